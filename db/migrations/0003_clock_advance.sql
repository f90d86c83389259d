-- gouge results store, schema version 3: the clock advance of the next slip at
-- stick-slip, for the perturbed runs a campaign's `clock_advance` continues until the reference's
-- next slip. Definitions: docs/reference/database.md. Other rows keep NULL.

ALTER TABLE measures ADD COLUMN next_slip REAL;      -- start of this run's first slip after W (t0)
ALTER TABLE measures ADD COLUMN ref_next_slip REAL;  -- the same in the reference
ALTER TABLE measures ADD COLUMN clock_advance REAL;  -- ref_next_slip - next_slip (t0): > 0, the slip came early
