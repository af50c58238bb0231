// Output files of the CLI (server/cli/output_files.hpp): one file however it is spelt, and a
// write that fails leaves the previous content, not a truncated file.
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli/output_files.hpp"

namespace prefpush::cli {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

fs::path fresh_dir() {
  const fs::path d = fs::temp_directory_path() / ("prefpush-out-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(OutputFiles, OneFileHoweverItIsSpeltWhetherItExistsOrNot) {
  const fs::path d = fresh_dir();
  const std::string a = (d / "a.json").string();
  const fs::path cwd = fs::current_path();
  fs::current_path(d);
  EXPECT_TRUE(same_file("a.json", "./a.json"));  // neither exists: compared as absolute paths
  EXPECT_TRUE(same_file("a.json", a));
  EXPECT_TRUE(same_file("sub/../a.json", "a.json"));
  EXPECT_FALSE(same_file("a.json", "b.json"));
  std::ofstream("a.json") << "x";
  EXPECT_TRUE(same_file("./a.json", a));
  fs::current_path(cwd);
  fs::remove_all(d);
}

TEST(OutputFiles, AFailedWriteLeavesThePreviousContentAndNoTemporaryFile) {
  const fs::path d = fresh_dir();
  const fs::path f = d / "result.json";
  ASSERT_TRUE(write_whole_file(f.string(), "{\"previous\": true}\n"));
  EXPECT_EQ(read(f), "{\"previous\": true}\n");
  // A full disk, made by a file size limit of 4 KiB for this process (SIGXFSZ ignored, so the
  // write fails with EFBIG instead of killing the test).
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit small = old;
  small.rlim_cur = 4096;
  const auto old_handler = signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  const bool ok = write_whole_file(f.string(), std::string(100000, 'x'));
  const bool new_ok = write_whole_file((d / "new.json").string(), std::string(100000, 'x'));
  setrlimit(RLIMIT_FSIZE, &old);
  signal(SIGXFSZ, old_handler);
  EXPECT_FALSE(ok);
  EXPECT_FALSE(new_ok);
  EXPECT_FALSE(fs::exists(d / "new.json"));  // a new file is not left half written either
  EXPECT_EQ(read(f), "{\"previous\": true}\n");
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++files;
  EXPECT_EQ(files, 1);  // no temporary left beside it
  // Through a symbolic link: the file it names gets the text, the link stays a link.
  const fs::path link = d / "link.json";
  fs::create_symlink(f, link);
  ASSERT_TRUE(write_whole_file(link.string(), "new\n"));
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(read(f), "new\n");
  // Not a regular file: written in place; /dev/full fails every write.
  EXPECT_FALSE(write_whole_file("/dev/full", "x"));
  EXPECT_TRUE(write_whole_file("/dev/null", "x"));
  fs::remove_all(d);
}

// A CLI review: `analyse --json DB-wal` passed the check, wrote the live server's WAL over and
// reported success (SQLite deleted the file on close); and the writability check through a
// dangling link removed the link and left an empty file where it pointed.
TEST(OutputFiles, TheFilesSqliteKeepsBesideADatabaseAreItsFileToo) {
  const fs::path d = fresh_dir();
  const std::string db = (d / "p.db").string();
  CLI::App app;
  std::string json_flag;
  app.add_option("--json", json_flag);
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
    try {
      check_outputs(app, {{"--json", db + suffix}}, {{"--db", db}});
      ADD_FAILURE() << "accepted " << db << suffix;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--json names the file of --db"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_NO_THROW(check_outputs(app, {{"--json", db + ".json"}}, {{"--db", db}}));
  fs::remove_all(d);
}

TEST(OutputFiles, TheCheckThroughADanglingLinkLeavesTheLinkAndNoFile) {
  const fs::path d = fresh_dir();
  fs::create_symlink(d / "target.json", d / "link.json");
  EXPECT_TRUE(writable((d / "link.json").string()));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(d / "link.json")));
  EXPECT_FALSE(fs::exists(d / "target.json"));
  fs::create_directories(d / "sub");
  fs::create_symlink("../target2.json", d / "sub" / "rel.json");  // relative to the link's folder
  EXPECT_TRUE(writable((d / "sub" / "rel.json").string()));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(d / "sub" / "rel.json")));
  EXPECT_FALSE(fs::exists(d / "target2.json"));
  fs::create_symlink(d / "link3.json", d / "link2.json");  // link2 -> link3 -> (nothing)
  fs::create_symlink("target3.json", d / "link3.json");
  EXPECT_TRUE(writable((d / "link2.json").string()));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(d / "link3.json")));  // a review: it was removed
  EXPECT_FALSE(fs::exists(d / "target3.json"));
  fs::remove_all(d);
}

}  // namespace
}  // namespace prefpush::cli
