#pragma once
// The caustic layers of `caustica view`, by method: the floor's caustic as a light map (E / E0 per
// texel) and, in a medium, the in-scattered radiance of the caustic along each pixel's ray up to
// the first surface it meets (L / E0 per pixel; docs/DESIGN.md "Volume caustics"):
//   baked      the asset's lookup at each texel centre (a wavefront asset: each texel's exact
//              mean) and its fluence channel marched along the pixel rays;
//   beams      the live mode: the ray grid's flux splat on the floor, its beams integrated
//              along the pixel rays (paper 002 eq. 4 or 5);
//   reference  brute-force photons: on the floor (receiver_reference.h) and scattered in the
//              medium (inscatter_reference.h), the truth the others are measured against.
// All in world space; the beams and the reference take the scene as it is (world = object).
#include <cstdint>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "caustica/baker/caster.h"
#include "caustica/baker/scene.h"
#include "caustica/beam_inscatter.h"
#include "caustica/live/live_frame.h"
#include "caustica/medium.h"
#include "caustica/pinhole_camera.h"
#include "caustica/receiver_plane.h"
#include "caustica/runtime.h"

namespace caustica::cli {

enum class ViewMethod { Baked, Beams, Reference };

[[nodiscard]] const char* methodName(ViewMethod m);

struct ViewSources {
  ViewSources(const SceneDesc& scene_, const Caster& caster_, const glm::vec3& light_) : scene(scene_), caster(caster_), light(light_) {}
  const SceneDesc& scene;
  const Caster& caster;
  glm::vec3 light;                        // world, towards the light
  const CausticAsset* asset = nullptr;    // baked: the asset and its frame
  CausticFrame frame;
  glm::mat4 object_to_world{1.0f};        // baked: the pose
  live::LiveSettings live;                // beams
  BeamIntegral integral = BeamIntegral::Integrated;
  std::uint64_t photons = 2000000;        // reference
  std::uint64_t seed = 1;
  float reach = 0.0f;                     // beams and reference: light gathered to this distance from O
  InscatterOptions march;                 // baked
};

// E / E0 over the texels of `floor` (world). Throws Error.
[[nodiscard]] std::vector<glm::vec3> floorLayer(ViewMethod method, const ViewSources& src, const ReceiverPlane& floor);

// L / E0 per pixel of `camera` (world), each pixel ray gathered to `depth` (per pixel). Throws Error.
[[nodiscard]] std::vector<glm::vec3> inscatterLayer(ViewMethod method, const ViewSources& src, const PinholeCamera& camera,
                                                    const Medium& medium, const std::vector<float>& depth);

}  // namespace caustica::cli
