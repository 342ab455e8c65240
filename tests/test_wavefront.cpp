// Wavefront light samples (docs/DESIGN.md "Wavefront samples"), against truth:
//  - the exact glass ball (reference --closed-form: exact pixel means of the ball lens) with the
//    light between samples, through the commands and the scene syntax a user types;
//  - point lookups, as a game's shader takes them, average over a pixel to the exact pixel mean
//    that `render` computes from the same beams (a z-test per pixel, Mitsuba style);
//  - energy: with fresnel on, the reflected sheets carry what the photon bake deposits;
//  - invariances: thread count (bytes), pose (a moved and scaled caster moves its caustic);
//  - refusals: what a wavefront cannot hold is an error, not a silent fallback.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "caustica/internal/asset_view.h"
#include "caustica/receiver_plane.h"
#include "caustica/runtime.h"
#include "caustica/wavefront_light_map.h"
#include "support/light_map_steps.h"
#include "support/cli_fixture.h"

namespace {

namespace fs = std::filesystem;

using Result = caustica::testing::CliResult;

// Every value of a CSV file `render` wrote, row by row (each parsed straight to T, as strtof or
// strtod round it).
template <class T>
std::vector<T> csvValues(const std::string& file) {
  std::ifstream csv(file);
  std::vector<T> out;
  for (std::string line; std::getline(csv, line);) {
    std::stringstream ss(line);
    for (std::string v; std::getline(ss, v, ',');) {
      T x{};
      std::istringstream(v) >> x;
      out.push_back(x);
    }
  }
  return out;
}

class Wavefront : public caustica::testing::CliFixture {
 protected:
  nlohmann::json runJson(const std::string& args) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
    return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
  }
  void bake(const std::string& scene_json, const std::string& asset, const std::string& extra = "") {
    const Result r = run("bake " + write("scene.json", scene_json) + " -o " + asset + " --quiet " + extra);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  // The receiver square d behind the centre along the light, facing it: the ball lens's axis.
  static std::string planeBehind(const glm::vec3& L, float d, float extent, int res) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "--light %.7g,%.7g,%.7g --plane %.7g,%.7g,%.7g,%.7g,%.7g,%.7g --up 0,0,1 --extent %g --res %d", L.x,
                  L.y, L.z, -d * L.x, -d * L.y, -d * L.z, L.x, L.y, L.z, extent, res);
    return buf;
  }
  double relL1(const std::string& a, const std::string& b, int block = 1) {
    const nlohmann::json j = runJson("compare " + a + " " + b + (block > 1 ? " --block " + std::to_string(block) : ""));
    return j.value("rel_l1", 1e9);
  }

};

// The issue's scene, word for word: level 1 (42 samples), no symmetry (the blend between three
// samples is exercised), fresnel off (the closed form has no Fresnel loss), M = 256.
const char* kBallScene = R"({"caster": {"shape": {"type": "sphere", "radius": 1}, "material": {"type": "dielectric", "ior": 1.5}},
 "bake": {"lights": {"level": 1}, "fresnel": false, "symmetry": "none", "volume": {"type": "wavefront", "rays": 256}}})";

// A light far from every sample of level 1 (its angles to the nearest three are 9.6-12.4 deg).
const glm::vec3 kBetween = glm::normalize(glm::vec3(0.3030f, 0.5051f, 0.8081f));

