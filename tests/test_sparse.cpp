// Sparse (vdb) volumes: the cooked brick layout against a hand-built field with a known answer,
// against the dense grid on the same lattice, the multiresolution rule against the ball lens's
// closed form, determinism, the reader's checks, and the GLSL include against the C++ sampler.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include <glm/geometric.hpp>

#include "caustica/internal/asset_view.h"
#include "caustica/brick_volume.h"
#include "caustica/format/asset_writer.h"
#include "caustica/format/brick_layout.h"
#include "caustica/live/vulkan_live.h"
#include "caustica/receiver_plane.h"
#include "gpu_harness.h"
#include "support/vulkan.h"
#include "support/ball_lens.h"
#include "support/sphere_assets.h"

namespace caustica::testing {
namespace {

using format::BrickPayload;
using format::Cell;
using format::Encoding;

// A vdb scene of the R = 1 glass ball: one light sample (spherical symmetry).
SceneDesc sparseSphereScene(float voxel, float coarsen, std::uint32_t levels, Encoding encoding) {
  SceneDesc s = glassSphereScene(1.5f, 64, 3.0f);
  s.bake.symmetry = "sphere";
  s.bake.volume.type = format::VolumeType::Sparse;
  s.bake.volume.voxel = voxel;
  s.bake.volume.coarsen = coarsen;
  s.bake.volume.levels = levels;
  s.bake.volume.prune = 1e-3f;
  s.bake.volume.encoding = encoding;
  return s;
}

// --- The layout itself, on a field whose interpolation is known exactly ------------------------

// A linear field g(x) = a + b . x (fine-cell units): trilinear interpolation reproduces it
// exactly, so any error in the index, the level arithmetic or the brick offsets shows.
float linearField(const glm::vec3& x) { return 6.0f + 0.25f * x.x - 0.125f * x.y + 0.0625f * x.z; }

struct HandPayload {
  std::vector<std::uint8_t> bytes;
  format::AssetHeader header;
  BrickPayload view;
};

// 32^3 fine cells (4 slots a side, levels 1..3): the tile x < 16 is one level-1 brick per
// 2x2x2 slots, x >= 16 holds level-0 bricks, except slot (3, 3, 3), which stays empty.
HandPayload handPayload(Encoding encoding) {
  HandPayload h;
  h.header.volume_type = format::VolumeType::Sparse;
  h.header.grid_resolution = 32;
  h.header.lod_levels = 2;
  h.header.encoding = encoding;
  const std::uint32_t slots = 4;
  std::vector<std::uint32_t> index(64, format::kEmptySlot);
  std::vector<Cell> cells;
  auto addBrick = [&](int l, int bx, int by, int bz) {  // bricks at level l, slot origin b
    const std::uint32_t id = std::uint32_t(cells.size() / format::kBrickCells);
    const int s = 1 << l;
    for (int z = 0; z < 8; ++z)
      for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
          // Level-l cell centre in fine units.
          const glm::vec3 c = (glm::vec3(bx * 8, by * 8, bz * 8) + (glm::vec3(x, y, z) + 0.5f) * float(s)) - 0.5f;
          const float g = linearField(c);
          cells.push_back(Cell{{g, 2.0f * g, 0.5f * g}, {32768, 40000}});
        }
    for (int z = 0; z < s; ++z)
      for (int y = 0; y < s; ++y)
        for (int x = 0; x < s; ++x) index[((bz + z) * slots + (by + y)) * slots + (bx + x)] = format::slotEntry(id, std::uint32_t(l));
  };
  for (int bz = 0; bz < 4; bz += 2)
    for (int by = 0; by < 4; by += 2) addBrick(1, 0, by, bz);
  for (int bz = 0; bz < 4; ++bz)
    for (int by = 0; by < 4; ++by)
      for (int bx = 2; bx < 4; ++bx)
        if (!(bx == 3 && by == 3 && bz == 3)) addBrick(0, bx, by, bz);
  format::encodeBrickPayload(slots, index, cells, encoding, h.bytes);
  const format::Status s = format::parseBrickPayload(h.bytes.data(), h.bytes.size(), h.header, h.view);
  EXPECT_TRUE(s.ok()) << s.message;
  return h;
}

TEST(SparseLayout, ReproducesALinearFieldInsideEachLevel) {
  const HandPayload h = handPayload(Encoding::Float32RgbOct16);
  std::mt19937 rng(3);
  int coarse = 0, fine = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    std::uniform_real_distribution<float> u(0.0f, 31.0f);
    const glm::vec3 v(u(rng), u(rng), u(rng));
    // Points whose whole interpolation stencil stays inside one level and inside the volume
    // (corners clamp at the border, where a linear field is not reproduced).
    const bool in_coarse = v.x >= 1.0f && v.x <= 14.0f && v.y >= 1.0f && v.y <= 30.0f && v.z >= 1.0f && v.z <= 30.0f;
    const bool in_fine = v.x >= 16.5f && v.x <= 30.0f && v.y <= 30.0f && v.z <= 30.0f && !(v.x >= 23.0f && v.y >= 23.0f && v.z >= 23.0f);
    if (!in_coarse && !in_fine) continue;
    const BrickValue b = sampleBricks(h.view, v);
    const float want = linearField(v);
    // float32 cells, eight products: rounding ~1e-6 of the value.
    ASSERT_NEAR(b.rgb.x, want, 2e-5f * want) << v.x << " " << v.y << " " << v.z;
    ASSERT_NEAR(b.rgb.y, 2.0f * want, 4e-5f * want);
    ASSERT_NEAR(b.rgb.z, 0.5f * want, 1e-5f * want);
    coarse += in_coarse, fine += in_fine;
  }
  EXPECT_GT(coarse, 500);
  EXPECT_GT(fine, 500);
  // The empty slot and the outside cost no cell fetch and give zero.
  EXPECT_EQ(sampleBricks(h.view, glm::vec3(28.0f, 28.0f, 28.0f)).rgb, glm::vec3(0.0f));
  EXPECT_EQ(sampleBricks(h.view, glm::vec3(-0.6f, 4.0f, 4.0f)).rgb, glm::vec3(0.0f));
  EXPECT_EQ(sampleBricks(h.view, glm::vec3(4.0f, 31.6f, 4.0f)).rgb, glm::vec3(0.0f));
}

