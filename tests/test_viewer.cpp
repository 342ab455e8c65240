// caustica-viewer (samples/viewer), headless under Xvfb as CI runs it: the GPU's per-pixel
// caustica_lookup in a real graphics pipeline against the CPU's `caustica view` of the same frame
// (same camera, floor, shading and light), over the caustic region: the floor in the caster's
// shadow that the ball does not hide, where all the light is the caustic's.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "support/cli_fixture.h"

namespace {

using caustica::testing::CliResult;

// `caustica view`'s camera ray through the centre of pixel (i, j) of a w x h picture, 40 degrees
// vertical field of view, y up (tools/cmd_view.cpp).
glm::vec3 viewRay(const glm::vec3& eye, const glm::vec3& target, int i, int j, int w, int h) {
  const glm::vec3 fwd = glm::normalize(target - eye), right = glm::normalize(glm::cross(fwd, glm::vec3(0, 1, 0)));
  const glm::vec3 up = glm::cross(right, fwd);
  const float tan_half = std::tan(glm::radians(40.0f) * 0.5f);
  const float u = (2.0f * (float(i) + 0.5f) / float(w) - 1.0f) * tan_half * float(w) / float(h);
  const float v = (1.0f - 2.0f * (float(j) + 0.5f) / float(h)) * tan_half;
  return glm::normalize(fwd + u * right + v * up);
}

class Viewer : public caustica::testing::CliFixture {
 protected:
  // A shell command, stdout and stderr captured.
  CliResult shell(const std::string& cmd) {
    const std::string out = path("sh_out.txt"), err = path("sh_err.txt");
    const int status = std::system((cmd + " >" + out + " 2>" + err).c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), slurp(out), slurp(err)};
  }
  // The scene `json` (file `name`.json) baked, then the same frame at `light` from `caustica view`
  // and from the viewer (4 frames under Xvfb): the viewer's JSON line and both pictures, linear,
  // 640 x 480 each.
  struct Frames {
    nlohmann::json times;
    std::vector<float> gpu, cpu;
    int w = 0, h = 0;
  };
  void viewBoth(const std::string& name, const std::string& json, const std::string& light, Frames& f) {
    const std::string scene = write(name + ".json", json), asset = path(name + ".caustic");
    ASSERT_EQ(run("bake " + scene + " -o " + asset + " --quiet").code, 0);
    ASSERT_EQ(run("view " + scene + " " + asset + " --light " + light + " -o " + path(name + "_cpu.png")).code, 0);
    const CliResult v = shell("xvfb-run -a -s '-screen 0 1024x768x24' " + std::string(CAUSTICA_VIEWER) + " " + scene + " " + asset +
                              " --light " + light + " --frames 4 --screenshot " + path(name + "_gpu.png"));
    ASSERT_EQ(v.code, 0) << v.err;
    f.times = nlohmann::json::parse(v.out);
    EXPECT_EQ(f.times.value("frames", 0), 4);
    int w2 = 0, h2 = 0;
    f.gpu = readLinear(path(name + "_gpu.png"), f.w, f.h), f.cpu = readLinear(path(name + "_cpu.png"), w2, h2);
    ASSERT_EQ(f.w, 640);
    ASSERT_EQ(f.h, 480);
    ASSERT_EQ(w2, f.w);
    ASSERT_EQ(h2, f.h);
  }
  // A PNG as linear floats (sRGB decoded), row by row, RGB.
  static std::vector<float> readLinear(const std::string& file, int& w, int& h) {
    auto in = OIIO::ImageInput::open(file);
    if (!in) return {};
    w = in->spec().width, h = in->spec().height;
    std::vector<unsigned char> px(std::size_t(w) * std::size_t(h) * 3);
    in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data());
    std::vector<float> out(px.size());
    for (std::size_t i = 0; i < px.size(); ++i) {
      const float c = float(px[i]) / 255.0f;
      out[i] = c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
    }
    return out;
  }
};

