#pragma once
// Bounds-checked little-endian reading and writing of byte buffers (NatNet). Every read checks
// the bytes left first, so a truncated or garbage packet gives a DecodeError, never a read out of
// bounds.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace prefpush::hw::robot {

static_assert(std::endian::native == std::endian::little,
              "NatNet codec assumes a little-endian host");

struct DecodeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ByteReader {
 public:
  explicit ByteReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}

  std::size_t offset() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }

  // Throws unless n bytes are left; `what` names the field in the message.
  void need(std::size_t n, const char* what) const {
    if (n > remaining())
      throw DecodeError(std::string("truncated packet: ") + what + " needs " + std::to_string(n) +
                        " bytes at offset " + std::to_string(pos_) + ", " +
                        std::to_string(remaining()) + " left");
  }

  template <typename T>
  T read(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }

  void skip(std::size_t n, const char* what) {
    need(n, what);
    pos_ += n;
  }

  // NUL-terminated string (the NUL is consumed, not returned).
  std::string read_cstring(const char* what) {
    const auto* begin = bytes_.data() + pos_;
    const void* nul = std::memchr(begin, 0, remaining());
    if (nul == nullptr)
      throw DecodeError(std::string("truncated packet: ") + what + " at offset " +
                        std::to_string(pos_) + " has no terminating NUL");
    const auto len = static_cast<std::size_t>(static_cast<const std::uint8_t*>(nul) - begin);
    std::string s(reinterpret_cast<const char*>(begin), len);
    pos_ += len + 1;
    return s;
  }

  // Fixed-size NUL-padded text field.
  std::string read_fixed_string(std::size_t n, const char* what) {
    need(n, what);
    const auto* begin = reinterpret_cast<const char*>(bytes_.data() + pos_);
    std::size_t len = 0;
    while (len < n && begin[len] != '\0') ++len;
    pos_ += n;
    return std::string(begin, len);
  }

  // An int32 count of records of at least min_record_bytes each: refuses negative counts and
  // counts the bytes left cannot hold (garbage counts after a parsing slip).
  std::size_t read_count(const char* what, std::size_t min_record_bytes) {
    const auto n = read<std::int32_t>(what);
    if (n < 0)
      throw DecodeError(std::string("bad packet: negative ") + what + " " + std::to_string(n));
    const auto count = static_cast<std::size_t>(n);
    if (min_record_bytes > 0 && count > remaining() / min_record_bytes)
      throw DecodeError(std::string("bad packet: ") + what + " " + std::to_string(n) +
                        " cannot fit in the " + std::to_string(remaining()) + " bytes left");
    return count;
  }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
};

class ByteWriter {
 public:
  template <typename T>
  void put(T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto at = bytes_.size();
    bytes_.resize(at + sizeof(T));
    std::memcpy(bytes_.data() + at, &v, sizeof(T));
  }
  template <typename T>
  void patch(std::size_t at, T v) {
    std::memcpy(bytes_.data() + at, &v, sizeof(T));
  }
  void put_cstring(const std::string& s) {
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
  }
  void put_fixed_string(const std::string& s, std::size_t n) {
    const auto at = bytes_.size();
    bytes_.resize(at + n, 0);
    std::memcpy(bytes_.data() + at, s.data(), std::min(s.size(), n - 1));
  }
  void put_zeros(std::size_t n) { bytes_.resize(bytes_.size() + n, 0); }
  std::size_t size() const { return bytes_.size(); }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

}  // namespace prefpush::hw::robot
