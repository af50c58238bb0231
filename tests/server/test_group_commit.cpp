// GroupCommit: concurrent jobs share a transaction; a failing job is rolled back alone; a job is
// acknowledged only once committed.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <stdexcept>
#include <thread>
#include <vector>

#include "store/group_commit.hpp"
#include "test_support.hpp"

using namespace prefpush;

namespace {

TEST(GroupCommit, FailingJobIsRolledBackAloneAndOthersAreCommitted) {
  const std::string dir = test::temp_dir();
  const std::string path = dir + "/g.db";
  {
    store::Db db(path);
    db.exec_script("CREATE TABLE t (k INTEGER PRIMARY KEY, v TEXT NOT NULL)");
    std::mutex m;
    store::GroupCommit gc(db, m);
    std::atomic<int> failures{0};
    std::vector<std::thread> threads;
    for (int i = 0; i < 40; ++i)
      threads.emplace_back([&, i] {
        try {
          gc.run([&] {
            db.prepare("INSERT INTO t (k, v) VALUES (?, 'x')").bind(1, i).run();
            if (i % 7 == 3) throw std::runtime_error("job fails after writing");
          });
        } catch (const std::runtime_error&) {
          ++failures;
        }
      });
    for (auto& t : threads) t.join();
    EXPECT_EQ(failures.load(), 6);  // i = 3, 10, 17, 24, 31, 38
  }
  // Reopened: every acknowledged job is stored, no failed one is.
  store::Db db(path);
  for (int i = 0; i < 40; ++i) {
    store::Stmt s = db.prepare("SELECT COUNT(*) FROM t WHERE k = ?");
    s.bind(1, i);
    ASSERT_TRUE(s.step());
    EXPECT_EQ(s.i64(0), i % 7 == 3 ? 0 : 1) << i;
  }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}

}  // namespace
