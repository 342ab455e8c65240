#include "caustica/live/beam_pass.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <optional>

#include "caustica/baker/segment_splat.h"
#include "caustica/live/cpu_tracer.h"
#include "caustica/live/vulkan_live.h"

namespace caustica::live {
namespace {

// The rays of ray-grid triangles that are no beam go down as photon segments (the reference's
// estimator, segment_splat.h), as the receiver splat takes them; serial, in grid order, each with
// its own jitter: the same bits for any thread count. Channel `c` (3: all) of `mask`.
void splatLooseRays(const std::vector<LooseRay>& loose, int c, const glm::vec3& mask, const SegmentSplatter& splatter,
                    std::vector<glm::vec3>& image, BeamPassStats& stats) {
  std::vector<PixelValue> points;
  for (std::size_t k = 0; k < loose.size(); ++k) {
    Pcg32 rng(hashIds(0xB3A5, std::uint64_t(c), k));
    points.clear();
    (void)splatter.splat(loose[k].origin, loose[k].direction, INFINITY, 1.0, mask * loose[k].flux, rng, points);
    for (const PixelValue& p : points) image[p.pixel] += p.value;
    stats.photon_points += points.size();
    stats.photon_flux += mask * loose[k].flux;
  }
}

}  // namespace

std::size_t inscatterBeamsBands(const std::vector<WaveBeam>& beams, const PinholeCamera& camera, const Medium& medium,
                                const BeamInscatterSettings& s, std::vector<glm::vec3>& image, const float* depth) {
  std::vector<BeamFootprint> footprints;
  beamFootprints(beams.data(), beams.size(), camera, s, footprints);
  std::atomic<std::size_t> evaluations{0};
  const int bands = (camera.res + kInscatterBandRows - 1) / kInscatterBandRows;
  tbb::parallel_for(tbb::blocked_range<int>(0, bands), [&](const tbb::blocked_range<int>& range) {
    for (int band = range.begin(); band != range.end(); ++band)
      evaluations += inscatterBeamsImage(beams.data(), beams.size(), camera, medium, s, image.data(), kInscatterBandRows * band,
                                         kInscatterBandRows * (band + 1), footprints.data(), depth);
  });
  return evaluations;
}

std::vector<glm::vec3> renderBeamsCpu(const Caster& caster, const glm::vec3& light_object, const PinholeCamera& camera,
                                      const Medium& medium, const LiveSettings& settings, BeamIntegral integral, float reach,
                                      BeamPassStats* stats, int threads, const float* depth) {
  const CasterGeometry& g = caster.geometry();
  BeamInscatterSettings s;
  s.integral = integral;
  s.centre = g.bound_centre;
  s.reach = reach;
  const std::size_t n_pix = std::size_t(camera.res) * std::size_t(camera.res);
  std::vector<glm::vec3> image(n_pix, glm::vec3(0.0f));
  BeamPassStats total;
  const bool dispersive = caster.material().dispersive();
  tbb::task_arena arena(threads > 0 ? threads : tbb::info::default_concurrency());
  // The non-beam photons' splatter (its pixels' solid angles), once for every channel.
  std::optional<SegmentSplatter> photons;
  if (settings.non_beams != NonBeams::Dropped) photons.emplace(camera, medium, g.bound_centre, reach, g.bound_radius / 32.0f, depth);
  for (int c = 0; c < (dispersive ? 3 : 1); ++c) {
    // 1. This frame's exit rays and their beams.
    const RayGrid grid = traceRayGridCpu(caster, light_object, settings, dispersive ? c : 3, threads);
    std::vector<WaveBeam> beams;
    std::vector<LooseRay> loose;
    glm::vec3 dropped(0.0f);
    rayGridBeams(grid, beams, &dropped, settings.non_beams != NonBeams::Dropped ? &loose : nullptr, settings.non_beams == NonBeams::Ghosts);
    const glm::vec3 mask = dispersive ? glm::vec3(c == 0, c == 1, c == 2) : glm::vec3(1.0f);
    for (WaveBeam& b : beams) b.flux *= mask;
    total.beams += beams.size();
    for (const WaveBeam& b : beams) total.beam_flux += b.flux;
    total.dropped_flux += mask * dropped;
    // 2. The beams integrated along the pixel rays, in bands of rows on this arena's threads.
    arena.execute([&] { total.evaluations += inscatterBeamsBands(beams, camera, medium, s, image, depth); });
    // 3. The triangles that are no beam, as photon segments.
    if (photons) splatLooseRays(loose, c, mask, *photons, image, total);
  }
  if (stats != nullptr) *stats = total;
  return image;
}

std::vector<glm::vec3> renderBeamsVulkan(VulkanLive& gpu, const Caster& caster, const glm::vec3& light_object,
                                         const PinholeCamera& camera, const Medium& medium, const LiveSettings& settings,
                                         BeamIntegral integral, float reach, BeamPassStats* stats, GpuBeamPass pass) {
  BeamInscatterSettings s;
  s.integral = integral;
  s.centre = caster.geometry().bound_centre;
  s.reach = reach;
  std::vector<glm::vec3> image(std::size_t(camera.res) * std::size_t(camera.res), glm::vec3(0.0f));
  BeamPassStats total;
  const bool dispersive = caster.material().dispersive();
  const CasterGeometry& g = caster.geometry();
  std::optional<SegmentSplatter> photons;
  if (settings.non_beams != NonBeams::Dropped) photons.emplace(camera, medium, g.bound_centre, reach, g.bound_radius / 32.0f, nullptr);
  for (int c = 0; c < (dispersive ? 3 : 1); ++c) {
    // A free-form patch is traced by Embree on the CPU (the GPU tracer takes spheres and meshes).
    const RayGrid grid = caster.geometry().free_form ? traceRayGridCpu(caster, light_object, settings, dispersive ? c : 3)
                                                     : gpu.traceOnly(light_object, settings, dispersive ? c : 3);
    std::vector<WaveBeam> beams;
    std::vector<LooseRay> loose;
    glm::vec3 dropped(0.0f);
    rayGridBeams(grid, beams, &dropped, settings.non_beams != NonBeams::Dropped ? &loose : nullptr, settings.non_beams == NonBeams::Ghosts);
    total.beams += beams.size();
    for (const WaveBeam& b : beams) total.beam_flux += b.flux;
    total.dropped_flux += dropped;
    double ms = 0.0;
    std::vector<glm::vec3> one = pass == GpuBeamPass::Raster ? gpu.rasterInscatterBeams(beams, camera, medium, s, &ms)
                                                             : gpu.inscatterBeams(beams, camera, medium, s, &ms);
    total.beam_pass_ms += ms;
    // The triangles that are no beam, as photon segments on the CPU (as renderBeamsCpu()).
    if (photons) splatLooseRays(loose, c, glm::vec3(1.0f), *photons, one, total);
    for (std::size_t p = 0; p < image.size(); ++p) {
      if (dispersive) image[p][c] = one[p][c];
      else image[p] = one[p];
    }
  }
  if (stats != nullptr) *stats = total;
  return image;
}

}  // namespace caustica::live
