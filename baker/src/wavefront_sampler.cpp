// A wavefront light sample: ray grids, derivatives, beam tree, payload (wavefront_sampler.h).
#include "caustica/baker/wavefront_sampler.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "caustica/baker/error.h"
#include "caustica/baker/exit_rays.h"
#include "caustica/baker/light_plane.h"
#include "caustica/format/wavefront_layout.h"
#include "caustica/rotation.h"
#include "caustica/wavefront_compact.h"
#include "caustica/wavefront_rays.h"
#include "caustica/wavefront_sheet_build.h"

namespace caustica {
namespace {

// zstd's level for compact payloads: 19 of 22 (the bake is dominated by tracing; decoding is as
// fast at any level).
constexpr int kCompactZstdLevel = 19;

// Where no direction has two rays of the path (a sliver one ray wide), its map's gradient traced:
// from each neighbour a on the path, the ray entering a quarter (then a sixteenth) of the way
// towards (i, j); where it keeps the path, r(a) + (r_t - r(a)) / t extrapolates it to (i, j).
struct GhostTracer {
  const Caster& caster;
  const LightPlane& plane;
  ExitRaySettings settings;
  const RayGrid& g;  // the traced rays
  const WaveGrid& grid;  // their signature indices
  glm::vec3 O;
  bool trace(std::uint32_t gi, std::uint32_t gj, std::uint32_t sig, WaveGridRay& out) const {
    const int i = int(gi), j = int(gj);
    const float step = 2.0f / float(g.m);
    auto entry = [&](float fi, float fj) { return plane.at(-1.0f + (fi + 0.5f) * step, -1.0f + (fj + 0.5f) * step); };
    const std::uint32_t path = grid.signatures[sig - 1];
    ExitRay sum;
    int n = 0;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const int ai = i + di, aj = j + dj;
        if ((di == 0 && dj == 0) || ai < 0 || aj < 0 || ai >= g.m || aj >= g.m || grid.at(std::uint32_t(ai), std::uint32_t(aj)).signature != sig) continue;
        const ExitRay& a = g.at(ai, aj);
        for (float t : {0.25f, 0.0625f}) {
          const ExitRay r = traceExitRay(caster, settings, entry(float(ai) - t * float(di), float(aj) - t * float(dj)),
                                         plane.direction, 3);
          if (r.signature != path) continue;
          sum.origin += a.origin + (r.origin - a.origin) / t;
          sum.direction += a.direction + (r.direction - a.direction) / t;
          sum.transmittance += a.transmittance;
          ++n;
          break;
        }
      }
    if (n == 0 || !(glm::length(sum.direction) > 0.0f)) return false;
    out.x = sum.origin / float(n) - O;
    out.w = glm::normalize(sum.direction);
    out.T = sum.transmittance / float(n);
    out.signature = sig;
    return true;
  }
};

// The sheet's rays with 1-based signature indices in order of first use; past 65535 a sheet
// cannot index them (dropped).
WaveGrid indexedGrid(const RayGrid& g, const std::vector<WaveRayDerivatives>* deriv, const glm::vec3& O, WavefrontStats& stats) {
  WaveGrid out;
  out.m = std::uint32_t(g.m);
  out.rays.resize(g.rays.size());
  std::unordered_map<std::uint32_t, std::uint32_t> sig_index;
  for (std::size_t k = 0; k < g.rays.size(); ++k) {
    const ExitRay& r = g.rays[k];
    out.rays[k] = WaveGridRay{r.origin - O, r.direction, r.transmittance, 0};
    if (r.signature == 0) continue;
    auto [it, fresh] = sig_index.try_emplace(r.signature, std::uint32_t(out.signatures.size() + 1));
    if (fresh && out.signatures.size() == 0xFFFFu) {
      sig_index.erase(it);
      ++stats.signatures_dropped;
      continue;
    }
    if (fresh) out.signatures.push_back(r.signature);
    out.rays[k].signature = it->second;
  }
  if (deriv != nullptr) out.derivatives = *deriv;
  return out;
}

void addSheetStats(const WaveSheetStats& s, WavefrontStats& stats) {
  stats.rays_stored += s.rays_stored, stats.beams += s.beams, stats.ghosts += s.ghosts;
  stats.beam_flux += s.beam_flux, stats.split_flux += s.split_flux, stats.ghost_flux += s.ghost_flux, stats.lost_flux += s.lost_flux;
}

// A compact sheet's rays (encoding 4), quantised; its traced ghosts come later.
format::CompactWaveSheet compactSheet(const WaveGrid& traced, float position_scale, const format::CompactPrecision& q, bool derivatives) {
  format::CompactWaveSheet out;
  out.signatures = traced.signatures;
  const std::uint32_t F = format::kCompactRayFields + (derivatives ? format::kCompactDerivFields : 0u);
  out.ray_signature.assign(traced.rays.size(), 0);
  for (std::size_t n = 0; n < traced.rays.size(); ++n) {
    if (traced.rays[n].signature == 0) continue;
    out.ray_signature[n] = std::uint16_t(traced.rays[n].signature);
    const std::size_t at = out.fields.size();
    out.fields.resize(at + F);
    quantizeCompactRay(traced.rays[n], derivatives ? &traced.derivatives[n] : nullptr, position_scale, q, &out.fields[at]);
  }
  return out;
}

}  // namespace

