-- gouge results store, schema version 2: twins of the control and the measures of
-- weakening. Definitions: docs/reference/database.md. Rows written by schema 1 keep NULL in the new columns.

-- perturbed, amplitude 0: the k-th twin (1..) of the control, forked with one gouge particle
-- nudged at round-off level; NULL for every other run (the control is amplitude 0, twin NULL)
ALTER TABLE runs ADD COLUMN twin INTEGER;

ALTER TABLE measures ADD COLUMN extension_end REAL;        -- the run's end: W's end + extension (t0)
ALTER TABLE measures ADD COLUMN friction_drop_cycle REAL;  -- max over W of the 3-period mean of mu_ref - mu_pert
ALTER TABLE measures ADD COLUMN friction_deficit REAL;     -- mean of mu_ref - mu_pert over the extension
ALTER TABLE measures ADD COLUMN energy_release_after REAL; -- E's sum over the extension
ALTER TABLE measures ADD COLUMN rs_excess_peak REAL;       -- max over W + extension of R_s,pert - R_s,ref
ALTER TABLE measures ADD COLUMN rs_excess_end REAL;        -- mean of R_s,pert - R_s,ref over the extension
