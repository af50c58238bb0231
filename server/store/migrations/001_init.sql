-- 001: campaigns, experiments, duels, append-only votes, experts and hashed tokens.
-- Times are ISO-8601 UTC strings with milliseconds; ids are SQLite rowids (stable, never reused:
-- AUTOINCREMENT), so an id seen by a client keeps meaning the same thing.

CREATE TABLE experts (
  id         INTEGER PRIMARY KEY AUTOINCREMENT,
  name       TEXT    NOT NULL UNIQUE,
  role       TEXT    NOT NULL CHECK (role IN ('admin', 'expert', 'remote')),
  kind       TEXT    NOT NULL DEFAULT 'human' CHECK (kind IN ('human', 'oracle')),
  created_at TEXT    NOT NULL
);

-- Only the SHA-256 of a token is stored; the token itself is shown once.
CREATE TABLE tokens (
  id         INTEGER PRIMARY KEY AUTOINCREMENT,
  expert_id  INTEGER NOT NULL REFERENCES experts(id),
  sha256     TEXT    NOT NULL UNIQUE,
  created_at TEXT    NOT NULL,
  revoked_at TEXT
);

CREATE TABLE campaigns (
  id            INTEGER PRIMARY KEY AUTOINCREMENT,
  name          TEXT    NOT NULL,
  space_json    TEXT    NOT NULL,
  method        TEXT    NOT NULL,
  options_json  TEXT    NOT NULL,
  seed          INTEGER NOT NULL,
  init_duels    INTEGER NOT NULL CHECK (init_duels >= 0),
  budget        INTEGER NOT NULL CHECK (budget >= 1),
  backend       TEXT    NOT NULL,
  weights_json  TEXT    NOT NULL,
  remote_open   INTEGER NOT NULL DEFAULT 0,
  remote_budget INTEGER NOT NULL DEFAULT 0,
  created_by    INTEGER NOT NULL REFERENCES experts(id),
  created_at    TEXT    NOT NULL,
  -- engine OptimizerState (JSON) after the last proposal of the campaign's method; NULL before
  -- the first. Comparisons in it are replaced by the active votes at every step.
  state_json    TEXT,
  -- the method's recommendation at the last proposal (JSON array, caller's units)
  recommended_json TEXT
);

CREATE TABLE experiments (
  id              INTEGER PRIMARY KEY AUTOINCREMENT,
  campaign_id     INTEGER NOT NULL REFERENCES campaigns(id),
  params_json     TEXT    NOT NULL,          -- JSON array in the order of the space
  backend         TEXT    NOT NULL,
  seed            INTEGER NOT NULL,
  status          TEXT    NOT NULL,          -- pending | reported | success | timeout | out_of_bounds | contact_lost | error
  steps           INTEGER,
  j1              REAL,
  j2              REAL,
  j3              REAL,
  cost            REAL,
  metrics_json    TEXT,
  trajectory_json TEXT,
  error           TEXT,
  created_at      TEXT    NOT NULL,
  finished_at     TEXT
);
CREATE INDEX experiments_by_campaign ON experiments(campaign_id);

CREATE TABLE duels (
  id               INTEGER PRIMARY KEY AUTOINCREMENT,
  campaign_id      INTEGER NOT NULL REFERENCES campaigns(id),
  seq              INTEGER NOT NULL,         -- order of proposal within the campaign (1, 2, ...)
  source           TEXT    NOT NULL CHECK (source IN ('method', 'pool')),
  pool_expert_id   INTEGER REFERENCES experts(id),   -- the remote expert a pool duel was made for
  a_experiment_id  INTEGER NOT NULL REFERENCES experiments(id),
  b_experiment_id  INTEGER NOT NULL REFERENCES experiments(id),
  a_reused         INTEGER NOT NULL,
  b_reused         INTEGER NOT NULL,
  assigned_expert_id INTEGER REFERENCES experts(id), -- primary voter of a method duel
  recommended_json TEXT,                     -- the method's recommendation when it proposed this duel
  created_at       TEXT    NOT NULL,
  UNIQUE (campaign_id, seq)
);

-- Which expert was given which duel (duels:next is idempotent per expert through this table).
CREATE TABLE assignments (
  duel_id     INTEGER NOT NULL REFERENCES duels(id),
  expert_id   INTEGER NOT NULL REFERENCES experts(id),
  assigned_at TEXT    NOT NULL,
  PRIMARY KEY (duel_id, expert_id)
);
CREATE INDEX assignments_by_expert ON assignments(expert_id);

-- Append-only log. kind 'vote' carries an outcome and the client's vote_id; 'undo' and
-- 'restore' point at the vote they act on. A vote is active unless its latest undo/restore row
-- is an undo.
CREATE TABLE votes (
  id             INTEGER PRIMARY KEY AUTOINCREMENT,
  duel_id        INTEGER NOT NULL REFERENCES duels(id),
  expert_id      INTEGER NOT NULL REFERENCES experts(id),
  kind           TEXT    NOT NULL CHECK (kind IN ('vote', 'undo', 'restore')),
  outcome        TEXT    CHECK (outcome IN ('a', 'b', 'tie')),
  target_vote_id INTEGER REFERENCES votes(id),
  client_vote_id TEXT,
  created_at     TEXT    NOT NULL,
  CHECK ((kind = 'vote') = (outcome IS NOT NULL)),
  CHECK ((kind = 'vote') = (target_vote_id IS NULL))
);
CREATE UNIQUE INDEX votes_client_id ON votes(expert_id, client_vote_id) WHERE kind = 'vote';
CREATE INDEX votes_by_duel ON votes(duel_id);
CREATE INDEX votes_by_target ON votes(target_vote_id);

-- Per remote expert: the engine state of the pool-restricted model of that expert's votes.
CREATE TABLE expert_models (
  campaign_id INTEGER NOT NULL REFERENCES campaigns(id),
  expert_id   INTEGER NOT NULL REFERENCES experts(id),
  state_json  TEXT    NOT NULL,
  PRIMARY KEY (campaign_id, expert_id)
);
