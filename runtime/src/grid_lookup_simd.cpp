// Eight points at once through a dense grid's rotated lookup (grid_lookup_simd.h). Each step
// names the scalar code it mirrors; the scalar lookup stays the reference.
#include "grid_lookup_simd.h"

#include <limits>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define CAUSTICA_GRID_SIMD 1
#include <immintrin.h>
#else
#define CAUSTICA_GRID_SIMD 0
#endif

namespace caustica {

#if CAUSTICA_GRID_SIMD
namespace {

// Only these functions use AVX2; the rest of the library stays baseline x86-64, and the CPU is
// asked once (gridLookupSimdAvailable) before any of them runs. No FMA: a fused multiply-add
// rounds once where the scalar lookup rounds twice, and the two must agree to the bit.
#define CAUSTICA_AVX2 __attribute__((target("avx2")))

struct Vec8 {
  __m256 x, y, z;
};

CAUSTICA_AVX2 inline __m256 splat(float v) { return _mm256_set1_ps(v); }
CAUSTICA_AVX2 inline __m256 negate(__m256 a) { return _mm256_xor_ps(a, _mm256_set1_ps(-0.0f)); }

// glm's dot of vec3: (a.x b.x + a.y b.y) + a.z b.z.
CAUSTICA_AVX2 inline __m256 dot(const Vec8& a, const Vec8& b) {
  return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(a.x, b.x), _mm256_mul_ps(a.y, b.y)), _mm256_mul_ps(a.z, b.z));
}

// glm's mat3 * vec3: row r is (m[0][r] v.x + m[1][r] v.y) + m[2][r] v.z.
CAUSTICA_AVX2 inline Vec8 transform(const glm::mat3& m, const Vec8& v) {
  Vec8 o;
  __m256* out[3] = {&o.x, &o.y, &o.z};
  for (int r = 0; r < 3; ++r)
    *out[r] = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(splat(m[0][r]), v.x), _mm256_mul_ps(splat(m[1][r]), v.y)),
                            _mm256_mul_ps(splat(m[2][r]), v.z));
  return o;
}

// format::halfToFloat, lane by lane: the half's bits moved into a float's and rescaled by 2^112,
// the all-ones exponent selected apart, the sign put back.
CAUSTICA_AVX2 inline __m256 halfToFloat8(__m256i h) {
  const __m256i sign = _mm256_slli_epi32(_mm256_and_si256(h, _mm256_set1_epi32(0x8000)), 16);
  const __m256i bits = _mm256_slli_epi32(_mm256_and_si256(h, _mm256_set1_epi32(0x7FFF)), 13);
  const __m256i magnitude = _mm256_castps_si256(_mm256_mul_ps(_mm256_castsi256_ps(bits), splat(0x1p112f)));
  const __m256i special = _mm256_or_si256(_mm256_set1_epi32(0x7F800000), _mm256_slli_epi32(_mm256_and_si256(h, _mm256_set1_epi32(0x3FF)), 13));
  const __m256i all_ones = _mm256_cmpeq_epi32(_mm256_and_si256(h, _mm256_set1_epi32(0x7C00)), _mm256_set1_epi32(0x7C00));
  return _mm256_castsi256_ps(_mm256_or_si256(_mm256_blendv_epi8(magnitude, special, all_ones), sign));
}

// decodeOctahedral (octahedral.h), lane by lane: e holds ex in its low 16 bits, ey in its high.
CAUSTICA_AVX2 inline Vec8 octahedral8(__m256i e) {
  const __m256 abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7FFFFFFF));
  const __m256 sign_mask = splat(-0.0f);
  const __m256 one = splat(1.0f), scale = splat(2.0f / 65535.0f);
  const __m256 x = _mm256_sub_ps(_mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_and_si256(e, _mm256_set1_epi32(0xFFFF))), scale), one);
  const __m256 y = _mm256_sub_ps(_mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_srli_epi32(e, 16)), scale), one);
  const __m256 z = _mm256_sub_ps(_mm256_sub_ps(one, _mm256_and_ps(x, abs_mask)), _mm256_and_ps(y, abs_mask));
  const __m256 t = _mm256_max_ps(negate(z), _mm256_setzero_ps());  // -z > 0 ? -z : 0 (t >= +0)
  // x - copysign(t, x): t carries no sign bit, so copysign is an OR of x's.
  return Vec8{_mm256_sub_ps(x, _mm256_or_ps(t, _mm256_and_ps(x, sign_mask))),
              _mm256_sub_ps(y, _mm256_or_ps(t, _mm256_and_ps(y, sign_mask))), z};
}

