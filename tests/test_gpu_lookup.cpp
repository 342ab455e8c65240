// The runtime's GPU lookup (runtime/shaders/caustica_lookup.glsl and .hlsl, issue 12) against the
// CPU runtime, on the Vulkan device (lavapipe here), through the C API an engine uses:
// caustica_frame_gpu fills the frame, caustica_grid_texture_fill the 3D textures, and
// caustica_asset_payload the sparse payloads, which share one buffer at per-sample offsets.
//  - the frame struct: every member's offset as the shader reads it, GLSL and HLSL;
//  - dense grids, each encoding and both normal modes, at random points of a posed caster between
//    light samples: within a bound derived per point from the hardware filter's precision;
//  - sparse (vdb) assets, each encoding: the same arithmetic as the CPU, to float rounding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "caustica/baker/baker.h"
#include "caustica/format/cell_encoding.h"
#include "caustica/live/vulkan_live.h"
#include "caustica/receiver_plane.h"
#include "caustica/runtime.h"
#include "caustica/wavefront_light_map.h"
#include "caustica/wavefront_splat.h"
#include "caustica_runtime.h"
#include "support/bake_fixture.h"
#include "gpu_harness.h"
#include "support/pixel_overlap.h"
#include "support/vulkan.h"

namespace caustica::testing {
namespace {

using Language = live::VulkanLive::ShaderLanguage;

// The unit glass ball (twelve samples, no symmetry: the blend of three is exercised), baked to a
// file and opened through the C API.
struct CAsset {
  caustica_asset* asset = nullptr;
  explicit CAsset(const SceneDesc& scene, const std::string& name) {
    const std::string path = tempPath(name);
    Baker baker(scene, BakeOptions{0, scene.bake.photons});
    (void)baker.bakeToFile(path, nullptr);
    char message[256];
    if (caustica_asset_open_file(path.c_str(), &asset, message, sizeof message) != CAUSTICA_OK) throw std::runtime_error(message);
    std::remove(path.c_str());  // the mapping keeps the bytes
  }
  ~CAsset() { caustica_asset_release(asset); }
  CAsset(const CAsset&) = delete;
  CAsset& operator=(const CAsset&) = delete;
};

// A pose with rotation, translation and a uniform scale, so that every affine map is exercised.
glm::mat4 pose() {
  glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(0.4f, -1.1f, 2.0f));
  m = glm::rotate(m, 0.7f, glm::normalize(glm::vec3(0.3f, 1.0f, -0.4f)));
  return glm::scale(m, glm::vec3(1.3f));
}

// A light between samples of level 0 (none of the three at weight 0).
const glm::vec3 kLight = glm::normalize(glm::vec3(0.3030f, 0.5051f, 0.8081f));

struct Points {
  std::vector<glm::vec3> p, n;
};
// Random points of the posed volume's ball (radius 3 r_b) and random unit normals.
Points randomPoints(std::size_t count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Points out;
  const glm::mat4 m = pose();
  while (out.p.size() < count) {
    const glm::vec3 x(u(rng), u(rng), u(rng)), d(u(rng), u(rng), u(rng));
    if (glm::dot(x, x) > 1.0f || glm::dot(d, d) > 1.0f || glm::dot(d, d) < 1e-4f) continue;
    out.p.push_back(glm::vec3(m * glm::vec4(3.0f * x, 1.0f)));
    out.n.push_back(glm::normalize(d));
  }
  return out;
}

caustica_frame prepareFrame(const caustica_asset* asset, caustica_normal_mode mode) {
  caustica_lookup_options o = caustica_lookup_options_default();
  o.normal_mode = mode;
  caustica_frame frame;
  const glm::mat4 m = pose();
  EXPECT_EQ(caustica_prepare_options(asset, glm::value_ptr(kLight), glm::value_ptr(m), &o, &frame), CAUSTICA_OK);
  return frame;
}

std::vector<glm::vec3> cpuLookups(const caustica_asset* asset, const caustica_frame& frame, const Points& pts) {
  std::vector<glm::vec3> out(pts.p.size());
  caustica_lookup_batch(asset, &frame, pts.p.size(), glm::value_ptr(pts.p[0]), glm::value_ptr(pts.n[0]), glm::value_ptr(out[0]));
  return out;
}

// Slot k's volume coordinates and normal in the GPU frame's own maps.
glm::vec3 slotPoint(const caustica_gpu_frame& g, int k, const glm::vec3& p) {
  glm::vec3 v(g.offset[k][0], g.offset[k][1], g.offset[k][2]);
  for (int c = 0; c < 3; ++c) v += p[c] * glm::vec3(g.volume_from_world[k][c][0], g.volume_from_world[k][c][1], g.volume_from_world[k][c][2]);
  return v;
}
glm::vec3 slotNormal(const caustica_gpu_frame& g, int k, const glm::vec3& n) {
  glm::vec3 m(0.0f);
  for (int c = 0; c < 3; ++c) m += n[c] * glm::vec3(g.normal_from_world[k][c][0], g.normal_from_world[k][c][1], g.normal_from_world[k][c][2]);
  return m;
}

class GpuLookup : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const std::string why = vulkanUnavailable([&] { gpu.initCompute(), harness.init(); }); !why.empty())
      GTEST_SKIP() << "NO VULKAN DEVICE, GPU lookups NOT TESTED: " << why;
  }
  live::VulkanLive gpu;  // the runtime's lookups and beam passes
  GpuHarness harness;    // the shader checks (tests/gpu/)
};

