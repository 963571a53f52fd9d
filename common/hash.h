// FNV-1a, 64 bit: a stable hash of raw bytes, used for determinism checks (golden hashes).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace copo {

class Fnv1a {
 public:
  void Bytes(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
      h_ ^= p[i];
      h_ *= 0x100000001b3ULL;
    }
  }
  template <typename T>
  void Add(const T& value) {
    Bytes(&value, sizeof(T));
  }
  uint64_t digest() const { return h_; }

 private:
  uint64_t h_ = 0xcbf29ce484222325ULL;
};

}  // namespace copo