// format::decodeCell for eight byte offsets into one payload: RGB and the octahedral code.
template <format::Encoding E>
CAUSTICA_AVX2 inline void gatherCells(const std::uint8_t* cells, __m256i offset, Vec8& rgb, __m256i& dir) {
  const auto at = [cells](int bytes) { return reinterpret_cast<const int*>(cells + bytes); };
  if constexpr (E == format::Encoding::HalfRgbOct16) {
    // Three 32-bit gathers inside the 10-byte cell: (r, g), (b, dir.x), (dir.x, dir.y).
    const __m256i rg = _mm256_i32gather_epi32(at(0), offset, 1);
    const __m256i b = _mm256_i32gather_epi32(at(4), offset, 1);
    dir = _mm256_i32gather_epi32(at(6), offset, 1);
    const __m256i low = _mm256_set1_epi32(0xFFFF);
    rgb = Vec8{halfToFloat8(_mm256_and_si256(rg, low)), halfToFloat8(_mm256_srli_epi32(rg, 16)), halfToFloat8(_mm256_and_si256(b, low))};
  } else if constexpr (E == format::Encoding::Rgb9e5Oct16) {
    // unpackRgb9e5: 9-bit mantissas times 2^(e - 15 - 9), a normal float for every e in 0..31.
    const __m256i v = _mm256_i32gather_epi32(at(0), offset, 1);
    dir = _mm256_i32gather_epi32(at(4), offset, 1);
    const __m256 scale = _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_add_epi32(_mm256_srli_epi32(v, 27), _mm256_set1_epi32(127 - 24)), 23));
    const __m256i nine = _mm256_set1_epi32(0x1FF);
    rgb = Vec8{_mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_and_si256(v, nine)), scale),
               _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(v, 9), nine)), scale),
               _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(v, 18), nine)), scale)};
  } else {
    rgb = Vec8{_mm256_i32gather_ps(reinterpret_cast<const float*>(at(0)), offset, 1),
               _mm256_i32gather_ps(reinterpret_cast<const float*>(at(4)), offset, 1),
               _mm256_i32gather_ps(reinterpret_cast<const float*>(at(8)), offset, 1)};
    dir = _mm256_i32gather_epi32(at(12), offset, 1);
  }
}

