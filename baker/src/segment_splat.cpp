// A photon segment's single scattering splatted into a pinhole image (segment_splat.h).
#include "caustica/baker/segment_splat.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "caustica/ray_sphere.h"

namespace caustica {

SegmentSplatter::SegmentSplatter(const PinholeCamera& camera, const Medium& medium, const glm::vec3& centre, float reach, float step,
                                 const float* depth)
    : camera_(camera), medium_(medium), centre_(centre), reach_(reach), step_(step),
      pixel_angle_(camera.tan_half / float(camera.res)),  // half of 2 tan(fov/2) / res
      depth_(depth) {
  inv_omega_.resize(std::size_t(camera.res) * std::size_t(camera.res));
  for (int j = 0; j < camera.res; ++j)
    for (int i = 0; i < camera.res; ++i) inv_omega_[std::size_t(j) * std::size_t(camera.res) + std::size_t(i)] = 1.0 / camera.pixelSolidAngle(i, j);
}

float SegmentSplatter::splat(const glm::vec3& o, const glm::vec3& d, float length, double flux, const glm::vec3& tint, Pcg32& rng,
                             std::vector<PixelValue>& out) const {
  // 1. The segment inside the medium ([r0, r1]) and, within it, inside the reach ([a, b]).
  float r0 = 0.0f, r1 = length;
  if (!medium_.region.clip(o, d, r0, r1)) return 0.0f;
  float q0, q1;
  if (raySphereInterval(o, d, centre_, reach_, q0, q1)) {
    const float a = std::max(r0, q0), b = std::min(r1, q1);
    // 2. Points stratified in the angle the segment subtends at the eye: with s0 the closest
    //    approach of the line to the eye and h its distance, s = s0 + h tan(theta) turns
    //    ds / |x - e|^2 into dtheta / h, so each point carries (theta_b - theta_a) / (k h) and
    //    nothing grows as a photon passes next to the eye (uniform points in s would splat
    //    1 / |x - e|^2: a heavy tail). k: one point per half pixel of angle, and per `step`.
    const glm::vec3 eo = camera_.eye - o;
    const float s0 = glm::dot(eo, d);
    const float h = glm::length(o + s0 * d - camera_.eye);
    if (a < b && h > 1e-6f * reach_) {
      const float th_a = std::atan((a - s0) / h), th_b = std::atan((b - s0) / h);
      const float span = th_b - th_a;
      const int k = std::clamp(std::max(int(std::ceil(span / pixel_angle_)), int(std::ceil((b - a) / step_))), 1, 1 << 16);
      const double per_point = flux * double(span) / (double(k) * double(h));
      for (int m = 0; m < k; ++m) {
        const float th = th_a + (float(m) + rng.uniform()) * span / float(k);
        const float s = s0 + h * std::tan(th);
        const glm::vec3 x = o + s * d;
        int i, j;
        if (!camera_.pixelOf(x, i, j)) continue;
        const glm::vec3 to_eye = camera_.eye - x;
        const float distance = glm::length(to_eye);
        const std::size_t pixel = std::size_t(j) * std::size_t(camera_.res) + std::size_t(i);
        if (depth_ != nullptr && distance > depth_[pixel]) continue;
        const float cos_theta = glm::dot(d, to_eye / distance);
        const float l1 = std::clamp(s, r0, r1) - r0, l2 = medium_.region.lengthInside(camera_.eye, x);
        const double scale = per_point * double(henyeyGreenstein(cos_theta, medium_.g)) * inv_omega_[pixel];
        out.push_back(PixelValue{std::uint32_t(pixel), glm::vec3(float(scale)) * tint * medium_.scattering * attenuation(medium_, l1 + l2)});
      }
    }
  }
  return r1 - r0;
}

}  // namespace caustica
