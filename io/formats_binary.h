#pragma once
/// Helpers shared by the binary mesh formats (openCARP .bpts/.belem/.blon, Gmsh binary):
/// a bounds-checked reader over bytes in memory with optional byte swapping, whose errors
/// name the file and the byte offset.
#include "core/errors.h"

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

namespace ecgtwin::io {

template <class T>
T byte_swapped(T v) {
  static_assert(std::is_trivially_copyable_v<T>);
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  std::memcpy(&v, b, sizeof(T));
  return v;
}

inline bool host_is_little_endian() {
  const uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

class ByteReader {
public:
  ByteReader(std::string path, std::string_view data, size_t pos = 0, bool swap = false)
      : path_(std::move(path)), data_(data), pos_(pos), swap_(swap) {}

  template <class T>
  T get(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return swap_ ? byte_swapped(v) : v;
  }
  /// Throws unless `n` more bytes are there.
  void need(size_t n, const char* what) const {
    if (n > data_.size() - pos_)
      fail(std::string("truncated: ") + what + " needs " + std::to_string(n) + " bytes, " +
           std::to_string(data_.size() - pos_) + " left");
  }
  /// Throws unless `count` records of `bytes` each fit in what is left.
  void check_count(unsigned long long count, size_t bytes, const char* what) const {
    if (bytes && count > (data_.size() - pos_) / bytes)
      fail(std::string(what) + " count " + std::to_string(count) + " needs " +
           "more bytes than the file has left (" + std::to_string(data_.size() - pos_) + ")");
  }
  [[noreturn]] void fail(const std::string& message) const {
    throw FormatError(path_, "byte " + std::to_string(pos_) + ": " + message);
  }
  size_t pos() const { return pos_; }
  void set_pos(size_t p) { pos_ = p; }
  size_t remaining() const { return data_.size() - pos_; }
  bool swap() const { return swap_; }
  void set_swap(bool s) { swap_ = s; }

private:
  std::string path_;
  std::string_view data_;
  size_t pos_;
  bool swap_;
};

} // namespace ecgtwin::io