// At 2.0 behind the centre (beyond the paraxial focus at 1.5) and at 1.3 (past the marginal rays'
// focus, inside the caustic's cusp, where the irradiance changes fastest) the exact pixel means of
// the rotated blend meet the exact ball lens. Measured here 0.051 % and 0.128 % with the default
// derivatives, 0.047 % and 0.12 % without (README "Wavefront light samples"); the tolerances are
// about four times that, well inside the issue's goals of 0.5 % and 1 %: what is left is the ray
// grid's sampling of the lens (M = 256) and half-float positions, not noise.
TEST_F(Wavefront, GlassBallBetweenSamplesMatchesTheClosedForm) {
  const std::string asset = path("ball.caustic");
  bake(kBallScene, asset);
  const nlohmann::json info = runJson("info " + asset);
  EXPECT_EQ(info.value("volume_type", ""), "wavefront");
  EXPECT_EQ(info.value("rays", 0), 256);
  EXPECT_EQ(info.value("light_samples", 0), 42);
  EXPECT_LE(info.value("bytes_per_sample", 1e12), 3.0 * 1024 * 1024);  // the issue's budget
  const std::string scene = write("truth_scene.json", kBallScene);
  for (const auto& [d, tolerance] : {std::pair<float, double>{2.0f, 0.002}, {1.3f, 0.005}}) {
    const std::string plane = planeBehind(kBetween, d, 0.8f, 64);
    ASSERT_EQ(run("render " + asset + " " + plane + " -o " + path("r.exr")).code, 0);
    ASSERT_EQ(run("reference " + scene + " --closed-form " + plane + " -o " + path("t.exr")).code, 0);
    const nlohmann::json c = runJson("compare " + path("r.exr") + " " + path("t.exr"));
    EXPECT_LT(c.value("rel_l1", 1.0), tolerance) << "d = " << d;
    EXPECT_NEAR(c.value("energy_ratio", 0.0), 1.0, tolerance) << "d = " << d;
    // The per-ray blend (wavefront_blend.h) meets the same tolerance: on the ball every sample's
    // rays agree on the path but near the rim, so almost nothing is cross-faded (1.1 % of the flux
    // measured: the rim's rays that miss or graze in one sample and not in another). Measured
    // 0.060 % and 0.163 %, a little above the cross-fade: the bilinear resampling of each sample's
    // grid smooths the caustic's cusp.
    const Result per_ray = run("render " + asset + " " + plane + " --wave-blend per-ray -o " + path("p.exr"));
    ASSERT_EQ(per_ray.code, 0) << per_ray.err;
    double fell_back = 100.0;
    ASSERT_EQ(std::sscanf(per_ray.err.substr(per_ray.err.find("per-ray blend: ")).c_str(), "per-ray blend: %lf", &fell_back), 1) << per_ray.err;
    EXPECT_LT(fell_back, 5.0) << "d = " << d;
    const nlohmann::json p = runJson("compare " + path("p.exr") + " " + path("t.exr"));
    std::printf("d = %.1f: cross-fade %.4f %%, per-ray %.4f %% (%.1f %% of the flux cross-faded)\n", double(d),
                100.0 * c.value("rel_l1", 1.0), 100.0 * p.value("rel_l1", 1.0), fell_back);
    EXPECT_LT(p.value("rel_l1", 1.0), tolerance) << "per-ray, d = " << d;
    EXPECT_NEAR(p.value("energy_ratio", 0.0), 1.0, tolerance) << "per-ray, d = " << d;
  }
}

