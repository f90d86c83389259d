-- gouge results store, schema version 5: further readings of the study's measures, beside the
-- measures table (which they never change). Filled from the run files by `campaign query DIR
-- mu-readings | rs-groups | energy-exponents` and at the end of `campaign run` / `resume`.
-- Definitions: docs/reference/database.md, "Readings".

-- Per reference run: friction read four ways, in the loading phase and in the steady state.
CREATE TABLE mu_readings (
    run_id      TEXT NOT NULL REFERENCES runs(id),
    phase       TEXT NOT NULL CHECK (phase IN ('loading', 'steady')),
    reading     TEXT NOT NULL
                CHECK (reading IN ('driver', 'mean_normal', 'sum_normal', 'substrate')),
    t_begin     REAL NOT NULL,      -- the phase (t0)
    t_end       REAL NOT NULL,
    samples     INTEGER NOT NULL,   -- finite samples in the phase (0: the run file predates it)
    mean        REAL,
    p5          REAL,
    p95         REAL,
    in_range    REAL,               -- fraction of the samples within the paper's 0.1..0.3
    PRIMARY KEY (run_id, phase, reading)
);

-- Per perturbed run: slipping/sticking contacts per interaction group against the control.
CREATE TABLE rs_group_readings (
    run_id          TEXT NOT NULL REFERENCES runs(id),
    contact_group   TEXT NOT NULL CHECK (contact_group IN
                    ('all', 'gouge_gouge', 'gouge_hcp', 'gouge_roughness', 'gouge_block')),
    rs_peak         REAL,           -- max over W of the perturbed run's ratio
    rs_excess_peak  REAL,           -- max over W + extension of R_pert - R_control
    PRIMARY KEY (run_id, contact_group)
);

-- Per perturbed run: the energy release read several ways.
CREATE TABLE energy_readings (
    run_id          TEXT NOT NULL REFERENCES runs(id),
    k_series        TEXT NOT NULL CHECK (k_series IN ('total', 'bulk')),
    background      TEXT NOT NULL CHECK (background IN ('control', 'steady', 'before')),
    thickness       TEXT NOT NULL CHECK (thickness IN ('blocks', 'gouge')),
    span            TEXT NOT NULL CHECK (span IN ('W', 'W+extension')),
    k_background    REAL,           -- K_0 (model energy); NULL for the control's K
    energy          REAL,           -- sum of (K_pert - K_0) gammadot dt (model energy)
    PRIMARY KEY (run_id, k_series, background, thickness, span)
);
