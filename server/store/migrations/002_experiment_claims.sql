-- An external robot runner (backend none) claims a pending experiment before it runs it, so that
-- two runners never execute the same push: status pending -> running -> reported.
ALTER TABLE experiments ADD COLUMN claimed_by INTEGER REFERENCES experts(id);
ALTER TABLE experiments ADD COLUMN claimed_at TEXT;
