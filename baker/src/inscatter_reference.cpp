#include "caustica/baker/inscatter_reference.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "caustica/baker/fixed_point.h"
#include "caustica/baker/photon_loop.h"
#include "caustica/ray_sphere.h"

namespace caustica {
namespace {

// One photon's points, gathered per pixel: (pixel, value) pairs, merged when the photon ends so
// that the variance is that of per-photon sums.
struct PixelValue {
  std::uint32_t pixel;
  glm::vec3 value;
};

struct InscatterSink {
  const PinholeCamera& camera;
  const Medium& medium;
  const std::vector<double>& inv_omega;  // per pixel
  glm::vec3 centre;
  float reach, step;
  float pixel_angle;               // half a pixel's angle at the image centre
  double flux;                     // Phi/E0 of one photon
  const float* depth;              // per pixel, or null (InscatterSettings::depth)
  Pcg32& rng;
  std::vector<PixelValue>& points;
  glm::vec3 through{1.0f};         // exp(-c_e l1) so far along the photon's path outside the caster
  std::uint64_t splats = 0;

  void segment(const glm::vec3& o, const glm::vec3& d, float length, const glm::vec3& w) {
    // 1. The segment inside the medium ([r0, r1]) and, within it, inside the reach ([a, b]).
    float r0 = 0.0f, r1 = length;
    if (!medium.region.clip(o, d, r0, r1)) return;
    float q0, q1;
    if (raySphereInterval(o, d, centre, reach, q0, q1)) {
      const float a = std::max(r0, q0), b = std::min(r1, q1);
      // 2. Points stratified in the angle the segment subtends at the eye: with s0 the closest
      //    approach of the line to the eye and h its distance, s = s0 + h tan(theta) turns
      //    ds / |x - e|^2 into dtheta / h, so each point carries (theta_b - theta_a) / (k h) and
      //    nothing grows as a photon passes next to the eye (uniform points in s would splat
      //    1 / |x - e|^2: a heavy tail). k: one point per half pixel of angle, and per `step`.
      const glm::vec3 eo = camera.eye - o;
      const float s0 = glm::dot(eo, d);
      const float h = glm::length(o + s0 * d - camera.eye);
      if (a < b && h > 1e-6f * reach) {
        const float th_a = std::atan((a - s0) / h), th_b = std::atan((b - s0) / h);
        const float span = th_b - th_a;
        const int k = std::clamp(std::max(int(std::ceil(span / pixel_angle)), int(std::ceil((b - a) / step))), 1, 1 << 16);
        const double per_point = flux * double(span) / (double(k) * double(h));
        for (int m = 0; m < k; ++m) {
          const float th = th_a + (float(m) + rng.uniform()) * span / float(k);
          const float s = s0 + h * std::tan(th);
          const glm::vec3 x = o + s * d;
          int i, j;
          if (!camera.pixelOf(x, i, j)) continue;
          const glm::vec3 to_eye = camera.eye - x;
          if (depth != nullptr && glm::length(to_eye) > depth[std::size_t(j) * std::size_t(camera.res) + std::size_t(i)]) continue;
          const float cos_theta = glm::dot(d, glm::normalize(to_eye));
          const float l1 = std::clamp(s, r0, r1) - r0, l2 = medium.region.lengthInside(camera.eye, x);
          const std::uint32_t pixel = std::uint32_t(j * camera.res + i);
          const double scale = per_point * double(henyeyGreenstein(cos_theta, medium.g)) * inv_omega[pixel];
          points.push_back(PixelValue{pixel, glm::vec3(float(scale)) * w * medium.scattering * through * attenuation(medium, l1 + l2)});
          ++splats;
        }
      }
    }
    // 3. The photon goes on attenuated by its whole path in the medium along this segment.
    if (std::isfinite(r1)) through *= attenuation(medium, r1 - r0);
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
  const float pixel_angle = camera.tan_half / float(camera.res);  // half of 2 tan(fov/2) / res
  std::vector<double> inv_omega(n_pix);
  for (int j = 0; j < camera.res; ++j)
    for (int i = 0; i < camera.res; ++i) inv_omega[std::size_t(j) * camera.res + i] = 1.0 / camera.pixelSolidAngle(i, j);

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
      InscatterSink sink{camera, medium, inv_omega, g.bound_centre, reach, step, pixel_angle, source.fluxPerPhoton(), settings.depth, rng, local.points};
      trace(sink);
      local.splats += sink.splats;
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
