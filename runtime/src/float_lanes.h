#pragma once
// Four floats computed together (beam_inscatter.cpp's view-ray geometry, four pixel rays at a
// time): `float_lanes`, which is float_lanes_sse2 where the target has SSE2 (every x86-64
// compiler, MSVC's included: no CPU check is needed), else float_lanes_portable, plain loops.
// Every operation is one IEEE operation per lane (sqrt and division correctly rounded, no fused
// multiply-add asked for), so a lane's result does not depend on its neighbours or on how many
// lanes are in use, and both forms give the same bits where the compiler does not fuse
// multiply-adds on its own (x86-64's baseline has no FMA to fuse with);
// tests/test_float_lanes.cpp holds the two to that.
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__) || defined(_M_X64) || (defined(_M_IX86_FP) && _M_IX86_FP >= 2)
#define CAUSTICA_FLOAT_LANES_SSE2 1
#include <emmintrin.h>
#else
#define CAUSTICA_FLOAT_LANES_SSE2 0
#endif

namespace caustica {

constexpr int kFloatLanes = 4;

namespace float_lanes_portable {

struct FloatLanes {
  float v[kFloatLanes];
};
struct LaneMask {
  bool m[kFloatLanes];
};

inline FloatLanes splat(float x) noexcept { return {{x, x, x, x}}; }
inline FloatLanes loadLanes(const float* p) noexcept {
  FloatLanes a;
  std::memcpy(a.v, p, sizeof a.v);
  return a;
}
inline void storeLanes(float* p, FloatLanes a) noexcept { std::memcpy(p, a.v, sizeof a.v); }
inline FloatLanes lanesOf(float a, float b, float c, float d) noexcept { return {{a, b, c, d}}; }
template <class Op>
inline FloatLanes eachLane(FloatLanes a, FloatLanes b, Op op) noexcept {
  FloatLanes o;
  for (int l = 0; l < kFloatLanes; ++l) o.v[l] = op(a.v[l], b.v[l]);
  return o;
}
template <class Op>
inline LaneMask eachLaneTest(FloatLanes a, FloatLanes b, Op op) noexcept {
  LaneMask o;
  for (int l = 0; l < kFloatLanes; ++l) o.m[l] = op(a.v[l], b.v[l]);
  return o;
}
inline FloatLanes operator+(FloatLanes a, FloatLanes b) noexcept { return eachLane(a, b, [](float x, float y) { return x + y; }); }
inline FloatLanes operator-(FloatLanes a, FloatLanes b) noexcept { return eachLane(a, b, [](float x, float y) { return x - y; }); }
inline FloatLanes operator*(FloatLanes a, FloatLanes b) noexcept { return eachLane(a, b, [](float x, float y) { return x * y; }); }
inline FloatLanes operator/(FloatLanes a, FloatLanes b) noexcept { return eachLane(a, b, [](float x, float y) { return x / y; }); }
inline FloatLanes sqrt(FloatLanes a) noexcept { return eachLane(a, a, [](float x, float) { return std::sqrt(x); }); }
inline FloatLanes abs(FloatLanes a) noexcept { return eachLane(a, a, [](float x, float) { return std::fabs(x); }); }
inline FloatLanes copysign(FloatLanes magnitude, FloatLanes sign) noexcept {
  return eachLane(magnitude, sign, [](float x, float y) { return std::copysign(x, y); });
}
inline LaneMask operator<(FloatLanes a, FloatLanes b) noexcept { return eachLaneTest(a, b, [](float x, float y) { return x < y; }); }
inline LaneMask operator>(FloatLanes a, FloatLanes b) noexcept { return eachLaneTest(a, b, [](float x, float y) { return x > y; }); }
inline LaneMask operator>=(FloatLanes a, FloatLanes b) noexcept { return eachLaneTest(a, b, [](float x, float y) { return x >= y; }); }
inline LaneMask operator==(FloatLanes a, FloatLanes b) noexcept { return eachLaneTest(a, b, [](float x, float y) { return x == y; }); }
inline LaneMask operator&(LaneMask a, LaneMask b) noexcept {
  LaneMask o;
  for (int l = 0; l < kFloatLanes; ++l) o.m[l] = a.m[l] && b.m[l];
  return o;
}
inline FloatLanes select(LaneMask m, FloatLanes a, FloatLanes b) noexcept {
  FloatLanes o;
  for (int l = 0; l < kFloatLanes; ++l) o.v[l] = m.m[l] ? a.v[l] : b.v[l];
  return o;
}
inline FloatLanes min(FloatLanes a, FloatLanes b) noexcept { return select(b < a, b, a); }
inline FloatLanes max(FloatLanes a, FloatLanes b) noexcept { return select(a < b, b, a); }
inline FloatLanes withLowBits(FloatLanes a, unsigned bits) noexcept {
  for (float& x : a.v) {
    std::uint32_t u;
    std::memcpy(&u, &x, sizeof u);
    u = (u & ~std::uint32_t(3)) | (bits & 3u);
    std::memcpy(&x, &u, sizeof u);
  }
  return a;
}
inline unsigned laneBits(LaneMask m) noexcept {
  unsigned bits = 0;
  for (int l = 0; l < kFloatLanes; ++l) bits |= unsigned(m.m[l]) << l;
  return bits;
}
}  // namespace float_lanes_portable

#if CAUSTICA_FLOAT_LANES_SSE2
namespace float_lanes_sse2 {

struct FloatLanes {
  __m128 v;
};
struct LaneMask {
  __m128 m;  // all bits set in a lane where true
};

inline FloatLanes splat(float x) noexcept { return {_mm_set1_ps(x)}; }
inline FloatLanes loadLanes(const float* p) noexcept { return {_mm_loadu_ps(p)}; }
inline FloatLanes lanesOf(float a, float b, float c, float d) noexcept { return {_mm_setr_ps(a, b, c, d)}; }
inline void storeLanes(float* p, FloatLanes a) noexcept { _mm_storeu_ps(p, a.v); }
inline FloatLanes operator+(FloatLanes a, FloatLanes b) noexcept { return {_mm_add_ps(a.v, b.v)}; }
inline FloatLanes operator-(FloatLanes a, FloatLanes b) noexcept { return {_mm_sub_ps(a.v, b.v)}; }
inline FloatLanes operator*(FloatLanes a, FloatLanes b) noexcept { return {_mm_mul_ps(a.v, b.v)}; }
inline FloatLanes operator/(FloatLanes a, FloatLanes b) noexcept { return {_mm_div_ps(a.v, b.v)}; }
inline FloatLanes sqrt(FloatLanes a) noexcept { return {_mm_sqrt_ps(a.v)}; }
inline FloatLanes abs(FloatLanes a) noexcept { return {_mm_andnot_ps(_mm_set1_ps(-0.0f), a.v)}; }
// |magnitude| with the sign of `sign`.
inline FloatLanes copysign(FloatLanes magnitude, FloatLanes sign) noexcept {
  const __m128 s = _mm_set1_ps(-0.0f);
  return {_mm_or_ps(_mm_andnot_ps(s, magnitude.v), _mm_and_ps(s, sign.v))};
}
inline LaneMask operator<(FloatLanes a, FloatLanes b) noexcept { return {_mm_cmplt_ps(a.v, b.v)}; }
inline LaneMask operator>(FloatLanes a, FloatLanes b) noexcept { return {_mm_cmpgt_ps(a.v, b.v)}; }
inline LaneMask operator>=(FloatLanes a, FloatLanes b) noexcept { return {_mm_cmpge_ps(a.v, b.v)}; }
inline LaneMask operator==(FloatLanes a, FloatLanes b) noexcept { return {_mm_cmpeq_ps(a.v, b.v)}; }
inline LaneMask operator&(LaneMask a, LaneMask b) noexcept { return {_mm_and_ps(a.m, b.m)}; }
// Where `m`, a; elsewhere b.
inline FloatLanes select(LaneMask m, FloatLanes a, FloatLanes b) noexcept {
  return {_mm_or_ps(_mm_and_ps(m.m, a.v), _mm_andnot_ps(m.m, b.v))};
}
// (b < a ? b : a) and (a < b ? b : a) per lane, as std::min and std::max (minps(x, y) is x < y ? x : y).
inline FloatLanes min(FloatLanes a, FloatLanes b) noexcept { return {_mm_min_ps(b.v, a.v)}; }
inline FloatLanes max(FloatLanes a, FloatLanes b) noexcept { return {_mm_max_ps(b.v, a.v)}; }
// Each lane's two lowest mantissa bits replaced by `bits` (0..3): a label carried in the value.
inline FloatLanes withLowBits(FloatLanes a, unsigned bits) noexcept {
  const __m128i cleared = _mm_andnot_si128(_mm_set1_epi32(3), _mm_castps_si128(a.v));
  return {_mm_castsi128_ps(_mm_or_si128(cleared, _mm_set1_epi32(int(bits & 3u))))};
}
// Bit l set where lane l is true.
inline unsigned laneBits(LaneMask m) noexcept { return unsigned(_mm_movemask_ps(m.m)); }
}  // namespace float_lanes_sse2
namespace float_lanes = float_lanes_sse2;
#else
namespace float_lanes = float_lanes_portable;
#endif

}  // namespace caustica