// The viewer against `caustica view` of the same frame over the caustic region of the unit ball
// lit from L (the floor in the ball's shadow that the ball does not hide): rel. L1 of the linear
// pixels, the pixels compared and both peaks.
struct RegionDiff {
  double rel = 0.0, peak_gpu = 0.0, peak_cpu = 0.0;
  int pixels = 0;
};
RegionDiff causticRegionDiff(const std::vector<float>& gpu, const std::vector<float>& cpu, int w, int h, const glm::vec3& light) {
  // `caustica view`'s camera and floor for this caster (tools/cmd_view.cpp): O = 0, r = 1.
  const glm::vec3 eye(2.6f, 2.0f, 3.4f), target(0.0f, -0.35f, 0.0f), L = glm::normalize(light);
  const float floor_y = -1.0f;
  auto hitsBall = [](const glm::vec3& o, const glm::vec3& d) {  // unit sphere at the origin, t > 0
    const float b = glm::dot(o, d), c = glm::dot(o, o) - 1.0f;
    return b * b - c > 0.0f && -b + std::sqrt(b * b - c) > 0.0f;
  };
  RegionDiff r;
  double diff = 0.0, sum = 0.0;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const glm::vec3 d = viewRay(eye, target, i, j, w, h);
      if (d.y >= 0.0f || hitsBall(eye, d)) continue;  // sky, or the ball in front of the floor
      const glm::vec3 q = eye + ((floor_y - eye.y) / d.y) * d;
      if (!hitsBall(q, L)) continue;  // lit directly: not the caustic region
      // Away from the shadow's rim by a pixel or so (the CPU supersamples it, the GPU does not).
      const glm::vec3 side = 0.02f * glm::normalize(glm::cross(L, glm::vec3(0, 1, 0)));
      if (!hitsBall(q + side, L) || !hitsBall(q - side, L)) continue;
      ++r.pixels;
      for (int c = 0; c < 3; ++c) {
        const std::size_t k = 3 * (std::size_t(j) * std::size_t(w) + std::size_t(i)) + std::size_t(c);
        diff += std::fabs(double(gpu[k]) - double(cpu[k]));
        sum += double(cpu[k]);
        r.peak_gpu = std::max(r.peak_gpu, double(gpu[k]));
        r.peak_cpu = std::max(r.peak_cpu, double(cpu[k]));
      }
    }
  r.rel = diff / sum;
  return r;
}

// The unit glass ball lit from behind-left, so that its caustic falls on the floor in front of it,
// in view (grid 48^3, 42 samples, between samples: the rotated blend of three).
TEST_F(Viewer, HeadlessFrameMatchesTheCpuViewInTheCausticRegion) {
  if (shell("command -v xvfb-run").code != 0) GTEST_SKIP() << "NO xvfb-run (Debian: xvfb, xauth): the viewer test NOT RUN";
  Frames f;
  viewBoth("ball", R"({"caster": {"shape": {"type": "sphere", "radius": 1},
    "material": {"type": "dielectric", "ior": 1.5}},
    "bake": {"lights": {"level": 1}, "fresnel": false, "symmetry": "none", "photons": 200000,
             "volume": {"type": "grid", "resolution": 48, "radius": 3.0}}})",
           "-0.5,0.55,-0.7", f);
  if (HasFatalFailure()) return;
  EXPECT_GT(f.times.value("median_lookup_ms", 0.0), 0.0);
  std::printf("viewer on %s: %.1f ms a frame, %.1f ms of it the receivers' lookups (median of 4, 640 x 480)\n",
              f.times.value("device", "").c_str(), f.times.value("median_frame_ms", 0.0), f.times.value("median_lookup_ms", 0.0));
  const RegionDiff r = causticRegionDiff(f.gpu, f.cpu, f.w, f.h, glm::vec3(-0.5f, 0.55f, -0.7f));
  std::printf("caustic region: %d pixels, rel. L1 %.4f, peak GPU %.3f CPU %.3f (linear)\n", r.pixels, r.rel, r.peak_gpu, r.peak_cpu);
  EXPECT_GT(r.pixels, 5000);
  // Tolerance: the same lookup data and shading formula; what differs is the CPU's 2 x 2
  // supersampling of the checker's edges against one GPU sample per pixel, the hardware filter's
  // rounding and 8-bit sRGB quantisation (~0.4 % a pixel): measured 0.49 %, held to 2 %. A wrong
  // frame map, a mirrored light or a missing normal rule is off by tens of per cent.
  EXPECT_LT(r.rel, 0.02);
  // The region holds the caustic (the ambient floor alone is below 0.1), on both sides; its
  // peak saturates the 8-bit picture, so it is not compared.
  EXPECT_GT(r.peak_cpu, 0.5);
  EXPECT_GT(r.peak_gpu, 0.5);
}

