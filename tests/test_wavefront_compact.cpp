// Compact wavefront samples (encoding 4; formats/SPEC.md "Compact wavefront payload"):
//  - the integer layer is lossless (every field, signature and ghost back exactly) and refuses
//    every truncation and corruption without reading outside its bytes;
//  - each quantity comes back within its stated precision (quantizeCompactRay and back);
//  - against truth: the glass ball between samples meets the closed form as the half encoding
//    does, within 0.01 points (the issue's goal);
//  - determinism (any thread count, the same bytes), a corrupted sample refused by its checksum
//    (and by its streams where the checksum was forged), and `info`'s bytes by part.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "caustica/format/byte_io.h"
#include "caustica/format/crc32.h"
#include "caustica/format/wavefront_compact.h"
#include "caustica/internal/asset_view.h"
#include "caustica/runtime.h"
#include "caustica/wavefront_compact.h"
#include "support/cli_fixture.h"

namespace {

using caustica::format::CompactGhost;
using caustica::format::CompactWavefront;
using caustica::format::CompactWaveSheet;

// A header that matches `w` (what parseCompactWavefront checks against).
caustica::format::AssetHeader headerFor(const CompactWavefront& w) {
  caustica::format::AssetHeader h;
  h.volume_type = caustica::format::VolumeType::Wavefront;
  h.encoding = caustica::format::Encoding::CompactWave;
  h.grid_resolution = w.rays;
  h.shell_count = std::uint32_t(w.sheets.size());
  return h;
}

// Random integers of every kind within their ranges: runs of paths with holes, fields near and
// far from their predictions (smooth ramps plus jumps), extreme values, and ghosts present or not.
CompactWavefront randomCompact(std::uint32_t M, bool derivatives, std::uint32_t seed) {
  std::mt19937 rng(seed);
  CompactWavefront w;
  w.rays = M;
  w.derivatives = derivatives;
  w.position_scale = 1.7f;
  w.precision = caustica::format::kDefaultCompactPrecision;
  w.precision.position_shift = w.precision.direction_shift = 3;  // codes below 8192
  const std::uint32_t F = w.fieldsPerRay();
  std::uniform_int_distribution<int> jump(0, 9), small(-40, 40), path(1, 5);
  for (int s = 0; s < 2; ++s) {
    CompactWaveSheet sh;
    if (s == 1) {  // an empty sheet (no ray leaves on that path)
      sh.ray_signature.assign(std::size_t(M) * M, 0);
      w.sheets.push_back(sh);
      continue;
    }
    sh.signatures = {0x1234u, 7u, 0xFFFFFFFFu, 99u, 5u};
    sh.ray_signature.resize(std::size_t(M) * M);
    for (std::uint32_t n = 0; n < M * M; ++n) {
      const std::uint32_t i = n % M, j = n / M;
      sh.ray_signature[n] = std::uint16_t((i + j) % 11 == 0 ? 0 : jump(rng) == 0 ? path(rng) : 1 + (i / 9 + j / 13) % 5);
      if (sh.ray_signature[n] == 0) continue;
      for (std::uint32_t f = 0; f < F; ++f) {
        std::int64_t v = f < 5 ? 3000 + 17 * std::int64_t(i) + 29 * std::int64_t(j) + small(rng) : f < 8 ? -std::abs(small(rng)) * 50 : small(rng) * 100;
        if (jump(rng) == 0) v = f < 5 ? rng() % 8192 : f < 8 ? -std::int64_t(rng() % 3000) : std::int64_t(std::int32_t(rng()));
        if (f >= 5 && f < 8 && jump(rng) == 1) v = caustica::format::kCompactZeroLog;
        sh.fields.push_back(std::int32_t(v));
      }
    }
    for (std::uint32_t k = 0; k < 300; ++k) {
      CompactGhost g;
      g.ray = rng() % (M * M), g.signature = std::uint32_t(path(rng)), g.present = jump(rng) < 7;
      // (ghost fields at the ghost shifts: codes below 65536 >> 9)
      for (std::uint32_t f = 0; f < caustica::format::kCompactRayFields; ++f) g.field[f] = f < 5 ? std::int32_t(rng() % 128) : -small(rng) * small(rng);
      if (!g.present) std::fill(std::begin(g.field), std::end(g.field), 0);
      sh.ghosts.push_back(g);
    }
    w.sheets.push_back(sh);
  }
  return w;
}

TEST(CompactFormat, IntegersRoundTripExactly) {
  for (const bool derivatives : {true, false}) {
    const CompactWavefront w = randomCompact(37, derivatives, derivatives ? 1u : 2u);
    std::vector<std::uint8_t> bytes;
    caustica::format::encodeCompactWavefront(w, 19, bytes);
    CompactWavefront back;
    caustica::format::CompactSummary summary;
    const caustica::format::Status s = caustica::format::parseCompactWavefront(bytes.data(), bytes.size(), headerFor(w), &back, &summary);
    ASSERT_TRUE(s.ok()) << s.message;
    EXPECT_EQ(summary.ray_bytes + summary.derivative_bytes + summary.ghost_bytes, bytes.size());
    EXPECT_EQ(derivatives, summary.derivative_bytes > 0);
    EXPECT_EQ(back.rays, w.rays);
    EXPECT_EQ(back.derivatives, derivatives);
    EXPECT_EQ(back.position_scale, w.position_scale);
    EXPECT_EQ(std::memcmp(&back.precision, &w.precision, sizeof w.precision), 0);
    ASSERT_EQ(back.sheets.size(), w.sheets.size());
    for (std::size_t s2 = 0; s2 < w.sheets.size(); ++s2) {
      EXPECT_EQ(back.sheets[s2].signatures, w.sheets[s2].signatures);
      EXPECT_EQ(back.sheets[s2].ray_signature, w.sheets[s2].ray_signature);
      EXPECT_EQ(back.sheets[s2].fields, w.sheets[s2].fields);
      // Ghosts come back in the order they are asked for, where they are asked for.
      caustica::format::CompactGhostReader reader(back, s2);
      for (const CompactGhost& g : w.sheets[s2].ghosts) {
        CompactGhost got;
        ASSERT_TRUE(reader.next(g.ray, g.signature, got));
        EXPECT_EQ(got.present, g.present);
        for (std::uint32_t f = 0; f < caustica::format::kCompactRayFields; ++f) EXPECT_EQ(got.field[f], g.field[f]);
      }
      EXPECT_TRUE(reader.finished());
      CompactGhost extra;
      EXPECT_FALSE(reader.next(0, 1, extra)) << "a ghost past the stream's last";
    }
  }
}

// Every truncation, and a flipped byte anywhere, is refused or (a flip the streams' checksums
// cannot see: a stored size that grows into the next stream is caught by the sizes) read back
// within the header's bounds; never a read outside the buffer (ASan builds check that).
TEST(CompactFormat, RefusesTruncationAndCorruption) {
  const CompactWavefront w = randomCompact(16, true, 3);
  std::vector<std::uint8_t> bytes;
  caustica::format::encodeCompactWavefront(w, 3, bytes);
  const caustica::format::AssetHeader h = headerFor(w);
  for (std::size_t n = 0; n < bytes.size(); n += 7) {
    std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + std::ptrdiff_t(n));
    CompactWavefront out;
    EXPECT_FALSE(caustica::format::parseCompactWavefront(cut.data(), cut.size(), h, &out).ok()) << "cut at " << n;
  }
  int refused = 0, flips = 0;
  for (std::size_t at = 0; at < bytes.size(); at += 5, ++flips) {
    std::vector<std::uint8_t> bad = bytes;
    bad[at] ^= 0x5Au;
    CompactWavefront out;
    refused += !caustica::format::parseCompactWavefront(bad.data(), bad.size(), h, &out).ok();
  }
  // A flip escapes only where it changes no checked value: a zstd frame header's unused bits, the
  // low bits of a float step the header stores. Measured 99.8 % refused; held to 97 %.
  std::printf("%d of %d flips refused\n", refused, flips);
  EXPECT_GE(refused, flips * 97 / 100) << refused << " of " << flips;
  caustica::format::AssetHeader other = h;
  other.grid_resolution = 17;
  EXPECT_FALSE(caustica::format::parseCompactWavefront(bytes.data(), bytes.size(), other, nullptr).ok()) << "M disagrees";
}

