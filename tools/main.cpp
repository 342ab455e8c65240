// caustica: the command line. Bad input gives one line on stderr and exit code 2.
#include <cstdio>
#include <new>
#include <utility>
#include <vector>

#include "caustica/baker/error.h"
#include "commands.h"

int main(int argc, char** argv) {
  using caustica::cli::Run;
  CLI::App app{"Caustica: bake, look up, trace live and measure caustics"};
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, Run>> commands;
  auto add = [&](CLI::App* parent, const char* name, const char* help, Run (*make)(CLI::App&)) {
    CLI::App* sub = parent->add_subcommand(name, help);
    commands.emplace_back(sub, make(*sub));
  };
  add(&app, "bake", "bake a scene's caustic volumes into an asset", caustica::cli::addBake);
  add(&app, "bake-all", "bake what is out of date in a library of assets (here, or as jobs for a batch engine)",
      caustica::cli::addBakeAll);
  add(&app, "stamp", "record an asset as up to date for its inputs (bake-all's emitted jobs)", caustica::cli::addStamp);
  add(&app, "merge", "join the shards of one bake (bake --shard I/N) into its asset", caustica::cli::addMerge);
  add(&app, "info", "print an asset's header (and its mesh report) as one JSON object", caustica::cli::addInfo);
  add(&app, "inspect", "what the baker makes of a mesh file (topology, repairs, normals), one JSON object",
      caustica::cli::addInspect);
  add(&app, "query", "look up receiver points read from stdin ('px py pz nx ny nz' per line)", caustica::cli::addQuery);
  add(&app, "render", "look up the caustic on a receiver square", caustica::cli::addRender);
  add(&app, "reference", "brute-force photon tracing onto a receiver square (ground truth)", caustica::cli::addReference);
  add(&app, "compare", "error of image A against reference B, one JSON line", caustica::cli::addCompare);
  add(&app, "view", "what a player sees: caster, floor, shadow, the caustic and (in a medium) its light shafts; baked, beams or reference",
      caustica::cli::addView);
  add(&app, "live", "the caustic from the ray characteristic equation, this frame (CPU or Vulkan)", caustica::cli::addLive);
  add(&app, "curvature", "mean and Gaussian curvature per vertex from normal rays", caustica::cli::addCurvature);
  add(&app, "export", "write an asset's light samples as OpenVDB grids (and EXR slices)", caustica::cli::addExport);
  add(&app, "plot", "log-log plot of a benchmark CSV (one curve per series)", caustica::cli::addPlot);
  CLI::App* bench = app.add_subcommand("bench", "benchmarks (one JSON line each)");
  bench->require_subcommand(1);
  add(bench, "trace", "tracing and deposition throughput against Embree's raw rays/s", caustica::cli::addBenchTrace);
  add(bench, "lookup", "runtime lookups per second against a plain trilinear fetch", caustica::cli::addBenchLookup);
  add(bench, "decode", "a wavefront sample's first use: the compact decode against a half sample's checks", caustica::cli::addBenchDecode);
  add(bench, "live", "live-mode frames per second per device and ray count", caustica::cli::addBenchLive);
  add(bench, "inscatter", "live volume-caustic frames (beams in a medium) per second per device, M and resolution",
      caustica::cli::addBenchInscatter);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "caustica: error: %s\n", e.what());
    return 2;
  }
  try {
    for (auto& [sub, run] : commands)
      if (sub->parsed()) return run();
  } catch (const caustica::Error& e) {
    // What the command printed first, then the error: the error stays the last line of a log
    // that holds both (bake-all reports a failed task by its last line).
    std::fflush(stdout);
    std::fprintf(stderr, "caustica: error: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fflush(stdout);
    std::fprintf(stderr, "caustica: error: out of memory\n");
    return 2;
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "caustica: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
