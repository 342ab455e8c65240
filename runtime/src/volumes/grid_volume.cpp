// The dense grid (volume type grid): trilinear interpolation of one cell lattice per light sample
// ([003] §4), and its fast paths: the samples' cache lines fetched together, and lookupBatch eight
// points at a time (grid_lookup_simd.h).
#include <algorithm>
#include <cmath>

#include "caustica/format/cell_encoding.h"
#include "caustica/octahedral.h"
#include "grid_lookup_simd.h"
#include "volumes/lattice.h"
#include "volumes/sample_volume.h"

namespace caustica {
namespace {

class GridVolume final : public BlendOfSamples<GridVolume> {
 public:
  explicit GridVolume(const format::AssetView& view) : view_(view), lattice_(view.header()), encoding_(view.header().encoding) {}

  void volumeFromRelative(glm::mat3& M, glm::vec3& b) const noexcept override { lattice_.cellsFromRelative(M, b); }

  // Trilinear on cell centres, times the receiver-normal factor.
  [[nodiscard]] glm::vec3 value(std::uint32_t s, const glm::vec3& v, const glm::vec3& n_s, const LookupOptions& o,
                                const float* angle) const noexcept {
    (void)angle;
    if (!lattice_.holds(v)) return glm::vec3(0.0f);
    const glm::vec3 rel = lattice_.relative(v);
    if (o.normal == NormalMode::Cosine && !(glm::dot(n_s, rel) < 0.0f)) return glm::vec3(0.0f);  // faces away: no fetch
    glm::vec3 dir(0.0f);
    const glm::vec3 rgb = cells(view_.payloadBytes(s), v, dir);  // fills dir first
    return rgb * normalFactor(rel, n_s, dir, o);
  }

  // The three fetches are independent: start all their cache misses before using any of them.
  void prefetch(const CausticFrame& frame, const glm::vec3* v) const noexcept {
    for (int k = 0; k < frame.count; ++k)
      if (frame.weight[k] > 0.0f) prefetchSample(frame.sample[k], v[k]);
  }

  [[nodiscard]] bool hasBatchPath() const noexcept override { return true; }
  [[nodiscard]] std::size_t blendBatch(const CausticFrame& frame, const glm::vec3* p, const glm::vec3* n, glm::vec3* rgb,
                                       std::size_t count) const noexcept override {
    GridBatch g;
    g.count = frame.count;
    for (int k = 0; k < frame.count; ++k)
      g.sample[k] = GridBatch::Sample{view_.payloadBytes(frame.sample[k]), frame.point[k], frame.offset[k], frame.normal[k], frame.weight[k]};
    g.n = lattice_.n, g.cell = lattice_.cell, g.lo = lattice_.lo, g.centre = lattice_.centre, g.encoding = encoding_;
    g.normal = frame.options.normal, g.delta = frame.options.delta, g.falloff = frame.falloff;
    return gridLookupSimd(g, p, n, rgb, count);
  }

  [[nodiscard]] glm::vec3 sampleValue(std::uint32_t s, const glm::vec3& p_object, const glm::vec3& n_object,
                                      const LookupOptions& options) const noexcept override {
    return value(s, lattice_.cellsOfObjectPoint(p_object), n_object, options, nullptr);
  }

  [[nodiscard]] glm::vec3 fluence(std::uint32_t s, const glm::vec3& v, glm::vec3& dir) const noexcept override {
    dir = glm::vec3(0.0f);
    if (!lattice_.holds(v)) return glm::vec3(0.0f);
    return cells(view_.fluenceBytes(s), v, dir);
  }
  [[nodiscard]] float cellLength(float r) const noexcept override {
    (void)r;
    return lattice_.cell;
  }
  [[nodiscard]] float reach() const noexcept override { return Lattice::reach(view_.header()); }
  [[nodiscard]] GpuLattice gpuLattice() const noexcept override { return Lattice::gpu(view_.header()); }
  [[nodiscard]] bool denseTextures() const noexcept override { return true; }
  // Its voxels are its cells.
  [[nodiscard]] int fieldResolution() const noexcept override { return lattice_.n; }
  void fieldVoxel(std::uint32_t s, int i, int j, int k, const glm::vec3&, glm::vec3& rgb, glm::vec3& dir) const noexcept override {
    const std::size_t n = std::size_t(lattice_.n);
    const format::Cell c = view_.cell(s, (std::size_t(k) * n + std::size_t(j)) * n + std::size_t(i));
    rgb = glm::vec3(c.rgb[0], c.rgb[1], c.rgb[2]);
    dir = glm::normalize(decodeOctahedral(c.dir[0], c.dir[1]));
  }