TEST(SparseLayout, ReaderAndWriterRejectInconsistentPayloads) {
  HandPayload h = handPayload(Encoding::HalfRgbOct16);
  BrickPayload out;
  // A brick id past the end, a level the header does not have, a short payload, a bad header.
  for (int mutation = 0; mutation < 4; ++mutation) {
    std::vector<std::uint8_t> b = h.bytes;
    format::AssetHeader hd = h.header;
    if (mutation == 0) b[format::kBrickPayloadHeaderBytes + 0] = 0xF0, b[format::kBrickPayloadHeaderBytes + 1] = 0x00,
                       b[format::kBrickPayloadHeaderBytes + 2] = 0x00, b[format::kBrickPayloadHeaderBytes + 3] = 0x00;
    if (mutation == 1) b[format::kBrickPayloadHeaderBytes + 3] = 0x20;  // level 2 of 2 levels
    if (mutation == 2) b.resize(b.size() - 10);
    if (mutation == 3) hd.grid_resolution = 40;
    const format::Status s = format::parseBrickPayload(b.data(), b.size(), hd, out);
    EXPECT_FALSE(s.ok()) << "mutation " << mutation;
    EXPECT_EQ(s.code, format::ErrorCode::Corrupted);
  }
  // The writer checks cooked payloads too, and refuses NaN in them.
  format::AssetHeader hd = h.header;
  hd.volume_radius = 1.0f;
  const std::string path = tempPath("sparse_nan.caustic");
  {
    format::AssetWriter w;
    ASSERT_TRUE(w.open(path, hd, {format::LightSample{0, {0, 0, 1}}}, {}).ok());
    std::vector<std::uint8_t> bad = h.bytes;
    const std::size_t nan_at = format::brickDataOffset(4) + 10 * 7;  // cell 7's red channel (half)
    bad[nan_at] = 0x00, bad[nan_at + 1] = 0x7E;                      // a half NaN
    EXPECT_FALSE(w.writeEncodedSample(0, bad.data(), bad.size()).ok());
    EXPECT_TRUE(w.writeEncodedSample(0, h.bytes.data(), h.bytes.size()).ok());
    ASSERT_TRUE(w.finish().ok());
  }
  format::AssetFile f;
  const format::Status s = format::AssetFile::open(path, f);
  std::remove(path.c_str());
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(f.view().bricks(0).brick_count, h.view.brick_count);
  EXPECT_EQ(f.view().payload(0), nullptr);  // no dense view of a sparse payload
}