// Each quantity within the precision SPEC.md states for it.
TEST(CompactWavefront, FieldsRoundTripWithinTheirPrecision) {
  const caustica::format::CompactPrecision q = caustica::format::kDefaultCompactPrecision;
  const float s = 2.5f;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), mag(-6.0f, 3.0f);
  const double code = double(s) / 32767.5;  // one position code
  const double half_step_x = (std::ldexp(1.0, q.position_shift - 1) + 0.5) * code;
  const double half_step_e = (std::ldexp(1.0, q.direction_shift - 1) + 0.5) * (2.0 / 65535.0);
  double worst_x = 0, worst_w = 0, worst_t = 0, worst_d = 0;
  for (int k = 0; k < 20000; ++k) {
    caustica::WaveGridRay r;
    r.x = glm::vec3(u(rng), u(rng), u(rng)) * s;
    r.w = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0.0f, 0.0f, 1e-3f));
    r.T = glm::vec3(std::exp2(mag(rng)), std::exp2(mag(rng)), k % 97 == 0 ? 0.0f : std::exp2(mag(rng)));
    caustica::WaveRayDerivatives d;
    for (int a = 0; a < 2; ++a)
      for (int c = 0; c < 3; ++c) d.dx[a][c] = s * u(rng) * std::exp2(mag(rng) + 2.0f), d.dw[a][c] = u(rng) * std::exp2(mag(rng) + 2.0f);
    std::int32_t f[20];
    caustica::quantizeCompactRay(r, &d, s, q, f);
    caustica::WaveGridRay b;
    caustica::WaveRayDerivatives db;
    caustica::dequantizeCompactRay(f, s, q, b, &db);
    for (int c = 0; c < 3; ++c) worst_x = std::max(worst_x, std::fabs(double(b.x[c] - r.x[c])) / half_step_x);
    // The octahedral map (d = (e_x, e_y, 1 - |e_x| - |e_y|), folded below) moves d by at most
    // sqrt(2) per unit of each component, and |d| >= 1 / sqrt(3): an angle within 2 sqrt(6) half
    // steps.
    const glm::dvec3 dw = glm::dvec3(b.w) / glm::length(glm::dvec3(b.w)) - glm::dvec3(r.w) / glm::length(glm::dvec3(r.w));
    worst_w = std::max(worst_w, 2.0 * std::asin(0.5 * glm::length(dw)) / (2.0 * std::sqrt(6.0) * half_step_e));
    for (int c = 0; c < 3; ++c) {
      if (r.T[c] == 0.0f) {
        EXPECT_EQ(b.T[c], 0.0f);
        continue;
      }
      worst_t = std::max(worst_t, std::fabs(std::log2(double(b.T[c]) / double(r.T[c]))) / (0.5 * double(q.transmittance_step)));
    }
    // asinh companding: a half step of u is |dD| <= step / 2 sqrt(1 + (D / c)^2) e^(r / 2).
    const double rel = q.derivative_relative_step;
    for (int a = 0; a < 2; ++a)
      for (int c = 0; c < 3; ++c) {
        const double cx = double(s) * q.dx_step / rel, cw = double(q.dw_step) / rel;
        const double bx = 0.5 * double(s) * q.dx_step * std::sqrt(1.0 + std::pow(double(d.dx[a][c]) / cx, 2)) * std::exp(rel / 2);
        const double bw = 0.5 * double(q.dw_step) * std::sqrt(1.0 + std::pow(double(d.dw[a][c]) / cw, 2)) * std::exp(rel / 2);
        worst_d = std::max({worst_d, std::fabs(double(db.dx[a][c] - d.dx[a][c])) / bx, std::fabs(double(db.dw[a][c] - d.dw[a][c])) / bw});
      }
  }
  std::printf("worst error over its bound: position %.3f, direction %.3f, transmittance %.3f, derivatives %.3f\n", worst_x, worst_w,
              worst_t, worst_d);
  // 1e-3 over each bound: float rounding of the decode.
  EXPECT_LE(worst_x, 1.001);
  EXPECT_LE(worst_w, 1.001);
  EXPECT_LE(worst_t, 1.001);
  EXPECT_LE(worst_d, 1.001);
}

