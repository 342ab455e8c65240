// Concentric geodesic shells (volume type shells, [003] §4): per light sample the cells of
// `shells` spheres of one geodesic level around O, linear in radius between the two shells around
// a point and barycentric on the geodesic triangle holding its direction.
#include <algorithm>
#include <cstring>

#include "caustica/format/cell_encoding.h"
#include "caustica/geodesic_sphere.h"
#include "caustica/octahedral.h"
#include "volumes/sample_volume.h"
#include "volumes/shell_radii.h"

namespace caustica {
namespace {

class ShellVolume final : public BlendOfSamples<ShellVolume> {
 public:
  explicit ShellVolume(const format::AssetView& view)
      : view_(view),
        sphere_(view.header().shell_level),
        vertices_(sphere_.vertices().size()),
        centre_(view.header().centre[0], view.header().centre[1], view.header().centre[2]),
        encoding_(view.header().encoding) {}

  // v = rel = p' - O.
  [[nodiscard]] glm::vec3 value(std::uint32_t s, const glm::vec3& rel, const glm::vec3& n_s, const LookupOptions& o,
                                const float* angle) const noexcept {
    (void)angle;
    const std::vector<float>& radii = view_.shellRadii();
    const float r = glm::length(rel);
    if (!(r >= radii.front() && r <= radii.back())) return glm::vec3(0.0f);
    if (o.normal == NormalMode::Cosine && !(glm::dot(n_s, rel) < 0.0f)) return glm::vec3(0.0f);  // faces away: no fetch
    glm::vec3 dir(0.0f);
    const glm::vec3 rgb = cells(view_.payloadBytes(s), rel, r, dir);  // fills dir first
    return rgb * normalFactor(rel, n_s, dir, o);
  }

  [[nodiscard]] glm::vec3 sampleValue(std::uint32_t s, const glm::vec3& p_object, const glm::vec3& n_object,
                                      const LookupOptions& options) const noexcept override {
    return value(s, p_object - centre_, n_object, options, nullptr);
  }

  [[nodiscard]] glm::vec3 fluence(std::uint32_t s, const glm::vec3& rel, glm::vec3& dir) const noexcept override {
    dir = glm::vec3(0.0f);
    const std::vector<float>& radii = view_.shellRadii();
    const float r = glm::length(rel);
    if (!(r >= radii.front() && r <= radii.back())) return glm::vec3(0.0f);
    return cells(view_.fluenceBytes(s), rel, r, dir);
  }
  [[nodiscard]] float cellLength(float r) const noexcept override { return shellSpacing(view_.shellRadii(), r); }
  [[nodiscard]] float reach() const noexcept override { return view_.header().volume_radius; }
  // Any voxel lattice the caller chooses: the value on a surface facing O is the stored quantity
  // itself (cosine factor 1), its direction radial.
  void fieldVoxel(std::uint32_t s, int i, int j, int k, const glm::vec3& p, glm::vec3& rgb, glm::vec3& dir) const noexcept override {
    (void)i, (void)j, (void)k;
    const glm::vec3 O(view_.header().centre[0], view_.header().centre[1], view_.header().centre[2]);
    const float r = glm::length(p - O);
    LookupOptions cosine;
    cosine.normal = NormalMode::Cosine;
    rgb = r > 0.0f ? sampleValue(s, p, (O - p) / r, cosine) : glm::vec3(0.0f);
    dir = r > 0.0f ? (p - O) / r : glm::vec3(0.0f, 0.0f, 1.0f);
  }
  [[nodiscard]] GpuLattice gpuLattice() const noexcept override {
    return GpuLattice{float(view_.header().shell_count), 0.0f, view_.shellRadii().back()};
  }

  // u32 words: level L, vertices V, shells S, the first face word F; the S radii; V vertices
  // (x, y, z, 0); the faces of levels 0..L (a, b, c, 0) (caustica_runtime.h).
  [[nodiscard]] bool shellTables(std::vector<std::uint32_t>& w) const override {
    const std::vector<float>& radii = view_.shellRadii();
    const std::uint32_t L = sphere_.level(), V = std::uint32_t(sphere_.vertices().size()), S = std::uint32_t(radii.size());
    const std::uint32_t F = 4 + S + 4 * V;
    auto bits = [](float x) {
      std::uint32_t u;
      std::memcpy(&u, &x, 4);
      return u;
    };
    w.clear();
    w.insert(w.end(), {L, V, S, F});
    for (float r : radii) w.push_back(bits(r));
    for (const glm::vec3& p : sphere_.vertices()) w.insert(w.end(), {bits(p.x), bits(p.y), bits(p.z), 0u});
    for (std::uint32_t k = 0; k <= L; ++k)
      for (const auto& f : sphere_.faces(k)) w.insert(w.end(), {f[0], f[1], f[2], 0u});
    return true;
  }

 private:
  // The interpolated value and luminance-weighted direction of a set of shell cells at rel (|rel|
  // = r between the innermost and outermost shells).
  [[nodiscard]] glm::vec3 cells(const std::uint8_t* data, const glm::vec3& rel, float r, glm::vec3& dir) const noexcept {
    const ShellBracket b = bracketShells(view_.shellRadii(), r);
    const std::size_t i = b.inner, i1 = b.outer;
    const float t = b.t;
    const GeodesicSphere::Location loc = sphere_.locate(rel);
    glm::vec3 rgb(0.0f);
    dir = glm::vec3(0.0f);
    for (int k = 0; k < 3; ++k) {
      for (int side = 0; side < 2; ++side) {
        const float w = loc.weight[k] * (side ? t : 1.0f - t);
        const format::Cell c = format::decodeCell(encoding_, data, (side ? i1 : i) * vertices_ + loc.vertex[std::size_t(k)]);
        rgb += w * glm::vec3(c.rgb[0], c.rgb[1], c.rgb[2]);
        dir += (w * luminance(c.rgb)) * decodeOctahedral(c.dir[0], c.dir[1]);
      }
    }
    return rgb;
  }

  const format::AssetView& view_;
  GeodesicSphere sphere_;
  std::size_t vertices_;
  glm::vec3 centre_;
  format::Encoding encoding_;
};

}  // namespace

std::unique_ptr<SampleVolume> makeShellVolume(const format::AssetView& view) { return std::make_unique<ShellVolume>(view); }

}  // namespace caustica
