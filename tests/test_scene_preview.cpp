// The view's picture (baker/include/caustica/baker/scene_preview.h) against closed forms: a ray
// down the axis of a ball meets its surfaces at normal incidence, where Fresnel's reflectance is
// ((n - 1) / (n + 1))^2, so the preview's radiance is exactly F sky(up) + (1 - F)^2 floor(q) for
// glass (per channel with its own n for a dispersive glass), and reflectance x sky(up) for metal.
// The view once had its own specular event (the middle channel's n for all three, no
// geometric-normal fall-back); it now calls the one surface event, which these pin down.
#include <gtest/gtest.h>

#include <cmath>

#include "caustica/baker/scene_preview.h"
#include "caustica/constants.h"

namespace caustica {
namespace {

ScenePreview previewOf(const Caster& caster) {
  ScenePreview p(caster);
  p.light = glm::vec3(0.0f, 1.0f, 0.0f);
  p.floor_y = -2.0f;
  p.checker = 0.5f;
  p.exposure = 2.0f;
  return p;
}

Caster ball(const MaterialDesc& m) {
  CasterDesc d;
  d.shape = CasterDesc::Shape::Sphere;
  d.sphere_radius = 1.0f;
  d.material = m;
  return Caster(d);
}

float fresnelAtNormalIncidence(float n) { return ((n - 1.0f) / (n + 1.0f)) * ((n - 1.0f) / (n + 1.0f)); }

TEST(ScenePreview, GlassBallOnItsAxisIsFresnelsClosedForm) {
  for (const glm::vec3 ior : {glm::vec3(1.5f), glm::vec3(1.4f, 1.5f, 1.7f)}) {
    MaterialDesc glass;
    glass.type = format::MaterialType::Dielectric;
    glass.ior = ior;
    const Caster caster = ball(glass);
    const ScenePreview p = previewOf(caster);
    const glm::vec3 got = p.radiance(glm::vec3(0.0f, 5.0f, 0.0f), glm::vec3(0.0f, -1.0f, 0.0f));
    // Under the ball the floor is in its shadow: ambient only (and no light map).
    const glm::vec3 floor = p.floorRadiance(glm::vec3(0.0f, -2.0f, 0.0f)), up = ScenePreview::sky(glm::vec3(0.0f, 1.0f, 0.0f));
    for (int c = 0; c < 3; ++c) {
      const float F = fresnelAtNormalIncidence(ior[c]);
      const float want = F * up[c] + (1.0f - F) * (1.0f - F) * floor[c];
      // float rounding of the sphere's normal and of the refracted direction at normal incidence: 1e-5.
      EXPECT_NEAR(got[c], want, 1e-5f * want) << "channel " << c << ", n = " << ior[c];
    }
    if (glass.dispersive()) {
      EXPECT_GT(std::fabs(got.x - got.z), 1e-3f);  // each channel its own n
    }
  }
}

TEST(ScenePreview, MetalBallReflectsTheSkyAboveIt) {
  MaterialDesc metal;
  metal.type = format::MaterialType::Metal;
  metal.reflectance = glm::vec3(0.9f, 0.6f, 0.3f);
  const Caster caster = ball(metal);
  const ScenePreview p = previewOf(caster);
  const glm::vec3 got = p.radiance(glm::vec3(0.0f, 5.0f, 0.0f), glm::vec3(0.0f, -1.0f, 0.0f));
  const glm::vec3 want = metal.reflectance * ScenePreview::sky(glm::vec3(0.0f, 1.0f, 0.0f));
  // (One reflection of a sky value below 1: float rounding of the normal, 1e-5 absolute.)
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1e-5f) << c;
  // A ray that misses everything sees the sky; one that meets the floor beside the ball, the
  // lit floor (direct light plus the ambient part).
  EXPECT_EQ(p.radiance(glm::vec3(5.0f, 0.0f, 0.0f), glm::vec3(1.0f, 0.0f, 0.0f)), ScenePreview::sky(glm::vec3(1.0f, 0.0f, 0.0f)));
  const glm::vec3 lit = p.radiance(glm::vec3(3.0f, 5.0f, 0.25f), glm::vec3(0.0f, -1.0f, 0.0f));
  EXPECT_NEAR(lit.x, 0.35f / kPiF * 2.0f + 0.08f * 0.35f, 1e-5f);  // checker square (6, 0): albedo 0.35
  EXPECT_FLOAT_EQ(p.firstSurface(glm::vec3(0.0f, 5.0f, 0.0f), glm::vec3(0.0f, -1.0f, 0.0f)), 4.0f);
}

}  // namespace
}  // namespace caustica
