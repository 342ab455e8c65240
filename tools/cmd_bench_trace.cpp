// caustica bench trace SCENE.json: one JSON line, all measured in this run on the same photons.
//   embree_rays_per_s          plain rtcIntersect1 on the rays the baker traces
//   trace_only_segments_per_s  the baker's tracing and shading, deposition off
//   photon_segments_per_s      the whole bake of one light sample: tracing and deposition
//   cell_updates_per_s         deposition alone, on the recorded segments
//   efficiency                 trace_only_segments_per_s / embree_rays_per_s
// Each figure is the median of --repeats runs (shared machines are noisy).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numeric>
#include <vector>

#include <nlohmann/json.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "caustica/baker/bake_benchmarks.h"
#include "caustica/baker/baker.h"
#include "caustica/baker/error.h"
#include "commands.h"

namespace caustica::cli {
namespace {

template <class F>
double medianSeconds(int repeats, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const auto a = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Read-modify-write bandwidth over a buffer much larger than the caches: the memory traffic a
// scattered deposit could at best sustain.
double memoryReadWriteBytesPerSecond(int threads, int repeats) {
  std::vector<std::int64_t> buffer(std::size_t(64) << 20 >> 3, 1);  // 64 MiB
  tbb::task_arena arena(threads);
  const double s = medianSeconds(repeats, [&] {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, buffer.size(), 1 << 16), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) buffer[i] += 3;
      });
    });
  });
  return 2.0 * double(buffer.size() * sizeof(std::int64_t)) / s;
}

}  // namespace

Run addBenchTrace(CLI::App& app) {
  struct Options {
    std::string scene;
    int threads = 0;
    std::uint64_t photons = 200000;
    int repeats = 5;
    std::uint32_t sample = 0;
  };
  auto o = std::make_shared<Options>();
  app.add_option("scene", o->scene, "scene file (JSON)")->required();
  app.add_option("--threads", o->threads, "worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  app.add_option("--photons", o->photons, "photons traced per run")->check(CLI::Range(std::uint64_t(1000), std::uint64_t(1) << 32));
  app.add_option("--repeats", o->repeats, "runs per figure (the median is reported)")->check(CLI::Range(1, 100));
  app.add_option("--sample", o->sample, "light sample index");
  return [o]() {
    const SceneDesc scene = loadScene(o->scene);
    Baker baker(scene, BakeOptions{o->threads, o->photons});
    if (o->sample >= baker.lights().size()) throw Error("--sample is beyond the scene's light samples");
    const int threads = baker.threads();

    // 1. Record the rays the baker traces and the segments it deposits, once.
    std::vector<RayRecord> rays, segments;
    std::vector<float> lengths;
    const PhotonStats recorded = traceOnly(baker.caster(), baker.plan(), o->sample, o->photons, &rays, &segments, &lengths);

    // 2. Each stage, timed on the same photons.
    std::uint64_t hits = 0;
    const double t_embree = medianSeconds(o->repeats, [&] { hits = baker.caster().scene().intersectRaw(rays, threads); });
    const double t_trace = medianSeconds(o->repeats, [&] { (void)traceOnly(baker.caster(), baker.plan(), o->sample, o->photons, nullptr, nullptr, nullptr); });
    std::vector<std::uint8_t> payload;
    const double t_bake = medianSeconds(o->repeats, [&] {
      BakeSummary summary;
      baker.bakeSamplePayload(o->sample, payload, summary);
    });
    std::uint64_t dep_updates = 0;
    SegmentDeposit deposit(baker.plan());
    const double t_deposit = medianSeconds(o->repeats, [&] { dep_updates = deposit.run(segments, lengths); });
    const double mem_bw = memoryReadWriteBytesPerSecond(threads, o->repeats);

    const double n_rays = double(recorded.rays);
    nlohmann::ordered_json j;
    j["scene"] = o->scene;
    j["threads"] = threads;
    j["photons"] = o->photons;
    j["rays"] = recorded.rays;
    j["rays_hit"] = hits;
    j["deposited_segments"] = recorded.deposited;
    j["embree_rays_per_s"] = n_rays / t_embree;
    j["trace_only_segments_per_s"] = n_rays / t_trace;
    j["photon_segments_per_s"] = n_rays / t_bake;
    j["cell_updates_per_s"] = double(dep_updates) / t_deposit;
    j["efficiency"] = t_embree / t_trace;
    // A cell update reads and writes 6 int64 (48 bytes each way).
    j["deposit_bytes_per_s"] = 96.0 * double(dep_updates) / t_deposit;
    j["memory_rw_bytes_per_s"] = mem_bw;
    j["repeats"] = o->repeats;
    std::printf("%s\n", j.dump().c_str());
    return 0;
  };
}

}  // namespace caustica::cli
