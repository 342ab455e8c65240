// Sharded bakes (docs/DESIGN.md "Sharded bakes"): `bake --shard I/N` then `merge` gives the bytes
// of the bake done at once, for every volume type and encoding, any shard order and thread count;
// missing, duplicate, foreign and corrupt shards are one-line errors naming the shard, with no
// output; the runtime refuses a shard; an interrupted shard resumes.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/cli_fixture.h"

namespace caustica {
namespace {

namespace fs = std::filesystem;

class Shards : public testing::CliFixture {
 protected:
  // The scene of one volume: a sphere, or the prism mesh (its MESH record travels too).
  std::string scene(const std::string& name, const std::string& caster, const std::string& volume, const std::string& extra = "") {
    return write(name + ".json", "{\"caster\": " + caster + ", \"bake\": {\"lights\": {\"level\": 0}, \"photons\": 4000, \"seed\": 3, "
                                 "\"symmetry\": \"none\", \"fresnel\": false, \"volume\": " + volume + extra + "}}");
  }
  static std::string sphere() { return R"({"shape": {"type": "sphere", "radius": 1.0}, "material": {"type": "dielectric", "ior": 1.5}})"; }
  static std::string prism() {
    return std::string(R"({"mesh": ")") + CAUSTICA_SAMPLES + R"(/meshes/prism.obj", "material": {"type": "dielectric", "ior": 1.5}})";
  }
  // bake --shard i/n for i = 1..n; returns the shard files.
  std::vector<std::string> shards(const std::string& scene_file, int n, const std::string& stem) {
    std::vector<std::string> out;
    for (int i = 1; i <= n; ++i) {
      out.push_back(path(stem + "_" + std::to_string(i) + ".part"));
      const testing::CliResult r = run("bake " + scene_file + " --shard " + std::to_string(i) + "/" + std::to_string(n) + " -o " + out.back() +
                                       " --quiet" + (i == 2 ? " --threads 1" : ""));
      EXPECT_EQ(r.code, 0) << r.err;
    }
    return out;
  }
};

TEST_F(Shards, MergeGivesTheBytesOfTheWholeBake) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"grid_half", scene("grid_half", sphere(), R"({"type": "grid", "resolution": 16, "radius": 3.0, "encoding": "half"})")},
      {"grid_float_prism", scene("grid_float_prism", prism(), R"({"type": "grid", "resolution": 12, "radius": 3.0, "encoding": "float"})")},
      {"shells_rgb9e5", scene("shells_rgb9e5", sphere(), R"({"type": "shells", "shells": 6, "level": 2, "radius": 3.0, "encoding": "rgb9e5"})")},
      {"vdb", scene("vdb", sphere(), R"({"type": "vdb", "voxel": 0.1, "radius": 2.0})")},
      {"fluence", scene("fluence", sphere(), R"({"type": "grid", "resolution": 12, "radius": 3.0, "fluence": true})")},
      {"wavefront", scene("wavefront", sphere(), R"({"type": "wavefront", "rays": 24, "radius": 4.0})")},
  };
  for (const auto& [name, file] : cases) {
    const std::string whole = path(name + ".caustic"), merged = path(name + "_merged.caustic");
    const testing::CliResult w = run("bake " + file + " -o " + whole + " --quiet");
    ASSERT_EQ(w.code, 0) << name << ": " << w.err;
    std::vector<std::string> parts = shards(file, 5, name);
    // Shards in another order than their numbers.
    const testing::CliResult m = run("merge " + parts[3] + " " + parts[0] + " " + parts[4] + " " + parts[2] + " " + parts[1] + " -o " + merged);
    ASSERT_EQ(m.code, 0) << name << ": " << m.err;
    EXPECT_NE(m.out.find("merged 5 shards, 12 light samples"), std::string::npos) << m.out;
    EXPECT_EQ(slurp(whole), slurp(merged)) << name << ": the merged asset differs from the whole bake";
    // One shard is a container of its own: info reads it, the runtime refuses it.
    const testing::CliResult info = run("info " + parts[1]);
    EXPECT_NE(info.out.find("\"shard\":{\"index\":2,\"count\":5,\"samples_of_the_bake\":12}"), std::string::npos) << info.out;
    const testing::CliResult render = run("render " + parts[1] + " --light 0,0,1 --plane 0,0,-2,0,0,1 --up 0,1,0 --extent 1 --res 8 -o " +
                                          path("x.exr"));
    EXPECT_EQ(render.code, 2);
    EXPECT_NE(render.err.find("join the shards with caustica merge"), std::string::npos) << render.err;
  }
}

