#include "store/db.hpp"

#include <sqlite3.h>

namespace prefpush::store {
namespace {
[[noreturn]] void fail(sqlite3* db, int rc, const std::string& what) {
  throw DbError(what + ": " + (db ? sqlite3_errmsg(db) : sqlite3_errstr(rc)), rc);
}
}  // namespace

bool DbError::is_constraint() const {
  return (code_ & 0xff) == SQLITE_CONSTRAINT;
}

Stmt::~Stmt() {
  if (s_) {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
}

Stmt& Stmt::bind(int i, std::int64_t v) {
  if (int rc = sqlite3_bind_int64(s_, i, v); rc != SQLITE_OK)
    fail(sqlite3_db_handle(s_), rc, "bind");
  return *this;
}
Stmt& Stmt::bind(int i, double v) {
  if (int rc = sqlite3_bind_double(s_, i, v); rc != SQLITE_OK)
    fail(sqlite3_db_handle(s_), rc, "bind");
  return *this;
}
Stmt& Stmt::bind(int i, const std::string& v) {
  if (int rc = sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
      rc != SQLITE_OK)
    fail(sqlite3_db_handle(s_), rc, "bind");
  return *this;
}
Stmt& Stmt::bind(int i, std::nullptr_t) {
  if (int rc = sqlite3_bind_null(s_, i); rc != SQLITE_OK) fail(sqlite3_db_handle(s_), rc, "bind");
  return *this;
}

bool Stmt::step() {
  const int rc = sqlite3_step(s_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail(sqlite3_db_handle(s_), rc, std::string("step '") + sqlite3_sql(s_) + "'");
}

void Stmt::run() {
  while (step()) {
  }
}

bool Stmt::is_null(int col) const {
  return sqlite3_column_type(s_, col) == SQLITE_NULL;
}
std::int64_t Stmt::i64(int col) const {
  return sqlite3_column_int64(s_, col);
}
double Stmt::f64(int col) const {
  return sqlite3_column_double(s_, col);
}
std::string Stmt::text(int col) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(s_, col));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(s_, col)))
           : std::string();
}
std::optional<std::int64_t> Stmt::opt_i64(int col) const {
  if (is_null(col)) return std::nullopt;
  return i64(col);
}
std::optional<double> Stmt::opt_f64(int col) const {
  if (is_null(col)) return std::nullopt;
  return f64(col);
}
std::optional<std::string> Stmt::opt_text(int col) const {
  if (is_null(col)) return std::nullopt;
  return text(col);
}

Db::Db(const std::string& path) {
  const int rc =
      sqlite3_open_v2(path.c_str(), &db_,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = "open '" + path + "': " + (db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc));
    sqlite3_close(db_);
    db_ = nullptr;
    throw DbError(msg, rc);
  }
  sqlite3_busy_timeout(db_, 5000);
  exec_script("PRAGMA journal_mode=WAL; PRAGMA foreign_keys=ON; PRAGMA synchronous=FULL;");
  // journal_mode can silently stay on another mode (e.g. in-memory databases): check it.
  Stmt s = prepare("PRAGMA journal_mode");
  if (s.step() && s.text(0) != "wal" && path != ":memory:")
    throw DbError("open '" + path + "': WAL journal mode not available", SQLITE_ERROR);
}

Db::~Db() {
  for (auto& [sql, st] : cache_) sqlite3_finalize(st);
  sqlite3_close(db_);
}

Stmt Db::prepare(const std::string& sql) {
  auto it = cache_.find(sql);
  if (it != cache_.end()) return Stmt(it->second);
  sqlite3_stmt* st = nullptr;
  const int rc = sqlite3_prepare_v3(db_, sql.c_str(), static_cast<int>(sql.size()),
                                    SQLITE_PREPARE_PERSISTENT, &st, nullptr);
  if (rc != SQLITE_OK) fail(db_, rc, "prepare '" + sql + "'");
  cache_.emplace(sql, st);
  return Stmt(st);
}

void Db::exec_script(const std::string& sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    std::string msg = err ? err : sqlite3_errstr(rc);
    sqlite3_free(err);
    throw DbError("exec: " + msg, rc);
  }
}

std::int64_t Db::last_insert_rowid() const {
  return sqlite3_last_insert_rowid(db_);
}
int Db::changes() const {
  return sqlite3_changes(db_);
}

Transaction::Transaction(Db& db) : db_(db) {
  db_.prepare("BEGIN IMMEDIATE").run();
}
Transaction::~Transaction() {
  if (!done_) {
    try {
      db_.prepare("ROLLBACK").run();
    } catch (...) {
      // A failed rollback leaves SQLite to roll back on close; nothing more can be done here.
    }
  }
}
void Transaction::commit() {
  db_.prepare("COMMIT").run();
  done_ = true;
}

ReadTransaction::ReadTransaction(Db& db) : db_(db) {
  db_.prepare("BEGIN").run();
}
ReadTransaction::~ReadTransaction() {
  try {
    db_.prepare("COMMIT").run();
  } catch (...) {
    // Ending a read transaction cannot lose data; SQLite ends it on close at the latest.
  }
}

}  // namespace prefpush::store
