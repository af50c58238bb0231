#pragma once
// Versioned schema migrations, embedded into the binary at build time from
// store/migrations/NNN_name.sql and applied in order at start-up, each in its own transaction.
#include <string>
#include <vector>

#include "store/db.hpp"

namespace prefpush::store {

struct Migration {
  int version = 0;  // NNN of the file name
  std::string name;
  std::string sql;
};

// The embedded migrations, sorted by version.
const std::vector<Migration>& migrations();

// Applies the migrations not yet recorded in schema_migrations; returns how many were applied.
// Throws DbError when the database was written by a newer schema than this binary knows.
int migrate(Db& db);
int schema_version(Db& db);

}  // namespace prefpush::store
