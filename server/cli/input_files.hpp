#pragma once
// Input files of a command (--rig, --problem learned:FILE): read whole, with an error that names
// the flag. A folder is refused by name (an ifstream opens one, and its first read throws an
// iostream error instead); pipes and /dev/stdin are read like files.
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace prefpush::cli {

// Far above any rig file or learned cost (kilobytes to a few MiB): /dev/zero or a 3 GB file was
// read whole into memory before it was found not to be JSON (a CLI review).
constexpr std::size_t kMaxInputFileBytes = 64u << 20;

inline std::string read_input_file(const std::string& path, const std::string& flag) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw std::invalid_argument(flag + ": '" + path + "' is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(flag + ": cannot read '" + path + "'");
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxInputFileBytes)
      throw std::invalid_argument(flag + ": '" + path + "' is larger than " +
                                  std::to_string(kMaxInputFileBytes >> 20) + " MiB");
  }
  return text;
}

}  // namespace prefpush::cli
