#pragma once
// Output files of a command (--json, --report, ...), checked before the work starts rather than
// after minutes of it: each must be writable (checked without truncating an existing file, and
// leaving no file behind), not empty, and no two flags may name the same file. Errors are
// std::invalid_argument naming the flag.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace prefpush::cli {

inline bool writable(const std::string& file) {
  std::error_code ec;
  const bool existed = std::filesystem::exists(file, ec);
  const bool ok = static_cast<bool>(std::ofstream(file, std::ios::app));
  if (ok && !existed) std::filesystem::remove(file, ec);
  return ok;
}

// The same file however it is spelt ("a.html", "./a.html", "dir/../a.html").
inline bool same_file(const std::string& a, const std::string& b) {
  std::error_code ea, eb;
  const auto ca = std::filesystem::weakly_canonical(a, ea),
             cb = std::filesystem::weakly_canonical(b, eb);
  return ea || eb ? a == b : ca == cb;
}

// outputs: (flag, file as given; empty when the flag was not given).
inline void check_outputs(const CLI::App& app,
                          const std::vector<std::pair<std::string, std::string>>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto& [flag, file] = outputs[i];
    if (app.count(flag) && file.empty()) throw std::invalid_argument(flag + ": empty file name");
    if (file.empty()) continue;
    for (std::size_t k = 0; k < i; ++k)
      if (!outputs[k].second.empty() && same_file(outputs[k].second, file))
        throw std::invalid_argument(outputs[k].first + " and " + flag + " name the same file");
    if (!writable(file)) throw std::invalid_argument(flag + ": cannot write " + file);
  }
}

}  // namespace prefpush::cli
