#include "caustica/baker/inscatter_reference.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "caustica/baker/fixed_point.h"
#include "caustica/baker/photon_loop.h"
#include "caustica/baker/segment_splat.h"

namespace caustica {
namespace {

// One photon's segments splatted (segment_splat.h); its points merged per pixel when it ends, so
// that the variance is that of per-photon sums.
struct InscatterSink {
  const SegmentSplatter& splatter;
  double flux;                     // Phi/E0 of one photon
  Pcg32& rng;
  std::vector<PixelValue>& points;
  glm::vec3 through{1.0f};         // exp(-c_e l1) so far along the photon's path outside the caster

  void segment(const glm::vec3& o, const glm::vec3& d, float length, const glm::vec3& w) {
    const float inside = splatter.splat(o, d, length, flux, w * through, rng, points);
    // The photon goes on attenuated by its whole path in the medium along this segment.
    if (std::isfinite(inside)) through *= attenuation(splatter.medium(), inside);
  }
};

}  // namespace

InscatterImage traceInscatterReference(const Caster& caster, const PathSettings& path, const glm::vec3& light_object,
                                       const PinholeCamera& camera, const Medium& medium, std::uint64_t photons,
                                       std::uint64_t seed, const InscatterSettings& settings, int threads,
                                       BakeObserver* observer) {
  const CasterGeometry& g = caster.geometry();
  const PhotonSource source(light_object, g.bound_centre, g.bound_radius, photons, seed, 0xFFFFFFFFull);
  const float step = settings.step > 0.0f ? settings.step : g.bound_radius / 32.0f;
  const float reach = settings.reach > 0.0f ? settings.reach : 6.0f * g.bound_radius;
  const std::size_t n_pix = std::size_t(camera.res) * camera.res;
  const SegmentSplatter splatter(camera, medium, g.bound_centre, reach, step, settings.depth);

  // Per worker: fixed-point sums and sums of squares per pixel and channel (any thread order gives
  // the same bits), and one photon's points.
  struct Local {
    std::vector<std::int64_t> sum, sum2;
    std::vector<PixelValue> points;
    PhotonStats stats;
    std::uint64_t splats = 0;
  };
  tbb::enumerable_thread_specific<Local> locals([&] { return Local{std::vector<std::int64_t>(3 * n_pix, 0), std::vector<std::int64_t>(3 * n_pix, 0), {}, {}, 0}; });
  // Squares are summed at a finer scale of their own (values are below ~1, squares far below).
  constexpr double kSquareScale = 1024.0;
  if (!medium.empty())
    forEachPhoton(caster, path, source, photons, seed, threads, observer, locals, [&](Local& local, std::uint64_t i, auto&& trace) {
      Pcg32 rng(hashIds(seed, i, 0x1A5C));
      local.points.clear();
      InscatterSink sink{splatter, source.fluxPerPhoton(), rng, local.points};
      trace(sink);
      local.splats += local.points.size();
      // The photon's per-pixel sums: each point into the sum, each pixel's total squared once.
      std::sort(local.points.begin(), local.points.end(), [](const PixelValue& a, const PixelValue& b) { return a.pixel < b.pixel; });
      for (std::size_t k = 0; k < local.points.size();) {
        const std::uint32_t pixel = local.points[k].pixel;
        glm::dvec3 total(0.0);
        for (; k < local.points.size() && local.points[k].pixel == pixel; ++k) total += glm::dvec3(local.points[k].value);
        for (int c = 0; c < 3; ++c) {
          local.sum[3 * pixel + std::size_t(c)] += toFixed(total[c]);
          local.sum2[3 * pixel + std::size_t(c)] += toFixed(kSquareScale * total[c] * total[c]);
        }
      }
    });

  InscatterImage image;
  std::vector<std::int64_t> sum(3 * n_pix, 0), sum2(3 * n_pix, 0);
  for (const Local& l : locals) {
    for (std::size_t k = 0; k < sum.size(); ++k) sum[k] += l.sum[k], sum2[k] += l.sum2[k];
    image.stats += l.stats;
    image.points += l.splats;
  }
  // Mean over photons times the count (every photon's flux already carries 1/N); the variance of
  // that sum is N (E[x^2] - E[x]^2) with x a photon's contribution.
  image.pixels.resize(n_pix);
  image.variance.resize(n_pix);
  const double n = double(std::max<std::uint64_t>(photons, 1));
  for (std::size_t p = 0; p < n_pix; ++p)
    for (int c = 0; c < 3; ++c) {
      const double s = fromFixed(sum[3 * p + std::size_t(c)]), s2 = fromFixed(sum2[3 * p + std::size_t(c)]) / kSquareScale;
      image.pixels[p][c] = float(s);
      image.variance[p][c] = float(std::max(0.0, s2 - s * s / n));
    }
  return image;
}

}  // namespace caustica
