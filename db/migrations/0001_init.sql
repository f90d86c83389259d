-- gouge results store, schema version 1.
-- The database is an index of the campaign folder: every run folder describes itself (run.json),
-- so the database can be rebuilt from the folder. Units are model units (L0, t0, M0) unless the
-- column name says otherwise (_mpa: MPa, _s: wall-clock seconds). Definitions: docs/reference/database.md.

CREATE TABLE campaigns (
    id          INTEGER PRIMARY KEY,
    name        TEXT NOT NULL,
    file        TEXT NOT NULL,            -- the campaign JSON as given
    spec_hash   TEXT NOT NULL,            -- hash of the canonical campaign JSON
    spec_json   TEXT NOT NULL,            -- the canonical campaign JSON
    created     REAL NOT NULL             -- unix time
);

CREATE TABLE runs (
    id              TEXT PRIMARY KEY,      -- hash of the run's canonical parameters
    campaign_id     INTEGER NOT NULL REFERENCES campaigns(id),
    kind            TEXT NOT NULL CHECK (kind IN ('consolidate', 'reference', 'perturbed')),
    pressure_mpa    REAL NOT NULL,         -- confining pressure sigma_n
    vibration_index INTEGER,               -- perturbed: which vibration time (0-based)
    t_prime         REAL,                  -- perturbed: vibration centre t' (t0)
    amplitude       REAL,                  -- perturbed: A (L0)
    parent          TEXT REFERENCES runs(id),  -- run whose checkpoint this run starts from
    state           TEXT NOT NULL DEFAULT 'pending'
                    CHECK (state IN ('pending', 'running', 'done', 'failed')),
    attempts        INTEGER NOT NULL DEFAULT 0,
    error           TEXT,                  -- last failure, one line
    started         REAL,                  -- unix time of the last start
    finished        REAL,                  -- unix time when done
    seconds         REAL,                  -- wall-clock seconds of the successful attempt
    steps           INTEGER,               -- solver steps of this run
    particles       INTEGER,
    progress        REAL,                  -- 0..1 of the running attempt
    output          TEXT,                  -- run file (HDF5), relative to the campaign folder
    checkpoint      TEXT,                  -- last checkpoint written, relative path
    provenance_json TEXT,                  -- gouge version, git hash, scene hash
    params_json     TEXT NOT NULL          -- the canonical parameters the id hashes
);
CREATE INDEX runs_by_kind ON runs (campaign_id, kind, pressure_mpa);

-- Fork points of a reference run: the checkpoint each perturbed run starts from.
CREATE TABLE fork_points (
    reference_id    TEXT NOT NULL REFERENCES runs(id),
    vibration_index INTEGER NOT NULL,
    t_prime         REAL NOT NULL,         -- vibration centre t' (t0)
    fork_time       REAL NOT NULL,         -- time of the checkpoint (t0), <= t' - 0.1
    checkpoint      TEXT NOT NULL,         -- relative path
    mu              REAL,                  -- reference friction coefficient at t'
    shear_stress    REAL,                  -- reference shear stress at t' (model units)
    PRIMARY KEY (reference_id, vibration_index)
);

-- Event measures of a perturbed run against its time-aligned reference (docs/reference/database.md).
CREATE TABLE measures (
    run_id              TEXT PRIMARY KEY REFERENCES runs(id),
    window_begin        REAL NOT NULL,     -- W = [t' - 4 tau, t' + T + 4 tau] (t0)
    window_end          REAL NOT NULL,
    mu_start            REAL NOT NULL,     -- reference mu at the start of W
    friction_drop       REAL NOT NULL,     -- max over W of (mu_ref - mu_pert)
    friction_drop_start REAL NOT NULL,     -- mu_pert at W's start minus min of mu_pert in W
    stress_drop         REAL NOT NULL,     -- friction_drop * sigma_n (model stress units)
    energy_release      REAL NOT NULL,     -- sum over W of (K_pert - K_ref) gammadot dt
    energy_integral     REAL NOT NULL,     -- integral over W of (K_pert - K_ref) dt
    rs_peak             REAL,              -- max over W of the slipping/sticking ratio
    rs_final            REAL,              -- slipping/sticking ratio at the end of W
    rs_ref_peak         REAL               -- the reference's max over W, for comparison
);

CREATE TABLE schema_version (version INTEGER NOT NULL);
INSERT INTO schema_version (version) VALUES (1);