// --- Through the command line, against truth -----------------------------------------------

class Compact : public caustica::testing::CliFixture {
 protected:
  nlohmann::json runJson(const std::string& args) {
    const caustica::testing::CliResult r = run(args);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
    return nlohmann::json::parse(r.out, nullptr, false);
  }
  void bake(const std::string& scene, const std::string& out, const std::string& extra = "") {
    const caustica::testing::CliResult r = run("bake " + write("scene.json", scene) + " -o " + out + " --quiet " + extra);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static std::string withEncoding(std::string scene, const std::string& encoding) {
    const std::string key = "\"type\": \"wavefront\"";
    scene.insert(scene.find(key) + key.size(), ", \"encoding\": \"" + encoding + "\"");
    return scene;
  }
};

// The issue's ball scene (test_wavefront.cpp's): level 1, no symmetry, fresnel off, M = 256.
const char* kBallScene = R"({"caster": {"shape": {"type": "sphere", "radius": 1}, "material": {"type": "dielectric", "ior": 1.5}},
 "bake": {"lights": {"level": 1}, "fresnel": false, "symmetry": "none", "volume": {"type": "wavefront", "rays": 256}}})";

// The issue's goal: the glass ball's between-sample figures (rel. L1 against the exact closed form
// at 2.0 and 1.3 behind, README "Wavefront light samples") no worse by more than 0.01 points with
// the compact encoding's default precision, at a fifth of the bytes or fewer (measured: 8 %;
// 0.0465 % / 0.1307 % half, 0.047 % / 0.132 % compact).
TEST_F(Compact, GlassBallBetweenSamplesUnchanged) {
  bake(withEncoding(kBallScene, "half"), path("half.caustic"));
  bake(withEncoding(kBallScene, "compact"), path("compact.caustic"));
  const double half_bytes = runJson("info " + path("half.caustic")).value("bytes_per_sample", 0.0);
  const double compact_bytes = runJson("info " + path("compact.caustic")).value("bytes_per_sample", 1e12);
  std::printf("bytes a sample: half %.0f, compact %.0f (%.3f)\n", half_bytes, compact_bytes, compact_bytes / half_bytes);
  EXPECT_LT(compact_bytes, 0.2 * half_bytes);
  const std::string truth_scene = write("truth.json", kBallScene);
  const glm::vec3 L = glm::normalize(glm::vec3(0.3030f, 0.5051f, 0.8081f));  // between samples (test_wavefront.cpp)
  for (const float d : {2.0f, 1.3f}) {
    // The plane facing the light, d behind the centre, 0.8 half-width, 64^2 pixels.
    char plane[256];
    std::snprintf(plane, sizeof plane, "--light %.6f,%.6f,%.6f --plane %.6f,%.6f,%.6f,%.6f,%.6f,%.6f --extent 0.8 --res 64", L.x, L.y,
                  L.z, -d * L.x, -d * L.y, -d * L.z, L.x, L.y, L.z);
    ASSERT_EQ(run("reference " + truth_scene + " --closed-form " + plane + " -o " + path("t.exr")).code, 0);
    double err[2];
    for (int k = 0; k < 2; ++k) {
      const std::string asset = path(k == 0 ? "half.caustic" : "compact.caustic");
      ASSERT_EQ(run("render " + asset + " " + plane + " -o " + path("r.exr")).code, 0);
      err[k] = runJson("compare " + path("r.exr") + " " + path("t.exr")).value("rel_l1", 1.0);
    }
    std::printf("d = %.1f: half %.4f %%, compact %.4f %%\n", double(d), 100.0 * err[0], 100.0 * err[1]);
    EXPECT_LE(err[1], err[0] + 1e-4) << "d = " << d;
  }
}