// A game takes point lookups; `render` integrates the same lookup exactly over each pixel. Their
// agreement is the runtime's lookup (tree traversal, bounds, ghost beams) against the splat of
// every beam: a bound that culls a beam wrongly shows as a pixel whose point mean falls short.
// Per pixel: N stratified-random points, the mean's standard error from their spread, and
// z = (mean - exact) / se; over the lit pixels |z| > 4 should occur with probability 6e-5 each,
// allowed for 1 % of them (a pixel where a caustic edge leaves only a few points lit has a
// poorly estimated spread), and the mean of z must stay within 4 / sqrt(pixels) of zero.
TEST_F(Wavefront, PointLookupsAverageToTheExactPixelMeans) {
  const std::string asset = path("ball.caustic");
  bake(R"({"caster": {"shape": {"type": "sphere", "radius": 1}, "material": {"type": "dielectric", "ior": 1.5}},
           "bake": {"lights": {"level": 0}, "fresnel": false, "symmetry": "none", "volume": {"type": "wavefront", "rays": 96}}})",
       asset);
  const float d = 1.6f, extent = 0.5f;
  const int res = 16;
  ASSERT_EQ(run("render " + asset + " " + planeBehind(kBetween, d, extent, res) + " -o " + path("exact.csv")).code, 0);
  const std::vector<double> exact = csvValues<double>(path("exact.csv"));
  ASSERT_EQ(exact.size(), std::size_t(3 * res * res));

  caustica::CausticAsset a;
  ASSERT_TRUE(a.openFile(asset).ok());
  const caustica::CausticFrame frame = a.prepare(kBetween, glm::mat4(1.0f));
  ASSERT_TRUE(frame.valid);
  caustica::ReceiverPlane plane;
  ASSERT_TRUE(caustica::ReceiverPlane::make(-d * kBetween, kBetween, glm::vec3(0, 0, 1), extent, res, plane));
  const float pixel = 2.0f * extent / float(res);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  constexpr int kSide = 16;  // 16 x 16 strata, one random point in each
  int lit = 0, outliers = 0;
  double z_sum = 0.0;
  for (int j = 0; j < res; ++j)
    for (int i = 0; i < res; ++i) {
      const double truth = exact[3 * (std::size_t(j) * res + i)];
      double sum = 0.0, sum2 = 0.0;
      for (int s = 0; s < kSide * kSide; ++s) {
        const float x = (float(s % kSide) + u(rng)) / kSide - 0.5f, y = (float(s / kSide) + u(rng)) / kSide - 0.5f;
        const glm::vec3 p = plane.pixelCentre(i, j) + pixel * (x * plane.right + y * plane.up);
        const double v = a.lookup(frame, p, plane.normal).x;
        sum += v, sum2 += v * v;
      }
      const double n = kSide * kSide, mean = sum / n, var = std::max(0.0, sum2 / n - mean * mean) / (n - 1);
      if (truth <= 0.0 && mean <= 0.0) continue;
      ++lit;
      const double se = std::sqrt(var) + 1e-6 * std::max(truth, mean);  // float rounding of the lookups
      const double z = (mean - truth) / se;
      z_sum += z;
      outliers += std::fabs(z) > 4.0;
    }
  ASSERT_GT(lit, 40);  // the caustic covers the plane's middle
  EXPECT_LE(outliers, std::max(1, lit / 100)) << lit << " lit pixels";
  EXPECT_LT(std::fabs(z_sum / lit), 4.0 / std::sqrt(double(lit)));
}

// The runtime's light map (WavefrontLightMap) is what `render` writes (the tool runs its steps on
// TBB's threads): here its steps run in reverse order and from std::threads, and give the file's
// values to the bit; a second frame on the same map (another light: other beams) equals a fresh
// map's, and a third frame of the first light equals the first (its buffers reused, not grown).
TEST_F(Wavefront, LightMapStepsGiveTheSameBitsInAnyOrder) {
  const std::string asset = path("map.caustic");
  bake(R"({"caster": {"shape": {"type": "sphere", "radius": 1}, "material": {"type": "dielectric", "ior": 1.5}},
           "bake": {"lights": {"level": 1}, "fresnel": false, "symmetry": "none", "volume": {"type": "wavefront", "rays": 64}}})",
       asset);
  const float d = 1.6f, extent = 0.6f;
  const int res = 24;
  // The light and plane printed to 9 digits, so that the tool reads back the same floats.
  const glm::vec3 L = kBetween, c = -d * kBetween;
  char receiver[320];
  std::snprintf(receiver, sizeof receiver, "--light %.9g,%.9g,%.9g --plane %.9g,%.9g,%.9g,%.9g,%.9g,%.9g --up 0,0,1 --extent %g --res %d",
                double(L.x), double(L.y), double(L.z), double(c.x), double(c.y), double(c.z), double(L.x), double(L.y), double(L.z),
                double(extent), res);
  ASSERT_EQ(run("render " + asset + " " + receiver + " -o " + path("map.csv")).code, 0);
  const std::vector<float> rendered = csvValues<float>(path("map.csv"));
  ASSERT_EQ(rendered.size(), std::size_t(3 * res * res));

  caustica::CausticAsset a;
  ASSERT_TRUE(a.openFile(asset).ok());
  caustica::ReceiverPlane plane;
  ASSERT_TRUE(caustica::ReceiverPlane::make(c, L, glm::vec3(0, 0, 1), extent, res, plane));
  auto make = [&](caustica::WavefrontLightMap& map, const glm::vec3& light, bool threads) {
    const caustica::CausticFrame frame = a.prepare(light, glm::mat4(1.0f));
    EXPECT_TRUE(map.begin(a, frame, plane));  // the bands `render` uses (the partition is part of the bits)
    EXPECT_EQ(map.sampleSteps(), 3);
    return caustica::testing::lightMapStepsInReverse(map, res, threads);  // every pixel must be written
  };
  caustica::WavefrontLightMap map;
  const std::vector<glm::vec3> first = make(map, kBetween, true);
  ASSERT_FALSE(::testing::Test::HasFailure());
  int lit = 0;
  for (std::size_t i = 0; i < first.size(); ++i) {
    // The CSV prints floats with 9 significant digits: they read back to the same float.
    for (int c = 0; c < 3; ++c) ASSERT_EQ(first[i][c], rendered[3 * i + std::size_t(c)]) << "pixel " << i;
    lit += first[i].x > 0.0f;
  }
  EXPECT_GT(lit, 50);
  const glm::vec3 other = glm::normalize(glm::vec3(0.5f, 0.3f, 0.81f));
  caustica::WavefrontLightMap fresh;
  EXPECT_EQ(make(map, other, false), make(fresh, other, true));
  const std::size_t bytes = map.bytes();  // room for both frames' beams now
  EXPECT_EQ(make(map, kBetween, false), first);
  EXPECT_EQ(map.bytes(), bytes);
}

