#ifndef OMNI_ESTIMATOR_NATNET_BYTE_READER_HPP
#define OMNI_ESTIMATOR_NATNET_BYTE_READER_HPP

// Bounds-checked little-endian reads over a byte span. A read past the end fails, leaves the
// reader failed for good, and yields zero, so a decoder can read a whole record and test ok()
// once.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>

namespace omni::estimator::natnet {

class ByteReader {
 public:
  explicit ByteReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}

  bool ok() const { return ok_; }
  std::size_t offset() const { return pos_; }
  std::size_t remaining() const { return ok_ ? bytes_.size() - pos_ : 0; }

  template <class T>
  T read() {
    T v{};
    if (!take(sizeof(T))) return v;
    std::memcpy(&v, bytes_.data() + pos_ - sizeof(T), sizeof(T));  // host is little-endian
    return v;
  }
  bool skip(std::size_t n) { return take(n); }
  // Moves to an absolute offset at or after the current one.
  bool seek(std::size_t to) { return to >= pos_ ? take(to - pos_) : fail(); }
  // A NUL-terminated string of at most max_len bytes before the NUL.
  bool read_cstring(std::string* out, std::size_t max_len = 256) {
    if (!ok_) return false;
    const std::size_t limit = std::min(bytes_.size() - pos_, max_len + 1);
    const void* nul = std::memchr(bytes_.data() + pos_, 0, limit);
    if (nul == nullptr) return fail();
    const auto len =
        static_cast<std::size_t>(static_cast<const std::uint8_t*>(nul) - (bytes_.data() + pos_));
    if (out != nullptr) out->assign(reinterpret_cast<const char*>(bytes_.data() + pos_), len);
    pos_ += len + 1;
    return true;
  }
  // A fixed-width, NUL-padded string field.
  bool read_fixed_string(std::string* out, std::size_t width) {
    if (!take(width)) return false;
    const char* start = reinterpret_cast<const char*>(bytes_.data() + pos_ - width);
    if (out != nullptr) out->assign(start, strnlen(start, width));
    return true;
  }

 private:
  bool take(std::size_t n) {
    if (!ok_ || n > bytes_.size() - pos_) return fail();
    pos_ += n;
    return true;
  }
  bool fail() {
    ok_ = false;
    return false;
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace omni::estimator::natnet

#endif  // OMNI_ESTIMATOR_NATNET_BYTE_READER_HPP
