#pragma once
// Output files of a command (--json, --report, ...), checked before the work starts rather than
// after minutes of it: each must be writable (checked without truncating an existing file, and
// leaving no file behind), not empty, and no two flags may name the same file, nor an output the
// command's input (a database or model would be overwritten by its own analysis). Errors are
// std::invalid_argument naming the flag. The files are then written whole or not at all.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace prefpush::cli {

inline bool writable(const std::string& file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool existed = fs::exists(file, ec);
  // Through a dangling link (or a chain of them) the open creates the file at its end: that one
  // goes, the links stay.
  fs::path created = file;
  for (int hops = 0; hops < 40 && fs::is_symlink(fs::symlink_status(created, ec)); ++hops) {
    const fs::path target = fs::read_symlink(created, ec);
    created = target.is_absolute() ? target : created.parent_path() / target;
  }
  const bool ok = static_cast<bool>(std::ofstream(file, std::ios::app));
  if (ok && !existed) fs::remove(created, ec);
  return ok;
}

// The same file however it is spelt ("a.html", "./a.html", "dir/../a.html", "/abs/a.html"),
// whether it exists yet or not.
inline bool same_file(const std::string& a, const std::string& b) {
  std::error_code ea, eb;
  const auto ca = std::filesystem::weakly_canonical(std::filesystem::absolute(a, ea), ea),
             cb = std::filesystem::weakly_canonical(std::filesystem::absolute(b, eb), eb);
  return ea || eb ? a == b : ca == cb;
}

// The input itself or one of the files SQLite keeps beside a database: overwriting its -wal
// loses what a running server has not yet checkpointed, and SQLite deletes it on close anyway.
inline bool names_input(const std::string& file, const std::string& input) {
  for (const char* suffix : {"", "-wal", "-shm", "-journal"})
    if (same_file(input + suffix, file)) return true;
  return false;
}

using NamedFiles = std::vector<std::pair<std::string, std::string>>;  // (flag, file as given)

// outputs: empty file when the flag was not given; inputs: the files the command reads.
inline void check_outputs(const CLI::App& app, const NamedFiles& outputs,
                          const NamedFiles& inputs = {}) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto& [flag, file] = outputs[i];
    if (app.count(flag) && file.empty()) throw std::invalid_argument(flag + ": empty file name");
    if (file.empty()) continue;
    for (std::size_t k = 0; k < i; ++k)
      if (!outputs[k].second.empty() && same_file(outputs[k].second, file))
        throw std::invalid_argument(outputs[k].first + " and " + flag + " name the same file");
    for (const auto& [in_flag, in_file] : inputs)
      if (!in_file.empty() && names_input(file, in_file))
        throw std::invalid_argument(flag + " names the file of " + in_flag +
                                    ": it would be overwritten");
    if (!writable(file)) throw std::invalid_argument(flag + ": cannot write " + file);
  }
}

// Writes text to a temporary file beside `file` and renames it over `file`, so that a full disk
// or a kill leaves the previous content, never a truncated one. A file that exists and is not a
// regular one (/dev/stdout, a pipe) is written in place.
// A writable file in a folder that is not writable is also written in place.
inline bool write_whole_file(const std::string& file, const std::string& text) {
  namespace fs = std::filesystem;
  auto in_place = [&] {
    std::ofstream out(file);
    out << text;
    return static_cast<bool>(out.flush());
  };
  std::error_code ec;
  if (fs::exists(file, ec) && !fs::is_regular_file(file, ec)) return in_place();
  // Through a symbolic link, the file it names is replaced; the link stays. (A file not there
  // yet is not an error here: symlink_status reports it in ec.)
  const bool link = fs::is_symlink(fs::symlink_status(file, ec));
  ec.clear();
  const fs::path target = link ? fs::canonical(file, ec) : fs::path(file);
  if (ec) return in_place();
  const std::string tmp = target.string() + ".tmp-" + std::to_string(::getpid());
  std::ofstream out(tmp, std::ios::trunc);
  if (!out) return in_place();
  out << text;
  const bool written = static_cast<bool>(out.flush());
  out.close();
  std::error_code renamed;
  if (written) fs::rename(tmp, target, renamed);
  if (!written || renamed) fs::remove(tmp, ec);
  return written && !renamed;
}

}  // namespace prefpush::cli
