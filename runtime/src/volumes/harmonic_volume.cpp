// Spherical-harmonic volumes (encoding sh_half, [003] §4's compression over light directions):
// one payload for every light, per cell (grid) or shell vertex (shells) the order^2 coefficients
// of RGB and of the luminance-weighted direction. A lookup interpolates in space as the
// per-sample kinds do (trilinear; radial and barycentric) and evaluates the fit at the frame's
// light, Y_k(L) from spherical_harmonics.h, instead of blending three light samples.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "caustica/format/cell_encoding.h"
#include "caustica/geodesic_sphere.h"
#include "caustica/spherical_harmonics.h"
#include "volumes/lattice.h"
#include "volumes/sample_volume.h"
#include "volumes/shell_radii.h"

namespace caustica {
namespace {

// The value of a set of harmonic cells: RGB and the luminance-weighted direction at a point,
// sum over cells c of w_c sum_k Y_k(L) a_ck (6 channels), the negative lobes of a low-order fit
// clamped away in RGB only at the end.
struct HarmonicCells {
  const std::uint8_t* data = nullptr;
  int coefficients = 0;  // order^2
  std::uint64_t cell_bytes = 0;

  // Accumulates w * (the cell's coefficients) into acc (coefficients x 6 floats).
  void add(std::uint64_t cell, float w, float* acc) const noexcept {
    const std::uint8_t* p = data + cell * cell_bytes;
    for (int i = 0; i < coefficients * 6; ++i) {
      std::uint16_t h;
      std::memcpy(&h, p + 2 * i, 2);
      acc[i] += w * format::halfToFloat(h);
    }
  }
  // Evaluates the accumulated coefficients at the light: RGB (clamped to >= 0) and direction.
  [[nodiscard]] glm::vec3 evaluate(const float* acc, const float* Y, glm::vec3& dir) const noexcept {
    float v[6] = {0, 0, 0, 0, 0, 0};
    for (int k = 0; k < coefficients; ++k)
      for (int c = 0; c < 6; ++c) v[c] += Y[k] * acc[6 * k + c];
    dir = glm::vec3(v[3], v[4], v[5]);
    return glm::max(glm::vec3(v[0], v[1], v[2]), glm::vec3(0.0f));
  }
};

constexpr int kMaxAcc = kMaxHarmonicOrder * kMaxHarmonicOrder * 6;

// What both kinds share: the one payload, the fit at the frame's light, the receiver factor.
class HarmonicVolume : public SampleVolume {
 public:
  explicit HarmonicVolume(const format::AssetView& view)
      : view_(view), order_(int(format::harmonicOrder(view.header()))),
        cells_{view.payloadBytes(0), order_ * order_, format::payloadCellBytes(view.header())} {}

  [[nodiscard]] glm::vec3 blend(const CausticFrame& frame, const glm::vec3& p, const glm::vec3& n) const noexcept final {
    if (frame.count < 1) return glm::vec3(0.0f);
    float Y[kMaxHarmonicOrder * kMaxHarmonicOrder];
    harmonicBasis(order_, frame.light_object, Y);
    return at(frame.point[0] * p + frame.offset[0], frame.normal[0] * n, Y, frame.options);
  }
  // The fit at the light of the asset's one light-table entry (its direction: the tools' view of
  // "sample 0").
  [[nodiscard]] glm::vec3 sampleValue(std::uint32_t s, const glm::vec3& p_object, const glm::vec3& n_object,
                                      const LookupOptions& options) const noexcept override {
    (void)s;
    float Y[kMaxHarmonicOrder * kMaxHarmonicOrder];
    const auto& d = view_.lights()[0].direction;
    harmonicBasis(order_, glm::vec3(d[0], d[1], d[2]), Y);
    return at(coordinatesOfObjectPoint(p_object), n_object, Y, options);
  }
  void fieldVoxel(std::uint32_t s, int i, int j, int k, const glm::vec3& p, glm::vec3& rgb, glm::vec3& dir) const noexcept override {
    (void)s, (void)i, (void)j, (void)k;
    const glm::vec3 O(view_.header().centre[0], view_.header().centre[1], view_.header().centre[2]);
    const float r = glm::length(p - O);
    LookupOptions cosine;
    cosine.normal = NormalMode::Cosine;
    rgb = r > 0.0f ? sampleValue(0, p, (O - p) / r, cosine) : glm::vec3(0.0f);
    dir = r > 0.0f ? (p - O) / r : glm::vec3(0.0f, 0.0f, 1.0f);
  }

 protected:
  // The kind's own coordinates of an object point, and its interpolated coefficients there
  // (false outside the volume); rel = p' - O.
  [[nodiscard]] virtual glm::vec3 coordinatesOfObjectPoint(const glm::vec3& p_object) const noexcept = 0;
  [[nodiscard]] virtual bool interpolate(const glm::vec3& v, float* acc, glm::vec3& rel) const noexcept = 0;

