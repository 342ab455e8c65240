// The two forms of FloatLanes (runtime/src/float_lanes.h) give the same bits: every operation of
// the SSE2 lanes against the plain loops, on random values and the special ones (zeros of both
// signs, infinities, NaN, denormals, the largest and smallest floats), lane by lane. The beam
// integrator's float step (beam_inscatter.cpp) is made of these operations only, so a build
// without SSE2 finds the same cuts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "float_lanes.h"

namespace caustica {
namespace {

namespace sse = float_lanes_sse2;
namespace plain = float_lanes_portable;

std::uint32_t bitsOf(float x) {
  std::uint32_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

// Values to try: specials and random floats over many magnitudes, both signs.
std::vector<float> trialValues() {
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> v = {0.0f, -0.0f, 1.0f, -1.0f, inf, -inf, std::numeric_limits<float>::quiet_NaN(),
                          std::numeric_limits<float>::denorm_min(), -std::numeric_limits<float>::denorm_min(),
                          std::numeric_limits<float>::min(), std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(),
                          1e-30f, 3.0f, 0.5f, 2.0f};
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> mantissa(-1.0f, 1.0f);
  std::uniform_int_distribution<int> exponent(-40, 40);
  for (int i = 0; i < 4000; ++i) v.push_back(std::ldexp(mantissa(rng), exponent(rng)));
  return v;
}

struct Quad {
  float v[4];
};

// Four consecutive values from `pool`, starting at i (wrapping).
Quad quad(const std::vector<float>& pool, std::size_t i) {
  Quad q;
  for (std::size_t l = 0; l < 4; ++l) q.v[l] = pool[(i + l) % pool.size()];
  return q;
}

template <class Lanes>
Quad stored(const Lanes& a, void (*store)(float*, Lanes)) {
  Quad q;
  store(q.v, a);
  return q;
}

void expectSameBits(const Quad& a, const Quad& b, const char* what, std::size_t i) {
  for (int l = 0; l < 4; ++l) ASSERT_EQ(bitsOf(a.v[l]), bitsOf(b.v[l])) << what << " at trial " << i << " lane " << l;
}

TEST(FloatLanes, BothFormsGiveTheSameBits) {
#if !CAUSTICA_FLOAT_LANES_SSE2
  GTEST_SKIP() << "this target has no SSE2 lanes to compare with";
#else
  const std::vector<float> pool = trialValues();
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::size_t> pick(0, pool.size() - 1);
  for (std::size_t i = 0; i < 20000; ++i) {
    const Quad qa = quad(pool, pick(rng)), qb = quad(pool, pick(rng));
    const sse::FloatLanes sa = sse::loadLanes(qa.v), sb = sse::loadLanes(qb.v);
    const plain::FloatLanes pa = plain::loadLanes(qa.v), pb = plain::loadLanes(qb.v);
    auto same = [&](const sse::FloatLanes& s, const plain::FloatLanes& p, const char* what) {
      expectSameBits(stored(s, &sse::storeLanes), stored(p, &plain::storeLanes), what, i);
    };
    same(sa + sb, pa + pb, "+");
    same(sa - sb, pa - pb, "-");
    same(sa * sb, pa * pb, "*");
    same(sa / sb, pa / pb, "/");
    same(sse::sqrt(sa), plain::sqrt(pa), "sqrt");
    same(sse::abs(sa), plain::abs(pa), "abs");
    same(sse::copysign(sa, sb), plain::copysign(pa, pb), "copysign");
    same(sse::min(sa, sb), plain::min(pa, pb), "min");
    same(sse::max(sa, sb), plain::max(pa, pb), "max");
    same(sse::withLowBits(sa, unsigned(i % 4)), plain::withLowBits(pa, unsigned(i % 4)), "withLowBits");
    same(sse::lanesOf(qa.v[0], qb.v[1], qa.v[2], qb.v[3]), plain::lanesOf(qa.v[0], qb.v[1], qa.v[2], qb.v[3]), "lanesOf");
    same(sse::splat(qa.v[1]), plain::splat(qa.v[1]), "splat");
    // Comparisons, their conjunction and selection by them.
    EXPECT_EQ(sse::laneBits(sa < sb), plain::laneBits(pa < pb)) << "<";
    EXPECT_EQ(sse::laneBits(sa > sb), plain::laneBits(pa > pb)) << ">";
    EXPECT_EQ(sse::laneBits(sa >= sb), plain::laneBits(pa >= pb)) << ">=";
    EXPECT_EQ(sse::laneBits(sa == sb), plain::laneBits(pa == pb)) << "==";
    EXPECT_EQ(sse::laneBits((sa < sb) & (sa > sse::splat(0.0f))), plain::laneBits((pa < pb) & (pa > plain::splat(0.0f)))) << "&";
    same(sse::select(sa < sb, sa, sb), plain::select(pa < pb, pa, pb), "select");
  }
  // min and max are std::min and std::max lane by lane (NaN and signed zeros included).
  const Quad qa{{0.0f, std::nanf(""), 1.0f, -0.0f}}, qb{{-0.0f, 2.0f, std::nanf(""), 0.0f}};
  const Quad lo = stored(sse::min(sse::loadLanes(qa.v), sse::loadLanes(qb.v)), &sse::storeLanes);
  const Quad hi = stored(sse::max(sse::loadLanes(qa.v), sse::loadLanes(qb.v)), &sse::storeLanes);
  for (int l = 0; l < 4; ++l) {
    EXPECT_EQ(bitsOf(lo.v[l]), bitsOf(std::min(qa.v[l], qb.v[l]))) << "min lane " << l;
    EXPECT_EQ(bitsOf(hi.v[l]), bitsOf(std::max(qa.v[l], qb.v[l]))) << "max lane " << l;
  }
#endif
}

}  // namespace
}  // namespace caustica
