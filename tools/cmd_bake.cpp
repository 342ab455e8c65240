// caustica bake SCENE.json -o ASSET.caustic [--threads N] [--photons N] [--quiet] [--reuse OLD] [--resume]
//                [--shard I/N] [--strict] [--import-memory-gib G] [--import-seconds S] [--in-process-import]
// caustica bake MODEL.gltf|.glb -o ASSET.caustic|DIR [--node NAME] [the same options]
// A glTF file without a scene file: each node that is a caster (gltf_scene.h) baked with
// kGltfBakeDefaults (scene.h), which are printed; several casters one asset each, DIR/NAME.caustic.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "caustica/baker/baker.h"
#include "caustica/baker/error.h"
#include "caustica/baker/gltf_scene.h"
#include "caustica/format/asset_reader.h"
#include "caustica/format/volume_kind.h"
#include "bake_settings.h"
#include "commands.h"
#include "progress_bar.h"
#include "scene_options.h"

namespace caustica::cli {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void onInterrupt(int) { g_interrupted = true; }

// Cancels the bake on Ctrl-C / SIGTERM between photon blocks; the light samples finished so far
// stay in ASSET.partial for --resume.
class InterruptibleProgress : public ProgressBar {
 public:
  using ProgressBar::ProgressBar;
  bool progress(std::uint64_t a, std::uint64_t b, std::uint32_t c, std::uint32_t d) override {
    return !g_interrupted && ProgressBar::progress(a, b, c, d);
  }
};

struct BakeCommand {
  std::string scene, output, node;
  int threads = 0;
  std::uint64_t photons = 0;
  bool quiet = false;
  std::string reuse;
  bool no_roulette = false;
  bool resume = false;
  std::string shard;
  SceneOptions scene_options;
};

// One asset: the bake of `scene` into `output`, with what it did printed.
void bakeOne(const SceneDesc& scene, const std::string& output, const BakeCommand& c, const ShardSpec* shard) {
  if (c.photons > 0 && format::volumeHoldsBeams(scene.bake.volume.type))
    throw Error("--photons applies to photon volumes (grid, shells, vdb); a wavefront traces a grid of rays (bake.volume.rays)");
  BakeOptions options{c.threads, c.photons};
  options.roulette = !c.no_roulette;
  options.keep_partial = true;  // a killed or interrupted bake can be resumed
  Baker baker(scene, options);
  std::printf("bake: %s\n", bakeSettingsLine(scene, baker.lights().size(), c.photons).c_str());
  const CasterGeometry& g = baker.caster().geometry();
  if (g.isMesh()) {
    const MeshReport& r = g.report;
    std::printf("mesh: %llu triangles, %llu vertices welded from %llu, %llu pieces, %s; boundary edges %llu, "
                "non-manifold %llu, inconsistent %llu (%llu triangles turned), degenerate %llu, dropped %llu; "
                "normals %s%s\n",
                (unsigned long long)r.triangles, (unsigned long long)r.vertices, (unsigned long long)r.file_vertices,
                (unsigned long long)r.components, r.closed() ? "closed" : "open", (unsigned long long)r.boundary_edges,
                (unsigned long long)r.non_manifold_edges, (unsigned long long)r.inconsistent_edges,
                (unsigned long long)r.flipped_triangles, (unsigned long long)r.degenerate_triangles,
                (unsigned long long)r.dropped_faces, normalsName(r.normals),
                r.normals == NormalsMode::Smooth ? (" (crease " + std::to_string(int(r.crease_deg)) + " deg)").c_str() : "");
    for (const std::string& w : r.importer_warnings) std::printf("mesh importer: %s\n", w.c_str());
    warnAboutMesh(scene.caster.mesh_path, r, scene.caster.material.type);
  }
  if (const PilotResult* pilot = baker.pilot())
    std::printf("radius auto: %.2f r_b (caustic surfaces out to %.2f r_b; %.2f %% of the beams' flux still above "
                "auto_tolerance %.3g beyond it; %zu pilot beams)\n",
                pilot->radius, pilot->focal_radius, 100.0 * pilot->flux_outside, double(scene.bake.volume.auto_tolerance),
                pilot->beams);
  std::signal(SIGINT, onInterrupt);
  std::signal(SIGTERM, onInterrupt);
  const bool beams = format::volumeHoldsBeams(scene.bake.volume.type);  // traced as a grid of rays, not photons
  InterruptibleProgress progress(c.quiet, beams ? "rays" : "photons");
  format::AssetFile old;
  if (!c.reuse.empty()) {
    if (format::Status st = format::AssetFile::open(c.reuse, old, format::PayloadCheck::Deferred); !st.ok()) throw Error("--reuse: " + st.message);
  }
  BakeSummary s;
  try {
    s = baker.bakeToFile(output, &progress, c.reuse.empty() ? nullptr : &old.view(), c.resume, c.shard.empty() ? nullptr : shard);
  } catch (const Error& e) {
    progress.finish();
    if (e.kind() != Error::Kind::Cancelled) throw;
    if (scene.bake.adaptive.on) throw Error("bake interrupted; nothing was written to '" + output + "' (an adaptive bake starts over)");
    throw Error("bake interrupted; nothing was written to '" + output + "'; the light samples finished so far are in '" +
                output + ".partial': run the same command with --resume to continue");
  }
  progress.finish();
  const double photons = double(s.stats.photons);
  if (c.resume) std::printf("resumed: %u of %u light samples were already finished in %s.partial\n", s.resumed, s.samples, output.c_str());
  if (s.reused > 0) std::printf("reused %u of %u light samples from %s\n", s.reused, s.samples, c.reuse.c_str());
  if (s.wave.rays_traced > 0 || beams) {
    std::printf("baked %u light samples x %u^2 rays in %.2f s, %.2f M rays/s\n", s.adaptive.on ? s.adaptive.traced : s.samples,
                scene.bake.volume.rays, s.seconds, double(s.wave.rays_traced) / s.seconds * 1e-6);
  } else {
    std::printf("baked %u light samples x %llu photons (%llu paths, %llu rays) in %.2f s, %.2f M photons/s\n",
                s.adaptive.on ? s.adaptive.traced : s.samples, (unsigned long long)s.photons_per_sample, (unsigned long long)s.stats.photons,
                (unsigned long long)s.stats.rays, s.seconds, photons / s.seconds * 1e-6);
    std::printf("entered the caster: %.2f %% of photons; stopped by max_bounces: %llu, by Russian roulette: %llu; "
                "cell updates: %llu\n",
                100.0 * double(s.stats.entered) / std::max(1.0, photons), (unsigned long long)s.stats.truncated,
                (unsigned long long)s.stats.roulette, (unsigned long long)s.volume.cell_updates);
  }
  if (baker.header().symmetry != format::Symmetry::None)
    std::printf("symmetry: %s, so %u light samples stand for every direction\n",
                baker.header().symmetry == format::Symmetry::Sphere ? "sphere" : "axial", s.samples);
  if (baker.header().volume_type == format::VolumeType::Sparse) {  // a sparse volume's bricks
    const format::AssetHeader& h = baker.header();
    std::printf("vdb: %u^3 voxels of %.4g; over all samples %llu voxels above the prune threshold, bricks of 8^3 by voxel "
                "size x1 / x2 / x4 / x8: %llu / %llu / %llu / %llu\n",
                h.grid_resolution, 2.0 * h.volume_radius / h.grid_resolution, (unsigned long long)s.volume.active_voxels,
                (unsigned long long)s.volume.bricks[0], (unsigned long long)s.volume.bricks[1],
                (unsigned long long)s.volume.bricks[2], (unsigned long long)s.volume.bricks[3]);
  }
  if (s.wave.rays_traced > 0) {
    const WavefrontStats& w = s.wave;
    std::printf("wavefront: %llu rays traced, %llu stored (%.1f a sample) in %llu beams, %llu ghosts; %.2f %% of the light "
                "that reaches all three rays of a triangle leaves on split paths; ghost beams carry %.2f %% of the beams' flux; "
                "%.2f %% of the light leaving the caster is in no beam\n",
                (unsigned long long)w.rays_traced, (unsigned long long)w.rays_stored,
                double(w.rays_stored) / std::max(1u, s.samples - s.reused - s.resumed), (unsigned long long)w.beams,
                (unsigned long long)w.ghosts, 100.0 * w.split_flux / std::max(1e-30, w.beam_flux + w.split_flux),
                100.0 * w.ghost_flux / std::max(1e-30, w.beam_flux + w.ghost_flux),
                100.0 * w.lost_flux / std::max(1e-30, w.beam_flux + w.ghost_flux + w.lost_flux));
    if (w.derivative_rays + w.one_sided + w.underived > 0)
      std::printf("derivatives: %llu central, %llu one-sided, %llu none (the path changes on both sides)\n",
                  (unsigned long long)w.derivative_rays, (unsigned long long)w.one_sided, (unsigned long long)w.underived);
    if (w.signatures_dropped > 0)
      std::printf("warning: %llu rays dropped: more than 65535 path signatures in a sheet\n", (unsigned long long)w.signatures_dropped);
  }
  if (s.adaptive.on) {
    const AdaptiveStats& a = s.adaptive;
    std::printf("adaptive light samples: %u kept of %u traced (tolerance %.3g, probes: two squares facing the light 1.5 and "
                "2.5 r_b behind the centre)\n",
                s.samples, a.traced, double(scene.bake.adaptive.tolerance));
    std::printf("  levels 0-1: %u samples (all)\n", a.samples[0] + (a.samples.size() > 1 ? a.samples[1] : 0u));
    for (std::size_t k = 2; k < a.samples.size(); ++k)
      std::printf("  level %zu: %u samples; %u midpoints tested (median error %.3f), %u faces split, %u more to keep "
                  "neighbours within a level\n",
                  k, a.samples[k], a.tested[k], a.median_error[k], a.split[k], a.balance[k]);
    if (a.budget_reached) std::printf("  the budget of %.1f MB stopped the refinement\n", scene.bake.adaptive.budget_mb);
  }
  if (!c.shard.empty())
    std::printf("shard %s: %u of the bake's %zu light samples\n", c.shard.c_str(), s.samples, baker.lights().size());
  if (const std::uint32_t order = format::harmonicOrder(baker.header()); order > 0)
    std::printf("wrote %s: %.2f MB, spherical harmonics of order %u (%u coefficients a cell) fitted to the %u light samples\n",
                output.c_str(), double(s.bytes) * 1e-6, order, order * order, s.samples);
  else
    std::printf("wrote %s: %.2f MB, %.1f KB per light sample\n", output.c_str(), double(s.bytes) * 1e-6, double(s.bytes) / s.samples * 1e-3);
}

}  // namespace

