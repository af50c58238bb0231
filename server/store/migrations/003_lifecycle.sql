-- 003: campaign status set by its owners (active | paused | closed; "completed" is derived from
-- the budget), skipped duels (a skip is not a vote), and who reported an experiment.
ALTER TABLE campaigns ADD COLUMN status TEXT NOT NULL DEFAULT 'active'
  CHECK (status IN ('active', 'paused', 'closed'));
-- A live duel its expert skipped leaves the campaign: it counts neither to the budget nor as open.
ALTER TABLE duels ADD COLUMN skipped_at TEXT;
-- A replayed or pool duel a remote expert skipped is no longer that expert's open duel.
ALTER TABLE assignments ADD COLUMN skipped_at TEXT;
ALTER TABLE experiments ADD COLUMN reported_by INTEGER REFERENCES experts(id);