// --- Baked volumes -----------------------------------------------------------------------------

// True when all eight cells of the dense grid's trilinear stencil at object point p (the same
// lattice as the vdb volume's) hold at least the prune threshold, or are outside the cube.
bool stencilUnpruned(const CausticAsset& dense, const glm::vec3& p) {
  const format::AssetHeader& h = dense.header();
  const int n = int(h.grid_resolution);
  const float cell = 2.0f * h.volume_radius / float(n);
  const glm::vec3 v = (p - glm::vec3(h.centre[0], h.centre[1], h.centre[2]) + h.volume_radius) / cell - 0.5f;
  const glm::ivec3 f(glm::floor(v));
  for (int k = 0; k < 8; ++k) {
    const glm::ivec3 c = glm::clamp(f + glm::ivec3(k & 1, (k >> 1) & 1, (k >> 2) & 1), glm::ivec3(0), glm::ivec3(n - 1));
    const format::Cell cc = assetView(dense).cell(0, (std::size_t(c.z) * std::size_t(n) + std::size_t(c.y)) * std::size_t(n) + std::size_t(c.x));
    const float lum = (cc.rgb[0] + cc.rgb[1] + cc.rgb[2]) / 3.0f;
    if (lum > 0.0f && lum < 1e-3f) return false;
  }
  return true;
}

TEST(SparseBake, FinestLevelEqualsTheDenseGridOnTheSameLattice) {
  // voxel 3/32 and radius 3 give 64 cells a side, the grid's lattice at resolution 64: the same
  // deposits, so the vdb volume differs only where voxels were pruned (below 1e-3).
  SceneDesc dense = glassSphereScene(1.5f, 64, 3.0f);
  dense.bake.symmetry = "sphere";
  dense.bake.photons = 200000;
  dense.bake.volume.encoding = Encoding::Float32RgbOct16;
  SceneDesc sparse = sparseSphereScene(3.0f / 32.0f, 0.0f, 1, Encoding::Float32RgbOct16);
  sparse.bake.photons = 200000;
  const CausticAsset a = bakeRuntimeAsset(dense, "sparse_dense.caustic");
  const CausticAsset b = bakeRuntimeAsset(sparse, "sparse_sparse.caustic");
  ASSERT_EQ(b.header().grid_resolution, 64u);
  ASSERT_FLOAT_EQ(b.header().volume_radius, 3.0f);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  int lit = 0, exact = 0;
  for (int i = 0; i < 20000; ++i) {
    const glm::vec3 p(u(rng), u(rng), u(rng));
    const glm::vec3 n = glm::normalize(-p);
    for (NormalMode mode : {NormalMode::Direction, NormalMode::Cosine}) {
      LookupOptions opt;
      opt.normal = mode;
      const glm::vec3 x = a.sampleValue(0, p, n, opt), y = b.sampleValue(0, p, n, opt);
      // Where no corner of the trilinear stencil was pruned, the two volumes hold the same eight
      // cells: only float rounding of the trilinear coordinate separates them (relative 1e-5).
      // A pruned corner held < 1e-3 (the prune threshold) and is read as 0: at most 8 x 1e-3
      // of E/E0 less, times the direction mode's normal factor (at most 1/delta = 20).
      if (stencilUnpruned(a, p)) {
        ASSERT_NEAR(y.x, x.x, 1e-5f * x.x + 1e-7f) << p.x << " " << p.y << " " << p.z;
        ++exact;
      } else {
        ASSERT_NEAR(y.x, x.x, 8 * 20 * 1e-3f) << p.x << " " << p.y << " " << p.z;
      }
      lit += x.x > 0.1f;
    }
  }
  EXPECT_GT(lit, 1000);
  EXPECT_GT(exact, 10000);  // most points see no pruned corner: the relative bound did the work
  // Sparse: the transmitted light fills a cone behind the ball, less than half of the cube.
  EXPECT_LT(assetView(b).payloadSize(0), assetView(a).payloadSize(0) / 2);
}

