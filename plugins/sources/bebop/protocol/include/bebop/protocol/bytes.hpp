#pragma once
// Little-endian byte writing and bounds-checked reading: every ARSDK3 field is little endian
// (RTP, which is big endian, has its own code in rtp.cpp).

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace bebop::proto {

using Bytes = std::vector<std::uint8_t>;

class ByteWriter {
 public:
  explicit ByteWriter(Bytes* out) : out_(out) {}
  void u8(std::uint8_t v) { out_->push_back(v); }
  void i8(std::int8_t v) { out_->push_back(static_cast<std::uint8_t>(v)); }
  void u16(std::uint16_t v) { put(v, 2); }
  void u32(std::uint32_t v) { put(v, 4); }
  void i32(std::int32_t v) { put(static_cast<std::uint32_t>(v), 4); }
  void u64(std::uint64_t v) { put(v, 8); }
  void f32(float v) {
    std::uint32_t u;
    std::memcpy(&u, &v, 4);
    put(u, 4);
  }
  void f64(double v) {
    std::uint64_t u;
    std::memcpy(&u, &v, 8);
    put(u, 8);
  }
  void str(const std::string& s) {  // ARCommands strings: NUL-terminated
    out_->insert(out_->end(), s.begin(), s.end());
    out_->push_back(0);
  }
  void raw(const std::uint8_t* p, std::size_t n) { out_->insert(out_->end(), p, p + n); }

 private:
  void put(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_->push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  Bytes* out_;
};

// Reads fields in order; a read past the end sets ok() false and returns 0 (no exceptions on
// the hot path, and a fuzzer can feed it anything).
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}
  bool ok() const { return ok_; }
  std::size_t remaining() const { return ok_ ? n_ - pos_ : 0; }
  std::size_t position() const { return pos_; }
  std::uint8_t u8() { return static_cast<std::uint8_t>(get(1)); }
  std::int8_t i8() { return static_cast<std::int8_t>(get(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(get(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(get(4)); }
  std::int32_t i32() { return static_cast<std::int32_t>(get(4)); }
  std::uint64_t u64() { return get(8); }
  float f32() {
    const std::uint32_t u = u32();
    float v;
    std::memcpy(&v, &u, 4);
    return v;
  }
  double f64() {
    const std::uint64_t u = u64();
    double v;
    std::memcpy(&v, &u, 8);
    return v;
  }
  std::string str() {
    if (!ok_) return {};
    const void* z = std::memchr(p_ + pos_, 0, n_ - pos_);
    if (!z) {
      ok_ = false;
      return {};
    }
    const std::size_t len = static_cast<const std::uint8_t*>(z) - (p_ + pos_);
    std::string s(reinterpret_cast<const char*>(p_ + pos_), len);
    pos_ += len + 1;
    return s;
  }

 private:
  std::uint64_t get(int n) {
    if (!ok_ || n_ - pos_ < static_cast<std::size_t>(n)) {
      ok_ = false;
      return 0;
    }
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p_[pos_ + i]) << (8 * i);
    pos_ += n;
    return v;
  }
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace bebop::proto
