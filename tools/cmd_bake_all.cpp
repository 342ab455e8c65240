// caustica bake-all LIBRARY [--out DIR] [-j N] [--threads T] [--shards N] [--force] [--dry-run]
//                   [--emit-jobs DIR]
// Bakes what is out of date in a library of assets (asset_library.h), like a build system: here,
// N shard bakes per asset as child processes, at most -j at a time, then their merge; or, with
// --emit-jobs, the same tasks as files for a batch engine (deploy/slurm, deploy/kubernetes).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <thread>

#include <nlohmann/json.hpp>

#include "asset_library.h"
#include "caustica/baker/error.h"
#include "commands.h"
#include "task_pool.h"
#include "text_file.h"

namespace caustica::cli {
namespace fs = std::filesystem;

namespace {

// This program, for the child processes and the emitted job lines.
std::string selfPath() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot find this program's path (/proc/self/exe)");
  return p.string();
}

// One asset's tasks: its N shard bakes (one whole bake when N = 1) and the merge.
struct AssetPlan {
  LibraryEntry entry;
  std::string inputs;
  std::vector<std::vector<std::string>> bakes;  // argv after the program name
  std::vector<std::string> merge;               // empty for N = 1
};

AssetPlan plan(const LibraryEntry& e, std::uint32_t shards, int threads, const std::string& inputs) {
  AssetPlan p{e, inputs, {}, {}};
  // --resume: a bake killed or requeued (a farm's preemption) continues its partial file.
  std::vector<std::string> common{"--quiet", "--resume"};
  if (threads > 0) common.insert(common.end(), {"--threads", std::to_string(threads)});
  if (!e.node.empty()) common.insert(common.end(), {"--node", e.node});
  if (shards <= 1) {
    p.bakes.push_back({"bake", e.scene, "-o", e.output});
  } else {
    p.merge = {"merge"};
    for (std::uint32_t i = 1; i <= shards; ++i) {
      p.bakes.push_back({"bake", e.scene, "--shard", std::to_string(i) + "/" + std::to_string(shards), "-o", shardPath(e.output, i, shards)});
      p.merge.push_back(shardPath(e.output, i, shards));
    }
    p.merge.insert(p.merge.end(), {"-o", e.output, "--stamp", inputs});
  }
  for (auto& b : p.bakes) b.insert(b.end(), common.begin(), common.end());
  return p;
}

// A command line for a shell: each argument quoted.
std::string shellLine(const std::vector<std::string>& args) {
  std::string line;
  for (const std::string& a : args) {
    std::string q = "'";
    for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += (line.empty() ? "" : " ") + q + "'";
  }
  return line;
}

}  // namespace