WavefrontStats& WavefrontStats::operator+=(const WavefrontStats& o) {
  rays_traced += o.rays_traced, rays_stored += o.rays_stored, beams += o.beams;
  derivative_rays += o.derivative_rays, one_sided += o.one_sided, underived += o.underived;
  signatures_dropped += o.signatures_dropped, payload_bytes += o.payload_bytes;
  beam_flux += o.beam_flux, split_flux += o.split_flux, ghost_flux += o.ghost_flux, lost_flux += o.lost_flux, ghosts += o.ghosts;
  return *this;
}

WavefrontSettings wavefrontSettings(const VolumeDesc& volume, const BakeDesc& bake) {
  WavefrontSettings w;
  w.rays = volume.rays;
  w.sheets = volume.sheets != 0 ? volume.sheets : (bake.fresnel ? 3u : 1u);
  if (!bake.fresnel) w.sheets = 1;  // without Fresnel nothing reflects off a dielectric
  w.derivatives = volume.derivatives;
  w.derivative_step = volume.derivative_step_deg * 0.017453292519943295f;
  w.encoding = volume.encoding;
  w.compact_precision = format::compactPrecisionAtLevel(volume.compact, bake.light_level);
  w.max_bounces = bake.max_bounces;
  w.fresnel = bake.fresnel;
  return w;
}