// A wavefront asset of the same ball: the viewer draws it through the frame's light map of the
// floor (caustica_light_map_*, 512^2 texel means, filtered bilinearly), `caustica view` through
// its own per-pixel means; the same region compared.
TEST_F(Viewer, WavefrontLightMapFrameMatchesTheCpuView) {
  if (shell("command -v xvfb-run").code != 0) GTEST_SKIP() << "NO xvfb-run (Debian: xvfb, xauth): the viewer test NOT RUN";
  Frames f;
  viewBoth("ball_wf", R"({"caster": {"shape": {"type": "sphere", "radius": 1},
    "material": {"type": "dielectric", "ior": 1.5}},
    "bake": {"lights": {"level": 1}, "fresnel": false, "symmetry": "none",
             "volume": {"type": "wavefront", "rays": 128, "radius": 3.0, "derivatives": true}}})",
           "-0.5,0.55,-0.7", f);
  if (HasFatalFailure()) return;
  EXPECT_EQ(f.times.value("light_maps", 0), 1);  // the floor: the walls lie beyond the reach (3 r_b)
  EXPECT_EQ(f.times.value("light_map_res", 0), 512);
  EXPECT_GT(f.times.value("median_light_map_ms", 0.0), 0.0);
  std::printf("viewer (wavefront, light maps) on %s: %.1f ms a frame on the device, light map %.1f ms on the CPU (median of 4)\n",
              f.times.value("device", "").c_str(), f.times.value("median_frame_ms", 0.0), f.times.value("median_light_map_ms", 0.0));
  const RegionDiff r = causticRegionDiff(f.gpu, f.cpu, f.w, f.h, glm::vec3(-0.5f, 0.55f, -0.7f));
  std::printf("caustic region: %d pixels, rel. L1 %.4f, peak GPU %.3f CPU %.3f (linear)\n", r.pixels, r.rel, r.peak_gpu, r.peak_cpu);
  EXPECT_GT(r.pixels, 5000);
  // Tolerance: the same beams; the viewer filters 512^2 texel means bilinearly where the CPU takes
  // each pixel's own mean (texels ~0.011 r_b against pixels of 0.01-0.02 r_b here), plus the checker
  // edges and 8-bit quantisation as above: measured 0.68 %, held to 2 %. The light map's square
  // mirrored (its rows read bottom-up) is 84 % off.
  EXPECT_LT(r.rel, 0.02);
  EXPECT_GT(r.peak_cpu, 0.5);
  EXPECT_GT(r.peak_gpu, 0.5);
}