// The frame as both shader languages read it from a uniform buffer: each member's words, in
// declaration order, must be the C struct's words at that member's offsetof. Every word differs
// (normal floats, so no NaN canonicalisation can hide a swap), so a shifted member shows.
TEST_F(GpuLookup, FrameLayoutMatchesTheCStructFieldByField) {
  static_assert(sizeof(caustica_gpu_frame) == 26 * 16, "caustica_gpu_frame: 26 vec4s");
  caustica_gpu_frame g;
  auto* words = reinterpret_cast<std::uint32_t*>(&g);
  for (std::size_t i = 0; i < sizeof g / 4; ++i) words[i] = 0x3F800000u + 0x1000u * std::uint32_t(i);  // 1.0f, 1.0005f, ...
  struct Member {
    const char* name;
    std::size_t offset, words;
  };
  const Member members[] = {{"info", offsetof(caustica_gpu_frame, info), 4},
                            {"samples", offsetof(caustica_gpu_frame, samples), 4},
                            {"weight", offsetof(caustica_gpu_frame, weight), 4},
                            {"lattice", offsetof(caustica_gpu_frame, lattice), 4},
                            {"volume_from_world", offsetof(caustica_gpu_frame, volume_from_world), 36},
                            {"offset", offsetof(caustica_gpu_frame, offset), 12},
                            {"normal_from_world", offsetof(caustica_gpu_frame, normal_from_world), 36},
                            {"base", offsetof(caustica_gpu_frame, base), 4}};
  for (Language language : {Language::Glsl, Language::Hlsl}) {
    const std::vector<std::uint32_t> read = harness.frameLayout(g, language == Language::Hlsl);
    std::size_t at = 0;
    for (const Member& m : members) {
      for (std::size_t w = 0; w < m.words; ++w)
        EXPECT_EQ(read[at + w], words[m.offset / 4 + w])
            << (language == Language::Glsl ? "GLSL " : "HLSL ") << m.name << " word " << w << " (offsetof " << m.offset << ")";
      at += m.words;
    }
    EXPECT_EQ(at, sizeof g / 4);
  }
}