TEST_F(Shards, BadShardSetsAreOneLineErrorsNamingTheShard) {
  const std::string file = scene("s", sphere(), R"({"type": "grid", "resolution": 10, "radius": 3.0})");
  const std::vector<std::string> parts = shards(file, 3, "s");
  const std::string out = path("out.caustic");
  auto refused = [&](const std::string& args, const std::string& message) {
    const testing::CliResult r = run("merge " + args + " -o " + out);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(out + ".partial"));
  };
  // Missing and duplicate.
  refused(parts[0] + " " + parts[2], "shard 2/3 is missing");
  refused(parts[0] + " " + parts[1] + " " + parts[1] + " " + parts[2], "are both shard 2/3");
  // Foreign: a shard of another seed's bake.
  const std::string other = scene("other", sphere(), R"({"type": "grid", "resolution": 10, "radius": 3.0})", ", \"seed\": 4");
  ASSERT_EQ(run("bake " + other + " --shard 2/3 -o " + path("other.part") + " --quiet").code, 0);
  refused(parts[0] + " " + path("other.part") + " " + parts[2], "'" + path("other.part") + "' is a shard of another bake");
  // Of the same scene but cut in 4: other settings.
  ASSERT_EQ(run("bake " + file + " --shard 2/4 -o " + path("four.part") + " --quiet").code, 0);
  refused(parts[0] + " " + path("four.part") + " " + parts[2], "'" + path("four.part") + "' was baked with other settings");
  // A whole asset is no shard.
  ASSERT_EQ(run("bake " + file + " -o " + path("whole.caustic") + " --quiet").code, 0);
  refused(parts[0] + " " + path("whole.caustic"), "is not a shard");
  // Corrupt: one byte of a payload flipped (the end of the file holds the last payload's bytes
  // before the table of contents); and cut short.
  std::string bytes = slurp(parts[1]);
  const std::string corrupt = path("corrupt.part"), cut = path("cut.part");
  std::string flipped = bytes;
  flipped[flipped.size() / 2] = char(flipped[flipped.size() / 2] ^ 0x40);
  std::ofstream(corrupt, std::ios::binary) << flipped;
  refused(parts[0] + " " + corrupt + " " + parts[2], "shard '" + corrupt + "'");
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() - 100);
  refused(parts[0] + " " + cut + " " + parts[2], "shard '" + cut + "'");
  // Shard numbers outside 1..N, and more shards than light samples.
  for (const char* bad : {"0/3", "4/3", "x", "1/0"}) {
    const testing::CliResult r = run("bake " + file + " --shard " + std::string(bad) + " -o " + path("bad.part") + " --quiet");
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_NE(r.err.find("--shard"), std::string::npos) << r.err;
  }
  const testing::CliResult r = run("bake " + file + " --shard 13/13 -o " + path("bad.part") + " --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("the bake has 12 light samples, fewer than the shards"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("bad.part")));
}

// A shard killed mid-way resumes (--resume, per shard) to the bytes of one never interrupted.
TEST_F(Shards, AKilledShardResumes) {
  const std::string file = scene("r", sphere(), R"({"type": "grid", "resolution": 16, "radius": 3.0})", ", \"photons\": 60000");
  const std::string clean = path("clean.part"), part = path("resumed.part");
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(run("bake " + file + " --shard 1/2 -o " + clean + " --quiet").code, 0);
  const double whole_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // SIGKILL at a share f of the shard's time, then --resume, until a resumed run found finished
  // samples in the partial file: f bisected, lower when the run finished before the kill, higher
  // when it died before its first sample.
  int resumed = 0, tries = 0;
  double lo = 0.0, hi = 1.5;
  for (; tries < 16 && resumed == 0; ++tries) {
    fs::remove(part);
    const double f = 0.5 * (lo + hi);
    (void)std::system(("timeout -s KILL " + std::to_string(f * whole_s) + " " + CAUSTICA_CLI + " bake " + file + " --shard 1/2 -o " + part +
                       " --quiet > /dev/null 2>&1").c_str());
    if (fs::exists(part)) {  // finished before the kill
      hi = f;
      continue;
    }
    lo = f;
    const testing::CliResult r = run("bake " + file + " --shard 1/2 -o " + part + " --quiet --resume");
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_EQ(slurp(clean), slurp(part));
    if (const std::size_t at = r.out.find("resumed: "); at != std::string::npos) (void)std::sscanf(r.out.c_str() + at, "resumed: %d", &resumed);
  }
  std::printf("shard resume: %d of its 6 samples kept from the killed run (try %d)\n", resumed, tries);
  EXPECT_GT(resumed, 0) << "no kill left a partial shard with finished samples";
}