// Fresnel on: the branches that carry energy are sheets (sheet 0 transmits at every partial event,
// sheet k reflects at the k-th), so a large receiver behind the ball gathers what the photon
// reference does, the forward-going external reflection at grazing incidence included. Measured:
// energy 0.9947 and rel. L1 0.94 % with 2 or 3 sheets; what is short are paths that reflect twice
// or more (T R R T), which no sheet holds. The reference's 4e6 photons leave ~0.05 % of energy noise
// and ~0.8 % of L1 noise over these 32^2 pixels. Tolerances: energy 1 %, L1 2 %. With one sheet the
// external reflection is missing: 0.958 measured, required below 0.975. "radius": 5 so that the
// whole receiver (corners 4.3 from the centre) is within the asset's reach.
TEST_F(Wavefront, FresnelSheetsCarryThePhotonReferenceEnergy) {
  const std::string scene_json = R"({"caster": {"shape": {"type": "sphere", "radius": 1}, "material": {"type": "dielectric", "ior": 1.5}},
      "bake": {"lights": {"level": 0}, "fresnel": true, "symmetry": "none", "volume": {"type": "wavefront", "rays": 128, "radius": 5, "sheets": 3}}})";
  const std::string asset = path("fresnel.caustic");
  bake(scene_json, asset);
  EXPECT_EQ(runJson("info " + asset).value("sheets", 0), 3);
  const std::string scene = write("fresnel.json", scene_json);
  const std::string plane = planeBehind(kBetween, 2.5f, 2.5f, 32);
  ASSERT_EQ(run("render " + asset + " " + plane + " -o " + path("w.exr")).code, 0);
  ASSERT_EQ(run("reference " + scene + " " + plane + " --photons 4000000 -o " + path("p.exr")).code, 0);
  const nlohmann::json c = runJson("compare " + path("w.exr") + " " + path("p.exr"));
  EXPECT_NEAR(c.value("energy_ratio", 0.0), 1.0, 0.01);
  EXPECT_LT(c.value("rel_l1", 1.0), 0.02);
  const std::string one = path("one.caustic");
  bake(std::string(scene_json).replace(scene_json.find("\"sheets\": 3"), 11, "\"sheets\": 1"), one);
  ASSERT_EQ(run("render " + one + " " + plane + " -o " + path("w1.exr")).code, 0);
  const nlohmann::json c1 = runJson("compare " + path("w1.exr") + " " + path("p.exr"));
  EXPECT_LT(c1.value("energy_ratio", 1.0), 0.975);
}

