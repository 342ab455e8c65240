#pragma once
// A wavefront light sample (volume type "wavefront"; docs/DESIGN.md "Wavefront samples"): the
// exit rays of an M x M ray grid over the light plane in the sample's disk frame
// (wavefront_rays.h), one grid per sheet (the transmitted path and, with Fresnel, the paths that
// reflect once), optionally their residual light-direction derivatives by central differences,
// and a bounding tree of frusta and cones over the grid's cells (format/wavefront_layout.h). No photons: the
// lookup evaluates the characteristic equation ([000]) on these rays, as the live mode does.
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/baker/caster.h"
#include "caustica/baker/scene.h"
#include "caustica/format/asset.h"
#include "caustica/format/wavefront_compact.h"

namespace caustica {

struct WavefrontSettings {
  std::uint32_t rays = 256;
  std::uint32_t sheets = 1;
  bool derivatives = false;
  float derivative_step = 0.035f;  // radians
  format::Encoding encoding = format::Encoding::HalfRgbOct16;  // or CompactWave
  format::CompactPrecision compact_precision = format::kDefaultCompactPrecision;
  std::uint32_t max_bounces = 8;
  bool fresnel = true;
};

// What one or more samples hold (the bake summary prints it).
struct WavefrontStats {
  std::uint64_t rays_traced = 0;      // every grid, derivative grids included
  std::uint64_t rays_stored = 0;      // rays of at least one beam, all sheets
  std::uint64_t beams = 0;            // ray-grid triangles of one signature
  std::uint64_t ghosts = 0;           // ghost rays (format/wavefront_layout.h)
  double beam_flux = 0.0;             // the beams' flux; that of the triangles whose three rays
  double split_flux = 0.0;            //   leave on different paths; the part of all that is not a
  double ghost_flux = 0.0;            //   beam that ghost beams carry, and that no beam carries
  double lost_flux = 0.0;             //   (no ghost could be extrapolated) (units: a triangle's light)
  std::uint64_t derivative_rays = 0;  // stored rays whose derivative has both sides (central)
  std::uint64_t one_sided = 0;        // ... one side only (the path changes on the other)
  std::uint64_t underived = 0;        // ... neither: stored as zero
  std::uint64_t signatures_dropped = 0;  // rays of signatures past the 65535 a sheet indexes
  std::uint64_t payload_bytes = 0;
  WavefrontStats& operator+=(const WavefrontStats& o);
};

// The settings a scene's volume and bake ask for (sheets resolved: 0 means 3 with fresnel, 1 without).
[[nodiscard]] WavefrontSettings wavefrontSettings(const VolumeDesc& volume, const BakeDesc& bake);

// The payload of light direction L (unit, towards the light, object space) for the frame (O, r_b),
// on `threads` threads. Throws Error for a dispersive material (one ray grid serves all channels).
void bakeWavefrontSample(const Caster& caster, const glm::vec3& O, float r_b, const glm::vec3& L, const WavefrontSettings& s,
                         int threads, std::vector<std::uint8_t>& payload, WavefrontStats& stats);

}  // namespace caustica