void bakeWavefrontSample(const Caster& caster, const glm::vec3& O, float r_b, const glm::vec3& L, const WavefrontSettings& s,
                         int threads, std::vector<std::uint8_t>& payload, WavefrontStats& stats) {
  if (caster.material().dispersive())
    throw Error("a wavefront volume traces one ray grid for all channels, and the material's IOR is dispersive; bake a grid, "
                "shells or vdb volume");
  // 1. The light plane in the sample's disk frame, so that neighbouring samples' grids correspond.
  glm::vec3 u, v;
  wavefrontDiskFrame(L, u, v);
  const LightPlane plane(L, O, r_b, u, v);
  const int M = int(s.rays);
  const std::size_t N = std::size_t(M) * std::size_t(M);

  // 2. Per sheet: the grid, and with derivatives the grids of the light plane turned by +-eps
  //    about u and v (about O: the rigid rotation the lookup applies).
  std::vector<RayGrid> grids;
  std::vector<std::vector<WaveRayDerivatives>> derivs;
  float position_scale = 0.0f;
  for (std::uint32_t sheet = 0; sheet < s.sheets; ++sheet) {
    const ExitRaySettings es{M, s.max_bounces, s.fresnel, sheet};
    grids.push_back(traceRayGrid(caster, plane, es, 3, threads));
    stats.rays_traced += N;
    const RayGrid& g = grids.back();
    for (const ExitRay& r : g.rays)
      if (r.signature != 0)
        for (int k = 0; k < 3; ++k) position_scale = std::max(position_scale, std::fabs(r.origin[k] - O[k]));
    if (!s.derivatives) continue;
    std::vector<WaveRayDerivatives> d(N);
    const glm::vec3 axes[2] = {u, v};
    for (int k = 0; k < 2; ++k) {
      RayGrid turned[2];
      for (int side = 0; side < 2; ++side) {
        const float angle = side == 0 ? s.derivative_step : -s.derivative_step;
        const glm::mat3 R = rodrigues(axes[k], std::sin(angle), std::cos(angle));
        turned[side] = traceRayGrid(caster, LightPlane(R * L, O, r_b, R * u, R * v), es, 3, threads);
        stats.rays_traced += N;
      }
      for (std::size_t n = 0; n < N; ++n) {
        const ExitRay& r0 = g.rays[n];
        if (r0.signature == 0) continue;
        const ExitRay& rp = turned[0].rays[n];
        const ExitRay& rm = turned[1].rays[n];
        const bool plus = rp.signature == r0.signature, minus = rm.signature == r0.signature;
        // Central where the path is the same on both sides, one-sided where on one, else none.
        glm::vec3 dx(0.0f), dw(0.0f);
        if (plus && minus) {
          dx = (rp.origin - rm.origin) / (2.0f * s.derivative_step), dw = (rp.direction - rm.direction) / (2.0f * s.derivative_step);
        } else if (plus || minus) {
          const ExitRay& r = plus ? rp : rm;
          const float step = plus ? s.derivative_step : -s.derivative_step;
          dx = (r.origin - r0.origin) / step, dw = (r.direction - r0.direction) / step;
        }
        if (plus || minus) {
          // The residual after the rigid rotation about O (docs/DESIGN.md).
          d[n].dx[k] = dx - glm::cross(axes[k], r0.origin - O);
          d[n].dw[k] = dw - glm::cross(axes[k], r0.direction);
        }
        if (k == 1) continue;  // counted once per ray, from the first axis
        stats.derivative_rays += plus && minus;
        stats.one_sided += plus != minus;
        stats.underived += !plus && !minus;
      }
    }
    derivs.push_back(std::move(d));
  }
  // 3. Fixed point spans the exit points (on the caster: within r_b of O); a little over, so that
  //    the extreme ray rounds inside.
  position_scale = position_scale > 0.0f ? position_scale * 1.0001f : r_b;

  // 4. Sheets, then the payload.
  if (s.encoding != format::Encoding::CompactWave) {
    std::vector<format::WaveSheetBytes> sheets;
    for (std::uint32_t sheet = 0; sheet < s.sheets; ++sheet) {
      const WaveGrid traced = indexedGrid(grids[sheet], s.derivatives ? &derivs[sheet] : nullptr, O, stats);
      const GhostTracer tracer{caster, plane, ExitRaySettings{M, s.max_bounces, s.fresnel, sheet}, grids[sheet], traced, O};
      WaveSheetStats st;
      sheets.push_back(buildWaveSheet(traced, s.encoding, position_scale, r_b,
                                      [&](std::uint32_t i, std::uint32_t j, std::uint32_t sig, WaveGridRay& ghost) {
                                        return tracer.trace(i, j, sig, ghost);
                                      },
                                      &st));
      addSheetStats(st, stats);
    }
    format::encodeWavefrontPayload(s.rays, s.derivatives, position_scale, sheets, format::waveRayBytes(s.encoding, s.derivatives),
                                   payload);
  } else {
    // Compact: the rays quantised; each sheet built from the dequantised rays exactly as the
    // runtime will decode it, keeping (quantised) the ghosts only a trace finds.
    format::CompactWavefront compact;
    compact.rays = s.rays;
    compact.derivatives = s.derivatives;
    compact.position_scale = position_scale;
    compact.precision = s.compact_precision;
    for (std::uint32_t sheet = 0; sheet < s.sheets; ++sheet) {
      const WaveGrid traced = indexedGrid(grids[sheet], s.derivatives ? &derivs[sheet] : nullptr, O, stats);
      const GhostTracer tracer{caster, plane, ExitRaySettings{M, s.max_bounces, s.fresnel, sheet}, grids[sheet], traced, O};
      compact.sheets.push_back(compactSheet(traced, position_scale, compact.precision, s.derivatives));
      const WaveGrid decoded = compactSheetGrid(compact, sheet);
      std::vector<format::CompactGhost>& kept = compact.sheets.back().ghosts;
      WaveSheetStats st;
      (void)buildWaveSheet(decoded, format::Encoding::HalfRgbOct16, position_scale, r_b,
                           [&](std::uint32_t i, std::uint32_t j, std::uint32_t sig, WaveGridRay& ghost) {
                             format::CompactGhost g;
                             g.ray = j * std::uint32_t(M) + i, g.signature = sig;
                             // (outside the fixed-point span it would be clamped: dropped, as buildWaveSheet drops it)
                             g.present = tracer.trace(i, j, sig, ghost) &&
                                         std::max({std::fabs(ghost.x.x), std::fabs(ghost.x.y), std::fabs(ghost.x.z)}) <= position_scale;
                             if (g.present) {
                               quantizeCompactRay(ghost, nullptr, position_scale, compact.precision.forGhosts(), g.field);
                               dequantizeCompactRay(g.field, position_scale, compact.precision.forGhosts(), ghost, nullptr);
                             }
                             kept.push_back(g);
                             return g.present;
                           },
                           &st);
      addSheetStats(st, stats);
    }
    format::encodeCompactWavefront(compact, kCompactZstdLevel, payload);
  }
  stats.payload_bytes += payload.size();
}

}  // namespace caustica