// 1 and 2 threads give the same bytes; a posed caster (moved, turned, scaled) renders the same
// caustic as the light and the receiver moved into its frame.
TEST_F(Wavefront, BytesIndependentOfThreadsAndPoseInvariant) {
  const std::string scene = R"({"caster": {"mesh": ")" + std::string(CAUSTICA_SAMPLES) +
                            R"(/meshes/prism.obj", "material": {"type": "dielectric", "ior": 1.5}},
      "bake": {"lights": {"level": 0}, "fresnel": false, "volume": {"type": "wavefront", "rays": 64, "derivatives": true}}})";
  bake(scene, path("t1.caustic"), "--threads 1");
  bake(scene, path("t2.caustic"), "--threads 2");
  EXPECT_TRUE(slurp(path("t1.caustic")) == slurp(path("t2.caustic")));
  // Pose: translate (1, 2, 3), rotate 90 deg about z, scale 2. In the caster's frame the world
  // light L becomes R^-1 L, the plane's centre R^-1 (c - t) / 2, its extent / 2, and the caustic's
  // E/E0 is unchanged: the two images agree to float rounding.
  const glm::vec3 L = glm::normalize(glm::vec3(0.2f, 0.9f, 0.4f));
  const std::string posed = "--light 0.2,0.9,0.4 --plane 1,-1,3,0.2,0.9,0.4 --up 0,0,1 --extent 4 --res 48 --pose 1,2,3,0,0,90,2";
  // R^-1 for 90 deg about z: (x, y, z) -> (y, -x, z).
  const glm::vec3 Lo(L.y, -L.x, L.z), c = glm::vec3(0.0f, -3.0f, 0.0f) / 2.0f, co(c.y, -c.x, c.z);
  char plain[256];
  std::snprintf(plain, sizeof plain, "--light %.7g,%.7g,%.7g --plane %.7g,%.7g,%.7g,%.7g,%.7g,%.7g --up 0,0,1 --extent 2 --res 48", Lo.x,
                Lo.y, Lo.z, co.x, co.y, co.z, Lo.x, Lo.y, Lo.z);
  ASSERT_EQ(run("render " + path("t1.caustic") + " " + posed + " -o " + path("posed.exr")).code, 0);
  ASSERT_EQ(run("render " + path("t1.caustic") + " " + plain + " -o " + path("plain.csv")).code, 0);
  double energy = 0.0;
  std::ifstream csv(path("plain.csv"));
  for (std::string v; std::getline(csv, v, ',');) energy += std::stod(v);
  EXPECT_GT(energy, 100.0);  // the caustic is on the receiver
  // The posed image's float rounding differs (another transform chain): 1e-3 of rel. L1.
  EXPECT_LT(relL1(path("posed.exr"), path("plain.csv")), 1e-3);
}