// bake-all: a library baked here (one asset in 3 shards, one whole; -j 2), byte-identical to single
// bakes; a second run bakes nothing; a changed scene re-bakes that asset alone; --emit-jobs writes
// the same tasks for a batch engine; a bad library is a one-line error.
TEST_F(Shards, BakeAllBakesWhatIsOutOfDate) {
  const std::string a = scene("a", sphere(), R"({"type": "grid", "resolution": 10, "radius": 3.0})");
  const std::string b = scene("b", sphere(), R"({"type": "wavefront", "rays": 16, "radius": 4.0})");
  const std::string lib = write("lib.json", R"({"assets": [{"scene": "a.json", "output": "out/a.caustic", "shards": 3},
                                                           {"scene": "b.json", "output": "out/b.caustic"}]})");
  testing::CliResult r = run("bake-all " + lib + " -j 2");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  ASSERT_EQ(run("bake " + a + " -o " + path("a_whole.caustic") + " --quiet").code, 0);
  ASSERT_EQ(run("bake " + b + " -o " + path("b_whole.caustic") + " --quiet").code, 0);
  EXPECT_EQ(slurp(path("out/a.caustic")), slurp(path("a_whole.caustic")));
  EXPECT_EQ(slurp(path("out/b.caustic")), slurp(path("b_whole.caustic")));
  EXPECT_FALSE(fs::exists(path("out/a.caustic.shard-1-of-3"))) << "merged shards are removed";
  // Nothing to do.
  const auto a_time = fs::last_write_time(path("out/a.caustic"));
  r = run("bake-all " + lib);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("up to date: " + path("out/a.caustic")), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("up to date: " + path("out/b.caustic")), std::string::npos) << r.out;
  EXPECT_EQ(fs::last_write_time(path("out/a.caustic")), a_time);
  // b's scene changes (the same JSON reformatted does not count): b alone is out of date.
  (void)scene("b", sphere(), R"({"type": "wavefront", "rays": 18, "radius": 4.0})");
  r = run("bake-all " + lib + " --dry-run");
  EXPECT_NE(r.out.find("out of date: " + path("out/b.caustic") + " (the scene or its mesh changed)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("up to date: " + path("out/a.caustic")), std::string::npos) << r.out;
  r = run("bake-all " + lib + " --emit-jobs " + path("jobs"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(path("jobs/bake.tasks")), "'bake' '" + b + "' '-o' '" + path("out/b.caustic") + "' '--quiet' '--resume'\n");
  EXPECT_NE(slurp(path("jobs/merge.tasks")).find("'stamp' '" + path("out/b.caustic") + "' '--inputs'"), std::string::npos);
  r = run("bake-all " + lib);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(fs::last_write_time(path("out/a.caustic")), a_time);
  EXPECT_NE(r.out.find("up to date: " + path("out/a.caustic")), std::string::npos) << r.out;
  // A shard that fails (a scene the baker refuses) fails its asset, named; the rest still bakes.
  const std::string bad = write("bad.json", R"({"caster": {"shape": {"type": "sphere", "radius": 1.0}, "material": {"type": "dielectric", "ior": 1.5}},
    "bake": {"lights": {"level": 0}, "volume": {"type": "grid", "resolution": 10}, "photons": 100}})");
  const std::string lib2 = write("lib2.json", R"({"assets": [{"scene": "bad.json", "output": "out/bad.caustic", "shards": 20},
                                                            {"scene": "a.json", "output": "out/a2.caustic"}]})");
  r = run("bake-all " + lib2 + " -j 2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("FAILED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the bake has 1 light samples, fewer than the shards"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(path("out/a2.caustic")));
  EXPECT_FALSE(fs::exists(path("out/bad.caustic")));
  // Bad libraries.
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {R"({"assets": [{"scene": "a.json"}]})", "needs \"scene\" and \"output\""},
           {R"({"assets": [{"scene": "a.json", "output": "x", "shard": 2}]})", "unknown key 'shard'"},
           {R"({"assets": [{"scene": "a.json", "output": "x"}, {"scene": "b.json", "output": "x"}]})", "is named twice"},
           {R"({"assets": [{"scene": "missing.json", "output": "x"}]})", "missing.json"},
           {R"([1, 2])", "expected {\"assets\""}}) {
    r = run("bake-all " + write("badlib.json", text));
    EXPECT_EQ(r.code, 2) << text;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace caustica
