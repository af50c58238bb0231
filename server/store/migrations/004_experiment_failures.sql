-- 004: failed attempts of a push an external runner claimed (a safety stop on its robot, say).
-- Each is kept with its reason; the experiment goes back to pending, to be run again, so a
-- failed push is never reported, never voted on, and never silently dropped.
CREATE TABLE experiment_failures (
  id INTEGER PRIMARY KEY,
  experiment_id INTEGER NOT NULL REFERENCES experiments(id),
  expert_id INTEGER NOT NULL REFERENCES experts(id),
  reason TEXT NOT NULL,
  failed_at TEXT NOT NULL
);
CREATE INDEX experiment_failures_by_experiment ON experiment_failures(experiment_id);