// Dense grids through 3D textures. Hardware trilinear filtering rounds each axis's fraction to
// subTexelPrecisionBits (b) bits, so the GPU may weigh the eight texels by up to 2^-b + (the GPU's
// own rounding of v, 1e-5 cells) per axis differently from the CPU: a filtered value moves by at
// most 3 x that x the eight texels' range. The direction texture holds half floats (relative
// 2^-11 of each texel). The receiver-normal factor F (cosine: no direction; direction mode:
// max(0, -w.n) / max(delta, -w.n_fixed)) then moves by at most |dw| (1 + F) / den with |dw| <=
// 2 |d dir| / |dir|. The bound per point is the sum of those over its three slots, plus 1e-5 of
// the value for float rounding; a point must not exceed it. Points within 1e-3 cells of the
// volume's edge or on the cosine mode's facing test (|n_s . rel| < 1e-4 |rel|) are skipped (there
// a rounding difference legitimately flips a zero), and in the direction mode those whose blended
// direction is shorter than 4 times its own bound (the factor is unbounded there). Where a slot's
// eight texels are dark both sides must give exactly zero.
TEST_F(GpuLookup, GridMatchesTheCpuLookupWithinTheHardwareFilterBound) {
  const std::uint32_t bits = harness.subTexelPrecisionBits();
  ASSERT_GE(bits, 4u);  // the Vulkan minimum
  const float step = std::ldexp(1.0f, -int(bits)) + 1e-5f;
  for (format::Encoding e : {format::Encoding::HalfRgbOct16, format::Encoding::Float32RgbOct16, format::Encoding::Rgb9e5Oct16}) {
    SceneDesc s = glassSphereScene(1.5f, 24, 3.0f);
    s.bake.photons = 200000;
    s.bake.volume.encoding = e;
    const CAsset a(s, "gpu_grid.caustic");
    caustica_grid_textures layout;
    ASSERT_EQ(caustica_grid_texture_layout(a.asset, &layout), CAUSTICA_OK);
    const std::size_t texels = std::size_t(layout.resolution) * layout.resolution * layout.resolution;
    const int n = int(layout.resolution);
    for (caustica_normal_mode mode : {CAUSTICA_NORMAL_COSINE, CAUSTICA_NORMAL_DIRECTION}) {
      const caustica_frame frame = prepareFrame(a.asset, mode);
      caustica_gpu_frame g;
      ASSERT_EQ(caustica_frame_gpu(a.asset, &frame, nullptr, &g), CAUSTICA_OK);
      ASSERT_EQ(g.info[0], 3u);
      // The CPU's view of each slot's textures: rgb and lum x direction per texel (as decoded floats).
      std::vector<std::vector<glm::vec3>> rgb(3, std::vector<glm::vec3>(texels)), dir(3, std::vector<glm::vec3>(texels));
      std::vector<std::uint8_t> rgb_bytes(layout.rgb_bytes);
      std::vector<std::uint16_t> dir_half(layout.dir_bytes / 2);
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(caustica_grid_texture_fill(a.asset, g.samples[k], rgb_bytes.data(), dir_half.data()), CAUSTICA_OK);
        for (std::size_t t = 0; t < texels; ++t) {
          float c[3];
          if (layout.rgb_format == CAUSTICA_TEXEL_RGB9E5) {
            std::uint32_t w;
            std::memcpy(&w, rgb_bytes.data() + 4 * t, 4);
            format::unpackRgb9e5(w, c);
          } else if (layout.rgb_format == CAUSTICA_TEXEL_RGBA16F) {
            for (int q = 0; q < 3; ++q) c[q] = format::halfToFloat(reinterpret_cast<const std::uint16_t*>(rgb_bytes.data())[4 * t + std::size_t(q)]);
          } else {
            std::memcpy(c, rgb_bytes.data() + 16 * t, 12);
          }
          rgb[std::size_t(k)][t] = glm::vec3(c[0], c[1], c[2]);
          for (int q = 0; q < 3; ++q) dir[std::size_t(k)][t][q] = format::halfToFloat(dir_half[4 * t + std::size_t(q)]);
        }
      }
      const Points pts = randomPoints(20000, 7);
      const std::vector<glm::vec3> want = cpuLookups(a.asset, frame, pts);
      for (Language language : {Language::Glsl, Language::Hlsl}) {
        const std::vector<glm::vec3> got = gpu.lookupAsset(a.asset, g, pts.p, pts.n, language);
        int lit = 0, over = 0, compared = 0;
        double worst = 0.0;
        for (std::size_t i = 0; i < pts.p.size(); ++i) {
          bool skip = false;
          glm::vec3 bound = 1e-5f * want[i] + glm::vec3(1e-7f);
          for (int k = 0; k < 3 && !skip; ++k) {
            const glm::vec3 v = slotPoint(g, k, pts.p[i]), n_s = slotNormal(g, k, pts.n[i]);
            const glm::vec3 rel = (v + 0.5f) * g.lattice[2] - g.lattice[3];
            const bool inside = v.x >= -0.5f && v.y >= -0.5f && v.z >= -0.5f && v.x <= float(n) - 0.5f && v.y <= float(n) - 0.5f &&
                                v.z <= float(n) - 0.5f;
            const float edge = std::min({v.x + 0.5f, v.y + 0.5f, v.z + 0.5f, float(n) - 0.5f - v.x, float(n) - 0.5f - v.y, float(n) - 0.5f - v.z});
            if (std::fabs(edge) < 1e-3f || (mode == CAUSTICA_NORMAL_COSINE && std::fabs(glm::dot(n_s, rel)) < 1e-4f * glm::length(rel))) skip = true;
            if (!inside || skip) continue;
            // The eight texels (clamped as the sampler does) and their ranges.
            const glm::vec3 f0 = glm::floor(v);
            glm::vec3 lo_rgb(1e30f), hi_rgb(-1e30f), lo_dir(1e30f), hi_dir(-1e30f), sum_rgb(0.0f), sum_dir(0.0f), big_dir(0.0f);
            const glm::vec3 f = v - f0;
            for (int c = 0; c < 8; ++c) {
              const int x = std::clamp(int(f0.x) + (c & 1), 0, n - 1), y = std::clamp(int(f0.y) + ((c >> 1) & 1), 0, n - 1),
                        z = std::clamp(int(f0.z) + ((c >> 2) & 1), 0, n - 1);
              const std::size_t t = (std::size_t(z) * std::size_t(n) + std::size_t(y)) * std::size_t(n) + std::size_t(x);
              const float w = ((c & 1) ? f.x : 1 - f.x) * (((c >> 1) & 1) ? f.y : 1 - f.y) * (((c >> 2) & 1) ? f.z : 1 - f.z);
              const glm::vec3& r = rgb[std::size_t(k)][t];
              const glm::vec3& d = dir[std::size_t(k)][t];
              lo_rgb = glm::min(lo_rgb, r), hi_rgb = glm::max(hi_rgb, r), lo_dir = glm::min(lo_dir, d), hi_dir = glm::max(hi_dir, d);
              big_dir = glm::max(big_dir, glm::abs(d));
              sum_rgb += w * r, sum_dir += w * d;
            }
            const glm::vec3 d_rgb = 3.0f * step * (hi_rgb - lo_rgb);
            float factor = 1.0f, d_factor = 0.0f;
            const glm::vec3 n_fixed = -glm::normalize(rel);
            if (mode == CAUSTICA_NORMAL_COSINE) {
              factor = std::max(0.0f, glm::dot(n_s, n_fixed));
            } else {
              const float dl = glm::length(sum_dir);
              const float d_dir = glm::length(3.0f * step * (hi_dir - lo_dir) + std::ldexp(1.0f, -11) * big_dir + glm::vec3(6e-8f));
              if (hi_rgb == glm::vec3(0.0f)) continue;  // no light in the stencil: both must be exactly zero
              if (!(dl > 4.0f * d_dir)) {  // light, but its direction is unresolved here: no bound to give
                skip = true;
                continue;
              }
              const glm::vec3 w = sum_dir / dl;
              const float dw = 2.0f * d_dir / dl;
              const float den = std::max(g.lattice[0], -glm::dot(w, n_fixed) - dw);
              factor = std::max(0.0f, -glm::dot(w, n_s)) / std::max(g.lattice[0], -glm::dot(w, n_fixed));
              d_factor = dw * (1.0f + factor) / den;
            }
            bound += g.weight[k] * (d_rgb * (factor + d_factor) + (sum_rgb + d_rgb) * d_factor);
          }
          if (skip) continue;
          ++compared;
          lit += want[i].x > 0.0f;
          for (int c = 0; c < 3; ++c) {
            const float err = std::fabs(got[i][c] - want[i][c]);
            if (err > bound[c]) {
              if (over < 5)
                ADD_FAILURE() << "encoding " << int(e) << " mode " << mode << (language == Language::Glsl ? " GLSL" : " HLSL") << " point " << i
                              << " channel " << c << ": GPU " << got[i][c] << " CPU " << want[i][c] << " bound " << bound[c];
              ++over;
            }
            if (bound[c] > 0.0f) worst = std::max(worst, double(err / bound[c]));
          }
        }
        std::printf("grid encoding %d, %s mode, %s: %d points compared, %d lit, worst error %.3f of its bound\n", int(e),
                    mode == CAUSTICA_NORMAL_COSINE ? "cosine" : "direction", language == Language::Glsl ? "GLSL" : "HLSL", compared, lit, worst);
        EXPECT_EQ(over, 0);
        EXPECT_GT(compared, 15000);
        EXPECT_GT(lit, 2000);
      }
    }
  }
}