// What a wavefront cannot hold is refused with one line, before any work.
TEST_F(Wavefront, RefusesWhatItCannotHold) {
  auto refused = [&](const std::string& scene, const std::string& needle) {
    const Result r = run("bake " + write("bad.json", scene) + " -o " + path("bad.caustic") + " --quiet");
    EXPECT_EQ(r.code, 2) << scene;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << "expected '" << needle << "' in: " << r.err;
    EXPECT_FALSE(fs::exists(path("bad.caustic")));
  };
  const std::string ball = R"("caster": {"shape": {"type": "sphere", "radius": 1}, "material": {"type": "dielectric", "ior": 1.5}})";
  refused("{" + ball + R"(, "bake": {"volume": {"type": "wavefront", "rays": 1}}})", "rays");
  refused("{" + ball + R"(, "bake": {"volume": {"type": "wavefront", "rays": 100000}}})", "rays");
  refused("{" + ball + R"(, "bake": {"volume": {"type": "wavefront", "encoding": "rgb9e5"}}})", "encoding");
  refused("{" + ball + R"(, "bake": {"volume": {"type": "wavefront", "sheets": 9}}})", "sheets");
  refused(R"({"caster": {"shape": {"type": "sphere", "radius": 1}, "material": {"type": "dielectric", "ior": [1.5, 1.52, 1.55]}},
             "bake": {"volume": {"type": "wavefront"}}})",
          "dispersive");
  // export: a wavefront is not a grid; it says so.
  bake("{" + ball + R"(, "bake": {"lights": {"level": 0}, "fresnel": false, "volume": {"type": "wavefront", "rays": 32}}})",
       path("w.caustic"));
  const Result e = run("export " + path("w.caustic") + " -o " + path("w.vdb"));
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.err.find("wavefront"), std::string::npos) << e.err;
  EXPECT_FALSE(fs::exists(path("w.vdb")));
  // The runtime's volume-only entry points on a wavefront asset: no cells, so no step and no
  // fluence (fluenceStep once read the first of its zero shell radii); a frame of another asset
  // gets nothing either.
  caustica::CausticAsset w, other;
  ASSERT_TRUE(w.openFile(path("w.caustic")).ok());
  ASSERT_TRUE(other.openFile(path("w.caustic")).ok());
  const caustica::CausticFrame frame = w.prepare(glm::vec3(0, 0, 1), glm::mat4(1.0f));
  ASSERT_TRUE(frame.valid);
  EXPECT_EQ(w.fluenceStep(frame, glm::vec3(0.0f, 0.0f, -1.5f)), 0.0f);
  caustica::FluenceSample fluence[caustica::CausticFrame::kMaxSamples];
  EXPECT_EQ(w.fluenceAt(frame, glm::vec3(0.0f, 0.0f, -1.5f), fluence), 0);
  EXPECT_EQ(other.fluenceStep(frame, glm::vec3(0.0f, 0.0f, -1.5f)), 0.0f);
}

}  // namespace

namespace {

// The sum over samples of |w_a(s) - w_b(s)| of two frames: how much the blend changes.
double weightChange(const caustica::CausticFrame& a, const caustica::CausticFrame& b) {
  std::vector<std::pair<std::uint32_t, double>> w;
  for (int k = 0; k < a.count; ++k) w.push_back({a.sample[k], a.weight[k]});
  for (int k = 0; k < b.count; ++k) w.push_back({b.sample[k], -double(b.weight[k])});
  std::sort(w.begin(), w.end());
  double change = 0.0;
  for (std::size_t i = 0; i < w.size();) {
    double sum = 0.0;
    std::size_t j = i;
    for (; j < w.size() && w[j].first == w[i].first; ++j) sum += w[j].second;
    change += std::fabs(sum);
    i = j;
  }
  return change;
}

// Adaptive light samples on the prism (its caustic changes fast with the light: every level-1
// midpoint is off by more than 100 %), with a byte budget that stops the refinement half way, so
// that leaves of levels 1-3 meet with midpoints hanging on their edges. The lookup's blend must be
// continuous everywhere: two lights 1e-4 rad apart change the weights by at most about 1e-4 over
// the smallest triangle's angular size (level 3: ~0.15 rad, so ~1e-3); a leaf that ignored a
// finer neighbour's vertex would jump by ~0.5. Tolerance 0.01. At a sample's own direction the
// blend is that sample alone. For a grid volume as for a wavefront: the hierarchy is the
// asset's, not the representation's.
TEST_F(Wavefront, AdaptiveLightSamplesAreContinuousAcrossEveryEdge) {
  for (const char* volume : {R"("type": "wavefront", "rays": 48)", R"("type": "grid", "resolution": 12)"}) {
    const std::string asset = path("adaptive.caustic");
    bake(R"({"caster": {"mesh": ")" + std::string(CAUSTICA_SAMPLES) + R"(/meshes/prism.obj", "material": {"type": "dielectric", "ior": 1.5}},
            "bake": {"lights": {"level": 3, "adaptive": {"tolerance": 0.1, "budget_mb": 2.2}}, "photons": 20000, "fresnel": false,
                     "volume": {)" + volume + "}}}",
         asset);
    const nlohmann::json info = runJson("info " + asset);
    const auto per_level = info["adaptive"]["samples_per_level"].get<std::vector<int>>();
    ASSERT_EQ(per_level.size(), 4u);
    EXPECT_EQ(per_level[0] + per_level[1], 42);                       // level 1 whole
    EXPECT_GT(per_level[2], 0) << volume;                              // refined somewhere ...
    EXPECT_LT(info.value("light_samples", 0), 642) << volume;          // ... not everywhere
    EXPECT_LE(info.value("bytes", 1e12), 2.2e6 + 2e5) << volume;       // the budget (+ neighbours' balance)