// One sample's gridValue for eight points: v in cells, n_s the sample-frame normals.
template <format::Encoding E>
CAUSTICA_AVX2 Vec8 gridValue8(const GridBatch& g, const std::uint8_t* cells, const Vec8& v, const Vec8& n_s) {
  const __m256 zero = _mm256_setzero_ps(), one = splat(1.0f), half = splat(0.5f);
  // Inside the lattice (NaN lanes are not).
  const __m256 lo_v = splat(-0.5f), hi_v = splat(float(g.n) - 0.5f);
  __m256 fetch = _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(v.x, lo_v, _CMP_GE_OQ), _mm256_cmp_ps(v.y, lo_v, _CMP_GE_OQ)),
                               _mm256_cmp_ps(v.z, lo_v, _CMP_GE_OQ));
  fetch = _mm256_and_ps(fetch, _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(v.x, hi_v, _CMP_LE_OQ), _mm256_cmp_ps(v.y, hi_v, _CMP_LE_OQ)),
                                             _mm256_cmp_ps(v.z, hi_v, _CMP_LE_OQ)));
  // rel = lo + (v + 1/2) h - O.
  const __m256 h = splat(g.cell);
  const Vec8 rel{_mm256_sub_ps(_mm256_add_ps(splat(g.lo.x), _mm256_mul_ps(_mm256_add_ps(v.x, half), h)), splat(g.centre.x)),
                 _mm256_sub_ps(_mm256_add_ps(splat(g.lo.y), _mm256_mul_ps(_mm256_add_ps(v.y, half), h)), splat(g.centre.y)),
                 _mm256_sub_ps(_mm256_add_ps(splat(g.lo.z), _mm256_mul_ps(_mm256_add_ps(v.z, half), h)), splat(g.centre.z))};
  if (g.normal == NormalMode::Cosine) fetch = _mm256_and_ps(fetch, _mm256_cmp_ps(dot(n_s, rel), zero, _CMP_LT_OQ));

  // gridCells: the two cells per axis, clamped at the border, and their linear weights. Lanes
  // outside read clamped (valid) cells and are masked at the end.
  const __m256 fx0 = _mm256_floor_ps(v.x), fy0 = _mm256_floor_ps(v.y), fz0 = _mm256_floor_ps(v.z);
  const __m256 fx = _mm256_sub_ps(v.x, fx0), fy = _mm256_sub_ps(v.y, fy0), fz = _mm256_sub_ps(v.z, fz0);
  const __m256i last = _mm256_set1_epi32(g.n - 1), none = _mm256_setzero_si256(), step = _mm256_set1_epi32(1);
  const __m256i ix = _mm256_cvttps_epi32(fx0), iy = _mm256_cvttps_epi32(fy0), iz = _mm256_cvttps_epi32(fz0);
  const __m256i row = _mm256_set1_epi32(g.n), slab = _mm256_set1_epi32(g.n * g.n);
  __m256i xs[2], ys[2], zs[2];
  for (int k = 0; k < 2; ++k) {
    const __m256i dk = k ? step : none;
    xs[k] = _mm256_max_epi32(_mm256_min_epi32(_mm256_add_epi32(ix, dk), last), none);
    ys[k] = _mm256_mullo_epi32(_mm256_max_epi32(_mm256_min_epi32(_mm256_add_epi32(iy, dk), last), none), row);
    zs[k] = _mm256_mullo_epi32(_mm256_max_epi32(_mm256_min_epi32(_mm256_add_epi32(iz, dk), last), none), slab);
  }
  const __m256 wx[2] = {_mm256_sub_ps(one, fx), fx}, wy[2] = {_mm256_sub_ps(one, fy), fy}, wz[2] = {_mm256_sub_ps(one, fz), fz};

  // corners: the eight cells' weighted RGB and luminance-weighted direction, in the scalar order.
  const __m256i bytes = _mm256_set1_epi32(int(format::cellBytes(E)));
  const __m256 third = splat(1.0f / 3.0f);
  Vec8 rgb{zero, zero, zero}, dir{zero, zero, zero};
  for (int k = 0; k < 8; ++k) {
    const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
    const __m256 w = _mm256_mul_ps(_mm256_mul_ps(wx[dx], wy[dy]), wz[dz]);
    const __m256i offset = _mm256_mullo_epi32(_mm256_add_epi32(_mm256_add_epi32(zs[dz], ys[dy]), xs[dx]), bytes);
    Vec8 c;
    __m256i code;
    gatherCells<E>(cells, offset, c, code);
    rgb.x = _mm256_add_ps(rgb.x, _mm256_mul_ps(w, c.x));
    rgb.y = _mm256_add_ps(rgb.y, _mm256_mul_ps(w, c.y));
    rgb.z = _mm256_add_ps(rgb.z, _mm256_mul_ps(w, c.z));
    const __m256 wl = _mm256_mul_ps(w, _mm256_mul_ps(_mm256_add_ps(_mm256_add_ps(c.x, c.y), c.z), third));
    const Vec8 o = octahedral8(code);
    dir.x = _mm256_add_ps(dir.x, _mm256_mul_ps(wl, o.x));
    dir.y = _mm256_add_ps(dir.y, _mm256_mul_ps(wl, o.y));
    dir.z = _mm256_add_ps(dir.z, _mm256_mul_ps(wl, o.z));
  }

  // normalFactor: n_fixed = -rel / |rel|; Cosine max(0, n . n_fixed), Direction
  // max(0, -w . n) / max(delta, -w . n_fixed) with w the unit mean direction.
  const __m256 r = _mm256_sqrt_ps(dot(rel, rel));
  __m256 ok = _mm256_cmp_ps(r, zero, _CMP_GT_OQ);
  const Vec8 n_fixed{_mm256_div_ps(negate(rel.x), r), _mm256_div_ps(negate(rel.y), r), _mm256_div_ps(negate(rel.z), r)};
  __m256 factor;
  if (g.normal == NormalMode::Cosine) {
    factor = _mm256_max_ps(dot(n_s, n_fixed), zero);
  } else {
    const __m256 dl = _mm256_sqrt_ps(dot(dir, dir));
    ok = _mm256_and_ps(ok, _mm256_cmp_ps(dl, zero, _CMP_GT_OQ));
    const Vec8 w{_mm256_div_ps(dir.x, dl), _mm256_div_ps(dir.y, dl), _mm256_div_ps(dir.z, dl)};
    factor = _mm256_div_ps(_mm256_max_ps(negate(dot(w, n_s)), zero), _mm256_max_ps(negate(dot(w, n_fixed)), splat(g.delta)));
  }
  factor = _mm256_and_ps(ok, factor);
  return Vec8{_mm256_and_ps(fetch, _mm256_mul_ps(rgb.x, factor)), _mm256_and_ps(fetch, _mm256_mul_ps(rgb.y, factor)),
              _mm256_and_ps(fetch, _mm256_mul_ps(rgb.z, factor))};
}