// The prism (several paths, ghosts, traced ghosts) at level 0, M = 64, with derivatives.
std::string prismScene() {
  return R"({"caster": {"mesh": ")" + std::string(CAUSTICA_SAMPLES) + R"(/meshes/prism.obj", "material": {"type": "dielectric", "ior": 1.5}},
      "bake": {"lights": {"level": 0}, "fresnel": false, "volume": {"type": "wavefront", "encoding": "compact", "rays": 64}}})";
}

TEST_F(Compact, SameBytesForAnyThreadCountAndLookupsOfTheHalfEncoding) {
  bake(prismScene(), path("t1.caustic"), "--threads 1");
  bake(prismScene(), path("t2.caustic"), "--threads 2");
  EXPECT_TRUE(slurp(path("t1.caustic")) == slurp(path("t2.caustic")));
  // Between samples (level 0: the light 24 degrees from the nearest), compact and half agree to
  // within what the derivatives' steps move (measured 0.40 %).
  std::string half = prismScene();
  half.replace(half.find("\"compact\""), 9, "\"half\"");
  bake(half, path("half.caustic"));
  const std::string view = "--light 0.2,0.9,0.4 --plane 0,-2,0,0.2,0.9,0.4 --up 0,0,1 --extent 3 --res 64";
  ASSERT_EQ(run("render " + path("t1.caustic") + " " + view + " -o " + path("c.exr")).code, 0);
  ASSERT_EQ(run("render " + path("half.caustic") + " " + view + " -o " + path("h.exr")).code, 0);
  const nlohmann::json c = runJson("compare " + path("c.exr") + " " + path("h.exr"));
  std::printf("prism: compact against half rel. L1 %.4f, energy %.5f\n", c.value("rel_l1", 1.0), c.value("energy_ratio", 0.0));
  EXPECT_LT(c.value("rel_l1", 1.0), 0.006);
  EXPECT_NEAR(c.value("energy_ratio", 0.0), 1.0, 0.002);
}