// The lookups on the receiver plane 2.5 behind the ball against the closed form.
PlaneError againstBallLens(const CausticAsset& asset) {
  ReceiverPlane plane;
  EXPECT_TRUE(ReceiverPlane::make(glm::vec3(0, 0, -2.5f), glm::vec3(0, 0, 1), glm::vec3(0, 1, 0), 0.8f, 64, plane));
  return ballLensLookupError(asset, asset.prepare(glm::vec3(0, 0, 1), glm::mat4(1.0f)), plane);
}

TEST(SparseBake, MultiresolutionKeepsEnergyAndBoundsTheErrorItTrades) {
  std::vector<std::uint64_t> bytes;
  std::vector<PlaneError> errors;
  for (float coarsen : {0.0f, 0.05f}) {
    SceneDesc s = sparseSphereScene(0.05f, coarsen, 3, Encoding::HalfRgbOct16);
    s.bake.photons = 500000;
    const CausticAsset a = bakeRuntimeAsset(s, "sparse_multires.caustic");
    errors.push_back(againstBallLens(a));
    bytes.push_back(assetView(a).payloadSize(0));
    std::printf("vdb voxel 0.05 coarsen %.2f: %llu bytes, rel L1 %.4f, energy %.4f\n", coarsen,
                (unsigned long long)bytes.back(), errors.back().rel_l1, errors.back().energy_ratio);
  }
  // Finest voxels everywhere: the grid's accuracy at this voxel (a 64^3 grid of voxel 0.094 gives
  // 0.6 %, README memory table); measured 0.3 % at 5e5 photons. Bound 1 %.
  EXPECT_LT(errors[0].rel_l1, 0.01);
  // Coarsened where the detail dropped stays within 5 % (vdb_deposit.h): the plane's error stays
  // below that budget (measured 0.70 %), and the asset shrinks (measured 16x here, 8.8 MB ->
  // 0.54 MB; 2.6x before the detail test and its noise allowance). Box averages keep the energy
  // (measured 0.9988 and 0.9979).
  EXPECT_LT(errors[1].rel_l1, 0.05);
  EXPECT_LT(bytes[1], bytes[0] / 2);
  EXPECT_NEAR(errors[1].energy_ratio, errors[0].energy_ratio, 0.01);
}

