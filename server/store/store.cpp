#include "store/store.hpp"

#include <sqlite3.h>

#include "store/migrations.hpp"

namespace prefpush::store {

namespace {
// Whether the open succeeds and the table has a row; false on any SQLite error.
bool has_migrations(const std::string& uri) {
  sqlite3* db = nullptr;
  bool found = false;
  if (sqlite3_open_v2(uri.c_str(), &db, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr) ==
      SQLITE_OK) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT COUNT(*) FROM schema_migrations", -1, &st, nullptr) ==
            SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW)
      found = sqlite3_column_int64(st, 0) > 0;
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return found;
}
}  // namespace

bool holds_prefpush_schema(const std::string& path) {
  std::string uri = "file:";
  for (const char c : path) {  // the three characters a file: URI gives a meaning
    if (c == '%')
      uri += "%25";
    else if (c == '?')
      uri += "%3f";
    else if (c == '#')
      uri += "%23";
    else
      uri += c;
  }
  // Read-only, which sees what a running server has in its WAL; where even that cannot open (a
  // read-only folder without the -shm file), as an immutable file.
  return has_migrations(uri) || has_migrations(uri + "?immutable=1");
}

Store::Store(const std::string& path)
    : db_(path), repo_(db_), read_db_(path), read_repo_(read_db_), group_(db_, mutex_) {
  migrate(db_);
}

}  // namespace prefpush::store