// `info` splits each sample's bytes by part for both encodings; the compact one stores no tree.
TEST_F(Compact, InfoReportsBytesByPart) {
  std::string half = prismScene();
  half.replace(half.find("\"compact\""), 9, "\"half\"");
  bake(half, path("half.caustic"));
  bake(prismScene(), path("compact.caustic"));
  for (const char* name : {"half.caustic", "compact.caustic"}) {
    const nlohmann::json info = runJson(std::string("info ") + path(name));
    double parts = 0.0;
    for (const char* key : {"bytes_per_sample_rays", "bytes_per_sample_derivatives", "bytes_per_sample_ghosts", "bytes_per_sample_tree"}) {
      ASSERT_TRUE(info.contains(key)) << name << " " << key;
      parts += info.value(key, 0.0);
    }
    // Parts leave out only the alignment padding between a payload's sections (< 16 bytes each,
    // six per sheet) and a sample's share of the file's rounding.
    const double bytes = info.value("bytes_per_sample", 0.0);
    EXPECT_LE(parts, bytes + 1.0) << name;
    EXPECT_GE(parts, bytes - 6 * 16 - 16) << name;
    EXPECT_GT(info.value("bytes_per_sample_derivatives", 0.0), 0.0) << name;
  }
  const nlohmann::json compact = runJson("info " + path("compact.caustic"));
  EXPECT_EQ(compact.value("encoding", ""), "compact_wavefront");
  EXPECT_EQ(compact.value("bytes_per_sample_tree", -1.0), 0.0);
  EXPECT_GT(runJson("info " + path("half.caustic")).value("bytes_per_sample_tree", 0.0), 0.0);
}

// The table of contents' entry of light sample `s`'s payload (SPEC.md "Layout").
std::uint8_t* payloadEntry(std::vector<std::uint8_t>& f, std::uint32_t s) {
  const std::uint64_t toc = caustica::format::loadU64(&f[16]);
  const std::uint32_t count = caustica::format::loadU32(&f[24]);
  for (std::uint32_t k = 0; k < count; ++k) {
    std::uint8_t* e = &f[toc + 32ull * k];
    if (caustica::format::loadU32(e) == caustica::format::fourcc("SMPL") && caustica::format::loadU32(e + 4) == s) return e;
  }
  return nullptr;
}

