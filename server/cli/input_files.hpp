#pragma once
// Input files of a command (--rig, --problem learned:FILE): read whole, with an error that names
// the flag. A folder is refused by name (an ifstream opens one, and its first read throws an
// iostream error instead); pipes and /dev/stdin are read like files.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

namespace prefpush::cli {

inline std::string read_input_file(const std::string& path, const std::string& flag) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw std::invalid_argument(flag + ": '" + path + "' is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(flag + ": cannot read '" + path + "'");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace prefpush::cli
