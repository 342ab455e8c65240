// The runtime lookup ([003]: C. Wyman, C. Hansen, P. Shirley, "Interactive Caustics Using Local
// Precomputed Irradiance", Pacific Graphics 2004, §5): per-frame sample selection and rotations,
// per-point fetch.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <new>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/gtc/matrix_access.hpp>

#include "caustica/brick_volume.h"
#include "caustica/constants.h"
#include "caustica/format/cell_encoding.h"
#include "caustica/light_domain.h"
#include "caustica/octahedral.h"
#include "caustica/rotation.h"
#include "caustica/runtime.h"
#include "caustica/wavefront_blend.h"
#include "caustica/wavefront_lookup.h"
#include "caustica/wavefront_rays.h"
#include "grid_lookup_simd.h"

namespace caustica {
namespace {

float luminance(const float rgb[3]) { return (rgb[0] + rgb[1] + rgb[2]) * (1.0f / 3.0f); }

}  // namespace

struct Pick {
  std::uint32_t sample = 0;
  float weight = 0.0f;        // normalised: the picks' weights sum to 1
  glm::mat3 rotation{1.0f};   // object frame -> the sample's frame
  glm::vec3 light{0.0f};      // Rotated: the light the sample's is rotated onto (object frame, after
                              //   any exact symmetry rotation); what wavefront derivatives predict for
};

// Process-unique asset ids (frames carry their asset's).
std::atomic<std::uint64_t> g_next_asset_id{1};

// The state of a light sample's checksum.
enum SampleCheck : std::uint8_t { kUnchecked = 0, kGood = 1, kBad = 2 };

struct CausticAsset::Impl {
  format::AssetFile file;                  // owned bytes: a memory map or a copy
  format::AssetView borrowed;              // openBorrowed(): a view over the caller's bytes
  const format::AssetView* asset = nullptr;  // whichever of the two is open
  std::uint64_t id = 0;
  std::unique_ptr<std::atomic<std::uint8_t>[]> checked;  // per sample: SampleCheck
  std::unique_ptr<GeodesicSphere> lights;  // the geodesic sphere the samples come from
  std::vector<std::int32_t> sample_of_vertex;
  std::unique_ptr<GeodesicSphere> shell_sphere;
  glm::vec3 centre{0.0f};
  float cell = 1.0f;      // grid cell size
  glm::vec3 lo{0.0f};     // grid corner
  int n = 0;              // grid resolution (sparse: of the finest voxels)
  bool sparse = false;    // a cooked brick layout (brick_volume.h) on the grid's lattice
  bool wavefront = false; // exit rays and their beam tree (wavefront_lookup.h)
  bool adaptive = false;  // adaptive light samples (format/asset.h LightHierarchy)
  float ray_spacing = 0;  // wavefront: delta = 2 r_b / M
  float reach = 0;        // wavefront: lookups beyond this distance from O are zero
  std::size_t shell_vertices = 0;
  format::Encoding encoding = format::Encoding::Float32RgbOct16;

  // Geodesic samples: the triangle holding L, barycentric weights ([003] §5.2).
  int pickGeodesic(const glm::vec3& L, LookupMethod method, Pick* picks) const {
    if (adaptive) return pickAdaptive(L, method, picks);
    const GeodesicSphere::Location loc = lights->locate(L);
    return pickTriangle(L, loc.vertex, loc.weight, method, picks);
  }