// The scene keys this encoding adds are refused, with a message and exit code 2, where they do
// not apply.
TEST_F(Compact, SceneRefusesWhatDoesNotApply) {
  const std::string grid = R"({"caster": {"shape": {"type": "sphere", "radius": 1}, "material": {"type": "dielectric", "ior": 1.5}},
      "bake": {"lights": {"level": 0}, "volume": {"type": "grid", "resolution": 8, "encoding": "compact"}}})";
  std::string no_encoding = prismScene(), bad_preset = prismScene(), bad_shift = prismScene();
  no_encoding.replace(no_encoding.find("\"encoding\": \"compact\""), 21, "\"compact_precision\": \"coarse\"");
  bad_preset.replace(bad_preset.find("\"rays\""), 6, "\"compact_precision\": \"fine\", \"rays\"");
  bad_shift.replace(bad_shift.find("\"rays\""), 6, "\"compact_precision\": {\"position_shift\": 16}, \"rays\"");
  const std::pair<std::string, const char*> cases[4] = {{grid, "'compact' is for wavefront volumes"},
                                                        {no_encoding, "needs \"encoding\": \"compact\""},
                                                        {bad_preset, "must be 'exact', 'coarse' or an object"},
                                                        {bad_shift, "must be in [0, 15]"}};
  for (const auto& [scene, message] : cases) {
    const caustica::testing::CliResult r = run("bake " + write("bad.json", scene) + " -o " + path("bad.caustic"));
    EXPECT_EQ(r.code, 2) << scene;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(std::ifstream(path("bad.caustic")).good()) << "no file for a refused scene";
  }
  EXPECT_NE(run("bench decode " + path("none.caustic")).code, 0);
}

// The CRC-32 of that entry recomputed (and the table's), so that a corruption passes the
// checksum and meets the payload's own checks.
void forgeChecksum(std::vector<std::uint8_t>& f, std::uint32_t s) {
  std::uint8_t* e = payloadEntry(f, s);
  const std::uint64_t off = caustica::format::loadU64(e + 8), size = caustica::format::loadU64(e + 16);
  caustica::format::storeU32(e + 24, caustica::format::crc32(&f[off], std::size_t(size)));
  const std::uint64_t toc = caustica::format::loadU64(&f[16]);
  caustica::format::storeU32(&f[28], caustica::format::crc32(&f[toc], 32ull * caustica::format::loadU32(&f[24])));
}

// A flipped byte in a compact sample: with the payload's checksum deferred, the frames that need
// the sample report it corrupted (and blend nothing); up front, the open fails. With the checksum
// forged to match, the sample's own streams (zstd's content checksums, the sizes) refuse it.
TEST_F(Compact, CorruptedSampleIsRefused) {
  bake(prismScene(), path("c.caustic"));
  const std::string file = slurp(path("c.caustic"));
  const std::vector<std::uint8_t> good(file.begin(), file.end());
  caustica::CausticAsset asset;
  ASSERT_TRUE(asset.openMemory(good.data(), good.size()).ok());
  const std::uint32_t s = 0;
  const std::array<float, 3> L = caustica::assetView(asset).lights()[s].direction;
  const glm::vec3 light(L[0], L[1], L[2]);
  EXPECT_FALSE(asset.prepare(light, glm::mat4(1.0f)).corrupted);
  for (const bool forged : {false, true}) {
    std::vector<std::uint8_t> bad = good;
    const std::uint8_t* e = payloadEntry(bad, s);
    bad[caustica::format::loadU64(e + 8) + caustica::format::loadU64(e + 16) / 2] ^= 0x10u;
    if (forged) forgeChecksum(bad, s);
    caustica::CausticAsset deferred;
    caustica::OpenOptions o;
    o.verify = caustica::PayloadVerification::OnFirstUse;
    ASSERT_TRUE(deferred.openMemory(bad.data(), bad.size(), o).ok());
    const caustica::CausticFrame frame = deferred.prepare(light, glm::mat4(1.0f));
    EXPECT_TRUE(frame.corrupted) << "forged " << forged;
    EXPECT_FALSE(deferred.verifySample(s).ok()) << "forged " << forged;
    caustica::CausticAsset upfront;
    const caustica::Status st = upfront.openMemory(bad.data(), bad.size());
    EXPECT_FALSE(st.ok()) << "forged " << forged;
    std::printf("forged %d: %s\n", int(forged), st.message.c_str());
  }
}

}  // namespace
