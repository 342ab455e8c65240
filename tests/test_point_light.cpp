// Point lights (issue 12 "Lights that games use"): the runtime's approximation (the direction
// from the caster's bounding centre, inverse-square falloff; CausticAsset::preparePoint) against
// a true point light traced by `caustica reference --light-position`, through the commands a
// user types; and the reference's point source against its directional limit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "support/cli_fixture.h"

namespace {

using caustica::testing::CliResult;

class PointLight : public caustica::testing::CliFixture {
 protected:
  nlohmann::json compare(const std::string& a, const std::string& b) {
    const CliResult r = run("compare " + a + " " + b);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
  }
  // The light at distance d (bounding radii) along L, "X,Y,Z".
  static std::string at(double d) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.7g,%.7g,%.7g", d * kL[0], d * kL[1], d * kL[2]);
    return buf;
  }
  static constexpr double kL[3] = {0.3030, 0.5051, 0.8081};  // unit to 2e-5
  // The receiver square 2.0 behind the centre, facing the light (the ball lens's axis).
  const std::string plane = "--plane -0.606,-1.0102,-1.6162,0.303,0.5051,0.8081 --up 0,0,1 --extent 0.8 --res 32";
};

// The unit glass ball as wavefront samples (M = 128, 42 samples, between samples). The
// approximation's error falls as the light recedes, as O(r_b / d): its rays diverge across the
// caster by up to asin(r_b / d) and its falloff varies over the caster by about 2 r_b / d.
// Measured here (M = 256, 64^2 pixels, 4e6 photons; README "Point and spot lights"): 95 % at
// d = 3, 28 % at 10, 13 % at 20, 5.2 % at 50, 2.6 % at 100 (d x error ~ 2.7 from 10 on).
TEST_F(PointLight, ApproximationErrorFallsAsTheLightRecedes) {
  const std::string scene = write("ball.json", R"({"caster": {"shape": {"type": "sphere", "radius": 1},
    "material": {"type": "dielectric", "ior": 1.5}},
    "bake": {"lights": {"level": 1}, "fresnel": false, "symmetry": "none", "volume": {"type": "wavefront", "rays": 128}}})");
  const std::string asset = path("ball.caustic");
  ASSERT_EQ(run("bake " + scene + " -o " + asset + " --quiet").code, 0);
  double err[3];
  const double distances[3] = {10.0, 30.0, 100.0};
  for (int k = 0; k < 3; ++k) {
    const std::string light = "--light-position " + at(distances[k]) + " " + plane;
    ASSERT_EQ(run("render " + asset + " " + light + " -o " + path("r.exr")).code, 0);
    ASSERT_EQ(run("reference " + scene + " " + light + " --photons 1000000 --quiet -o " + path("t.exr")).code, 0);
    err[k] = compare(path("r.exr"), path("t.exr")).value("rel_l1", 1.0);
    std::printf("point light at %.0f r_b: rel. L1 %.4f (x d = %.2f)\n", distances[k], err[k], err[k] * distances[k]);
  }
  // Monotone, and O(1/d): d x error stays within a factor 2 of itself from 10 to 100 (measured
  // 2.7-2.8). At 100 the error (2.6 % measured) is above the reference's noise (1e6 photons over
  // 32^2 pixels: ~0.5 %), so the bound 5 % is the approximation's, not the noise's.
  EXPECT_GT(err[0], err[1]);
  EXPECT_GT(err[1], err[2]);
  EXPECT_LT(err[2], 0.05);
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(err[k] * distances[k], 1.3) << distances[k];
    EXPECT_LT(err[k] * distances[k], 5.5) << distances[k];
  }
}

