#pragma once
// Concentric shell volume: surface-crossing estimator (docs/DESIGN.md "Shells"). A photon crossing
// shell s outwards at q adds Phi/E0 to the three vertices of the shell triangle holding q, by
// barycentric weight; each vertex then divides by its dual area on the sphere of radius r_s.
// The result is exactly the irradiance on a surface facing O. The fluence channel (format/asset.h
// kChannelFluence) is the surface-crossing fluence estimator: every crossing, in or out, adds
// Phi/E0 / |mu| (mu the cosine to the shell's normal) to the same vertices; |mu| < 0.1 counts as
// 0.05, MCNP's grazing rule (exact for light isotropic over the grazing band, and bounded).
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include <memory>

#include "caustica/baker/volume_builder.h"
#include "caustica/format/asset.h"
#include "caustica/geodesic_sphere.h"

namespace caustica {

// Shell radii rule: geometric spacing from r_b / 4 out to radius = volume_radius * r_b,
// r_i = (r_b / 4) * (4 volume_radius)^(i / (S - 1)). The ratio r_{i+1}/r_i is constant, so
// shells are densest next to the caster, where focal lines of curved surfaces lie and the
// caustic changes fastest, and sparse far out where it has spread and falls as 1/r^2. They
// start inside the bounding sphere because receivers such as a floor under the caster cut it;
// shell points inside the caster itself simply receive nothing.
[[nodiscard]] std::vector<float> shellRadii(float bound_radius, float volume_radius, std::uint32_t shells);

class ShellDeposit final : public DenseVolumeBuilder {
 public:
  // `radii` in object units; `photon_share` = (Phi/E0) / r_b^2 = pi / N (kept dimensionless).
  ShellDeposit(const glm::vec3& centre, float bound_radius, std::vector<float> radii,
               std::shared_ptr<const GeodesicSphere> sphere, double photon_share, format::Encoding encoding,
               bool fluence = false);

  [[nodiscard]] std::unique_ptr<VolumeBuilder> emptyCopy() const override;
  void segment(const glm::vec3& origin, const glm::vec3& dir, float length, const glm::vec3& weight,
               const SegmentMedium* medium = nullptr) override;
  void clear() override;
  void add(const VolumeBuilder& other) override;
  // g per vertex, shell after shell (innermost first), vertices in geodesic order (then the
  // fluence, in the same order).
  bool cells(std::vector<format::Cell>& out) const override;

 private:
  glm::vec3 centre_;
  float bound_radius_;
  std::vector<float> radii_;
  std::shared_ptr<const GeodesicSphere> sphere_;  // shared by the threads' copies
  double share_;
  std::size_t vertices_;
  bool fluence_;
  std::size_t stride_;             // 6, or 12 with the fluence
  std::vector<std::int64_t> acc_;  // per (shell, vertex): r, g, b, direction x, y, z (then the fluence's six)
};

}  // namespace caustica
