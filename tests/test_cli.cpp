// The command line on bad input: one line on stderr naming the problem, exit code 2, no crash
// and no output file. And the happy path: bake, info, byte-identical thread counts.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "caustica/format/asset.h"
#include "support/cli_fixture.h"

namespace {

namespace fs = std::filesystem;

using Result = caustica::testing::CliResult;

class Cli : public caustica::testing::CliFixture {
 protected:
  // A bad scene: exit 2, exactly one line on stderr that contains `needle`, no asset written.
  void expectRejected(const std::string& scene_json, const std::string& needle, const std::string& extra = "") {
    const std::string scene = write("scene.json", scene_json);
    const fs::path asset = dir_ / "out.caustic";
    const Result r = run("bake " + scene + " -o " + asset.string() + " --quiet " + extra);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("caustica: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << "expected '" << needle << "' in: " << r.err;
    EXPECT_FALSE(fs::exists(asset));
    EXPECT_FALSE(fs::exists(asset.string() + ".partial"));
  }

};

const char* kSphere = R"("caster": {"shape": {"type": "sphere", "radius": 1}})";
std::string sphereWith(const std::string& bake) { return std::string("{") + kSphere + ", \"bake\": " + bake + "}"; }

TEST_F(Cli, RejectsBadScenes) {
  expectRejected("{ \"caster\": {", "malformed JSON");
  expectRejected(sphereWith(R"({"photon": 10})"), "unknown key 'bake.photon'");
  expectRejected(R"({"caster": {"mesh": "missing.obj"}})", "not found");
  write("empty.obj", "# no geometry\n");
  expectRejected(R"({"caster": {"mesh": "empty.obj"}})", "empty.obj");
  write("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  expectRejected(R"({"caster": {"mesh": "nan.obj"}})", "nan.obj' is corrupt: vertex 0 of its mesh 0 (as imported) has a non-finite coordinate");
  // One non-finite vertex of a tetrahedron: its three faces were once dropped with a warning and the
  // fourth baked with exit 0. A corrupt file is an error naming the file and the vertex.
  write("nan_tetra.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 nan\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n");
  expectRejected(R"({"caster": {"mesh": "nan_tetra.obj"}})", "nan_tetra.obj' is corrupt: vertex");
  write("lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n");
  expectRejected(R"({"caster": {"mesh": "lines.obj"}})", "lines.obj");
  expectRejected(R"({"caster": {"shape": {"type": "sphere"}, "material": {"type": "dielectric", "ior": -1.5}}})",
                 "ior must be > 0");
  expectRejected(sphereWith(R"({"photons": 0})"), "bake.photons");
  expectRejected(sphereWith(R"({"volume": {"type": "grid", "radius": 0}})"), "bake.volume.radius must be > 0");
  expectRejected(sphereWith(R"({"volume": {"type": "grid", "resolution": 0}})"), "bake.volume.resolution");
  expectRejected(R"({"caster": {"shape": {"type": "sphere", "radius": 0}}})", "caster.shape.radius must be > 0");
  expectRejected(sphereWith(R"({"lights": {"level": 0}, "photons": 100})"), "photons", "--photons 0");
}

TEST_F(Cli, RejectsMissingSceneAndBadAssets) {
  Result r = run("bake " + (dir_ / "nope.json").string() + " -o " + (dir_ / "a.caustic").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cannot open scene file"), std::string::npos);
  write("junk.caustic", "this is not an asset at all, just some text");
  r = run("info " + (dir_ / "junk.caustic").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not a Caustica asset"), std::string::npos);
  r = run("bake");
  EXPECT_EQ(r.code, 2);
}

TEST_F(Cli, BakeInfoAndThreadIndependence) {
  const std::string scene = write("s.json", sphereWith(R"({"lights": {"level": 0}, "photons": 20000, "symmetry": "none",
      "volume": {"type": "grid", "resolution": 16, "radius": 3}, "fresnel": true})"));
  const fs::path a1 = dir_ / "t1.caustic", a2 = dir_ / "t2.caustic";
  Result r = run("bake " + scene + " -o " + a1.string() + " --threads 1 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("12 light samples"), std::string::npos) << r.out;
  for (const char* threads : {"2", "7"}) {
    r = run("bake " + scene + " -o " + a2.string() + " --threads " + threads + " --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(slurp(a1), slurp(a2)) << "--threads 1 and --threads " << threads << " differ";
  }

  r = run("info " + a1.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format_version"], int(caustica::format::kFormatVersion));
  EXPECT_EQ(j["light_samples"], 12);
  EXPECT_EQ(j["geodesic_level"], 0);
  EXPECT_EQ(j["volume_type"], "grid");
  EXPECT_EQ(j["bytes"], fs::file_size(a1));
  EXPECT_EQ(j["bytes_per_sample"], 16 * 16 * 16 * 10);  // half floats: the default encoding
  EXPECT_EQ(j["encoding"], "half_rgb_oct16");

  // Truncated asset: error, no crash.
  const std::string bytes = slurp(a1);
  write("cut.caustic", bytes.substr(0, bytes.size() / 2));
  r = run("info " + (dir_ / "cut.caustic").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;
}

TEST_F(Cli, IncrementalBakeIsByteIdenticalAndRefusesOtherScenes) {
  for (const std::string volume : {R"({"type": "grid", "resolution": 12})", R"({"type": "vdb", "voxel": 0.25})"}) {
  SCOPED_TRACE(volume);
  auto scene = [&](int level, int photons) {
    return write("s" + std::to_string(level) + "_" + std::to_string(photons) + ".json",
                 sphereWith(R"({"lights": {"level": )" + std::to_string(level) + R"(}, "photons": )" +
                            std::to_string(photons) + R"(, "symmetry": "none", "volume": )" + volume + "}"));
  };
  const std::string old = (dir_ / "old.caustic").string(), fresh = (dir_ / "fresh.caustic").string(),
                    reused = (dir_ / "reused.caustic").string();
  ASSERT_EQ(run("bake " + scene(0, 5000) + " -o " + old + " --quiet").code, 0);
  ASSERT_EQ(run("bake " + scene(1, 5000) + " -o " + fresh + " --quiet").code, 0);
  const Result r = run("bake " + scene(1, 5000) + " --reuse " + old + " -o " + reused + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("reused 12 of 42"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(fresh), slurp(reused)) << "a reused bake must equal a bake from scratch";
  // Another photon count changes every sample: refused with a message, nothing written.
  const Result bad = run("bake " + scene(1, 6000) + " --reuse " + old + " -o " + (dir_ / "bad.caustic").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--reuse"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad.caustic"));
  }
}

// Interrupted bakes: killed (SIGKILL) at random moments and resumed until one finishes, the
// result is byte for byte the bake that was never interrupted, and the final name never holds
// a partial file. A graceful Ctrl-C (SIGINT) keeps the finished samples for --resume too.
TEST_F(Cli, KilledBakesResumeToTheSameBytes) {
  const std::string scene = write("resume.json", sphereWith(R"({"lights": {"level": 1}, "photons": 30000, "symmetry": "none",
                                                               "volume": {"type": "grid", "resolution": 20}})"));
  const fs::path whole = dir_ / "whole.caustic", resumed = dir_ / "resumed.caustic";
  // The time of the whole bake, and of its start-up alone (one photon per light sample).
  auto timed = [&](const std::string& args) {
    const auto start = std::chrono::steady_clock::now();
    EXPECT_EQ(run(args).code, 0) << args;
    return int(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  };
  const int whole_ms = timed("bake " + scene + " -o " + whole.string() + " --quiet");
  const int startup_ms = timed("bake " + scene + " --photons 1 -o " + (dir_ / "startup.caustic").string() + " --quiet");
  const int work_ms = std::max(20, whole_ms - startup_ms);
  // Kill delays of start-up plus 5 % to 25 % of the work (about 0.4 s of 0.6 s here; several
  // times that under the sanitizers or on a loaded machine): each run dies mid-bake having added
  // at most a quarter of the work, so several runs are needed (measured 2-12 here).
  // Should that estimate fail, runs from the 100th on get twice the whole time and finish.
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> short_ms(startup_ms + work_ms / 20, startup_ms + work_ms / 4), long_ms(2 * whole_ms, 3 * whole_ms);
  int kills = 0, attempts = 0;
  bool captured = false;
  for (; attempts < 200; ++attempts) {
    const std::string signal = attempts % 4 == 1 ? "INT" : "KILL";  // the second run, and every fourth
    const int delay = attempts < 100 ? short_ms(rng) : long_ms(rng);
    const int status = std::system(("timeout --preserve-status -s " + signal + " " + std::to_string(delay / 1000.0) + " " + CAUSTICA_CLI +
                                    " bake " + scene + " -o " + resumed.string() + " --quiet --resume > /dev/null 2>&1")
                                       .c_str());
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (code == 0) break;
    ++kills;
    // Keep the first partial file a kill leaves, for the refusal below.
    if (!captured && fs::exists(resumed.string() + ".partial") && fs::exists(resumed.string() + ".partial.journal")) {
      fs::copy_file(resumed.string() + ".partial", dir_ / "x.caustic.partial");
      fs::copy_file(resumed.string() + ".partial.journal", dir_ / "x.caustic.partial.journal");
      captured = true;
    }
    // Killed (137), interrupted before the handler was set (130) or after (2, a clean exit):
    EXPECT_TRUE(code == 137 || code == 130 || code == 2) << code;
    // nothing under the final name, or (killed after the rename, while printing) the whole asset.
    if (fs::exists(resumed)) {
      ASSERT_EQ(slurp(resumed), slurp(whole)) << "a partial asset under the final name";
      break;
    }
  }
  ASSERT_LT(attempts, 200) << "the bake never finished";
  std::printf("resume: %d runs killed before one finished\n", kills);
  ASSERT_TRUE(captured) << "the test must interrupt the bake mid-way (no kill left a partial file)";
  EXPECT_EQ(slurp(whole), slurp(resumed));
  EXPECT_FALSE(fs::exists(resumed.string() + ".partial"));
  EXPECT_FALSE(fs::exists(resumed.string() + ".partial.journal"));

  // A partial file of another scene is refused, not continued.
  const std::string other = write("other.json", sphereWith(R"({"lights": {"level": 1}, "photons": 30001, "symmetry": "none",
                                                              "volume": {"type": "grid", "resolution": 20}})"));
  const Result r = run("bake " + other + " -o " + (dir_ / "x.caustic").string() + " --quiet --resume");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("different bake"), std::string::npos) << r.err;
}

// No NaN or Inf reaches an image or a metric: images holding one are refused by name and
// pixel, and nothing is written.
TEST_F(Cli, NonFiniteImagesAreRefused) {
  const std::string bad = write("nan.csv", "1,1,1,nan,0,0\n1,1,1,1,1,1\n"), inf = write("inf.csv", "1,1,1,1,1,1\n1,1,1,1,inf,1\n"),
                    good = write("one.csv", "1,1,1,1,1,1\n1,1,1,1,1,1\n");
  for (const std::string& img : {bad, inf}) {
    const Result r = run("compare " + img + " " + good + " -o " + (dir_ / "cmp.png").string());
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.err.find("non-finite value at pixel"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "cmp.png"));
    EXPECT_EQ(run("compare " + good + " " + img).code, 2);
  }
  // A cell that is not wholly a number is refused too (it used to be read as its prefix).
  const Result r = run("compare " + write("junk.csv", "1,1,1,2x,0,0\n1,1,1,1,1,1\n") + " " + good);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not a number: '2x'"), std::string::npos) << r.err;
}

// `plot` draws whatever a CSV holds or says in one line why not: 40 curves (a legend taller than
// the old fixed 600-pixel picture, where OpenImageIO's text rendering aborted: bench/sweep.sh's
// wavefront rows), points a log axis cannot show (0, negative, inf, text) skipped, and a CSV
// with nothing to draw or without the column refused with exit 2 and no picture.
// `bench lookup --live SCENE` times a wavefront asset's light map against the scene's live frame
// in the same run (both keys and their ratio present and positive); on another kind, which has no
// light map of beams, it is refused with one line and exit 2 instead of being ignored.
TEST_F(Cli, BenchLookupLiveIsForWavefrontAssets) {
  const std::string scene = write("ball.json", sphereWith(R"({"lights": {"level": 0}, "fresnel": false, "symmetry": "none",
      "volume": {"type": "wavefront", "rays": 32}})"));
  const std::string grid_scene = write("grid.json", sphereWith(R"({"lights": {"level": 0}, "photons": 20000, "volume": {"type": "grid", "resolution": 16}})"));
  const std::string wave = (dir_ / "w.caustic").string(), grid = (dir_ / "g.caustic").string();
  ASSERT_EQ(run("bake " + scene + " -o " + wave + " --quiet").code, 0);
  ASSERT_EQ(run("bake " + grid_scene + " -o " + grid + " --quiet").code, 0);
  const Result r = run("bench lookup " + wave + " --points 1000 --repeats 1 --live " + scene);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"light_map_ms", "light_map_fresh_ms", "live_frame_ms", "light_map_vs_live", "index_rotated_per_s"})
    EXPECT_GT(j.value(key, 0.0), 0.0) << key << " in " << r.out;
  const Result refused = run("bench lookup " + grid + " --points 1000 --repeats 1 --live " + grid_scene);
  EXPECT_EQ(refused.code, 2) << refused.err;
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
  EXPECT_NE(refused.err.find("--live times a wavefront asset's light map"), std::string::npos) << refused.err;
  EXPECT_TRUE(refused.out.empty()) << refused.out;
}

TEST_F(Cli, PlotDrawsAnyCsvOrSaysWhyNot) {
  std::string csv = "scene,variant,bytes,rel_l1\n";
  for (int s = 0; s < 40; ++s)
    for (int k = 1; k <= 3; ++k)
      csv += "scene" + std::to_string(s) + ",M256-derivatives," + std::to_string(1000 * k * (s + 1)) + "," +
             std::to_string(0.5 / (k + s)) + "\n";
  csv += "odd,zero,0,1\nodd,negative,-5,1\nodd,inf,inf,1\nodd,text,abc,1\n,,100,0.5\n";
  const fs::path png = dir_ / "many.png";
  const Result r = run("plot " + write("many.csv", csv) + " -x bytes -y rel_l1 --series scene variant --title 'forty curves' -o " +
                       png.string());
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(png));
  const std::string bytes = slurp(png);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_FALSE(fs::exists(png.string() + ".partial.png"));
  for (const auto& [body, needle] : {std::pair<std::string, std::string>{"scene,variant,bytes,rel_l1\na,b,0,0\n", "no positive points"},
                                     {"scene,variant,size,rel_l1\na,b,1,1\n", "no column 'bytes'"}}) {
    const fs::path out = dir_ / "none.png";
    const Result bad = run("plot " + write("bad.csv", body) + " -x bytes -y rel_l1 --series scene variant -o " + out.string());
    EXPECT_EQ(bad.code, 2) << bad.err;
    EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
    EXPECT_NE(bad.err.find(needle), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

// Meshes nobody here made (Debian's assimp-testmodels): every file of assimp's own invalid
// models ends with exit 2 and one line naming it, or bakes where it is in fact a valid mesh
// (malformed2.obj: a box missing a face, baked with a warning). The importer's own deadline
// (caster.import.seconds, 10 s here) turns a hang into such an error; timing is no test's business.
TEST_F(Cli, EveryInvalidAssimpModelEndsQuicklyWithAnError) {
  const fs::path invalid = "/usr/share/assimp/models/invalid";
  if (!fs::is_directory(invalid)) GTEST_SKIP() << "assimp-testmodels NOT INSTALLED (./run.sh installs it)";
  int files = 0, baked = 0;
  for (const auto& e : fs::directory_iterator(invalid)) {
    ++files;
    const std::string scene =
        write("s.json", R"({"caster": {"mesh": ")" + e.path().string() +
                            R"(", "import": {"seconds": 10}}, "bake": {"lights": {"level": 0}, "photons": 2000, "volume": {"type": "grid", "resolution": 8}}})");
    const Result r = run("bake " + scene + " -o " + (dir_ / "x.caustic").string() + " --quiet");
    if (r.code == 0) {
      ++baked;
      EXPECT_EQ(e.path().filename(), "malformed2.obj") << "baked: " << e.path();
      EXPECT_NE(r.err.find("boundary edges"), std::string::npos) << r.err;  // the missing face is reported
      fs::remove(dir_ / "x.caustic");
      continue;
    }
    EXPECT_EQ(r.code, 2) << e.path() << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(e.path().filename().string()), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "x.caustic")) << e.path();
  }
  EXPECT_GE(files, 15);
  EXPECT_EQ(baked, 1);
}

// Open, non-manifold and broken meshes are reported: in the bake summary, in `info`, by
// `inspect`; a warning for an open dielectric; --strict (or caster.mesh_check) an error.
TEST_F(Cli, MeshProblemsAreReportedAndStrictRefusesThem) {
  const fs::path hole = "/usr/share/assimp/models/STL/sphereWithHole.stl";
  if (!fs::exists(hole)) GTEST_SKIP() << "assimp-testmodels NOT INSTALLED (./run.sh installs it)";
  // inspect: one JSON object.
  Result r = run("inspect " + hole.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["closed"], false);
  EXPECT_GT(j["boundary_edges"].get<int>(), 0);
  EXPECT_EQ(j["file_normals"], "per_face");  // STL: one normal per facet
  EXPECT_EQ(j["normals"], "smooth");         // so the default smooths it
  EXPECT_EQ(j["problems"].size(), 1u);
  EXPECT_EQ(run("inspect " + hole.string() + " --strict").code, 2);
  EXPECT_EQ(run("inspect " + hole.string() + " --material metal --strict").code, 0);  // a metal may be open
  // bake: the summary and a warning; the asset carries the report for `info`.
  const std::string scene = write("hole.json", R"({"caster": {"mesh": ")" + hole.string() +
                                                   R"("}, "bake": {"lights": {"level": 0}, "photons": 2000, "volume": {"type": "grid", "resolution": 8}}})");
  const fs::path asset = dir_ / "hole.caustic";
  r = run("bake " + scene + " -o " + asset.string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("mesh: 285 triangles"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", open;"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("caustica: warning: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("refraction inside/outside is ambiguous"), std::string::npos) << r.err;
  r = run("info " + asset.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto info = nlohmann::json::parse(r.out);
  EXPECT_EQ(info["mesh"]["boundary_edges"], j["boundary_edges"]);
  EXPECT_EQ(info["mesh"]["normals"], "smooth");
  // --strict: exit 2, one line, no asset.
  expectRejected(slurp(scene), "fails caster.mesh_check \"strict\"", "--strict");
  // A glTF with indices out of range: assimp drops those faces; its warning reaches the summary.
  const fs::path gltf = "/usr/share/assimp/models/glTF2/IndexOutOfRange/IndexOutOfRange.gltf";
  r = run("bake " + write("oor.json", R"({"caster": {"mesh": ")" + gltf.string() +
                                           R"("}, "bake": {"lights": {"level": 0}, "photons": 2000, "volume": {"type": "grid", "resolution": 8}}})") +
          " -o " + (dir_ / "oor.caustic").string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("mesh importer: Some faces had out-of-range indices"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("boundary edges"), std::string::npos) << r.err;
}

}  // namespace