// The reference's point source: photons uniform in the cone that subtends the caster, each with
// Omega / N of a unit intensity. Far away it is the directional light of irradiance I / d^2: at
// d = 1000 r_b the point reference's total is the directional one's / d^2 within 1.5 % (both
// 1e6 photons, ~0.5 % noise each at the pixel sums' scale; the beams' angular spread is 1e-3).
TEST_F(PointLight, ReferencePointSourceReachesItsDirectionalLimit) {
  const std::string scene = write("ball.json", R"({"caster": {"shape": {"type": "sphere", "radius": 1},
    "material": {"type": "dielectric", "ior": 1.5}}, "bake": {"fresnel": false}})");
  ASSERT_EQ(run("reference " + scene + " --light-position " + at(1000.0) + " " + plane + " --photons 1000000 --quiet -o " +
                path("point.exr")).code, 0);
  ASSERT_EQ(run("reference " + scene + " --light 0.3030,0.5051,0.8081 " + plane + " --photons 1000000 --quiet -o " +
                path("dir.exr")).code, 0);
  // compare's energy ratio is sum(A) / sum(B): the point image times d^2 against the directional.
  const double ratio = compare(path("point.exr"), path("dir.exr")).value("energy_ratio", 0.0) * 1e6;
  std::printf("point light at 1000 r_b x d^2 against the directional reference: energy %.4f\n", ratio);
  EXPECT_NEAR(ratio, 1.0, 0.015);
  // A light inside the bounding sphere has no direction to approximate: refused, exit 2.
  const CliResult inside = run("reference " + scene + " --light-position 0.2,0,0 " + plane + " --quiet -o " + path("x.exr"));
  EXPECT_EQ(inside.code, 2);
  EXPECT_NE(inside.err.find("inside"), std::string::npos) << inside.err;
  const CliResult both = run("reference " + scene + " --light 0,0,1 --light-position 0,0,5 " + plane + " -o " + path("x.exr"));
  EXPECT_EQ(both.code, 2);
}

// The live mode traces a true point light too (rays from S through the light plane's grid, each
// carrying cos(theta) / |x - S|^2 of a unit intensity): at 5 r_b, where the runtime's approximation
// is ~60 % off, live (CPU and Vulkan) agrees with the reference as closely as at a directional
// light. Measured (M = 512, 64^2 pixels, 4e6 photons): 0.24 %; here M = 256 and 1e6 photons, held
// to 2 % (the reference's noise is ~0.5 %, the ray grid's sampling of the lens about as much).
TEST_F(PointLight, LiveTracesATruePointLight) {
  const std::string scene = write("ball.json", R"({"caster": {"shape": {"type": "sphere", "radius": 1},
    "material": {"type": "dielectric", "ior": 1.5}}, "bake": {"fresnel": false}})");
  const std::string light = "--light-position " + at(5.0) + " " + plane;
  ASSERT_EQ(run("reference " + scene + " " + light + " --photons 1000000 --quiet -o " + path("t.exr")).code, 0);
  for (const char* device : {"cpu", "vulkan"}) {
    const CliResult r = run("live " + scene + " " + light + " --rays 256 --device " + device + " -o " + path("l.exr"));
    if (std::string(device) == "vulkan" && r.code != 0 && r.err.find("vulkan") != std::string::npos) {
      std::printf("NO VULKAN DEVICE: live --device vulkan with a point light NOT TESTED: %s\n", r.err.c_str());
      continue;
    }
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json c = compare(path("l.exr"), path("t.exr"));
    std::printf("live %s, point light at 5 r_b: rel. L1 %.4f, energy %.4f\n", device, c.value("rel_l1", 1.0), c.value("energy_ratio", 0.0));
    EXPECT_LT(c.value("rel_l1", 1.0), 0.02) << device;
    EXPECT_NEAR(c.value("energy_ratio", 0.0), 1.0, 0.01) << device;
  }
  // The vertex splat's characteristic equation starts from a plane wave: refused, not wrong.
  EXPECT_EQ(run("live " + scene + " " + light + " --splat vertex -o " + path("v.exr")).code, 2);
}

}  // namespace