Run addBakeAll(CLI::App& app) {
  struct Options {
    std::string library, out_dir, emit_jobs;
    int jobs = 0, threads = 0;
    std::uint32_t shards = 1;
    bool force = false, dry_run = false;
  };
  auto o = std::make_shared<Options>();
  app.add_option("library", o->library,
                 "LIBRARY.json ({\"assets\": [{\"scene\", \"output\", \"shards\", \"node\"}]}), a folder of scenes, one scene, "
                 "or a glTF file (each caster)")
      ->required();
  app.add_option("--out", o->out_dir, "a folder or scene: where the assets go (default: beside the scenes)");
  app.add_option("-j,--jobs", o->jobs, "bakes at once (default: one per 2 cores, at least 1)")->check(CLI::Range(1, 4096));
  app.add_option("--threads", o->threads, "threads per bake (default: all cores / jobs)")->check(CLI::Range(1, 1024));
  app.add_option("--shards", o->shards, "shards per asset where the library says none")->check(CLI::Range(1, 100000));
  app.add_flag("--force", o->force, "bake every asset, up to date or not");
  app.add_flag("--dry-run", o->dry_run, "say what is out of date and why; bake nothing");
  app.add_option("--emit-jobs", o->emit_jobs,
                 "write the tasks to this folder instead of running them: bake.tasks (one caustica command line per shard), "
                 "merge.tasks (one per asset) and jobs.json, for a batch engine (deploy/slurm)");
  return [o]() {
    const std::vector<LibraryEntry> library = loadLibrary(o->library, o->out_dir);
    const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
    const int jobs = o->jobs > 0 ? o->jobs : std::max(1, cores / 2);
    const int threads = o->threads > 0 ? o->threads : (o->emit_jobs.empty() ? std::max(1, cores / jobs) : 0);
    // 1. What is out of date.
    std::vector<AssetPlan> plans;
    for (const LibraryEntry& e : library) {
      const std::string inputs = inputsHash(e);
      std::string why;
      if (!o->force && upToDate(e.output, inputs, &why)) {
        std::printf("up to date: %s\n", e.output.c_str());
        continue;
      }
      std::printf("%s: %s (%s)\n", o->dry_run ? "out of date" : "to bake", e.output.c_str(), o->force && why.empty() ? "--force" : why.c_str());
      plans.push_back(plan(e, e.shards > 0 ? e.shards : o->shards, threads, inputs));
    }
    if (o->dry_run || plans.empty()) return 0;
    const std::string self = selfPath();

    // 2a. For a batch engine: the tasks as files.
    if (!o->emit_jobs.empty()) {
      fs::create_directories(o->emit_jobs);
      std::string bake_lines, merge_lines;
      nlohmann::ordered_json j;
      j["tool"] = toolVersion();
      j["program"] = self;
      j["assets"] = nlohmann::ordered_json::array();
      for (const AssetPlan& p : plans) {
        nlohmann::ordered_json a;
        a["scene"] = p.entry.scene;
        if (!p.entry.node.empty()) a["node"] = p.entry.node;
        a["output"] = p.entry.output;
        a["inputs"] = p.inputs;
        a["bake"] = nlohmann::ordered_json::array();
        for (const auto& b : p.bakes) bake_lines += shellLine(b) + "\n", a["bake"].push_back(shellLine(b));
        // A whole bake's merge step only stamps it.
        const std::vector<std::string> last = p.merge.empty() ? std::vector<std::string>{"stamp", p.entry.output, "--inputs", p.inputs} : p.merge;
        merge_lines += shellLine(last) + "\n";
        a["merge"] = shellLine(last);
        j["assets"].push_back(a);
      }
      writeTextFile((fs::path(o->emit_jobs) / "bake.tasks").string(), bake_lines);
      writeTextFile((fs::path(o->emit_jobs) / "merge.tasks").string(), merge_lines);
      writeTextFile((fs::path(o->emit_jobs) / "jobs.json").string(), j.dump(2) + "\n");
      std::printf("wrote %s/{bake.tasks, merge.tasks, jobs.json}: %zu bake tasks, then %zu merge tasks\n", o->emit_jobs.c_str(),
                  std::size_t(std::count(bake_lines.begin(), bake_lines.end(), '\n')), plans.size());
      return 0;
    }

    // 2b. Here: the bakes as child processes, each asset's merge after its shards.
    std::vector<Task> tasks;
    for (const AssetPlan& p : plans) {
      fs::create_directories(fs::path(p.entry.output).parent_path());
      std::vector<std::size_t> shards;
      for (std::size_t k = 0; k < p.bakes.size(); ++k) {
        Task t;
        t.argv = {self};
        t.argv.insert(t.argv.end(), p.bakes[k].begin(), p.bakes[k].end());
        t.log = (p.merge.empty() ? p.entry.output : shardPath(p.entry.output, std::uint32_t(k + 1), std::uint32_t(p.bakes.size()))) + ".log";
        if (p.merge.empty()) t.then = [p] { writeStamp(p.entry.output, p.inputs); };
        shards.push_back(tasks.size());
        tasks.push_back(std::move(t));
      }
      if (!p.merge.empty()) {
        Task m;
        m.argv = {self};
        m.argv.insert(m.argv.end(), p.merge.begin(), p.merge.end());
        m.after = shards;
        m.log = p.entry.output + ".log";
        m.then = [p] {  // the shards are merged: remove them and their logs
          for (std::uint32_t i = 1; i <= p.bakes.size(); ++i) {
            const std::string part = shardPath(p.entry.output, i, std::uint32_t(p.bakes.size()));
            fs::remove(part), fs::remove(part + ".log");
          }
        };
        tasks.push_back(std::move(m));
      }
    }
    const std::size_t failed = runTasks(tasks, jobs, [](const Task& t) {
      if (t.state == Task::State::Done) std::printf("done (%.1f s): %s\n", t.seconds, shellLine({t.argv.begin() + 1, t.argv.end()}).c_str());
      else if (t.state == Task::State::Skipped) std::printf("skipped (a shard failed): %s\n", t.log.c_str());
      else std::printf("FAILED: %s: %s (log: %s)\n", shellLine({t.argv.begin() + 1, t.argv.end()}).c_str(), t.error.c_str(), t.log.c_str());
      std::fflush(stdout);
    });
    if (failed > 0) throw Error(std::to_string(failed) + " of " + std::to_string(tasks.size()) + " bake-all tasks did not succeed (see above)");
    return 0;
  };
}

// caustica stamp ASSET --inputs HASH: records that ASSET is up to date (bake-all's emitted jobs
// after a whole bake; merge --stamp does it after a merge).
Run addStamp(CLI::App& app) {
  struct Options {
    std::string asset, inputs;
  };
  auto o = std::make_shared<Options>();
  app.add_option("asset", o->asset, "the asset just baked")->required();
  app.add_option("--inputs", o->inputs, "the hash of its inputs (bake-all --emit-jobs writes it)")->required();
  return [o]() {
    writeStamp(o->asset, o->inputs);
    return 0;
  };
}

}  // namespace caustica::cli