// Near the focus (issue 15): the plane 1.3 behind the ball crosses the caustic's needle, whose
// fold ring has a radius of 0.038 r_b (a fine voxel of 0.025 gives 3 %). A finest voxel of
// 0.0125 with four levels (up to 0.1) and the detail test of vdb_deposit.h: fine bricks stay
// along the caustic, the smooth cone coarsens, and photon noise no longer vetoes it.
TEST(SparseBake, RefinesTheFocusAndCoarsensTheRest) {
  ReceiverPlane plane;
  ASSERT_TRUE(ReceiverPlane::make(glm::vec3(0, 0, -1.3f), glm::vec3(0, 0, 1), glm::vec3(0, 1, 0), 0.8f, 64, plane));
  std::vector<std::uint64_t> bytes;
  std::vector<PlaneError> errors;
  for (float coarsen : {0.0f, 0.05f}) {
    SceneDesc s = sparseSphereScene(0.0125f, coarsen, 4, Encoding::HalfRgbOct16);
    s.bake.volume.radius = 1.5f;
    s.bake.photons = 1000000;
    const CausticAsset a = bakeRuntimeAsset(s, "sparse_focus.caustic");
    // Against the exact mean over each pixel (BallLensPupil, as `reference --closed-form`): point
    // values miss the ring's mass inside the central pixels.
    const CausticFrame frame = a.prepare(glm::vec3(0, 0, 1), glm::mat4(1.0f));
    const analytic::BallLensPupil pupil(1.3, 1.0, 1.5, 40000);
    double l1 = 0.0, ref = 0.0, sum = 0.0;
    for (int j = 0; j < plane.res; ++j)
      for (int i = 0; i < plane.res; ++i) {
        const glm::vec3 q = plane.pixelCentre(i, j);
        const double exact = pupil.squareMean(q.x, q.y, double(plane.extent) / plane.res), v = a.lookup(frame, q, plane.normal).x;
        l1 += std::fabs(v - exact), ref += exact, sum += v;
      }
    errors.push_back(PlaneError{l1 / ref, sum / ref, 0.0});
    bytes.push_back(assetView(a).payloadSize(0));
    std::printf("vdb voxel 0.0125, 4 levels, coarsen %.2f, plane 1.3: %llu bytes, rel L1 %.4f, energy %.4f\n", coarsen,
                (unsigned long long)bytes.back(), errors.back().rel_l1, errors.back().energy_ratio);
  }
  // The goal: within 1 % of the closed form at no more than 4 MiB. Measured 0.75 % (the finest
  // voxels everywhere give 0.70 %: the error is the voxel's, not the coarsening's) and 1.3 MB
  // against 40.5 MB.
  EXPECT_LT(errors[1].rel_l1, 0.01);
  EXPECT_LE(bytes[1], 4u << 20);
  // Coarsening where it is smooth costs this plane next to nothing: at most 0.1 % more (measured
  // 0.05 %); a focus coarsened by one level would cost ~2 % (the 0.025 voxel gives 2.9 %).
  EXPECT_LT(errors[1].rel_l1, errors[0].rel_l1 + 0.001);
  EXPECT_LT(bytes[1], bytes[0] / 10);
  EXPECT_NEAR(errors[1].energy_ratio, errors[0].energy_ratio, 0.005);
}