// Sparse and shell payloads: no filter hardware, the same arithmetic as the CPU
// (caustica_bricks.glsl is brick_volume.cpp line for line, cs_locate GeodesicSphere::locate);
// the GPU's fused multiply-adds differ by ~1e-6 relative, which the direction mode's normal
// factor amplifies by at most 1 / delta = 20: within 1e-4 (1 + |g|). A shell point on a geodesic
// edge may fall in either triangle, where the weight of the vertex off the edge is ~0: the same
// value. Every light sample's payload shares one buffer, so the frame's base offsets are exercised.
void expectPayloadLookupsMatch(live::VulkanLive& gpu, const SceneDesc& s, const char* kind) {
  const CAsset a(s, std::string("gpu_") + kind + ".caustic");
  std::uint64_t table_bytes = 0;
  if (s.bake.volume.type == format::VolumeType::Shells) {
    // The tables: sized on request (header, radii, vertices, faces of levels 0..3), refused short.
    ASSERT_EQ(caustica_shell_tables(a.asset, nullptr, &table_bytes), CAUSTICA_OK);
    const std::uint64_t vertices = 10 * 64 + 2, faces = 20 * (1 + 4 + 16 + 64);
    EXPECT_EQ(table_bytes, 4 * (4 + 12 + 4 * vertices + 4 * faces));
    std::vector<std::uint32_t> t(table_bytes / 4);
    std::uint64_t short_bytes = table_bytes - 4;
    EXPECT_EQ(caustica_shell_tables(a.asset, t.data(), &short_bytes), CAUSTICA_ERROR_INVALID_ARGUMENT);
    ASSERT_EQ(caustica_shell_tables(a.asset, t.data(), &table_bytes), CAUSTICA_OK);
    EXPECT_EQ(t[0], 3u);
    EXPECT_EQ(t[1], vertices);
    EXPECT_EQ(t[2], 12u);
    EXPECT_EQ(t[3], 4u + 12u + 4u * vertices);
  } else {
    EXPECT_EQ(caustica_shell_tables(a.asset, nullptr, &table_bytes), CAUSTICA_ERROR_INVALID_ARGUMENT);
  }
  for (caustica_normal_mode mode : {CAUSTICA_NORMAL_COSINE, CAUSTICA_NORMAL_DIRECTION}) {
    const caustica_frame frame = prepareFrame(a.asset, mode);
    caustica_gpu_frame g;
    ASSERT_EQ(caustica_frame_gpu(a.asset, &frame, nullptr, &g), CAUSTICA_OK);
    ASSERT_EQ(g.info[0], 3u);
    const Points pts = randomPoints(20000, 11);
    const std::vector<glm::vec3> want = cpuLookups(a.asset, frame, pts);
    for (Language language : {Language::Glsl, Language::Hlsl}) {
      const std::vector<glm::vec3> got = gpu.lookupAsset(a.asset, g, pts.p, pts.n, language);
      int lit = 0, flipped = 0;
      for (std::size_t i = 0; i < pts.p.size(); ++i) {
        lit += want[i].x > 0.0f;
        const float err = glm::length(got[i] - want[i]), tol = 1e-4f * (1.0f + glm::length(want[i]));
        // A zero on one side only: a point on a facing test or an empty slot's edge (rounding).
        if ((glm::length(got[i]) == 0.0f) != (glm::length(want[i]) == 0.0f)) {
          ++flipped;
          continue;
        }
        ASSERT_LE(err, tol) << kind << " encoding " << int(s.bake.volume.encoding) << " mode " << mode
                            << (language == Language::Glsl ? " GLSL" : " HLSL") << " point " << i << ": GPU " << got[i].x << " CPU "
                            << want[i].x;
      }
      EXPECT_GT(lit, 1000) << kind;
      EXPECT_LE(flipped, 5) << kind << ": a zero on one side only happens at rounding ties, rarely";
    }
  }
}

// The glass ball as a vdb volume: `levels` voxel sizes from `voxel`, coarsened at 5 %.
SceneDesc sparseBall(float voxel, std::uint32_t levels, format::Encoding e) {
  SceneDesc s = glassSphereScene(1.5f, 64, 3.0f);
  s.bake.volume.type = format::VolumeType::Sparse;
  s.bake.volume.voxel = voxel;
  s.bake.volume.coarsen = 0.05f;
  s.bake.volume.levels = levels;
  s.bake.volume.prune = 1e-3f;
  s.bake.volume.encoding = e;
  s.bake.photons = 100000;
  return s;
}

TEST_F(GpuLookup, SparseMatchesTheCpuLookup) {
  for (format::Encoding e : {format::Encoding::HalfRgbOct16, format::Encoding::Float32RgbOct16, format::Encoding::Rgb9e5Oct16})
    expectPayloadLookupsMatch(gpu, sparseBall(0.08f, 3, e), "sparse");
  // Four levels (voxel to 8 voxels, all four used here): the shader's level arithmetic beyond three.
  expectPayloadLookupsMatch(gpu, sparseBall(0.04f, 4, format::Encoding::HalfRgbOct16), "sparse, four levels");
}

TEST_F(GpuLookup, ShellsMatchTheCpuLookup) {
  for (format::Encoding e : {format::Encoding::HalfRgbOct16, format::Encoding::Float32RgbOct16, format::Encoding::Rgb9e5Oct16}) {
    SceneDesc s = glassSphereScene(1.5f, 64, 3.0f);
    s.bake.volume.type = format::VolumeType::Shells;
    s.bake.volume.shells = 12;
    s.bake.volume.level = 3;
    s.bake.volume.encoding = e;
    s.bake.photons = 100000;
    expectPayloadLookupsMatch(gpu, s, "shells");
  }
}

