#pragma once
// FNV-1a, 64 bits: the hash of a bake's inputs (the asset's scene hash, baker.h sceneHash; a
// library's input stamps, tools/asset_library.h). Not cryptographic: it tells changes apart.
#include <cstddef>
#include <cstdint>

namespace caustica {

class Fnv1a {
 public:
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ b[i]) * 0x100000001B3ull;
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
  [[nodiscard]] std::uint64_t digest() const { return h_; }

 private:
  std::uint64_t h_ = 0xCBF29CE484222325ull;
};

}  // namespace caustica
