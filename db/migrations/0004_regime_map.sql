-- gouge results store, schema version 4: the regime map (a study of references only over
-- pressure x shear speed). Definitions: docs/reference/database.md.

-- reference: its driving speed V (L0/t0), read back from its parameters for the rows of older
-- schemas; NULL for other runs
ALTER TABLE runs ADD COLUMN velocity REAL;
UPDATE runs SET velocity = json_extract(params_json, '$.shear.velocity') WHERE kind = 'reference';

-- The regime of each finished reference over the second half of its drive distance
-- (orchestrator/measure/regime_class.hpp, docs/regime-map/README.md).
CREATE TABLE regimes (
    reference_id     TEXT PRIMARY KEY REFERENCES runs(id),
    drive_distance   REAL NOT NULL,     -- D = V x the shear's duration (L0)
    window_begin     REAL NOT NULL,     -- the statistics: from the drive's midpoint (t0)
    window_end       REAL NOT NULL,     -- to the end of shear (t0)
    slips            INTEGER NOT NULL,  -- slips in the window (the one slip rule)
    slip_rate        REAL NOT NULL,     -- slips per L0 of drive: slips / (D/2)
    slip_rate_se     REAL NOT NULL,     -- sqrt(max(slips, 1)) / (D/2)
    k_jump           REAL,              -- median over the slips of peak K_bulk / background; NULL: no slip
    k_jump_log_se    REAL,              -- standard error of log10 of that median; NULL: fewer than 2 slips
    mu_p5            REAL NOT NULL,
    mu_p50           REAL NOT NULL,
    mu_p95           REAL NOT NULL,
    mu_spread_se     REAL NOT NULL,     -- standard error of mu_p95 - mu_p5 (5 blocks)
    sigma_p5_mpa     REAL NOT NULL,     -- normal stress on the driver's outer sheet (MPa)
    sigma_p95_mpa    REAL NOT NULL,
    class            TEXT NOT NULL
                     CHECK (class IN ('stick-slip', 'steady sliding', 'transitional')),
    borderline       INTEGER NOT NULL,  -- 1: a rule's value within 2 standard errors of its threshold
    borderline_rules TEXT               -- which: slip_rate, k_jump, mu_spread (comma-separated)
);