// A mesh caster (the prism, grid volume): its shadow comes from the viewer's shadow map, not the
// exact ray test `caustica view` makes. Over the floor outside the caster's bounding sphere's
// image (lit floor, shadow and caustic; the same asset on both sides), the two pictures agree to
// what a 2048^2 shadow map with a 3 x 3 filter and one sample a pixel resolve: measured 1.35 %,
// held to 2 %; without the shadow map (the floor lit through the caster) it is 3.05 %, so the
// test sees a missing shadow.
TEST_F(Viewer, MeshCasterShadowMatchesTheCpuView) {
  if (shell("command -v xvfb-run").code != 0) GTEST_SKIP() << "NO xvfb-run (Debian: xvfb, xauth): the viewer test NOT RUN";
  const std::string scene = write("prism.json", std::string(R"({"caster": {"mesh": ")") + CAUSTICA_SAMPLES +
                                                    R"(/meshes/prism.obj", "material": {"type": "dielectric", "ior": 1.5}},
    "bake": {"lights": {"level": 0}, "fresnel": false, "symmetry": "none", "photons": 50000,
             "volume": {"type": "grid", "resolution": 32, "radius": 3.0}}})");
  const std::string asset = path("prism.caustic"), light = "-1,1.1,-0.7";
  ASSERT_EQ(run("bake " + scene + " -o " + asset + " --quiet").code, 0);
  const nlohmann::json info = nlohmann::json::parse(run("info " + asset).out);
  const std::vector<float> c = info.value("centre", std::vector<float>{0, 0, 0});
  const glm::vec3 O(c[0], c[1], c[2]);
  const float r = info.value("bounding_radius", 1.0f);
  ASSERT_EQ(run("view " + scene + " " + asset + " --light " + light + " -o " + path("cpu.png")).code, 0);
  const CliResult v = shell("xvfb-run -a -s '-screen 0 1024x768x24' " + std::string(CAUSTICA_VIEWER) + " " + scene + " " + asset +
                            " --light " + light + " --frames 2 --screenshot " + path("gpu.png"));
  ASSERT_EQ(v.code, 0) << v.err;
  int w = 0, h = 0, w2 = 0, h2 = 0;
  const std::vector<float> gpu = readLinear(path("gpu.png"), w, h), cpu = readLinear(path("cpu.png"), w2, h2);
  ASSERT_TRUE(w == w2 && h == h2 && w > 0);
  // The camera of `caustica view`. Floor pixels: rays that miss the caster's bounding sphere and
  // meet the plane y = O.y - r (below the mesh's lowest point, so the real floor is met sooner)
  // in front of the viewer's walls (6 r behind O on -x and -z; `caustica view` has none).
  const glm::vec3 eye = O + r * glm::vec3(2.6f, 2.0f, 3.4f), target = O - glm::vec3(0, 0.35f * r, 0);
  double diff = 0.0, sum = 0.0;
  int pixels = 0;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const glm::vec3 d = viewRay(eye, target, i, j, w, h);
      const glm::vec3 oc = eye - O;
      const float b = glm::dot(oc, d), cc = glm::dot(oc, oc) - 1.1f * 1.1f * r * r;
      if (d.y >= 0.0f || b * b - cc > 0.0f) continue;  // the sky, or the caster's sphere
      const glm::vec3 q = eye + ((O.y - r - eye.y) / d.y) * d;
      if (q.x < O.x - 5.5f * r || q.z < O.z - 5.5f * r) continue;  // the walls' side
      ++pixels;
      for (int k = 0; k < 3; ++k) {
        const std::size_t q = 3 * (std::size_t(j) * std::size_t(w) + std::size_t(i)) + std::size_t(k);
        diff += std::fabs(double(gpu[q]) - double(cpu[q]));
        sum += double(cpu[q]);
      }
    }
  const double rel = diff / sum;
  std::printf("mesh caster: %d floor pixels, rel. L1 %.4f against caustica view\n", pixels, rel);
  EXPECT_GT(pixels, 50000);
  EXPECT_LT(rel, 0.02);
}

// Bad input is an error with exit code 2, as for the command line.
TEST_F(Viewer, RefusesBadInput) {
  const CliResult missing = shell(std::string(CAUSTICA_VIEWER) + " " + path("none.json") + " " + path("none.caustic"));
  EXPECT_EQ(missing.code, 2) << missing.err;
  EXPECT_NE(missing.err.find("error"), std::string::npos);
  const CliResult shot = shell(std::string(CAUSTICA_VIEWER) + " a.json b.caustic --screenshot x.png");
  EXPECT_EQ(shot.code, 2) << shot.err;
  // The light-map options are for wavefront assets: refused for a grid one (before any window),
  // and --lookups with --light-map-res refused as a contradiction.
  const std::string scene = write("tiny.json", R"({"caster": {"shape": {"type": "sphere", "radius": 1}, "material": {"type": "dielectric", "ior": 1.5}},
    "bake": {"lights": {"level": 0}, "fresnel": false, "symmetry": "none", "photons": 20000, "volume": {"type": "grid", "resolution": 8}}})");
  ASSERT_EQ(run("bake " + scene + " -o " + path("tiny.caustic") + " --quiet").code, 0);
  for (const char* option : {" --light-map-res 256", " --lookups"}) {
    const CliResult grid = shell(std::string(CAUSTICA_VIEWER) + " " + scene + " " + path("tiny.caustic") + option);
    EXPECT_EQ(grid.code, 2) << grid.err;
    EXPECT_NE(grid.err.find("is for wavefront assets"), std::string::npos) << grid.err;
  }
  const CliResult both = shell(std::string(CAUSTICA_VIEWER) + " " + scene + " " + path("tiny.caustic") + " --lookups --light-map-res 256");
  EXPECT_EQ(both.code, 2) << both.err;
}

}  // namespace
