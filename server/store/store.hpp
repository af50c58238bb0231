#pragma once
// The SQLite file of the server: a write connection with its lock and group committer, and a read
// connection with its own lock. Every unit of work runs inside read() or write(), which hold the
// lock and one transaction for the length of the callback, so no caller can touch the database
// unlocked or half-committed. In WAL mode readers see the last commit and never wait for a
// writer's fsync: fifty experts voting at once do not stall the views and the worker's reads.
#include <mutex>
#include <string>
#include <type_traits>

#include "store/db.hpp"
#include "store/group_commit.hpp"
#include "store/repo.hpp"

namespace prefpush::store {

// Whether the file is a SQLite database with at least one prefpush migration applied, read
// without writing (no WAL files, no schema). A command that analyses a given database checks this
// first: opening a Store on any other file would create prefpush's tables in it.
bool holds_prefpush_schema(const std::string& path);

class Store {
 public:
  // Opens (creating) the file and applies the pending migrations.
  explicit Store(const std::string& path);

  // One read transaction: a consistent snapshot of the last commit.
  template <class F>
  auto read(F&& f) {
    std::lock_guard lk(read_mutex_);
    ReadTransaction tx(read_db_);
    return f(read_repo_);
  }
  // One transaction, committed (synchronous=FULL) before write() returns; rolled back if f throws.
  template <class F>
  auto write(F&& f) {
    std::lock_guard lk(mutex_);
    Transaction tx(db_);
    if constexpr (std::is_void_v<decltype(f(repo_))>) {
      f(repo_);
      tx.commit();
    } else {
      auto out = f(repo_);
      tx.commit();
      return out;
    }
  }
  // Like write(), but writes that arrive together share one transaction and one fsync; f runs in
  // a savepoint of its own, so a throwing f is rolled back alone and its exception rethrown here.
  template <class F>
  void write_grouped(F&& f) {
    group_.run([&] { f(repo_); });
  }

 private:
  Db db_;
  std::mutex mutex_;
  Repo repo_;
  Db read_db_;
  std::mutex read_mutex_;
  Repo read_repo_;
  GroupCommit group_;  // last: its thread uses the members above
};

}  // namespace prefpush::store