  [[nodiscard]] glm::vec3 at(const glm::vec3& v, const glm::vec3& n_s, const float* Y, const LookupOptions& o) const noexcept {
    float acc[kMaxAcc];
    std::fill(acc, acc + order_ * order_ * 6, 0.0f);
    glm::vec3 rel(0.0f);
    if (!interpolate(v, acc, rel)) return glm::vec3(0.0f);
    if (o.normal == NormalMode::Cosine && !(glm::dot(n_s, rel) < 0.0f)) return glm::vec3(0.0f);
    glm::vec3 dir(0.0f);
    const glm::vec3 rgb = cells_.evaluate(acc, Y, dir);
    return rgb * normalFactor(rel, n_s, dir, o);
  }

  const format::AssetView& view_;
  int order_;
  HarmonicCells cells_;
};

class HarmonicGridVolume final : public HarmonicVolume {
 public:
  explicit HarmonicGridVolume(const format::AssetView& view) : HarmonicVolume(view), lattice_(view.header()) {}
  void volumeFromRelative(glm::mat3& M, glm::vec3& b) const noexcept override { lattice_.cellsFromRelative(M, b); }
  [[nodiscard]] float cellLength(float r) const noexcept override {
    (void)r;
    return lattice_.cell;
  }
  [[nodiscard]] float reach() const noexcept override { return Lattice::reach(view_.header()); }
  [[nodiscard]] GpuLattice gpuLattice() const noexcept override { return Lattice::gpu(view_.header()); }
  [[nodiscard]] int fieldResolution() const noexcept override { return lattice_.n; }

 private:
  [[nodiscard]] glm::vec3 coordinatesOfObjectPoint(const glm::vec3& p) const noexcept override { return lattice_.cellsOfObjectPoint(p); }
  // Trilinear on cell centres, clamped at the border (as grid_volume.cpp).
  [[nodiscard]] bool interpolate(const glm::vec3& v, float* acc, glm::vec3& rel) const noexcept override {
    if (!lattice_.holds(v)) return false;
    rel = lattice_.relative(v);
    const std::size_t n = std::size_t(lattice_.n);
    const glm::vec3 f0 = glm::floor(v), f = v - f0;
    const float wx[2] = {1 - f.x, f.x}, wy[2] = {1 - f.y, f.y}, wz[2] = {1 - f.z, f.z};
    for (int k = 0; k < 8; ++k) {
      const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
      const std::size_t x = std::size_t(std::clamp(int(f0.x) + dx, 0, lattice_.n - 1));
      const std::size_t y = std::size_t(std::clamp(int(f0.y) + dy, 0, lattice_.n - 1));
      const std::size_t z = std::size_t(std::clamp(int(f0.z) + dz, 0, lattice_.n - 1));
      cells_.add((z * n + y) * n + x, wx[dx] * wy[dy] * wz[dz], acc);
    }
    return true;
  }

  Lattice lattice_;
};

class HarmonicShellVolume final : public HarmonicVolume {
 public:
  explicit HarmonicShellVolume(const format::AssetView& view)
      : HarmonicVolume(view), sphere_(view.header().shell_level), vertices_(sphere_.vertices().size()),
        centre_(view.header().centre[0], view.header().centre[1], view.header().centre[2]) {}
  [[nodiscard]] float cellLength(float r) const noexcept override { return shellSpacing(view_.shellRadii(), r); }
  [[nodiscard]] float reach() const noexcept override { return view_.header().volume_radius; }
  [[nodiscard]] GpuLattice gpuLattice() const noexcept override {
    return GpuLattice{float(view_.header().shell_count), 0.0f, view_.shellRadii().back()};
  }

 private:
  [[nodiscard]] glm::vec3 coordinatesOfObjectPoint(const glm::vec3& p) const noexcept override { return p - centre_; }
  // Linear in radius between the two shells around the point, barycentric on the geodesic
  // triangle holding its direction (as shell_volume.cpp).
  [[nodiscard]] bool interpolate(const glm::vec3& v, float* acc, glm::vec3& rel) const noexcept override {
    const std::vector<float>& radii = view_.shellRadii();
    const float r = glm::length(v);
    if (!(r >= radii.front() && r <= radii.back())) return false;
    rel = v;
    const ShellBracket b = bracketShells(radii, r);
    const GeodesicSphere::Location loc = sphere_.locate(v);
    for (int k = 0; k < 3; ++k)
      for (int side = 0; side < 2; ++side)
        cells_.add((side ? b.outer : b.inner) * vertices_ + loc.vertex[std::size_t(k)], loc.weight[k] * (side ? b.t : 1.0f - b.t), acc);
    return true;
  }

  GeodesicSphere sphere_;
  std::size_t vertices_;
  glm::vec3 centre_;
};

}  // namespace

std::unique_ptr<SampleVolume> makeHarmonicVolume(const format::AssetView& view) {
  if (view.header().volume_type == format::VolumeType::Grid) return std::make_unique<HarmonicGridVolume>(view);
  if (view.header().volume_type == format::VolumeType::Shells) return std::make_unique<HarmonicShellVolume>(view);
  return nullptr;
}

}  // namespace caustica
