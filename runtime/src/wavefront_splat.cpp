// The characteristic-equation evaluation of a wavefront (wavefront_splat.h).
#include "caustica/wavefront_splat.h"

#include "caustica/ray_grid_ghosts.h"
#include "caustica/ray_grid_walk.h"

#include "caustica/coverage_accumulation.h"

#include "caustica/wavefront_lookup.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "caustica/characteristic.h"
#include "caustica/wavefront_lookup.h"

namespace caustica {
namespace {

// Area of the triangle (a, b, c) inside the pixel square [x0, x0+1] x [y0, y0+1]
// (Sutherland-Hodgman clipping against the four sides, then the shoelace formula), computed in
// the pixel's own coordinates: near a caustic footprints shrink to 1e-5 pixels, and the shoelace
// sum in absolute coordinates would lose them to rounding.
float clippedArea(const glm::vec2 tri[3], float x0, float y0) {
  std::array<glm::vec2, 9> poly{}, next{};
  int n = 3;
  for (int k = 0; k < 3; ++k) poly[std::size_t(k)] = tri[k] - glm::vec2(x0, y0);
  const float bounds[4] = {0.0f, 1.0f, 0.0f, 1.0f};
  for (int side = 0; side < 4 && n > 0; ++side) {
    const int axis = side / 2;
    const bool keep_greater = side % 2 == 0;
    const float b = bounds[side];
    auto inside = [&](const glm::vec2& p) { return keep_greater ? p[axis] >= b : p[axis] <= b; };
    int m = 0;
    for (int k = 0; k < n; ++k) {
      const glm::vec2& p = poly[std::size_t(k)];
      const glm::vec2& q = poly[std::size_t((k + 1) % n)];
      const bool pin = inside(p), qin = inside(q);
      if (pin) next[std::size_t(m++)] = p;
      if (pin != qin) {
        const float t = (b - p[axis]) / (q[axis] - p[axis]);
        next[std::size_t(m++)] = p + t * (q - p);
      }
    }
    poly = next;
    n = m;
  }
  float area = 0.0f;
  for (int k = 0; k < n; ++k) {
    const glm::vec2& p = poly[std::size_t(k)];
    const glm::vec2& q = poly[std::size_t((k + 1) % n)];
    area += p.x * q.y - q.x * p.y;
  }
  return 0.5f * std::fabs(area);
}

// A convex polygon of at most 10 corners: a triangle cut by up to four lines (splitTriangle).
struct Piece {
  glm::vec2 v[10];
  int n = 0;
};

// Cuts convex `in` by the line {p[axis] = c} into the parts below (`lo`) and above (`hi`), both
// other than `in`.
void cut(const Piece& in, int axis, float c, Piece& lo, Piece& hi) {
  lo.n = hi.n = 0;
  for (int k = 0; k < in.n; ++k) {
    const glm::vec2& p = in.v[k];
    const glm::vec2& q = in.v[(k + 1) % in.n];
    const float dp = p[axis] - c, dq = q[axis] - c;
    if (dp <= 0.0f) lo.v[lo.n++] = p;
    if (dp >= 0.0f) hi.v[hi.n++] = p;
    if ((dp < 0.0f && dq > 0.0f) || (dp > 0.0f && dq < 0.0f)) {
      glm::vec2 x = p + (dp / (dp - dq)) * (q - p);
      x[axis] = c;  // exactly on the line
      lo.v[lo.n++] = x, hi.v[hi.n++] = x;
    }
  }
}

float shoelace(const Piece& p) {
  float area = 0.0f;
  for (int k = 0; k < p.n; ++k) {
    const glm::vec2& a = p.v[k];
    const glm::vec2& b = p.v[(k + 1) % p.n];
    area += a.x * b.y - b.x * a.y;
  }
  return 0.5f * std::fabs(area);
}

// Adds v to pixel (x, y): of the image, or of a coverage buffer (coverage_accumulation.h), where a
// pixel's own value is the step of the row's prefix sum at x, taken back at x + 1.
void addToPixel(glm::vec3* image, glm::dvec3* coverage, int res, int x, int y, const glm::vec3& v) {
  if (coverage == nullptr) {
    image[std::size_t(y) * std::size_t(res) + std::size_t(x)] += v;
    return;
  }
  glm::dvec3* row = coverage + std::size_t(y) * std::size_t(res + 2);
  row[x] += glm::dvec3(v), row[x + 1] -= glm::dvec3(v);
}

}  // namespace

bool PointReceiver::make(const glm::vec3& p, const glm::vec3& n, PointReceiver& out) noexcept {
  const float ln = glm::length(n);
  if (!(ln > 0.0f) || !std::isfinite(ln)) return false;
  out.p = p;
  out.normal = n / ln;
  const glm::vec3 up_hint = std::fabs(out.normal.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  out.right = glm::normalize(glm::cross(up_hint, out.normal));
  out.up = glm::cross(out.normal, out.right);
  return true;
}

bool footprintHoldsOrigin(const glm::vec2 q[3], float w[3], float& area2) noexcept {
  area2 = (q[1].x - q[0].x) * (q[2].y - q[0].y) - (q[2].x - q[0].x) * (q[1].y - q[0].y);
  if (area2 == 0.0f) return false;
  int order[3] = {0, 1, 2};
  if (area2 < 0.0f) std::swap(order[1], order[2]);
  bool inside = true;
  for (int e = 0; e < 3; ++e) {
    const glm::vec2& a = q[order[(e + 1) % 3]];
    const glm::vec2& b = q[order[(e + 2) % 3]];
    const float f = (b.x - a.x) * (0.0f - a.y) - (b.y - a.y) * (0.0f - a.x);
    inside = inside && (f > 0.0f || (f == 0.0f && ownsEdge(a, b)));
    w[order[e]] = f / std::fabs(area2);
  }
  return inside;
}

ReceiverHit hitReceiver(const ExitRay& r, const ReceiverPlane& plane) noexcept {
  ReceiverHit h;
  if (r.signature == 0) return h;
  const float denom = glm::dot(r.direction, plane.normal);
  if (!(denom < 0.0f)) return h;  // receivers are lit from their front side
  const float lambda = glm::dot(plane.centre - r.origin, plane.normal) / denom;
  if (!(lambda > 0.0f)) return h;
  const glm::vec3 q = r.origin + lambda * r.direction - plane.centre;
  h.x = (glm::dot(q, plane.right) / plane.extent + 1.0f) * 0.5f * float(plane.res);
  h.y = (1.0f - glm::dot(q, plane.up) / plane.extent) * 0.5f * float(plane.res);
  h.lambda = lambda;
  h.ok = std::isfinite(h.x) && std::isfinite(h.y);
  return h;
}

glm::vec3 rayIntensity(const RayGrid& grid, int i, int j, const ReceiverPlane& plane, float epsilon) noexcept {
  const ExitRay& r = grid.at(i, j);
  const ReceiverHit h = hitReceiver(r, plane);
  if (!h.ok) return glm::vec3(0.0f);
  const float c_in = grid.spacing * grid.spacing;  // twice the area of a triplet on the light grid
  const float cos_receiver = std::fabs(glm::dot(r.direction, plane.normal));
  // The four triplets around r, counter-clockwise on the light grid.
  const int di[4][4] = {{1, 0, 0, 1}, {0, 1, -1, 0}, {-1, 0, 0, -1}, {0, -1, 1, 0}};
  float sum = 0.0f;
  int count = 0;
  for (const auto& t : di) {
    const int i1 = i + t[0], j1 = j + t[1], i2 = i + t[2], j2 = j + t[3];
    if (i1 < 0 || j1 < 0 || i2 < 0 || j2 < 0 || i1 >= grid.m || j1 >= grid.m || i2 >= grid.m || j2 >= grid.m) continue;
    const ExitRay& r1 = grid.at(i1, j1);
    const ExitRay& r2 = grid.at(i2, j2);
    if (r1.signature != r.signature || r2.signature != r.signature) continue;
    const Characteristic<float> c =
        tripletCharacteristic(r.origin, r.direction, r1.origin, r1.direction, r2.origin, r2.direction);
    if (!c.valid) continue;
    // E/E0 = T C_in |d.N| / (|a(lambda_R)| + eps)   ([000], eq. 8-10)
    sum += c_in * cos_receiver / (std::fabs(c.area2(h.lambda)) + epsilon * c_in);
    ++count;
  }
  return count > 0 ? r.transmittance * (sum / float(count)) : glm::vec3(0.0f);
}

bool waveBeamFootprint(const WaveBeam& beam, const ReceiverPlane& plane, glm::vec2 p[3]) noexcept {
  const float res = float(plane.res);
  for (int c = 0; c < 3; ++c) {
    const ReceiverHit h = hitReceiver(ExitRay{beam.x[c], beam.w[c], glm::vec3(1.0f), 1u}, plane);
    // As splatRows(): all three on the plane's front, and not grazing it far outside.
    if (!(h.ok && h.x > -res && h.x < 2.0f * res && h.y > -res && h.y < 2.0f * res)) return false;
    p[c] = glm::vec2(h.x, h.y);
  }
  return true;
}

void splatWaveBeams(const WaveBeam* beams, std::size_t count, const ReceiverPlane& plane, glm::vec3* image) noexcept {
  for (std::size_t b = 0; b < count; ++b) {
    glm::vec2 p[3];
    if (waveBeamFootprint(beams[b], plane, p)) splatBeamFlux(p, beams[b].flux, plane, image);
  }
}

void splatBeamFlux(const glm::vec2 p[3], const glm::vec3& flux, const ReceiverPlane& plane, glm::vec3* img, int row_begin,
                   int row_end, glm::dvec3* coverage) noexcept {
  const int res = plane.res;
  row_begin = std::max(row_begin, 0), row_end = std::min(row_end, res);
  const float pixel_area = plane.pixelArea();
  // A pixel's share: into the image, or (with a coverage buffer) as the step its prefix sum takes there.
  auto deposit = [&](int x, int y, const glm::vec3& v) { addToPixel(img, coverage, res, x, y, v); };
  const float area2 = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y);
  const float footprint = 0.5f * std::fabs(area2);  // pixels
  if (!(footprint > 1e-6f)) {  // collapsed onto a caustic point: all of it in one pixel
    const int x = int(std::floor((p[0].x + p[1].x + p[2].x) / 3.0f)), y = int(std::floor((p[0].y + p[1].y + p[2].y) / 3.0f));
    if (x >= 0 && y >= row_begin && x < res && y < row_end) deposit(x, y, flux / pixel_area);
    return;
  }
  const float fx0 = std::floor(std::min({p[0].x, p[1].x, p[2].x})), fx1 = std::floor(std::max({p[0].x, p[1].x, p[2].x}));
  const float fy0 = std::floor(std::min({p[0].y, p[1].y, p[2].y})), fy1 = std::floor(std::max({p[0].y, p[1].y, p[2].y}));
  if (fx1 < 0.0f || fy1 < float(row_begin) || fx0 >= float(res) || fy0 >= float(row_end)) return;
  const int x0 = std::max(0, int(fx0)), x1 = std::min(res - 1, int(fx1));
  const int y0 = std::max(row_begin, int(fy0)), y1 = std::min(row_end - 1, int(fy1));
  if (fx0 == fx1 && fy0 == fy1) {  // inside one pixel of the receiver: all of it there
    deposit(x0, y0, flux / pixel_area);
    return;
  }
  // A footprint within 3 x 3 pixels, wholly in the image (most of them, away from the receiver's
  // largest beams): cut into its columns, each column into its pixels, every piece's area once
  // (two cuts a pixel instead of four clips), in coordinates relative to its box's corner; the
  // flux shared in proportion to the pieces' areas, so that all of it lands.
  if (x1 - x0 <= 2 && y1 - y0 <= 2 && int(fx0) >= 0 && int(fy0) >= row_begin && int(fx1) < res && int(fy1) < row_end) {
    const glm::vec2 origin(fx0, fy0);
    // Pieces by pointer (no copies): the rest of the footprint right of the cut so far, the
    // column left of it, and in the column the pixel below the cut and the rest above it.
    Piece buf[6];
    Piece *rest = &buf[0], *next_rest = &buf[1], *column = &buf[2], *below = &buf[3], *above = &buf[4], *next_above = &buf[5];
    rest->n = 3;
    for (int k = 0; k < 3; ++k) rest->v[k] = p[k] - origin;
    float share[9] = {};
    float total = 0.0f;
    for (int x = x0; x <= x1 && rest->n > 0; ++x) {
      const Piece* col = rest;
      if (x < x1) {
        cut(*rest, 0, float(x - x0 + 1), *column, *next_rest);
        std::swap(rest, next_rest);
        col = column;
      } else {
        rest = next_rest, rest->n = 0;  // the last column is all that was left
      }
      const Piece* cell = col;
      for (int y = y0; y <= y1 && cell->n > 0; ++y) {
        const Piece* pixel_piece = cell;
        if (y < y1) {
          cut(*cell, 1, float(y - y0 + 1), *below, *next_above);
          std::swap(above, next_above);
          pixel_piece = below, cell = above;
        } else {
          cell = nullptr;
        }
        const float a = pixel_piece->n >= 3 ? shoelace(*pixel_piece) : 0.0f;
        share[3 * (y - y0) + (x - x0)] = a, total += a;
        if (cell == nullptr) break;
      }
    }
    if (!(total > 0.0f)) {  // rounding left no area: all of it at the centroid
      deposit(int((p[0].x + p[1].x + p[2].x) / 3.0f), int((p[0].y + p[1].y + p[2].y) / 3.0f), flux / pixel_area);
      return;
    }
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if (const float a = share[3 * (y - y0) + (x - x0)]; a > 0.0f) deposit(x, y, flux * (a / total) / pixel_area);
    return;
  }
  // Larger ones into the coverage buffer when there is one: their perimeters, not their areas.
  if (coverage != nullptr) {
    accumulateTriangle(p, flux / (footprint * pixel_area), res, row_begin, row_end, coverage);
    return;
  }
  // Else row by row: in the strip [y, y + 1] the footprint spans [xa, xb]; the pixels
  // between the largest left and the smallest right bound of its top and bottom lines are wholly
  // inside (a convex shape's left bound is convex, its right bound concave: their extremes over the
  // strip are at its ends) and take a full share; only the pixels its edges cross are clipped.
  const float ty0 = std::min({p[0].y, p[1].y, p[2].y}), ty1 = std::max({p[0].y, p[1].y, p[2].y});
  auto span = [&](float yl, float& xl, float& xr) {  // the footprint on the line y = yl
    xl = INFINITY, xr = -INFINITY;
    for (int k = 0; k < 3; ++k) {
      const glm::vec2& a = p[k];
      const glm::vec2& b = p[(k + 1) % 3];
      if (a.y == b.y) {
        if (a.y == yl) xl = std::min({xl, a.x, b.x}), xr = std::max({xr, a.x, b.x});
      } else if ((a.y - yl) * (b.y - yl) <= 0.0f) {
        const float x = a.x + (yl - a.y) / (b.y - a.y) * (b.x - a.x);
        xl = std::min(xl, x), xr = std::max(xr, x);
      }
    }
  };
  for (int y = y0; y <= y1; ++y) {
    const float s0 = std::max(float(y), ty0), s1 = std::min(float(y + 1), ty1);
    float l0, r0, l1, r1;
    span(s0, l0, r0);
    span(s1, l1, r1);
    float xa = std::min(l0, l1), xb = std::max(r0, r1);
    for (int k = 0; k < 3; ++k)
      if (p[k].y > s0 && p[k].y < s1) xa = std::min(xa, p[k].x), xb = std::max(xb, p[k].x);
    if (!(xa <= xb)) continue;
    // Wholly covered columns [f0, f1): only where the footprint spans the whole strip.
    int f0 = 1, f1 = 0;
    if (ty0 <= float(y) && ty1 >= float(y + 1)) f0 = int(std::ceil(std::max(l0, l1))), f1 = int(std::floor(std::min(r0, r1)));
    const int c0 = std::max(x0, int(std::floor(xa))), c1 = std::min(x1, int(std::floor(xb)));
    for (int x = c0; x <= c1; ++x) {
      const float overlap = x >= f0 && x + 1 <= f1 ? 1.0f : clippedArea(p, float(x), float(y));
      if (overlap > 0.0f) deposit(x, y, flux * (overlap / footprint) / pixel_area);
    }
  }
}

void splatRows(const RayGrid& grid, const ReceiverPlane& plane, Splat splat, const ReceiverHit* hits,
               const glm::vec3* intensity, int j_begin, int j_end, glm::vec3* img, NonBeams non_beams, glm::dvec3* coverage) noexcept {
  const int m = grid.m, res = plane.res;
  const float tri_flux = 0.5f * grid.spacing * grid.spacing;  // Phi/E0 of a half cell of the ray grid
  const float pixel_area = plane.pixelArea();
  auto pixel = [&](int x, int y) -> glm::vec3& { return img[std::size_t(y) * std::size_t(res) + std::size_t(x)]; };
  auto ray = [&](int i, int j) { return std::size_t(j) * std::size_t(m) + std::size_t(i); };
  auto photon = [&](const ReceiverHit& h, const glm::vec3& flux) {
    const int x = int(std::floor(h.x)), y = int(std::floor(h.y));
    if (x >= 0 && y >= 0 && x < res && y < res) addToPixel(img, coverage, res, x, y, flux / pixel_area);
  };
  if (m < 2 || j_end <= j_begin) return;
  // The grid's triangles (ray_grid_walk.h): beams splatted, the rest as photons.
  forEachGridTriangle(0, std::uint32_t(m - 1), std::uint32_t(j_begin), std::uint32_t(j_end), [&](const GridTriangle& g) {
        const std::size_t tri[3] = {ray(int(g.i[0]), int(g.j[0])), ray(int(g.i[1]), int(g.j[1])), ray(int(g.i[2]), int(g.j[2]))};
        const ExitRay *a = &grid.rays[tri[0]], *b = &grid.rays[tri[1]], *c = &grid.rays[tri[2]];
        const ReceiverHit *ha = &hits[tri[0]], *hb = &hits[tri[1]], *hc = &hits[tri[2]];
        // A beam: one signature, all three on the receiver's plane, and not grazing it so far
        // out that float clipping of its footprint would lose the flux (then photons).
        auto near = [&](const ReceiverHit* h) {
          return h->ok && h->x > -float(res) && h->x < 2.0f * float(res) && h->y > -float(res) && h->y < 2.0f * float(res);
        };
        const bool one_path = isBeam(a->signature, b->signature, c->signature);
        const bool beam = one_path && near(ha) && near(hb) && near(hc);
        if (!beam) {
          if (non_beams == NonBeams::Dropped) return;
          const ExitRay* r[3] = {a, b, c};
          const ReceiverHit* h[3] = {ha, hb, hc};
          // The rays of the path through vertex `first` as photons, a third of the triangle's flux each.
          auto photons = [&](int first) {
            for (int k = 0; k < 3; ++k)
              if (r[k]->signature == r[first]->signature && h[k]->ok) photon(*h[k], r[k]->transmittance * (tri_flux / 3.0f));
          };
          if (non_beams == NonBeams::Ghosts && splat == Splat::Flux && !one_path) {
            // Each path's share as its ghost beam, footprint clipped exactly (photons where it has none).
            forEachGhostBeam(
                grid, g,
                [&](int first, const ExitRay* const* member, float share) {
                  glm::vec2 p[3];
                  glm::vec3 T(0.0f);
                  for (int k = 0; k < 3; ++k) {
                    const ReceiverHit hk = member[k] == r[k] ? *h[k] : hitReceiver(*member[k], plane);
                    if (!near(&hk)) return photons(first);
                    p[k] = glm::vec2(hk.x, hk.y), T += member[k]->transmittance;
                  }
                  splatBeamFlux(p, share * tri_flux * T / 3.0f, plane, img, 0, 1 << 30, coverage);
                },
                [&](int first, float) { photons(first); });
            return;
          }
          // Not one beam: each ray carries a third of the triangle's flux as a photon.
          for (int k = 0; k < 3; ++k)
            if (h[k]->ok) photon(*h[k], r[k]->transmittance * (tri_flux / 3.0f));
          return;
        }
        const glm::vec2 p[3] = {{ha->x, ha->y}, {hb->x, hb->y}, {hc->x, hc->y}};
        const float area2 = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y);
        const int x0 = std::max(0, int(std::floor(std::min({p[0].x, p[1].x, p[2].x})))),
                  x1 = std::min(res - 1, int(std::floor(std::max({p[0].x, p[1].x, p[2].x})))),
                  y0 = std::max(0, int(std::floor(std::min({p[0].y, p[1].y, p[2].y})))),
                  y1 = std::min(res - 1, int(std::floor(std::max({p[0].y, p[1].y, p[2].y}))));
        if (splat == Splat::Flux) {
          splatBeamFlux(p, tri_flux * (a->transmittance + b->transmittance + c->transmittance) / 3.0f, plane, img, 0, 1 << 30, coverage);
        } else {
          if (area2 == 0.0f) return;
          // Edge functions with a top-left rule: a pixel centre on an edge shared by two
          // triangles belongs to exactly one of them. Orient counter-clockwise first.
          glm::vec2 q[3] = {p[0], p[1], p[2]};
          glm::vec3 iv[3] = {intensity[tri[0]], intensity[tri[1]], intensity[tri[2]]};
          if (area2 < 0.0f) std::swap(q[1], q[2]), std::swap(iv[1], iv[2]);
          const float area = std::fabs(area2);
          for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
              const glm::vec2 centre(float(x) + 0.5f, float(y) + 0.5f);
              float w[3];
              bool inside = true;
              for (int k = 0; k < 3; ++k) {
                const glm::vec2& e0 = q[(k + 1) % 3];
                const glm::vec2& e1 = q[(k + 2) % 3];
                const float e = (e1.x - e0.x) * (centre.y - e0.y) - (e1.y - e0.y) * (centre.x - e0.x);
                inside = inside && (e > 0.0f || (e == 0.0f && ownsEdge(e0, e1)));
                w[k] = e / area;
              }
              // Every layer of a fold adds.
              if (inside) pixel(x, y) += w[0] * iv[0] + w[1] * iv[1] + w[2] * iv[2];
            }
        }
  });
}