TEST(SparseBake, ByteIdenticalForAnyThreadCount) {
  SceneDesc s = sparseSphereScene(0.08f, 0.05f, 3, Encoding::HalfRgbOct16);
  s.bake.photons = 100000;
  std::vector<std::vector<std::uint8_t>> files;
  for (int threads : {1, 2, 7}) {
    Baker baker(s, BakeOptions{threads, 0});
    const std::string path = tempPath("sparse_threads.caustic");
    (void)baker.bakeToFile(path, nullptr);
    std::ifstream f(path, std::ios::binary);
    files.emplace_back((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::remove(path.c_str());
  }
  // The payload is no empty index: bricks at more than one level of detail.
  format::AssetFile a;
  ASSERT_TRUE(format::AssetFile::fromBytes(files[0], a).ok());
  ASSERT_GT(a.view().bricks(0).brick_count, 20u);
  EXPECT_TRUE(files[0] == files[1]) << "1 and 2 threads";
  EXPECT_TRUE(files[0] == files[2]) << "1 and 7 threads";
}

// --- The GLSL include ----------------------------------------------------------------------------

// Every layout constant of the GLSL include equals the C++ one.
TEST(SparseGlsl, ConstantsMatchTheCppLayout) {
  std::ifstream f(std::string(CAUSTICA_SOURCE_DIR) + "/runtime/shaders/caustica_bricks.inc");
  ASSERT_TRUE(f) << "runtime/shaders/caustica_bricks.inc";
  std::stringstream text;
  text << f.rdbuf();
  const std::string src = text.str();
  auto constant = [&](const char* name) -> long long {
    std::smatch m;
    const std::regex re(std::string("CAUSTICA_CONST_UINT ") + name + " = (0x[0-9A-Fa-f]+|[0-9]+)u;");
    if (!std::regex_search(src, m, re)) return -1;
    return std::stoll(m[1].str(), nullptr, 0);
  };
  EXPECT_EQ(constant("CB_BRICK_LOG2"), format::kBrickLog2);
  EXPECT_EQ(constant("CB_BRICK_EDGE"), format::kBrickEdge);
  EXPECT_EQ(constant("CB_BRICK_CELLS"), format::kBrickCells);
  EXPECT_EQ(constant("CB_EMPTY_SLOT"), format::kEmptySlot);
  EXPECT_EQ(constant("CB_SLOT_BRICK_BITS"), format::kSlotBrickBits);
  EXPECT_EQ(constant("CB_SLOT_BRICK_MASK"), format::kSlotBrickMask);
  EXPECT_EQ(constant("CB_HEADER_BYTES"), (long long)format::kBrickPayloadHeaderBytes);
  EXPECT_EQ(constant("CB_FLOAT32_RGB_OCT16"), (long long)Encoding::Float32RgbOct16);
  EXPECT_EQ(constant("CB_HALF_RGB_OCT16"), (long long)Encoding::HalfRgbOct16);
  EXPECT_EQ(constant("CB_RGB9E5_OCT16"), (long long)Encoding::Rgb9e5Oct16);
}

// The GPU reads the same bytes to the same values as the CPU, for each encoding, on a baked
// multiresolution asset and on the hand-built one.
TEST(SparseGlsl, GpuLookupMatchesTheCpuSampler) {
  GpuHarness gpu;
  if (const std::string why = vulkanUnavailable([&] { gpu.init(); }); !why.empty()) GTEST_SKIP() << "NO VULKAN DEVICE, GLSL layout check NOT RUN: " << why;
  for (Encoding e : {Encoding::Float32RgbOct16, Encoding::HalfRgbOct16, Encoding::Rgb9e5Oct16}) {
    SceneDesc s = sparseSphereScene(0.08f, 0.05f, 3, e);
    s.bake.photons = 100000;
    const CausticAsset asset = bakeRuntimeAsset(s, "sparse_gpu.caustic");
    const BrickPayload& b = assetView(asset).bricks(0);
    ASSERT_GT(b.brick_count, 0u);
    std::mt19937 rng(21);
    const float n = float(asset.header().grid_resolution);
    std::uniform_real_distribution<float> u(-1.0f, n);
    std::vector<glm::vec3> points(20000);
    for (auto& p : points) p = glm::vec3(u(rng), u(rng), u(rng));
    std::vector<glm::vec3> rgb, dir;
    gpu.sampleBricks(assetView(asset), 0, points, rgb, dir);
    int lit = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
      const BrickValue want = sampleBricks(b, points[k]);
      // Same bytes, same arithmetic: only the GPU's fused multiply-adds differ (~1e-6).
      for (int c = 0; c < 3; ++c) {
        ASSERT_NEAR(rgb[k][c], want.rgb[c], 1e-5f * (1.0f + want.rgb[c])) << "encoding " << int(e) << " point " << k;
        ASSERT_NEAR(dir[k][c], want.dir[c], 1e-5f * (1.0f + glm::length(want.dir)));
      }
      lit += want.rgb.x > 0.0f;
    }
    EXPECT_GT(lit, 1000);
  }
}

}  // namespace
}  // namespace caustica::testing
