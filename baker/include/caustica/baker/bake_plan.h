#pragma once
// What a bake is, resolved from its scene before a photon or ray is traced (docs/DESIGN.md
// "Baking one light sample"): the caster's symmetry, the frame (O, r_b) it implies, the light
// samples (geodesic, polar, or the one of a sphere; restricted to the light domain; every vertex
// as an adaptive bake's candidates), the pilot pass's volume radius, the asset header, the medium
// that attenuates the fluence channel's light, and the hash of all that shapes a sample's bytes.
// The per-kind sample baker (sample_baker.h) adds the volume's header fields in between:
//   BakePlan plan = planBake(scene, options, caster);
//   auto samples = makeSampleBaker(plan, caster);   // the volume's header fields, shell radii
//   sealPlan(plan, caster);                          // the medium, the scene hash
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/baker/caster.h"
#include "caustica/baker/light_path_medium.h"
#include "caustica/baker/photon_path.h"
#include "caustica/baker/pilot.h"
#include "caustica/baker/scene.h"
#include "caustica/format/asset.h"
#include "caustica/format/asset_writer.h"

namespace caustica {

struct BakeOptions {
  int threads = 0;                 // 0: all cores
  std::uint64_t photons = 0;       // 0: the scene's count
  bool roulette = true;            // Russian roulette on negligible throughput
  bool keep_partial = false;       // an interrupted bake leaves <path>.partial and its journal,
                                   // for bakeToFile(..., resume = true) to continue
};

struct BakePlan {
  SceneDesc scene;                  // the scene, its "auto" volume radius resolved by the pilot pass
  int threads = 1;
  std::uint64_t photons = 0;        // per light sample
  PathSettings path;
  format::AssetHeader header;
  std::vector<format::LightSample> lights;
  std::vector<float> shell_radii;
  format::SymmetryAxis axis;        // axial symmetry: the axis and the samples' half-plane
  bool adaptive = false;            // lights holds every vertex; the bake keeps some (adaptive_lights.cpp)
  bool radius_auto = false;         // the pilot pass sized the volume
  PilotResult pilot;
  LightPathMedium light_medium;     // the scene's medium along the light's path (fluence channel), or off

  [[nodiscard]] glm::vec3 centre() const noexcept { return {header.centre[0], header.centre[1], header.centre[2]}; }
  [[nodiscard]] float radius() const noexcept { return header.bounding_radius; }
  // The asset's metadata for these light samples (all, a shard's, an adaptive round's).
  [[nodiscard]] format::AssetMetadata metadata(const std::vector<format::LightSample>& lights, const Caster& caster) const;
};

// Symmetry, frame, header, light samples and the pilot pass. Throws Error.
[[nodiscard]] BakePlan planBake(const SceneDesc& scene, const BakeOptions& options, const Caster& caster);
// Once the volume's fields are in the header: the medium of the fluence channel and the scene hash.
void sealPlan(BakePlan& plan, const Caster& caster);

// FNV-1a 64 over everything that affects one light sample's payload, stored in the header for
// incremental bakes (--reuse): the resolved header `resolved` as the asset stores it (the frame
// O, r_b that the symmetry chose, the symmetry, material, volume, photons, seed, bounces, Fresnel,
// channels; not its geodesic level, which moves no sample, nor its own hash field), the symmetry
// axis, the shell radii, the caster's geometry, and what the header does not hold (roulette, the
// vdb cook's prune and coarsen, the wavefront's derivatives, the medium of the fluence channel).
[[nodiscard]] std::uint64_t sceneHash(const CasterGeometry& caster, const SceneDesc& scene, const format::AssetHeader& resolved,
                                      const format::SymmetryAxis& axis, const std::vector<float>& shell_radii, float roulette);

}  // namespace caustica
