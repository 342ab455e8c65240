#pragma once
// Which light samples a frame blends, with what weights and rotations ([003] §5.2 steps A-D):
// the geodesic triangle holding the light (uniform or adaptive samples, format/asset.h
// LightHierarchy), the one sample of a sphere, or the two polar samples of an axially symmetric
// caster after the exact rotation about its axis; each sample's rotation taking the light's
// configuration onto its own. Internal to the runtime (CausticAsset::prepare).
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "caustica/format/asset_reader.h"
#include "caustica/geodesic_sphere.h"
#include "caustica/runtime.h"

namespace caustica {

struct Pick {
  std::uint32_t sample = 0;
  float weight = 0.0f;        // normalised: the picks' weights sum to 1
  glm::mat3 rotation{1.0f};   // object frame -> the sample's frame
  glm::vec3 light{0.0f};      // Rotated: the light the sample's is rotated onto (object frame, after
                              //   any exact symmetry rotation); what wavefront derivatives predict for
};

class LightSampleChoice {
 public:
  explicit LightSampleChoice(const format::AssetView& view);

  // The samples for light L (object frame, unit, inside the asset's domain): how many (0..3) went into `picks`.
  [[nodiscard]] int pick(const glm::vec3& L, LookupMethod method, Pick* picks) const;

 private:
  [[nodiscard]] int pickGeodesic(const glm::vec3& L, LookupMethod method, Pick* picks) const;
  [[nodiscard]] int pickAdaptive(const glm::vec3& L, LookupMethod method, Pick* picks) const;
  [[nodiscard]] int pickTriangle(const glm::vec3& L, const GeodesicSphere::Face& vertex, const glm::vec3& weight,
                                 LookupMethod method, Pick* picks) const;
  [[nodiscard]] int pickSphere(const glm::vec3& L, Pick* picks) const;
  [[nodiscard]] int pickAxial(const glm::vec3& L, LookupMethod method, Pick* picks) const;

  const format::AssetView& view_;
  std::unique_ptr<GeodesicSphere> lights_;  // the geodesic sphere the samples come from
  std::vector<std::int32_t> sample_of_vertex_;
  bool adaptive_ = false;
};

}  // namespace caustica