// Wavefront point lookups on the GPU (caustica_wavefront.inc, the tree walk, the leaf's beams,
// the ghost beams and the derivative moves of wavefrontValue()): on the glass ball between light
// samples (so the moves are exercised) and posed. The same arithmetic, but a point within
// rounding of a footprint's edge may fall in the neighbouring beam on one side only (the
// top-left rule decides on values the GPU rounds differently, fused multiply-adds): those few
// points differ by a beam's value; the rest agree to 1e-3 of the value (crossings of rays a few
// radii long, then a footprint area). At most 0.5 % of the lit points may disagree. A compact
// asset (encoding 4) the shaders read decoded: caustica_asset_pack_payloads hands out the half
// form and the frame's info[3] says so.
TEST_F(GpuLookup, WavefrontMatchesTheCpuLookup) {
  SceneDesc s = glassSphereScene();
  s.bake.light_level = 1;
  s.bake.volume.type = format::VolumeType::Wavefront;
  s.bake.volume.rays = 128;
  s.bake.volume.derivatives = true;
  for (format::Encoding e : {format::Encoding::HalfRgbOct16, format::Encoding::Float32RgbOct16, format::Encoding::CompactWave}) {
    s.bake.volume.encoding = e;
    const CAsset a(s, "gpu_wavefront_points.caustic");
    const caustica_frame frame = prepareFrame(a.asset, CAUSTICA_NORMAL_DIRECTION);
    caustica_gpu_frame g;
    ASSERT_EQ(caustica_frame_gpu(a.asset, &frame, nullptr, &g), CAUSTICA_OK);
    ASSERT_EQ(g.info[0], 3u);
    EXPECT_EQ(g.info[3], std::uint32_t(format::recordEncoding(e)));
    const Points pts = randomPoints(4000, 13);
    const std::vector<glm::vec3> want = cpuLookups(a.asset, frame, pts);
    for (Language language : {Language::Glsl, Language::Hlsl}) {
      const std::vector<glm::vec3> got = gpu.lookupAsset(a.asset, g, pts.p, pts.n, language);
      int lit = 0, off = 0;
      for (std::size_t i = 0; i < pts.p.size(); ++i) {
        lit += want[i].x > 0.0f || got[i].x > 0.0f;
        off += glm::length(got[i] - want[i]) > 1e-3f * glm::length(want[i]) + 1e-6f;
      }
      std::printf("wavefront encoding %d %s: %d lit points, %d off\n", int(e), language == Language::Glsl ? "GLSL" : "HLSL", lit, off);
      EXPECT_GT(lit, 400);
      EXPECT_LE(off, lit / 200 + 1);
    }
  }
}

// The posed glass ball's wavefront asset (level 1, M = 128) and its frame's beams at kLight under
// pose(): the light maps' tests' case.
void wavefrontBallBeams(const char* file, caustica::CausticAsset& asset, std::vector<WaveBeam>& beams) {
  SceneDesc s = glassSphereScene();
  s.bake.light_level = 1;
  s.bake.volume.type = format::VolumeType::Wavefront;
  s.bake.volume.rays = 128;
  const std::string path = tempPath(file);
  {
    Baker baker(s, BakeOptions{0, 0});
    (void)baker.bakeToFile(path, nullptr);
  }
  ASSERT_TRUE(asset.openFile(path).ok());
  std::remove(path.c_str());
  const caustica::CausticFrame frame = asset.prepare(kLight, pose());
  ASSERT_TRUE(frame.valid);
  ASSERT_TRUE(asset.frameBlendedBeams(frame, beams));
}