 private:
  // The trilinear value and luminance-weighted direction of a lattice of cells at v (inside).
  [[nodiscard]] glm::vec3 cells(const std::uint8_t* data, const glm::vec3& v, glm::vec3& dir) const noexcept {
    // The two cells per axis (clamped at the border) and their linear weights.
    const int n = lattice_.n;
    const glm::vec3 f0 = glm::floor(v);
    const glm::vec3 f = v - f0;
    std::size_t xs[2], ys[2], zs[2];
    for (int k = 0; k < 2; ++k) {
      xs[k] = std::size_t(std::clamp(int(f0.x) + k, 0, n - 1));
      ys[k] = std::size_t(std::clamp(int(f0.y) + k, 0, n - 1)) * std::size_t(n);
      zs[k] = std::size_t(std::clamp(int(f0.z) + k, 0, n - 1)) * std::size_t(n) * std::size_t(n);
    }
    const float wx[2] = {1 - f.x, f.x}, wy[2] = {1 - f.y, f.y}, wz[2] = {1 - f.z, f.z};
    // The encoding chosen once, not per cell.
    switch (encoding_) {
      case format::Encoding::HalfRgbOct16: return corners<format::Encoding::HalfRgbOct16>(data, xs, ys, zs, wx, wy, wz, dir);
      case format::Encoding::Rgb9e5Oct16: return corners<format::Encoding::Rgb9e5Oct16>(data, xs, ys, zs, wx, wy, wz, dir);
      default: return corners<format::Encoding::Float32RgbOct16>(data, xs, ys, zs, wx, wy, wz, dir);
    }
  }

  // The eight corners' weighted sum, for one encoding.
  template <format::Encoding E>
  static glm::vec3 corners(const std::uint8_t* data, const std::size_t xs[2], const std::size_t ys[2], const std::size_t zs[2],
                           const float wx[2], const float wy[2], const float wz[2], glm::vec3& dir) noexcept {
    glm::vec3 rgb(0.0f);
    dir = glm::vec3(0.0f);
    for (int k = 0; k < 8; ++k) {
      // Straight-line code: on random points a data-dependent branch mispredicts half the time.
      const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
      const float w = wx[dx] * wy[dy] * wz[dz];
      const format::Cell c = format::decodeCell(E, data, zs[dz] + ys[dy] + xs[dx]);
      rgb += w * glm::vec3(c.rgb[0], c.rgb[1], c.rgb[2]);
      dir += (w * luminance(c.rgb)) * decodeOctahedral(c.dir[0], c.dir[1]);
    }
    return rgb;
  }

  // Touches the four cache lines (y, z pairs; x pairs share one) that value() will read.
  void prefetchSample(std::uint32_t s, const glm::vec3& v) const noexcept {
#if defined(__GNUC__)
    if (!lattice_.holds(v)) return;
    const int n = lattice_.n;
    const std::uint8_t* data = view_.payloadBytes(s);
    const std::size_t bytes = format::cellBytes(encoding_);
    const int x = std::clamp(int(std::floor(v.x)), 0, n - 1), y = int(std::floor(v.y)), z = int(std::floor(v.z));
    for (int k = 0; k < 4; ++k) {
      const int yy = std::clamp(y + (k & 1), 0, n - 1), zz = std::clamp(z + (k >> 1), 0, n - 1);
      __builtin_prefetch(data + ((std::size_t(zz) * std::size_t(n) + std::size_t(yy)) * std::size_t(n) + std::size_t(x)) * bytes);
    }
#else
    (void)s, (void)v;
#endif
  }

  const format::AssetView& view_;
  Lattice lattice_;
  format::Encoding encoding_;
};

}  // namespace

std::unique_ptr<SampleVolume> makeGridVolume(const format::AssetView& view) { return std::make_unique<GridVolume>(view); }

}  // namespace caustica