Run addBake(CLI::App& app) {
  auto o = std::make_shared<BakeCommand>();
  app.add_option("scene", o->scene, "scene file (JSON), or a glTF file (.gltf, .glb) to bake its casters with the defaults")->required();
  app.add_option("-o,--output", o->output, "asset to write (.caustic); for a glTF file of several casters a folder")->required();
  app.add_option("--node", o->node, "glTF file: bake this node only (its name, or #N for node N)");
  app.add_option("--threads", o->threads, "worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  app.add_option("--photons", o->photons, "photons per light sample (overrides the scene; grid, shells and vdb: a wavefront refuses it)")
      ->check(CLI::Range(std::uint64_t(1), std::uint64_t(100000000000ull)));
  app.add_flag("--quiet", o->quiet, "no progress output");
  app.add_flag("--no-roulette", o->no_roulette, "trace negligible paths to the end (to measure what roulette saves)");
  app.add_option("--reuse", o->reuse, "copy the light samples an earlier asset of the same scene already holds");
  app.add_flag("--resume", o->resume, "continue an interrupted bake of the same scene from ASSET.partial (same bytes as one never interrupted)");
  app.add_option("--shard", o->shard,
                 "bake shard I of N (1 <= I <= N): the light samples i with i mod N = I - 1, into a shard file for caustica merge");
  o->scene_options.add(app);
  return [o]() {
    ShardSpec shard;
    if (!o->shard.empty()) {
      unsigned i = 0, n = 0;
      char tail = 0;
      if (std::sscanf(o->shard.c_str(), "%u/%u%c", &i, &n, &tail) != 2 || i < 1 || i > n)
        throw Error("--shard '" + o->shard + "': give I/N with 1 <= I <= N, e.g. 2/8");
      shard = ShardSpec{i - 1, n};
    }
    ShardSpec* shard_arg = o->shard.empty() ? nullptr : &shard;
    if (!isGltfPath(o->scene)) {
      if (!o->node.empty()) throw Error("--node names a node of a glTF file; '" + o->scene + "' is a scene file");
      bakeOne(o->scene_options.load(o->scene), o->output, *o, shard_arg);
      return 0;
    }
    // A glTF file: its casters (or the one --node names), each with the scene-file defaults.
    const GltfScene file = readGltfScene(o->scene);
    std::vector<const GltfNode*> casters;
    if (!o->node.empty()) casters.push_back(&findGltfNode(file, o->node));
    for (const GltfNode& n : file.nodes) {
      const GltfCasterChoice choice = gltfCasterOf(n);
      const bool caster = choice.kind == GltfCasterChoice::Kind::Dielectric || choice.kind == GltfCasterChoice::Kind::Metal;
      if (o->node.empty() && caster) casters.push_back(&n);
      if (o->node.empty() && !caster && n.mesh >= 0)
        std::printf("%s: node '%s' is not baked: %s\n", o->scene.c_str(), gltfNodeLabel(n).c_str(), choice.why.c_str());
    }
    if (casters.empty()) throw Error("'" + o->scene + "' has no caster: no node is solid glass or a smooth metal (caustica inspect lists what each is)");
    const std::vector<std::string> outputs = gltfAssetPaths(o->scene, casters, o->output);
    if (casters.size() > 1 && (shard_arg != nullptr || !o->reuse.empty()))
      throw Error(std::string(shard_arg != nullptr ? "--shard" : "--reuse") + " applies to one asset: give --node");
    for (const std::string& out : outputs) {
      const std::filesystem::path folder = std::filesystem::path(out).parent_path();
      std::error_code ec;
      if (!folder.empty()) std::filesystem::create_directories(folder, ec);
      if (ec) throw Error("cannot make the folder '" + folder.string() + "' for the assets: " + ec.message());
    }
    for (std::size_t k = 0; k < casters.size(); ++k) {
      SceneDesc scene;
      scene.caster = gltfCaster(file, *casters[k]);
      scene.bake = parseBakeSettings(kGltfBakeDefaults);
      o->scene_options.apply(scene.caster);
      std::printf("%s: node '%s' (%s) -> %s\n", o->scene.c_str(), scene.caster.gltf_node.c_str(), gltfCasterOf(*casters[k]).why.c_str(),
                  outputs[k].c_str());
      std::printf("defaults for a glTF file (no scene file): the scene {\"caster\": {\"gltf\": %s, \"node\": %s}, "
                  "\"bake\": %s}; a scene file changes them\n",
                  nlohmann::json(o->scene).dump().c_str(), nlohmann::json(scene.caster.gltf_node).dump().c_str(), kGltfBakeDefaults);
      bakeOne(scene, outputs[k], *o, shard_arg);
    }
    return 0;
  };
}

}  // namespace caustica::cli