// Wavefront assets on the GPU as an engine takes them per frame: the frame's beams (decoded,
// moved by their derivatives, posed) splatted exactly onto a receiver square, the light map
// (beam_splat.comp against splatWaveBeams). The same footprints and clipped areas in float; the
// GPU adds beams in another order (atomics) and contracts to fused multiply-adds: each pixel within
// 1e-4 of the image's mean plus 1e-4 of its own value, and the totals within 1e-5.
TEST_F(GpuLookup, WavefrontLightMapMatchesTheCpuSplat) {
  caustica::CausticAsset asset;  // the C++ API: frameBlendedBeams is the engine's per-frame call
  std::vector<WaveBeam> beams;
  wavefrontBallBeams("gpu_wavefront_cpp.caustic", asset, beams);
  if (HasFatalFailure()) return;
  const glm::mat4 m = pose();
  ASSERT_GT(beams.size(), 10000u);
  // The receiver 2 bounding radii behind the posed centre, facing the light.
  const glm::vec3 O(m * glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  ReceiverPlane plane;
  ASSERT_TRUE(ReceiverPlane::make(O - 2.0f * 1.3f * kLight, kLight, glm::vec3(0, 0, 1), 1.2f, 128, plane));
  std::vector<glm::vec3> cpu(std::size_t(plane.res) * std::size_t(plane.res), glm::vec3(0.0f));
  splatWaveBeams(beams.data(), beams.size(), plane, cpu.data());
  const std::vector<glm::vec3> got = gpu.splatBeams(beams, plane);
  ASSERT_EQ(got.size(), cpu.size());
  double sum_cpu = 0.0, sum_gpu = 0.0;
  for (std::size_t i = 0; i < cpu.size(); ++i) sum_cpu += cpu[i].x, sum_gpu += got[i].x;
  const float mean = float(sum_cpu / double(cpu.size()));
  ASSERT_GT(mean, 0.1f);
  for (std::size_t i = 0; i < cpu.size(); ++i)
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(got[i][c], cpu[i][c], 1e-4f * (mean + cpu[i][c])) << "pixel " << i;
  EXPECT_NEAR(sum_gpu / sum_cpu, 1.0, 1e-5);
}

// The GPU's light maps given the frame's reach are the runtime's (WavefrontLightMap, what render,
// view and the C API make): zero where a texel's centre lies beyond the asset's reach, the exact
// splat elsewhere. A square of half-width 4 r_b, 2.6 r_b behind the posed ball, reaches past it;
// the test fails if no texel that holds light is cut (the reach would test nothing) or if a map
// ignores it. Bounds: the compute splat's and the drawing's float rounding against the CPU's
// splat, 1e-5 rel. L1 (measured 5e-7 here; the bunny's slivers, the worst case seen, 8e-6 in
// `bench lookup --gpu`), every cut texel exactly zero.
TEST_F(GpuLookup, LightMapsAreZeroBeyondTheReachAsTheRuntimesAre) {
  caustica::CausticAsset asset;
  std::vector<WaveBeam> beams;
  wavefrontBallBeams("gpu_wavefront_reach.caustic", asset, beams);
  if (HasFatalFailure()) return;
  const caustica::CausticFrame frame = asset.prepare(kLight, pose());
  const glm::vec3 O(pose() * glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  ReceiverPlane plane;
  ASSERT_TRUE(ReceiverPlane::make(O - 2.6f * kLight, kLight, glm::vec3(0, 0, 1), 4.0f, 128, plane));
  caustica::WavefrontLightMap map;
  ASSERT_TRUE(map.begin(asset, frame, plane));
  for (int k = 0; k < map.sampleSteps(); ++k) ASSERT_TRUE(map.addSample(k));
  ASSERT_TRUE(map.bin());
  std::vector<glm::vec3> runtime_map(std::size_t(plane.res) * std::size_t(plane.res));
  for (int b = 0; b < map.bands(); ++b) map.splatBand(b, runtime_map.data());
  std::vector<glm::vec3> uncut(runtime_map.size(), glm::vec3(0.0f));
  splatWaveBeams(beams.data(), beams.size(), plane, uncut.data());
  const live::MapReach reach = live::mapReach(asset, frame);
  const std::vector<glm::vec3> splat = gpu.splatBeams(beams, plane, reach);
  const std::vector<glm::vec3> drawn = gpu.rasterBeams(beams, plane, {live::RasterCoverage::Exact, 1, reach});
  int cut = 0;
  double sum = 0.0, diff_splat = 0.0, diff_drawn = 0.0;
  for (std::size_t i = 0; i < runtime_map.size(); ++i) {
    const bool beyond = glm::length(plane.pixelCentre(int(i % 128), int(i / 128)) - reach.centre) > reach.radius;
    if (beyond) {
      cut += uncut[i].x > 0.0f;
      ASSERT_EQ(runtime_map[i], glm::vec3(0.0f)) << "texel " << i;
      ASSERT_EQ(splat[i], glm::vec3(0.0f)) << "texel " << i;
      ASSERT_EQ(drawn[i], glm::vec3(0.0f)) << "texel " << i;
    }
    for (int c = 0; c < 3; ++c)
      sum += runtime_map[i][c], diff_splat += std::fabs(double(splat[i][c]) - runtime_map[i][c]), diff_drawn += std::fabs(double(drawn[i][c]) - runtime_map[i][c]);
  }
  std::printf("beyond the reach: %d lit texels cut; rel. L1 off the runtime's map: splat %.2e, drawn %.2e\n", cut, diff_splat / sum, diff_drawn / sum);
  EXPECT_GT(cut, 100);
  EXPECT_LT(diff_splat / sum, 1e-5);
  EXPECT_LT(diff_drawn / sum, 1e-5);
}

// The rasterised light map (beam_raster.vert/.frag: caustic mapping, 4x multisampled) against the
// exact one, on the ball's frame as above: each sample takes the density of the footprints over
// it, so edge pixels get their share in quarters, and footprints under a quarter pixel (one
// sample's area) go as points whose 1-pixel square covers one sample of each kind: the flux kept
// whole, shared in quarters. Measured on lavapipe: rel. L1 0.31 % near the focus and 0.14 % past
// it at 256^2, held to 2 % (the bound for this path); 2.25 % at 32^2, where most
// footprints are points, held to 4 %; the totals within 3e-4, held to 1e-3 (the sampled areas are
// unbiased). Without the points the 32^2 map keeps 2 % of the flux.
TEST_F(GpuLookup, RasterLightMapMatchesTheExactMap) {
  caustica::CausticAsset asset;  // the C++ API: frameBlendedBeams is the engine's per-frame call
  std::vector<WaveBeam> beams;
  wavefrontBallBeams("gpu_wavefront_raster.caustic", asset, beams);
  if (HasFatalFailure()) return;
  const glm::mat4 m = pose();
  const glm::vec3 O(m * glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  // Near the focus and past it at 256^2 (footprints of a pixel and more), and near the focus at
  // 32^2, where most footprints are under a quarter pixel and drawn as points.
  const std::pair<float, int> cases[3] = {{2.0f, 256}, {4.0f, 256}, {2.0f, 32}};
  for (const auto& [behind, res] : cases) {
    ReceiverPlane plane;
    ASSERT_TRUE(ReceiverPlane::make(O - behind * 1.3f * kLight, kLight, glm::vec3(0, 0, 1), 1.2f * behind / 2.0f, res, plane));
    std::vector<glm::vec3> exact(std::size_t(plane.res) * std::size_t(plane.res), glm::vec3(0.0f));
    splatWaveBeams(beams.data(), beams.size(), plane, exact.data());
    double device_ms = 0.0;
    const std::vector<glm::vec3> raster = gpu.rasterBeams(beams, plane, {live::RasterCoverage::Samples4, 1, {}}, &device_ms);
    ASSERT_EQ(raster.size(), exact.size());
    double diff = 0.0, sum = 0.0, sum_raster = 0.0;
    for (std::size_t i = 0; i < exact.size(); ++i)
      for (int c = 0; c < 3; ++c) diff += std::fabs(double(raster[i][c]) - double(exact[i][c])), sum += exact[i][c], sum_raster += raster[i][c];
    std::printf("raster light map, %g r behind, %d^2: rel. L1 %.4f, total %.5f of the exact, %.2f ms on the device\n", double(behind),
                res, diff / sum, sum_raster / sum, device_ms);
    ASSERT_GT(sum, 10.0);
    EXPECT_LT(diff / sum, res >= 256 ? 0.02 : 0.04);
    EXPECT_NEAR(sum_raster / sum, 1.0, 1e-3);
    // Exact coverage: the exact map to float rounding (the overlaps' and the blending's order):
    // measured 7-10e-8, held to 1e-4, the compute splat's own per-pixel bound against the CPU
    // (WavefrontLightMapMatchesTheCpuSplat).
    const std::vector<glm::vec3> cover = gpu.rasterBeams(beams, plane);
    double diff_cover = 0.0;
    for (std::size_t i = 0; i < exact.size(); ++i)
      for (int c = 0; c < 3; ++c) diff_cover += std::fabs(double(cover[i][c]) - double(exact[i][c]));
    std::printf("  exact coverage: rel. L1 %.2e\n", diff_cover / sum);
    EXPECT_LT(diff_cover / sum, 1e-4);
    if (res == 32) {  // 4 x 4 supersampled: the edges' error about a quarter (measured 0.28 %; held to half)
      const std::vector<glm::vec3> fine = gpu.rasterBeams(beams, plane, {live::RasterCoverage::Samples4, 4, {}});
      double diff4 = 0.0;
      for (std::size_t i = 0; i < exact.size(); ++i)
        for (int c = 0; c < 3; ++c) diff4 += std::fabs(double(fine[i][c]) - double(exact[i][c]));
      std::printf("  4 x 4 supersampled: rel. L1 %.4f\n", diff4 / sum);
      EXPECT_LT(diff4 / sum, 0.5 * diff / sum);
    }
  }
}

// The GPU's flux footprint (flux_footprint.glsl through beam_splat.comp) is the CPU's algorithm:
// each pixel's share is the exact overlap of the footprint with it, as
// FluxSplat.SharesAreTheExactOverlaps checks on the CPU, against Sutherland-Hodgman in double.
// Each beam's rays fall straight onto a receiver whose pixels are 1 unit, at integer-and-binary
// offsets, so both sides see the same float corners. 600 random triangles of 0.1 to 200 px^2 (a
// third within 3 x 3 pixels, a third larger, a third reaching out of the 16 x 16 image): the
// same bounds as the CPU's (2e-5 of the flux a pixel, 1e-5 in all for those inside); the GPU may
// contract to fused multiply-adds, which moves areas by ~1e-7 px^2 at these sizes.
TEST_F(GpuLookup, FluxSplatSharesAreTheExactOverlaps) {
  ReceiverPlane plane;
  ASSERT_TRUE(ReceiverPlane::make(glm::vec3(0.0f), glm::vec3(0, 0, 1), glm::vec3(0, 1, 0), 8.0f, 16, plane));
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  double worst = 0.0, worst_energy = 0.0;
  int tested = 0, first_path = 0;
  for (int t = 0; t < 600; ++t) {
    const float size = t % 3 == 0 ? 0.5f + 2.0f * u(rng) : t % 3 == 1 ? 2.0f + 8.0f * u(rng) : 4.0f + 16.0f * u(rng);
    const glm::vec2 base = t % 3 == 2 ? glm::vec2(-6.0f + 14.0f * u(rng), -6.0f + 14.0f * u(rng)) : glm::vec2(2.0f + 3.0f * u(rng), 2.0f + 3.0f * u(rng));
    WaveBeam beam;
    glm::dvec2 tri[3];
    for (int c = 0; c < 3; ++c) {
      // Corners on a 1/1024 pixel lattice: exact in float on both sides.
      const glm::vec2 q = glm::round((base + size * glm::vec2(u(rng), u(rng))) * 1024.0f) / 1024.0f;
      tri[c] = glm::dvec2(q);
      beam.x[c] = glm::vec3(q.x - 8.0f, 8.0f - q.y, 1.0f);  // pixel (x, y) from the top-left corner
      beam.w[c] = glm::vec3(0.0f, 0.0f, -1.0f);
    }
    beam.flux = glm::vec3(1.0f);
    const double area = 0.5 * std::fabs((tri[1].x - tri[0].x) * (tri[2].y - tri[0].y) - (tri[2].x - tri[0].x) * (tri[1].y - tri[0].y));
    if (area < 0.1) continue;
    glm::vec2 p[3];
    ASSERT_TRUE(waveBeamFootprint(beam, plane, p));
    for (int c = 0; c < 3; ++c) ASSERT_EQ(glm::dvec2(p[c]), tri[c]) << "the CPU footprint's corner " << c;  // the lattice survives
    const std::vector<glm::vec3> img = gpu.splatBeams({beam}, plane);
    ASSERT_EQ(img.size(), 256u);
    const SplatShares shares = splatShares(img, 16, plane.pixelArea(), tri, area);
    worst = std::max(worst, shares.worst);
    if (t % 3 != 2) worst_energy = std::max(worst_energy, std::fabs(shares.landed - 1.0));
    // Step 2 of flux_footprint.glsl: a pixel box of at most 3 x 3, more than one pixel, in the image.
    const double bx0 = std::floor(std::min({tri[0].x, tri[1].x, tri[2].x})), bx1 = std::floor(std::max({tri[0].x, tri[1].x, tri[2].x}));
    const double by0 = std::floor(std::min({tri[0].y, tri[1].y, tri[2].y})), by1 = std::floor(std::max({tri[0].y, tri[1].y, tri[2].y}));
    ++tested;
    first_path += bx1 - bx0 <= 2 && by1 - by0 <= 2 && (bx1 > bx0 || by1 > by0) && bx0 >= 0 && by0 >= 0 && bx1 < 16 && by1 < 16;
  }
  std::printf("GPU flux splat (%d triangles): worst pixel share off by %.2e, worst total by %.2e\n", tested, worst, worst_energy);
  EXPECT_GT(first_path, 60);  // the column-cut path (step 2) is exercised, not only the row spans
  EXPECT_LT(worst, 2e-5);
  EXPECT_LT(worst_energy, 1e-5);
}

// The exact-coverage rasterised map (beam_cover.vert/.frag, RasterCoverage::Exact) is the exact
// splat drawn: each pixel a footprint's grown region covers takes its exact overlap. The same
// lattice triangles as FluxSplatSharesAreTheExactOverlaps, each drawn alone, against clipping in
// double, with two more kinds that test the region drawn: slivers (3 to 14 px long, 0.02 to 0.5
// px wide, at any angle: every pixel they cross must be drawn, though a pixel's centre may lie far
// outside them) and footprints of 0.2 to 0.9 px, inside one pixel or across a corner. The bounds
// are the compute splat's (2e-5 of the flux a pixel, 1e-5 in all for those inside the image): the
// fragment clips as flux_footprint.glsl does, in float; the slivers' totals are held to 3e-5 (below).
// Before the region's margin covered the rasteriser's snapping, a pixel holding 1.2e-5 of a
// footprint's flux at its corner was not drawn.
TEST_F(GpuLookup, CoverRasterSharesAreTheExactOverlaps) {
  ReceiverPlane plane;
  ASSERT_TRUE(ReceiverPlane::make(glm::vec3(0.0f), glm::vec3(0, 0, 1), glm::vec3(0, 1, 0), 8.0f, 16, plane));
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  double worst = 0.0, worst_energy = 0.0, worst_sliver = 0.0, worst_sliver_energy = 0.0;
  int tested = 0;
  for (int t = 0; t < 500; ++t) {
    const int kind = t % 5;  // 0 small, 1 larger, 2 reaching out of the image, 3 slivers, 4 under a pixel
    glm::vec2 q[3];
    if (kind == 3) {
      const float angle = 6.2831853f * u(rng), length = 3.0f + 11.0f * u(rng), width = 0.02f + 0.48f * u(rng);
      const glm::vec2 mid(7.5f + u(rng), 7.5f + u(rng)), d(std::cos(angle), std::sin(angle));  // all of it in the image
      q[0] = mid - 0.5f * length * d, q[1] = mid + 0.5f * length * d;
      q[2] = q[0] + (0.2f + 0.6f * u(rng)) * length * d + width * glm::vec2(-d.y, d.x);
    } else {
      const float size = kind == 0 ? 0.5f + 2.0f * u(rng) : kind == 1 ? 2.0f + 8.0f * u(rng) : kind == 2 ? 4.0f + 16.0f * u(rng)
                                                                                            : 0.2f + 0.7f * u(rng);
      const glm::vec2 base = kind == 2 ? glm::vec2(-6.0f + 14.0f * u(rng), -6.0f + 14.0f * u(rng)) : glm::vec2(2.0f + 3.0f * u(rng), 2.0f + 3.0f * u(rng));
      for (glm::vec2& c : q) c = base + size * glm::vec2(u(rng), u(rng));
    }
    WaveBeam beam;
    glm::dvec2 tri[3];
    for (int c = 0; c < 3; ++c) {
      q[c] = glm::round(q[c] * 1024.0f) / 1024.0f;  // corners on a 1/1024 pixel lattice: exact in float on both sides
      tri[c] = glm::dvec2(q[c]);
      beam.x[c] = glm::vec3(q[c].x - 8.0f, 8.0f - q[c].y, 1.0f);  // pixel (x, y) from the top-left corner
      beam.w[c] = glm::vec3(0.0f, 0.0f, -1.0f);
    }
    beam.flux = glm::vec3(1.0f);
    const double area = 0.5 * std::fabs((tri[1].x - tri[0].x) * (tri[2].y - tri[0].y) - (tri[2].x - tri[0].x) * (tri[1].y - tri[0].y));
    if (area < 0.01) continue;
    const std::vector<glm::vec3> img = gpu.rasterBeams({beam}, plane);
    ASSERT_EQ(img.size(), 256u);
    const SplatShares shares = splatShares(img, 16, plane.pixelArea(), tri, area);
    worst = std::max(worst, shares.worst);
    if (kind == 3) worst_sliver = std::max(worst_sliver, shares.worst);
    double& worst_total = kind == 3 ? worst_sliver_energy : worst_energy;
    if (kind != 2) worst_total = std::max(worst_total, std::fabs(shares.landed - 1.0));  // all of it in the image
    ++tested;
  }
  std::printf("GPU exact-coverage raster (%d triangles): worst pixel share off by %.2e (slivers %.2e), worst total by %.2e (slivers %.2e)\n",
              tested, worst, worst_sliver, worst_energy, worst_sliver_energy);
  EXPECT_GT(tested, 430);  // footprints under 0.01 px^2 (a few of the smallest) are skipped
  EXPECT_LT(worst, 2e-5);
  EXPECT_LT(worst_energy, 1e-5);
  // A sliver's pieces are clipped at corners up to 14 px away, each cut point to ~1e-6 px in
  // float, a few 1e-5 of a 0.02-0.5 px width; unlike the compute splat's small footprints, the
  // draw cannot renormalise by the pieces' sum (measured 8.4e-6).
  EXPECT_LT(worst_sliver_energy, 3e-5);
}

}  // namespace
}  // namespace caustica::testing