glm::vec3 beamFluxDensity(const ExitRay& a, const ExitRay& b, const ExitRay& c, const glm::vec3& flux, const glm::vec3& p,
                          const glm::vec3& n) noexcept {
  PointReceiver at;
  if (!PointReceiver::make(p, n, at)) return glm::vec3(0.0f);
  glm::vec2 q[3];
  if (a.signature == 0 || b.signature == 0 || c.signature == 0 || !at.crossing(a.origin, a.direction, q[0]) ||
      !at.crossing(b.origin, b.direction, q[1]) || !at.crossing(c.origin, c.direction, q[2]))
    return glm::vec3(0.0f);
  float w[3], area2;
  if (!footprintHoldsOrigin(q, w, area2)) return glm::vec3(0.0f);
  return flux / (0.5f * std::fabs(area2));
}

glm::vec3 evaluatePoint(const RayGrid& grid, const glm::vec3& p, const glm::vec3& n, Splat splat, float epsilon) noexcept {
  PointReceiver at;
  ReceiverPlane plane;  // the vertex splat's intensity wants the plane through p
  if (!PointReceiver::make(p, n, at) || !ReceiverPlane::make(p, n, at.up, 1.0f, 1, plane)) return glm::vec3(0.0f);
  const int m = grid.m;
  const float tri_flux = 0.5f * grid.spacing * grid.spacing;
  glm::vec3 sum(0.0f);
  if (m < 2) return sum;
  // Every beam of the grid (ray_grid_walk.h) whose footprint on p's plane holds p.
  forEachGridTriangle(0, std::uint32_t(m - 1), 0, std::uint32_t(m - 1), [&](const GridTriangle& g) {
    const ExitRay* r[3];
    for (int c = 0; c < 3; ++c) r[c] = &grid.at(int(g.i[c]), int(g.j[c]));
    if (!isBeam(r[0]->signature, r[1]->signature, r[2]->signature)) return;
    glm::vec2 q[3];
    for (int c = 0; c < 3; ++c)
      if (!at.crossing(r[c]->origin, r[c]->direction, q[c])) return;
    float w[3], area2;
    if (!footprintHoldsOrigin(q, w, area2)) return;
    if (splat == Splat::Flux) {
      const glm::vec3 flux = tri_flux * (r[0]->transmittance + r[1]->transmittance + r[2]->transmittance) / 3.0f;
      sum += flux / (0.5f * std::fabs(area2));
    } else {
      sum += w[0] * rayIntensity(grid, int(g.i[0]), int(g.j[0]), plane, epsilon) +
             w[1] * rayIntensity(grid, int(g.i[1]), int(g.j[1]), plane, epsilon) +
             w[2] * rayIntensity(grid, int(g.i[2]), int(g.j[2]), plane, epsilon);
    }
  });
  return sum;
}

}  // namespace caustica
