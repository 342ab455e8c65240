// The light samples of a frame (light_sample_choice.h).
#include "light_sample_choice.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "caustica/constants.h"
#include "caustica/rotation.h"

namespace caustica {

LightSampleChoice::LightSampleChoice(const format::AssetView& view) : view_(view), adaptive_(view.hierarchy().adaptive) {
  if (format::harmonicOrder(view.header()) > 0) return;  // one payload for every light: no sphere of samples to search
  lights_ = std::make_unique<GeodesicSphere>(view.header().geodesic_level);
  sample_of_vertex_.assign(lights_->vertices().size(), -1);
  for (std::size_t i = 0; i < view.sampleCount(); ++i) sample_of_vertex_[view.lights()[i].geodesic_index] = std::int32_t(i);
}

int LightSampleChoice::pick(const glm::vec3& L, LookupMethod method, Pick* picks) const {
  // A spherical-harmonic asset's one payload serves every light, unrotated: its fit is evaluated
  // at the frame's light (volumes/harmonic_volume.cpp).
  if (format::harmonicOrder(view_.header()) > 0) {
    picks[0] = Pick{0, 1.0f, glm::mat3(1.0f), L};
    return 1;
  }
  switch (view_.header().symmetry) {
    case format::Symmetry::Sphere: return pickSphere(L, picks);
    case format::Symmetry::Axial: return pickAxial(L, method, picks);
    default: return pickGeodesic(L, method, picks);
  }
}

// Geodesic samples: the triangle holding L, barycentric weights ([003] §5.2).
int LightSampleChoice::pickGeodesic(const glm::vec3& L, LookupMethod method, Pick* picks) const {
  if (adaptive_) return pickAdaptive(L, method, picks);
  const GeodesicSphere::Location loc = lights_->locate(L);
  return pickTriangle(L, loc.vertex, loc.weight, method, picks);
}

// Adaptive samples (format/asset.h LightHierarchy): descend while the face's three edge
// midpoints are samples; in the leaf, the triangle of its fan around the midpoints it holds
// (a finer neighbour's) that contains L, so that both sides of an edge blend the same two
// samples along it.
int LightSampleChoice::pickAdaptive(const glm::vec3& L, LookupMethod method, Pick* picks) const {
  const auto& V = lights_->vertices();
  auto present = [&](std::uint32_t v) { return sample_of_vertex_[v] >= 0; };
  std::uint32_t face = lights_->baseFace(L), k = 0;
  for (; k < lights_->level(); ++k) {
    const GeodesicSphere::Face& m = lights_->midpoints(k, face);
    if (!present(m[0]) || !present(m[1]) || !present(m[2])) break;
    face = lights_->childHolding(k, face, L);
  }
  const GeodesicSphere::Face& f = lights_->faces(k)[face];
  // Sub-triangles: corners a, b, c and the edge midpoints ab, bc, ca that are samples.
  GeodesicSphere::Face tri[3];
  int subs = 0;
  if (k < lights_->level()) {
    const GeodesicSphere::Face& m = lights_->midpoints(k, face);
    const bool h[3] = {present(m[0]), present(m[1]), present(m[2])};  // on edges ab, bc, ca
    const int count = int(h[0]) + int(h[1]) + int(h[2]);
    if (count == 1) {
      // One midpoint, on the edge (e0, e1) opposite corner e2: two halves.
      const int e = h[0] ? 0 : h[1] ? 1 : 2;
      const std::uint32_t e0 = f[std::size_t(e)], e1 = f[std::size_t((e + 1) % 3)], e2 = f[std::size_t((e + 2) % 3)];
      tri[subs++] = {e0, m[std::size_t(e)], e2};
      tri[subs++] = {m[std::size_t(e)], e1, e2};
    } else if (count == 2) {
      // Two midpoints; the missing one is on the edge (e0, e1): the corner between the two
      // present midpoints is cut off, the rest split along the diagonal from e0.
      const int e = !h[0] ? 0 : !h[1] ? 1 : 2;
      const std::uint32_t e0 = f[std::size_t(e)], e1 = f[std::size_t((e + 1) % 3)], e2 = f[std::size_t((e + 2) % 3)];
      const std::uint32_t m12 = m[std::size_t((e + 1) % 3)], m20 = m[std::size_t((e + 2) % 3)];
      tri[subs++] = {m12, e2, m20};
      tri[subs++] = {e0, e1, m12};
      tri[subs++] = {e0, m12, m20};
    }
  }
  if (subs == 0) tri[subs++] = f;
  int best = 0;
  float inside = -INFINITY;
  for (int t = 0; t < subs; ++t) {
    const float q = GeodesicSphere::insideness(V[tri[t][0]], V[tri[t][1]], V[tri[t][2]], L);
    if (q > inside) inside = q, best = t;
  }
  const GeodesicSphere::Face& t = tri[best];
  return pickTriangle(L, t, GeodesicSphere::barycentric(V[t[0]], V[t[1]], V[t[2]], L), method, picks);
}

// The samples of a triangle's vertices with their weights (missing ones dropped, the rest
// renormalised), reduced to the nearest for LookupMethod::Nearest.
int LightSampleChoice::pickTriangle(const glm::vec3& L, const GeodesicSphere::Face& vertex, const glm::vec3& weight,
                                  LookupMethod method, Pick* picks) const {
  int count = 0;
  float total = 0.0f;
  glm::vec3 dirs[3];
  for (int k = 0; k < 3; ++k) {
    const std::int32_t s = sample_of_vertex_[vertex[std::size_t(k)]];
    if (s < 0 || weight[k] <= 0.0f) continue;  // zero weights cost no fetch
    const auto& d = view_.lights()[std::size_t(s)].direction;
    dirs[count] = glm::vec3(d[0], d[1], d[2]);
    picks[count++] = Pick{std::uint32_t(s), weight[k], glm::mat3(1.0f)};
    total += weight[k];
  }
  if (count == 0) return 0;
  if (method == LookupMethod::Nearest) {
    int best = 0;
    for (int k = 1; k < count; ++k)
      if (glm::dot(L, dirs[k]) > glm::dot(L, dirs[best])) best = k;
    picks[0] = picks[best];
    dirs[0] = dirs[best];
    picks[0].weight = total = 1.0f;
    count = 1;
  }
  for (int k = 0; k < count; ++k) {
    picks[k].weight /= total;
    if (method == LookupMethod::Rotated) picks[k].rotation = rotationBetween(L, dirs[k]), picks[k].light = L;
  }
  return count;
}

// A spherical caster: its one sample, rotated onto exactly (every method: symmetry is exact).
int LightSampleChoice::pickSphere(const glm::vec3& L, Pick* picks) const {
  const auto& d = view_.lights()[0].direction;
  picks[0] = Pick{0, 1.0f, rotationBetween(L, glm::vec3(d[0], d[1], d[2])), glm::vec3(d[0], d[1], d[2])};  // exact: no prediction
  return 1;
}

// An axially symmetric caster: rotate L about the axis into the samples' half-plane (exact),
// then blend the two polar samples around its polar angle like the geodesic triangle's three.
int LightSampleChoice::pickAxial(const glm::vec3& L, LookupMethod method, Pick* picks) const {
  const format::SymmetryAxis& sa = view_.symmetryAxis();
  const glm::vec3 a(sa.axis[0], sa.axis[1], sa.axis[2]), e(sa.reference[0], sa.reference[1], sa.reference[2]);
  const float c = std::clamp(glm::dot(L, a), -1.0f, 1.0f);
  const glm::vec3 perp = L - c * a;
  const float lp = glm::length(perp);
  const glm::mat3 about = lp > 1e-6f ? rotationAbout(a, perp / lp, e) : glm::mat3(1.0f);
  const glm::vec3 Lh = about * L;
  const std::size_t K = format::axialSampleCount(view_.header().geodesic_level);
  const float t = std::acos(c) / kPiF * float(K - 1);
  const std::size_t k0 = std::min<std::size_t>(std::size_t(t), K - 2);
  const float w1 = std::clamp(t - float(k0), 0.0f, 1.0f);
  int count = 0;
  float total = 0.0f;
  for (std::size_t k : {k0, k0 + 1}) {
    const float w = k == k0 ? 1.0f - w1 : w1;
    const std::int32_t s = sample_of_vertex_[k];  // polar index k -> payload (a domain may drop some)
    if (w <= 0.0f || s < 0) continue;
    const auto& d = view_.lights()[std::size_t(s)].direction;
    const glm::mat3 align = method == LookupMethod::Rotated ? rotationBetween(Lh, glm::vec3(d[0], d[1], d[2])) : glm::mat3(1.0f);
    picks[count++] = Pick{std::uint32_t(s), w, align * about, method == LookupMethod::Rotated ? Lh : glm::vec3(0.0f)};
    total += w;
  }
  for (int k = 0; k < count; ++k) picks[k].weight /= total;
  if (method == LookupMethod::Nearest && count == 2) {
    if (picks[1].weight > picks[0].weight) picks[0] = picks[1];
    picks[0].weight = 1.0f;
    count = 1;
  }
  return count;
}

}  // namespace caustica