// CausticAsset::lookup for eight consecutive points of p and n.
template <format::Encoding E>
CAUSTICA_AVX2 void lookup8(const GridBatch& g, const glm::vec3* p, const glm::vec3* n, glm::vec3* rgb) {
  // The points' and normals' components: a stride of three floats.
  const __m256i stride = _mm256_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21);
  const float* pf = &p[0].x;
  const float* nf = &n[0].x;
  const Vec8 P{_mm256_i32gather_ps(pf, stride, 4), _mm256_i32gather_ps(pf + 1, stride, 4), _mm256_i32gather_ps(pf + 2, stride, 4)};
  const Vec8 N{_mm256_i32gather_ps(nf, stride, 4), _mm256_i32gather_ps(nf + 1, stride, 4), _mm256_i32gather_ps(nf + 2, stride, 4)};
  const __m256 zero = _mm256_setzero_ps();
  Vec8 sum{zero, zero, zero};
  for (int k = 0; k < g.count; ++k) {
    const GridBatch::Sample& s = g.sample[k];
    Vec8 v = transform(s.point, P);
    v.x = _mm256_add_ps(v.x, splat(s.offset.x));
    v.y = _mm256_add_ps(v.y, splat(s.offset.y));
    v.z = _mm256_add_ps(v.z, splat(s.offset.z));
    const Vec8 value = gridValue8<E>(g, s.cells, v, transform(s.normal, N));
    const __m256 w = splat(s.weight);
    sum.x = _mm256_add_ps(sum.x, _mm256_mul_ps(w, value.x));
    sum.y = _mm256_add_ps(sum.y, _mm256_mul_ps(w, value.y));
    sum.z = _mm256_add_ps(sum.z, _mm256_mul_ps(w, value.z));
  }
  const __m256 falloff = splat(g.falloff);
  alignas(32) float out[3][8];
  _mm256_store_ps(out[0], _mm256_mul_ps(falloff, sum.x));
  _mm256_store_ps(out[1], _mm256_mul_ps(falloff, sum.y));
  _mm256_store_ps(out[2], _mm256_mul_ps(falloff, sum.z));
  for (int j = 0; j < 8; ++j) rgb[j] = glm::vec3(out[0][j], out[1][j], out[2][j]);
}

template <format::Encoding E>
CAUSTICA_AVX2 void lookupAll(const GridBatch& g, const glm::vec3* p, const glm::vec3* n, glm::vec3* rgb, std::size_t count) {
  for (std::size_t i = 0; i + 8 <= count; i += 8) lookup8<E>(g, p + i, n + i, rgb + i);
}

}  // namespace

bool gridLookupSimdAvailable() noexcept {
  static const bool available = __builtin_cpu_supports("avx2");
  return available;
}

std::size_t gridLookupSimd(const GridBatch& g, const glm::vec3* p, const glm::vec3* n, glm::vec3* rgb, std::size_t count) noexcept {
  // The gathers take 32-bit byte offsets.
  const double payload_bytes = double(g.n) * g.n * g.n * double(format::cellBytes(g.encoding));
  if (!gridLookupSimdAvailable() || g.n <= 0 || payload_bytes > double(std::numeric_limits<std::int32_t>::max())) return 0;
  switch (g.encoding) {
    case format::Encoding::HalfRgbOct16: lookupAll<format::Encoding::HalfRgbOct16>(g, p, n, rgb, count); break;
    case format::Encoding::Rgb9e5Oct16: lookupAll<format::Encoding::Rgb9e5Oct16>(g, p, n, rgb, count); break;
    default: lookupAll<format::Encoding::Float32RgbOct16>(g, p, n, rgb, count); break;
  }
  return count / 8 * 8;
}

#else

bool gridLookupSimdAvailable() noexcept { return false; }
std::size_t gridLookupSimd(const GridBatch&, const glm::vec3*, const glm::vec3*, glm::vec3*, std::size_t) noexcept { return 0; }

#endif

}  // namespace caustica