    caustica::CausticAsset a;
    ASSERT_TRUE(a.openFile(asset).ok());
    std::mt19937 rng(11);
    std::normal_distribution<float> g;
    double worst = 0.0;
    for (int i = 0; i < 20000; ++i) {
      const glm::vec3 L = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
      const glm::vec3 side = glm::normalize(glm::cross(L, glm::vec3(g(rng), g(rng), g(rng))));
      const caustica::CausticFrame f0 = a.prepare(L, glm::mat4(1.0f)), f1 = a.prepare(glm::normalize(L + 1e-4f * side), glm::mat4(1.0f));
      ASSERT_TRUE(f0.valid && f1.valid);
      worst = std::max(worst, weightChange(f0, f1));
    }
    EXPECT_LT(worst, 0.01) << volume;
    for (std::size_t s = 0; s < a.sampleCount(); s += 7) {
      const auto& d = assetView(a).lights()[s].direction;
      const caustica::CausticFrame f = a.prepare(glm::vec3(d[0], d[1], d[2]), glm::mat4(1.0f));
      ASSERT_TRUE(f.valid);
      double own = 0.0;
      for (int k = 0; k < f.count; ++k) own += f.sample[k] == s ? f.weight[k] : 0.0f;
      EXPECT_NEAR(own, 1.0, 1e-4) << "sample " << s;
    }
  }
}

}  // namespace

namespace {

// Level 1's samples are level 2's first ones: --reuse copies them, to the same bytes as a bake from
// scratch. A sphere-symmetric caster needs one wavefront sample, exact at any light (0.075 %
// measured against the closed form at 1.6 behind; the tolerance 0.3 % leaves room for the ray
// grid's rotation onto another light, which resamples nothing but rounds the half positions).
TEST_F(Wavefront, ReuseGivesTheSameBytesAndSymmetryOneExactSample) {
  auto scene = [](int level) {
    return R"({"caster": {"mesh": ")" + std::string(CAUSTICA_SAMPLES) + R"(/meshes/prism.obj", "material": {"type": "dielectric", "ior": 1.5}},
               "bake": {"lights": {"level": )" + std::to_string(level) + R"(}, "fresnel": true, "volume": {"type": "wavefront", "rays": 32, "derivatives": true}}})";
  };
  bake(scene(1), path("one.caustic"));
  bake(scene(2), path("two.caustic"));
  bake(scene(2), path("two_reused.caustic"), "--reuse " + path("one.caustic"));
  EXPECT_NE(slurp(path("stdout.txt")).find("reused 42 of 162"), std::string::npos);
  EXPECT_TRUE(slurp(path("two.caustic")) == slurp(path("two_reused.caustic")));

  const std::string ball = R"({"caster": {"shape": {"type": "sphere", "radius": 1}, "material": {"type": "dielectric", "ior": 1.5}},
      "bake": {"lights": {"level": 1}, "fresnel": false, "volume": {"type": "wavefront", "rays": 256}}})";
  bake(ball, path("sym.caustic"));
  EXPECT_EQ(runJson("info " + path("sym.caustic")).value("light_samples", 0), 1);
  const std::string plane = planeBehind(kBetween, 1.6f, 0.8f, 64);
  ASSERT_EQ(run("render " + path("sym.caustic") + " " + plane + " -o " + path("s.exr")).code, 0);
  ASSERT_EQ(run("reference " + write("ball.json", ball) + " --closed-form " + plane + " -o " + path("t.exr")).code, 0);
  EXPECT_LT(relL1(path("s.exr"), path("t.exr")), 0.003);
}

}  // namespace
