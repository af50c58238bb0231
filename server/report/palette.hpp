#pragma once
// Series colours of the reports: Okabe and Ito's palette, told apart by people with colour
// vision deficiency; lines also differ by dash pattern so a greyscale print keeps them apart.
#include <array>
#include <string>

namespace prefpush::report {

inline const std::string& colour(int i) {
  static const std::array<std::string, 7> c = {"#0072B2", "#E69F00", "#009E73", "#CC79A7",
                                               "#56B4E9", "#D55E00", "#000000"};
  return c[static_cast<std::size_t>(((i % 7) + 7) % 7)];
}

// "" (solid) for the first seven series, then dashes.
inline std::string dash(int i) {
  static const std::array<std::string, 3> d = {"", "6 3", "2 2"};
  return d[static_cast<std::size_t>((((i / 7) % 3) + 3) % 3)];
}

inline const std::string kAgree = "#009E73", kDisagree = "#D55E00", kTie = "#999999";

}  // namespace prefpush::report