  // Adaptive samples (format/asset.h LightHierarchy): descend while the face's three edge
  // midpoints are samples; in the leaf, the triangle of its fan around the midpoints it holds
  // (a finer neighbour's) that contains L, so that both sides of an edge blend the same two
  // samples along it.
  int pickAdaptive(const glm::vec3& L, LookupMethod method, Pick* picks) const {
    const auto& V = lights->vertices();
    auto present = [&](std::uint32_t v) { return sample_of_vertex[v] >= 0; };
    std::uint32_t face = lights->baseFace(L), k = 0;
    for (; k < lights->level(); ++k) {
      const GeodesicSphere::Face& m = lights->midpoints(k, face);
      if (!present(m[0]) || !present(m[1]) || !present(m[2])) break;
      face = lights->childHolding(k, face, L);
    }
    const GeodesicSphere::Face& f = lights->faces(k)[face];
    // Sub-triangles: corners a, b, c and the edge midpoints ab, bc, ca that are samples.
    GeodesicSphere::Face tri[3];
    int subs = 0;
    if (k < lights->level()) {
      const GeodesicSphere::Face& m = lights->midpoints(k, face);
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
  int pickTriangle(const glm::vec3& L, const GeodesicSphere::Face& vertex, const glm::vec3& weight, LookupMethod method,
                   Pick* picks) const {
    int count = 0;
    float total = 0.0f;
    glm::vec3 dirs[3];
    for (int k = 0; k < 3; ++k) {
      const std::int32_t s = sample_of_vertex[vertex[std::size_t(k)]];
      if (s < 0 || weight[k] <= 0.0f) continue;  // zero weights cost no fetch
      const auto& d = asset->lights()[std::size_t(s)].direction;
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
  int pickSphere(const glm::vec3& L, Pick* picks) const {
    const auto& d = asset->lights()[0].direction;
    picks[0] = Pick{0, 1.0f, rotationBetween(L, glm::vec3(d[0], d[1], d[2])), glm::vec3(d[0], d[1], d[2])};  // exact: no prediction
    return 1;
  }

  // An axially symmetric caster: rotate L about the axis into the samples' half-plane (exact),
  // then blend the two polar samples around its polar angle like the geodesic triangle's three.
  int pickAxial(const glm::vec3& L, LookupMethod method, Pick* picks) const {
    const format::SymmetryAxis& sa = asset->symmetryAxis();
    const glm::vec3 a(sa.axis[0], sa.axis[1], sa.axis[2]), e(sa.reference[0], sa.reference[1], sa.reference[2]);
    const float c = std::clamp(glm::dot(L, a), -1.0f, 1.0f);
    const glm::vec3 perp = L - c * a;
    const float lp = glm::length(perp);
    const glm::mat3 about = lp > 1e-6f ? rotationAbout(a, perp / lp, e) : glm::mat3(1.0f);
    const glm::vec3 Lh = about * L;
    const std::size_t K = format::axialSampleCount(asset->header().geodesic_level);
    const float t = std::acos(c) / kPiF * float(K - 1);
    const std::size_t k0 = std::min<std::size_t>(std::size_t(t), K - 2);
    const float w1 = std::clamp(t - float(k0), 0.0f, 1.0f);
    int count = 0;
    float total = 0.0f;
    for (std::size_t k : {k0, k0 + 1}) {
      const float w = k == k0 ? 1.0f - w1 : w1;
      const std::int32_t s = sample_of_vertex[k];  // polar index k -> payload (a domain may drop some)
      if (w <= 0.0f || s < 0) continue;
      const auto& d = asset->lights()[std::size_t(s)].direction;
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

  // Lock-free once per sample: two threads may both compute a checksum; both store the same.
  bool sampleGood(std::uint32_t s) const {
    std::uint8_t state = checked[s].load(std::memory_order_acquire);
    if (state == kUnchecked) {
      try {
        state = asset->verifySample(s).ok() ? kGood : kBad;
      } catch (...) {  // out of memory for the message: undecided, try again next time
        return false;
      }
      checked[s].store(state, std::memory_order_release);
    }
    return state == kGood;
  }

  void init(const format::AssetView& view, const OpenOptions& options) {
    asset = &view;
    id = g_next_asset_id.fetch_add(1);
    checked = std::make_unique<std::atomic<std::uint8_t>[]>(view.sampleCount());
    const std::uint8_t initial = options.verify == PayloadVerification::UpFront ? kGood : kUnchecked;
    for (std::size_t i = 0; i < view.sampleCount(); ++i) checked[i].store(initial);
    const format::AssetView& v = view;
    const format::AssetHeader& h = v.header();
    centre = glm::vec3(h.centre[0], h.centre[1], h.centre[2]);
    encoding = h.encoding;
    lights = std::make_unique<GeodesicSphere>(h.geodesic_level);
    sample_of_vertex.assign(lights->vertices().size(), -1);
    for (std::size_t i = 0; i < v.sampleCount(); ++i) sample_of_vertex[v.lights()[i].geodesic_index] = std::int32_t(i);
    adaptive = v.hierarchy().adaptive;
    if (h.volume_type == format::VolumeType::Grid || h.volume_type == format::VolumeType::Sparse) {
      sparse = h.volume_type == format::VolumeType::Sparse;
      n = int(h.grid_resolution);
      cell = 2.0f * h.volume_radius / float(n);
      lo = centre - glm::vec3(h.volume_radius);
    } else if (h.volume_type == format::VolumeType::Wavefront) {
      wavefront = true;
      ray_spacing = 2.0f * h.bounding_radius / float(h.grid_resolution);
      reach = h.volume_radius;
    } else {
      shell_sphere = std::make_unique<GeodesicSphere>(h.shell_level);
      shell_vertices = shell_sphere->vertices().size();
    }
  }

  // Receiver-normal factor (docs/DESIGN.md): `rel` = p' - O in the sample's frame, `n` the normal
  // there, `dir` the interpolated mean propagation direction (unnormalised, may be zero).
  static float normalFactor(const glm::vec3& rel, const glm::vec3& n, const glm::vec3& dir, const LookupOptions& o) {
    const float r = glm::length(rel);
    if (!(r > 0.0f)) return 0.0f;
    const glm::vec3 n_fixed = -rel / r;
    if (o.normal == NormalMode::Cosine) return std::max(0.0f, glm::dot(n, n_fixed));
    const float dl = glm::length(dir);
    if (!(dl > 0.0f)) return 0.0f;
    const glm::vec3 w = dir / dl;
    return std::max(0.0f, -glm::dot(w, n)) / std::max(o.delta, -glm::dot(w, n_fixed));
  }

  // Grid: trilinear on cell centres; v in cell units with centres on integers.
  glm::vec3 gridValue(std::uint32_t s, const glm::vec3& v, const glm::vec3& n_s, const LookupOptions& o) const {
    const float hi = float(n) - 0.5f;
    if (!(v.x >= -0.5f && v.y >= -0.5f && v.z >= -0.5f && v.x <= hi && v.y <= hi && v.z <= hi)) return glm::vec3(0.0f);
    const glm::vec3 rel = lo + (v + 0.5f) * cell - centre;
    if (o.normal == NormalMode::Cosine && !(glm::dot(n_s, rel) < 0.0f)) return glm::vec3(0.0f);  // faces away: no fetch
    glm::vec3 dir(0.0f);
    const glm::vec3 rgb = gridCells(asset->payloadBytes(s), v, dir);  // fills dir first
    return rgb * normalFactor(rel, n_s, dir, o);
  }

  // The trilinear value and luminance-weighted direction of a dense lattice of cells at v (inside).
  glm::vec3 gridCells(const std::uint8_t* cells, const glm::vec3& v, glm::vec3& dir) const {
    // The two cells per axis (clamped at the border) and their linear weights.
    const glm::vec3 f0 = glm::floor(v);
    const glm::vec3 f = v - f0;
    std::size_t xs[2], ys[2], zs[2];
    for (int k = 0; k < 2; ++k) {
      xs[k] = std::size_t(std::clamp(int(f0.x) + k, 0, n - 1));
      ys[k] = std::size_t(std::clamp(int(f0.y) + k, 0, n - 1)) * std::size_t(n);
      zs[k] = std::size_t(std::clamp(int(f0.z) + k, 0, n - 1)) * std::size_t(n) * std::size_t(n);
    }
    const float wx[2] = {1 - f.x, f.x}, wy[2] = {1 - f.y, f.y}, wz[2] = {1 - f.z, f.z};
    // The encoding chosen once, not per cell.
    switch (encoding) {
      case format::Encoding::HalfRgbOct16: return corners<format::Encoding::HalfRgbOct16>(cells, xs, ys, zs, wx, wy, wz, dir);
      case format::Encoding::Rgb9e5Oct16: return corners<format::Encoding::Rgb9e5Oct16>(cells, xs, ys, zs, wx, wy, wz, dir);
      default: return corners<format::Encoding::Float32RgbOct16>(cells, xs, ys, zs, wx, wy, wz, dir);
    }
  }

  // The eight corners' weighted sum, for one encoding.
  template <format::Encoding E>
  static glm::vec3 corners(const std::uint8_t* cells, const std::size_t xs[2], const std::size_t ys[2], const std::size_t zs[2],
                           const float wx[2], const float wy[2], const float wz[2], glm::vec3& dir) {
    glm::vec3 rgb(0.0f);
    dir = glm::vec3(0.0f);
    for (int k = 0; k < 8; ++k) {
      // Straight-line code: on random points a data-dependent branch mispredicts half the time.
      const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
      const float w = wx[dx] * wy[dy] * wz[dz];
      const format::Cell c = format::decodeCell(E, cells, zs[dz] + ys[dy] + xs[dx]);
      rgb += w * glm::vec3(c.rgb[0], c.rgb[1], c.rgb[2]);
      dir += (w * luminance(c.rgb)) * decodeOctahedral(c.dir[0], c.dir[1]);
    }
    return rgb;
  }

  // Sparse: the same lattice and normal factor as the grid; the bricks give the raw value.
  glm::vec3 sparseValue(std::uint32_t s, const glm::vec3& v, const glm::vec3& n_s, const LookupOptions& o) const {
    const glm::vec3 rel = lo + (v + 0.5f) * cell - centre;
    if (o.normal == NormalMode::Cosine && !(glm::dot(n_s, rel) < 0.0f)) return glm::vec3(0.0f);  // faces away: no fetch
    const BrickValue b = sampleBricks(asset->bricks(s), v);
    return b.rgb * normalFactor(rel, n_s, b.dir, o);
  }

  // Wavefront: the beams of sample s (rel = p' - O in its frame), moved by `angle` when it has derivatives.
  glm::vec3 waveValue(std::uint32_t s, const glm::vec3& rel, const glm::vec3& n_s, const float angle[2]) const {
    if (!(glm::dot(rel, rel) <= reach * reach)) return glm::vec3(0.0f);
    WavefrontQuery q;
    q.p = rel;
    q.n = n_s;
    q.a = glm::vec2(angle[0], angle[1]);
    q.spacing = ray_spacing;
    return wavefrontValue(asset->wavefront(s), q);
  }

  glm::vec3 latticeValue(std::uint32_t s, const glm::vec3& v, const glm::vec3& n_s, const LookupOptions& o) const {
    return sparse ? sparseValue(s, v, n_s, o) : gridValue(s, v, n_s, o);
  }

  // Touches the four cache lines (y, z pairs; x pairs share one) that gridValue() will read.
  void prefetchGrid(std::uint32_t s, const glm::vec3& v) const {
#if defined(__GNUC__)
    const float hi = float(n) - 0.5f;
    if (!(v.x >= -0.5f && v.y >= -0.5f && v.z >= -0.5f && v.x <= hi && v.y <= hi && v.z <= hi)) return;
    const std::uint8_t* cells = asset->payloadBytes(s);
    const std::size_t bytes = format::cellBytes(encoding);
    const int x = std::clamp(int(std::floor(v.x)), 0, n - 1), y = int(std::floor(v.y)), z = int(std::floor(v.z));
    for (int k = 0; k < 4; ++k) {
      const int yy = std::clamp(y + (k & 1), 0, n - 1), zz = std::clamp(z + (k >> 1), 0, n - 1);
      __builtin_prefetch(cells + ((std::size_t(zz) * std::size_t(n) + std::size_t(yy)) * std::size_t(n) + std::size_t(x)) * bytes);
    }
#else
    (void)s, (void)v;
#endif
  }

  // Shells: linear in radius between the two shells around |rel|, barycentric on the geodesic
  // triangle holding its direction (hierarchical descent).
  glm::vec3 shellValue(std::uint32_t s, const glm::vec3& rel, const glm::vec3& n_s, const LookupOptions& o) const {
    const std::vector<float>& radii = asset->shellRadii();
    const float r = glm::length(rel);
    if (!(r >= radii.front() && r <= radii.back())) return glm::vec3(0.0f);
    if (o.normal == NormalMode::Cosine && !(glm::dot(n_s, rel) < 0.0f)) return glm::vec3(0.0f);  // faces away: no fetch
    glm::vec3 dir(0.0f);
    const glm::vec3 rgb = shellCells(asset->payloadBytes(s), rel, r, dir);  // fills dir first
    return rgb * normalFactor(rel, n_s, dir, o);
  }

  // The interpolated value and luminance-weighted direction of a set of shell cells at rel (|rel|
  // = r between the innermost and outermost shells).
  glm::vec3 shellCells(const std::uint8_t* cells, const glm::vec3& rel, float r, glm::vec3& dir) const {
    const std::vector<float>& radii = asset->shellRadii();
    std::size_t i = std::size_t(std::upper_bound(radii.begin(), radii.end(), r) - radii.begin());
    i = std::min(std::max<std::size_t>(i, 1), radii.size() - 1) - 1;  // radii[i] <= r <= radii[i+1]
    const std::size_t i1 = std::min(i + 1, radii.size() - 1);
    const float t = i1 > i ? (r - radii[i]) / (radii[i1] - radii[i]) : 0.0f;
    const GeodesicSphere::Location loc = shell_sphere->locate(rel);
    glm::vec3 rgb(0.0f);
    dir = glm::vec3(0.0f);
    for (int k = 0; k < 3; ++k) {
      for (int side = 0; side < 2; ++side) {
        const float w = loc.weight[k] * (side ? t : 1.0f - t);
        const format::Cell c = format::decodeCell(encoding, cells, (side ? i1 : i) * shell_vertices + loc.vertex[std::size_t(k)]);
        rgb += w * glm::vec3(c.rgb[0], c.rgb[1], c.rgb[2]);
        dir += (w * luminance(c.rgb)) * decodeOctahedral(c.dir[0], c.dir[1]);
      }
    }
    return rgb;
  }

  // The fluence channel of sample s at its volume coordinates v (lattice: cells; shells: rel = p'
  // - O), with the luminance-weighted direction in the sample's frame; zero outside the volume.
  glm::vec3 fluenceValue(std::uint32_t s, const glm::vec3& v, glm::vec3& dir) const {
    dir = glm::vec3(0.0f);
    if (n > 0 && sparse) {
      format::BrickPayload b = asset->bricks(s);
      b.bricks = b.fluence;  // the same bricks, their fluence cells
      const BrickValue value = sampleBricks(b, v);
      dir = value.dir;
      return value.rgb;
    }
    if (n > 0) {
      const float hi = float(n) - 0.5f;
      if (!(v.x >= -0.5f && v.y >= -0.5f && v.z >= -0.5f && v.x <= hi && v.y <= hi && v.z <= hi)) return glm::vec3(0.0f);
      return gridCells(asset->fluenceBytes(s), v, dir);
    }
    const std::vector<float>& radii = asset->shellRadii();
    const float r = glm::length(v);
    if (!(r >= radii.front() && r <= radii.back())) return glm::vec3(0.0f);
    return shellCells(asset->fluenceBytes(s), v, r, dir);
  }
};

CausticAsset::CausticAsset() = default;
CausticAsset::~CausticAsset() = default;
CausticAsset::CausticAsset(CausticAsset&&) noexcept = default;
CausticAsset& CausticAsset::operator=(CausticAsset&&) noexcept = default;

namespace {
format::PayloadCheck payloadCheck(const OpenOptions& o) {
  return o.verify == PayloadVerification::UpFront ? format::PayloadCheck::UpFront : format::PayloadCheck::Deferred;
}

// A shard holds some of a bake's light samples: no asset to look up until it is merged.
Status refuseShard(const format::AssetView& v) {
  if (!v.shard().present) return Status::success();
  return Status{format::ErrorCode::InvalidArgument, "this is shard " + std::to_string(v.shard().index + 1) + " of " +
                                                        std::to_string(v.shard().count) +
                                                        " of a bake, not an asset: join the shards with caustica merge"};
}
}  // namespace

Status CausticAsset::openFile(const std::string& path, const OpenOptions& options) noexcept {
  try {
    close();
    auto impl = std::make_unique<Impl>();
    if (Status s = format::AssetFile::open(path, impl->file, payloadCheck(options)); !s.ok()) return s;
    if (Status s = refuseShard(impl->file.view()); !s.ok()) return s;
    impl->init(impl->file.view(), options);
    impl_ = std::move(impl);
    return Status::success();
  } catch (const std::bad_alloc&) {
    return Status{format::ErrorCode::IoError, "out of memory opening an asset"};
  } catch (...) {
    return Status{format::ErrorCode::IoError, "cannot open an asset"};
  }
}

Status CausticAsset::openMemory(const void* data, std::size_t size, const OpenOptions& options) noexcept {
  try {
    close();
    if (data == nullptr && size > 0) return Status{format::ErrorCode::InvalidArgument, "null buffer"};
    auto impl = std::make_unique<Impl>();
    const auto* bytes = static_cast<const std::uint8_t*>(data);
    if (Status s = format::AssetFile::fromBytes(std::vector<std::uint8_t>(bytes, bytes + size), impl->file, payloadCheck(options));
        !s.ok())
      return s;
    if (Status s = refuseShard(impl->file.view()); !s.ok()) return s;
    impl->init(impl->file.view(), options);
    impl_ = std::move(impl);
    return Status::success();
  } catch (...) {
    return Status{format::ErrorCode::IoError, "out of memory reading an asset buffer"};
  }
}

Status CausticAsset::openBorrowed(const void* data, std::size_t size, const OpenOptions& options) noexcept {
  try {
    close();
    if (data == nullptr && size > 0) return Status{format::ErrorCode::InvalidArgument, "null buffer"};
    auto impl = std::make_unique<Impl>();
    if (Status s = format::parseAsset(static_cast<const std::uint8_t*>(data), size, impl->borrowed, payloadCheck(options));
        !s.ok())
      return s;
    if (Status s = refuseShard(impl->borrowed); !s.ok()) return s;
    impl->init(impl->borrowed, options);
    impl_ = std::move(impl);
    return Status::success();
  } catch (...) {
    return Status{format::ErrorCode::IoError, "out of memory opening an asset buffer"};
  }
}

void CausticAsset::close() noexcept { impl_.reset(); }

bool CausticAsset::isOpen() const noexcept { return impl_ != nullptr; }

const format::AssetView& CausticAsset::view() const noexcept {
  static const format::AssetView empty;
  return impl_ ? *impl_->asset : empty;
}

std::uint64_t CausticAsset::id() const noexcept { return impl_ ? impl_->id : 0; }

Status CausticAsset::verifySample(std::uint32_t s) const noexcept {
  try {
    if (!impl_ || s >= view().sampleCount()) return Status{format::ErrorCode::InvalidArgument, "no such light sample"};
    if (impl_->sampleGood(s)) return Status::success();
    return view().verifySample(s);
  } catch (...) {
    return Status{format::ErrorCode::IoError, "out of memory"};
  }
}

CausticFrame CausticAsset::prepare(const glm::vec3& light_dir_world, const glm::mat4& object_to_world,
                                   const LookupOptions& options) const noexcept {
  return prepareSamples(light_dir_world, object_to_world, nullptr, nullptr, 0, options);
}

CausticFrame CausticAsset::preparePoint(const glm::vec3& light_position_world, const glm::mat4& object_to_world,
                                        const LookupOptions& options, const SpotCone* spot) const noexcept {
  if (!impl_) return CausticFrame{};
  // O and r_b in the world: the pose's uniform scale (prepare() refuses any other).
  const glm::vec3 O(object_to_world * glm::vec4(impl_->centre, 1.0f));
  const float scale = std::cbrt(std::fabs(glm::determinant(glm::mat3(object_to_world))));
  const glm::vec3 to_light = light_position_world - O;
  const float d2 = glm::dot(to_light, to_light);
  const float r_b = view().header().bounding_radius * scale;
  if (!(d2 > r_b * r_b) || !std::isfinite(d2)) {
    CausticFrame invalid;
    invalid.asset = impl_->id;
    invalid.options = options;
    return invalid;
  }
  CausticFrame frame = prepare(to_light, object_to_world, options);
  float profile = 1.0f;
  if (spot != nullptr) {
    // The spot's smoothstep profile at the direction from the light to O.
    const float c = glm::dot(glm::normalize(spot->axis), -to_light / std::sqrt(d2));
    const float t = std::clamp((c - spot->cos_outer) / std::max(spot->cos_inner - spot->cos_outer, 1e-6f), 0.0f, 1.0f);
    profile = t * t * (3.0f - 2.0f * t);
  }
  frame.falloff = profile / d2;
  return frame;
}

CausticFrame CausticAsset::prepareSamples(const glm::vec3& light_dir_world, const glm::mat4& object_to_world,
                                          const std::uint32_t* samples, const float* weights, int given,
                                          const LookupOptions& options) const noexcept {
  CausticFrame frame;
  frame.options = options;
  if (!impl_) return frame;
  const Impl& I = *impl_;
  frame.asset = I.id;
  // 1. World to object: uniform scale s, rotation R (a mirror allowed), translation t. Columns
  //    of one length within 0.1 % and orthogonal within 1e-3 (a float pose composed of a few
  //    products stays far inside); anything else would distort the stored light field.
  const glm::mat3 A(object_to_world);
  const float scale = std::cbrt(std::fabs(glm::determinant(A)));
  if (!(scale > 0.0f) || !std::isfinite(scale)) return frame;
  for (int c = 0; c < 3; ++c) {
    const float len = glm::length(A[c]);
    if (!(std::fabs(len - scale) <= 1e-3f * scale) || !(std::fabs(glm::dot(A[c], A[(c + 1) % 3])) <= 1e-3f * scale * scale)) {
      frame.non_uniform = true;
      return frame;
    }
  }
  const glm::mat3 R = A / scale;
  const glm::mat3 Rt = glm::transpose(R);
  const glm::vec3 t(object_to_world[3]);
  // Any non-zero finite light vector: scaled by its largest component first, so that neither
  // 1e30 nor 1e-30 over- or underflows the length.
  const float lmax = std::fmax(std::fabs(light_dir_world.x), std::fmax(std::fabs(light_dir_world.y), std::fabs(light_dir_world.z)));
  if (!(lmax > 0.0f) || !std::isfinite(lmax) || !std::isfinite(light_dir_world.x + light_dir_world.y + light_dir_world.z))
    return frame;
  glm::vec3 L = glm::normalize(Rt * glm::normalize(light_dir_world / lmax));
  // 2a. Outside the baked light domain: clamp to its edge (the frame says so).
  if (!insideDomain(view().domain(), L)) {
    L = clampToDomain(view().domain(), L);
    frame.clamped = true;
  }

  // 2. The samples to blend, their weights, and the rotation that maps the current light's
  //    configuration onto each sample's ([003] steps B-E).
  Pick picks[3];
  int count = 0;
  if (samples != nullptr) {
    // Given samples: geodesic assets only (a symmetric sample also needs its symmetry rotation).
    if (given < 1 || given > 3 || view().header().symmetry != format::Symmetry::None) return frame;
    float total = 0.0f;
    for (int k = 0; k < given; ++k) {
      if (samples[k] >= view().sampleCount() || !(weights[k] >= 0.0f)) return frame;
      const auto& d = view().lights()[samples[k]].direction;
      const glm::vec3 Ls(d[0], d[1], d[2]);
      picks[k] = Pick{samples[k], weights[k], glm::mat3(1.0f)};
      if (options.method == LookupMethod::Rotated) picks[k].rotation = rotationBetween(L, Ls), picks[k].light = L;
      total += weights[k];
    }
    if (!(total > 0.0f) || !std::isfinite(total)) return frame;
    for (int k = 0; k < given; ++k) picks[k].weight /= total;
    count = given;
  } else {
    switch (view().header().symmetry) {
      case format::Symmetry::Sphere: count = I.pickSphere(L, picks); break;
      case format::Symmetry::Axial: count = I.pickAxial(L, options.method, picks); break;
      default: count = I.pickGeodesic(L, options.method, picks); break;
    }
  }
  if (count == 0) return frame;

  // 3. Each sample's checksum, the first time it is used (OpenOptions).
  for (int k = 0; k < count; ++k)
    if (!I.sampleGood(picks[k].sample)) {
      frame.corrupted = true;
      return frame;
    }

  // 4. Per sample, compose the rotation with world-to-object into one affine map.
  const glm::vec3 O = I.centre;
  for (int k = 0; k < count; ++k) {
    const glm::mat3& rot = picks[k].rotation;
    const glm::mat3 sampleFromWorld = rot * Rt / scale;
    // rel = p' - O = rot (p_object - O), p_object = Rt (p - t) / s.
    glm::mat3 M = sampleFromWorld;
    glm::vec3 b = -(sampleFromWorld * t) - rot * O;
    if (I.n > 0) {
      // Cell coordinates with centres on integers: v = (O + rel - lo) / h - 1/2.
      M = M / I.cell;
      b = (b + O - I.lo) / I.cell - 0.5f;
    }
    frame.sample[k] = picks[k].sample;
    frame.weight[k] = picks[k].weight;
    frame.point[k] = M;
    frame.offset[k] = b;
    frame.normal[k] = rot * Rt;
    // Wavefront derivatives: the rotation vector a taking the sample's light onto the light it
    // stands for, in the sample's disk frame (a_u, a_v) (wavefront_lookup.h).
    frame.angle[k][0] = frame.angle[k][1] = 0.0f;
    if (I.wavefront && glm::dot(picks[k].light, picks[k].light) > 0.0f) {
      const auto& d = view().lights()[picks[k].sample].direction;
      const glm::vec3 Lm(d[0], d[1], d[2]);
      const glm::vec3 axis = glm::cross(Lm, picks[k].light);
      const float s = glm::length(axis);
      if (s > 1e-7f) {
        const glm::vec3 a = (std::atan2(s, glm::dot(Lm, picks[k].light)) / s) * axis;
        glm::vec3 u, v;
        wavefrontDiskFrame(Lm, u, v);
        frame.angle[k][0] = glm::dot(a, u);
        frame.angle[k][1] = glm::dot(a, v);
      }
    }
  }
  frame.centre_world = scale * (R * I.centre) + t;
  frame.world_per_object = scale;
  frame.count = count;
  frame.valid = true;
  return frame;
}

glm::vec3 CausticAsset::sampleValue(std::uint32_t sample, const glm::vec3& p_object, const glm::vec3& n_object,
                                    const LookupOptions& options) const noexcept {
  if (!impl_ || sample >= view().sampleCount() || !impl_->sampleGood(sample)) return glm::vec3(0.0f);
  const Impl& I = *impl_;
  if (I.n > 0) return I.latticeValue(sample, (p_object - I.lo) / I.cell - 0.5f, n_object, options);
  const float no_angle[2] = {0.0f, 0.0f};
  if (I.wavefront) return I.waveValue(sample, p_object - I.centre, glm::normalize(n_object), no_angle);
  return I.shellValue(sample, p_object - I.centre, n_object, options);
}

glm::vec3 CausticAsset::lookup(const CausticFrame& frame, const glm::vec3& p, const glm::vec3& n) const noexcept {
  if (!frame.valid || !impl_ || frame.asset != impl_->id) return glm::vec3(0.0f);  // a frame of another asset: no fetch
  const Impl& I = *impl_;
  glm::vec3 v[CausticFrame::kMaxSamples];
  for (int k = 0; k < frame.count; ++k) v[k] = frame.point[k] * p + frame.offset[k];
  // The three fetches are independent: start all their cache misses before using any of them.
  if (I.n > 0 && !I.sparse)
    for (int k = 0; k < frame.count; ++k)
      if (frame.weight[k] > 0.0f) I.prefetchGrid(frame.sample[k], v[k]);
  glm::vec3 sum(0.0f);
  for (int k = 0; k < frame.count; ++k) {
    const glm::vec3 n_s = frame.normal[k] * n;
    sum += frame.weight[k] * (I.n > 0       ? I.latticeValue(frame.sample[k], v[k], n_s, frame.options)
                              : I.wavefront ? I.waveValue(frame.sample[k], v[k], n_s, frame.angle[k])
                                            : I.shellValue(frame.sample[k], v[k], n_s, frame.options));
  }
  return frame.falloff * sum;
}

bool CausticAsset::frameBeams(const CausticFrame& frame, int k, std::vector<WaveBeam>& out) const noexcept {
  if (!frame.valid || !impl_ || frame.asset != impl_->id || !impl_->wavefront || k < 0 || k >= frame.count) return false;
  const format::WavefrontPayload& w = view().wavefront(frame.sample[k]);
  try {
    // World from the sample's frame: the inverse of rel = point p + offset.
    const glm::mat3 world = glm::inverse(frame.point[k]);
    const float scale = std::cbrt(std::fabs(glm::determinant(world)));
    const std::size_t first = out.size();
    for (std::uint32_t sheet = 0; sheet < w.sheets; ++sheet)
      wavefrontBeams(w, sheet, impl_->ray_spacing, glm::vec2(frame.angle[k][0], frame.angle[k][1]), out);
    for (std::size_t b = first; b < out.size(); ++b) poseWaveBeam(out[b], world, frame.offset[k], frame.weight[k] * scale * scale * frame.falloff);
    return true;
  } catch (...) {
    return false;
  }
}

bool CausticAsset::frameBlendedBeams(const CausticFrame& frame, std::vector<WaveBeam>& out, double* fell_back) const noexcept {
  if (!frame.valid || !impl_ || frame.asset != impl_->id || !impl_->wavefront) return false;
  if (fell_back != nullptr) *fell_back = 0.0;
  if (frame.options.wave_blend != WaveBlend::PerRay) {
    for (int k = 0; k < frame.count; ++k)
      if (!frameBeams(frame, k, out)) return false;
    return true;
  }
  try {
    BlendSample s[CausticFrame::kMaxSamples];
    for (int k = 0; k < frame.count; ++k) {
      s[k].payload = &view().wavefront(frame.sample[k]);
      s[k].angle = glm::vec2(frame.angle[k][0], frame.angle[k][1]);
      s[k].world = glm::inverse(frame.point[k]);
      s[k].offset = frame.offset[k];
      s[k].weight = frame.weight[k];
      const auto& d = view().lights()[frame.sample[k]].direction;
      wavefrontDiskFrame(glm::vec3(d[0], d[1], d[2]), s[k].u, s[k].v);
    }
    const float scale = frame.count > 0 ? std::cbrt(std::fabs(glm::determinant(s[0].world))) : 1.0f;  // one pose for all samples
    BlendStats stats;
    const std::size_t first = out.size();
    blendWavefronts(s, frame.count, impl_->ray_spacing, scale, out, stats);
    for (std::size_t b = first; b < out.size(); ++b) out[b].flux *= frame.falloff;
    const double all = stats.blended_flux + stats.fallback_flux;
    if (fell_back != nullptr) *fell_back = all > 0.0 ? stats.fallback_flux / all : 0.0;
    return true;
  } catch (...) {
    return false;
  }
}

int CausticAsset::fluenceAt(const CausticFrame& frame, const glm::vec3& p, FluenceSample out[CausticFrame::kMaxSamples]) const noexcept {
  if (!frame.valid || !impl_ || frame.asset != impl_->id || !view().hasFluence()) return 0;
  const Impl& I = *impl_;
  // Per sample: its volume coordinates, the fluence there, and the direction back in world space
  // (normal[k] is the orthonormal sample-from-world rotation, so its transpose inverts it).
  const float density = frame.falloff;  // F/E0 has no unit (track length per volume times Phi/E0, an area)
  for (int k = 0; k < frame.count; ++k) {
    const glm::vec3 v = frame.point[k] * p + frame.offset[k];
    glm::vec3 dir(0.0f);
    out[k].rgb = frame.weight[k] * density * I.fluenceValue(frame.sample[k], v, dir);
    const float len = glm::length(dir);
    out[k].dir = len > 0.0f ? glm::transpose(frame.normal[k]) * (dir / len) : glm::vec3(0.0f);
  }
  return frame.count;
}

float CausticAsset::fluenceStep(const CausticFrame& frame, const glm::vec3& p) const noexcept {
  if (!frame.valid || !impl_ || frame.asset != impl_->id) return 0.0f;  // a frame of another asset
  const Impl& I = *impl_;
  if (I.n > 0) return I.cell * frame.world_per_object;
  if (I.wavefront) return 0.0f;  // no cells: its beams are integrated exactly (beam_inscatter.h)
  // Shells: the radial spacing of the two shells around p (geometric spacing: r (q - 1)), or the
  // innermost one's radius inside it.
  const std::vector<float>& radii = view().shellRadii();
  const float r = glm::length(p - frame.centre_world) / frame.world_per_object;
  std::size_t i = std::size_t(std::upper_bound(radii.begin(), radii.end(), r) - radii.begin());
  i = std::min(std::max<std::size_t>(i, 1), radii.size() - 1);
  const float spacing = radii.size() > 1 ? radii[i] - radii[i - 1] : radii[0];
  return spacing * frame.world_per_object;
}

float CausticAsset::volumeReach() const noexcept {
  if (!impl_) return 0.0f;
  const format::AssetHeader& h = view().header();
  // A lattice's cube reaches its corners; shells their outermost radius.
  return impl_->n > 0 ? h.volume_radius * std::sqrt(3.0f) : h.volume_radius;
}

bool CausticAsset::lookupBatchIsSimd() noexcept { return gridLookupSimdAvailable(); }

void CausticAsset::lookupBatch(const CausticFrame& frame, const glm::vec3* p, const glm::vec3* n, glm::vec3* rgb,
                               std::size_t count) const noexcept {
  std::size_t done = 0;
  // A dense grid: eight points at a time where the CPU can (grid_lookup_simd.h, equal to lookup()
  // to the bit), the rest one by one.
  if (frame.valid && impl_ && frame.asset == impl_->id && impl_->n > 0 && !impl_->sparse) {
    const Impl& I = *impl_;
    GridBatch g;
    g.count = frame.count;
    for (int k = 0; k < frame.count; ++k)
      g.sample[k] = GridBatch::Sample{I.asset->payloadBytes(frame.sample[k]), frame.point[k], frame.offset[k], frame.normal[k], frame.weight[k]};
    g.n = I.n, g.cell = I.cell, g.lo = I.lo, g.centre = I.centre, g.encoding = I.encoding;
    g.normal = frame.options.normal, g.delta = frame.options.delta, g.falloff = frame.falloff;
    done = gridLookupSimd(g, p, n, rgb, count);
  }
  for (std::size_t i = done; i < count; ++i) rgb[i] = lookup(frame, p[i], n[i]);
}

}  // namespace caustica
