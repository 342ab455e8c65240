// caustica bench lookup ASSET: single-thread lookups per second, one JSON line, all in one run
// on the same random points inside the volume:
//   dense_trilinear_per_s  a plain trilinear fetch of all channels (value and direction) of one
//                          payload, no light blending, no transform: the baseline
//   rotated_per_s, blend_per_s, nearest_per_s   the runtime's methods (direction normals) through
//                          lookupBatch (grids: eight points at once with AVX2, batch_simd)
//   rotated_scalar_per_s   the rotated lookup one point at a time (lookup()); batch_vs_scalar
//   prepare_us             the median time of prepare() over random light directions
//   light_map_ms           wavefront assets: a frame's exact light map (every beam of its three
//                          samples splatted, lookup_options.h exactWavefrontMeans) on a 256^2
//                          square of half-width 2 r_b facing the light 2 r_b behind the centre,
//                          all threads: what an engine does once a frame instead of point lookups,
//                          its map kept from frame to frame (light_map_fresh_ms: a new map each frame)
//   mesh_light_map_ms      the same square as a UV-mapped mesh of 512 triangles
//                          (wavefront_mesh_light_map.h), all threads, a new map each frame;
//                          mesh_light_map_vs_plane its ratio to light_map_fresh_ms,
//                          mesh_light_map_max_diff its largest texel difference over the peak
// `rotated` fetches three samples, so its physical limit is a third of the baseline. For a
// wavefront asset the points are random points of the volume's ball, and again points where the
// rotated lookup is lit (lit_rotated_per_s: a receiver inside the caustic, the costly case), and
// the baseline fetches a 128^3 grid of float cells.
//   index_*                wavefront assets: the frame's point index (wavefront_point_index.h):
//                          prepare when the light changed (all threads, and one), when nothing
//                          did, lookups at the random and the lit points, beams, bytes, and its
//                          largest difference from the asset's lookup relative to the value
// With --live SCENE (wavefront assets; the scene the asset was baked from): the live frame of that
// scene (CPU, flux splat, the asset's M, bounces and Fresnel) on the light map's receiver and light,
// timed in the same run (live_frame_ms), and light_map_vs_live, the light map's cost in live frames.
// With --gpu (grid, shells and vdb assets): the same points through the runtime's GPU lookup on
// the Vulkan device, GLSL and HLSL (caustica_lookup.glsl / .hlsl; VulkanLive::lookupAsset):
// gpu_glsl_per_s and gpu_hlsl_per_s time the dispatch alone (the upload excluded), and
// gpu_max_abs_diff is their largest difference from the CPU's rotated lookup. For wavefront assets
// it makes the light map on the GPU instead (gpu_light_map_beams_ms: the frame's beams on the
// CPU; gpu_light_map_splat_ms: their exact splat on the device, compute; gpu_light_map_raster_ms:
// the same beams rasterised with exact coverage, graphics pipeline, its draws alone
// gpu_light_map_raster_device_ms, gpu_raster_vs_splat the ratio and gpu_light_map_raster_rel_l1
// its error against the exact CPU map (gpu_light_map_splat_rel_l1 the compute splat's; all zero
// beyond the asset's reach), _rel_l1_splat against the compute splat's; the same with _raster_sampled for 4 samples a pixel and
// _raster_sampled4 for those 4 x 4 supersampled; upload and readback in the wall times).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include <glm/geometric.hpp>
#include <tbb/parallel_for.h>
#include <nlohmann/json.hpp>

#include "caustica/internal/asset_view.h"
#include "caustica/baker/error.h"
#include "caustica/brick_volume.h"
#include "caustica/baker/caster.h"
#include "caustica/live/cpu_tracer.h"
#include "caustica/live/vulkan_live.h"
#include "caustica_runtime.h"
#include "caustica/format/cell_encoding.h"
#include "caustica/octahedral.h"
#include "caustica/receiver_plane.h"
#include "caustica/runtime.h"
#include "caustica/wavefront_mesh_light_map.h"
#include "caustica/wavefront_point_index.h"
#include "commands.h"
#include "lookup_options.h"
#include "receiver_options.h"
#include "scene_options.h"

namespace caustica::cli {
namespace {

template <class F>
double medianRate(int repeats, std::size_t n, F&& f) {
  std::vector<double> rates;
  for (int r = 0; r < repeats; ++r) {
    const auto a = std::chrono::steady_clock::now();
    f();
    rates.push_back(double(n) / std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(rates.begin(), rates.end());
  return rates[rates.size() / 2];
}

// The baseline: trilinear interpolation of RGB and the decoded direction of one dense grid.
glm::vec3 trilinear(const format::Cell* cells, int n, const glm::vec3& v, glm::vec3& dir) {
  const glm::vec3 f0 = glm::floor(v), f = v - f0;
  const int x0 = int(f0.x), y0 = int(f0.y), z0 = int(f0.z);
  glm::vec3 rgb(0.0f);
  dir = glm::vec3(0.0f);
  for (int k = 0; k < 8; ++k) {
    const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
    const float w = (dx ? f.x : 1 - f.x) * (dy ? f.y : 1 - f.y) * (dz ? f.z : 1 - f.z);
    const int x = std::min(x0 + dx, n - 1), y = std::min(y0 + dy, n - 1), z = std::min(z0 + dz, n - 1);
    const format::Cell& c = cells[(std::size_t(z) * n + y) * n + x];
    rgb += w * glm::vec3(c.rgb[0], c.rgb[1], c.rgb[2]);
    dir += w * decodeOctahedral(c.dir[0], c.dir[1]);  // the same decoder as the runtime
  }
  return rgb;
}

}  // namespace

Run addBenchLookup(CLI::App& app) {
  struct Options {
    std::string asset;
    std::size_t points = 1 << 20;
    int repeats = 5;
    std::string light = "0.3,0.5,0.8";
    std::string normal = "direction";
    bool gpu = false;
    std::string live_scene;
  };
  auto o = std::make_shared<Options>();
  app.add_option("asset", o->asset, "asset file (.caustic)")->required();
  app.add_option("--points", o->points, "lookups per run")->check(CLI::Range(std::size_t(1000), std::size_t(1) << 28));
  app.add_option("--repeats", o->repeats, "runs per figure (the median is reported)")->check(CLI::Range(1, 100));
  app.add_option("--light", o->light, "light direction for the runtime methods");
  app.add_option("--normal", o->normal, "receiver normals: direction or cosine")->check(CLI::IsMember({"direction", "cosine"}));
  app.add_flag("--gpu", o->gpu, "also the GPU lookup (Vulkan: GLSL and HLSL) on the same points");
  app.add_option("--live", o->live_scene, "wavefront assets: the asset's scene (JSON), to time its live frame on the light map's receiver");
  return [o]() {
    CausticAsset asset;
    if (Status s = asset.openFile(o->asset); !s.ok()) throw Error(s.message);
    const format::AssetHeader& h = asset.header();
    const glm::vec3 O(h.centre[0], h.centre[1], h.centre[2]);
    const float R = h.volume_radius;
    const bool wavefront = asset.hasBeams();
    if (!o->live_scene.empty() && !wavefront)
      throw Error("--live times a wavefront asset's light map against its scene's live frame; '" + o->asset + "' is a " +
                  volumeTypeName(h.volume_type) + " asset");

    // Random points inside the volume (its cube where it has a cube lattice, else its ball),
    // random unit normals.
    const bool cube = fieldResolution(asset) > 0;
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<glm::vec3> p(o->points), n(o->points), out(o->points);
    for (std::size_t i = 0; i < o->points; ++i) {
      glm::vec3 q;
      do q = glm::vec3(u(rng), u(rng), u(rng));
      while (!cube && glm::dot(q, q) > 1.0f);
      p[i] = O + 0.999f * R * q;
      glm::vec3 d;
      do d = glm::vec3(u(rng), u(rng), u(rng));
      while (glm::dot(d, d) > 1.0f || glm::dot(d, d) < 1e-4f);
      n[i] = glm::normalize(d);
    }

    // Baseline grid: the stored field of sample 0 (fieldVoxel) on the asset's own lattice (a grid's
    // cells, a vdb's finest voxels), or on a dense grid of as many cells (shells); for beams, which
    // store no field, a 128^3 grid of made-up values (the fetch costs the same).
    const std::uint64_t cells = assetView(asset).cellsPerSample();
    const int gn = cube ? fieldResolution(asset) : cells > 0 ? std::max(2, int(std::cbrt(double(cells)))) : 128;
    std::vector<format::Cell> stand_in(std::size_t(gn) * gn * gn);  // decoded to floats
    if (!storesField(asset)) {
      for (std::size_t i = 0; i < stand_in.size(); ++i) stand_in[i] = format::Cell{{float(i % 7), 0.5f, 0.25f}, {32768, 32768}};
    } else {
      std::size_t i = 0;
      for (int z = 0; z < gn; ++z)
        for (int y = 0; y < gn; ++y)
          for (int x = 0; x < gn; ++x, ++i) {
            glm::vec3 rgb, dir;
            fieldVoxel(asset, 0, gn, x, y, z, rgb, dir);
            const glm::u16vec2 e = encodeOctahedral(dir);
            stand_in[i] = format::Cell{{rgb.x, rgb.y, rgb.z}, {e.x, e.y}};
          }
    }
    const format::Cell* grid = stand_in.data();
    std::vector<glm::vec3> v(o->points);
    for (std::size_t i = 0; i < o->points; ++i) v[i] = glm::clamp((p[i] - O + R) / (2.0f * R) * float(gn) - 0.5f, 0.0f, float(gn - 1));
    float guard = 0.0f;  // keeps the loops from being optimised away
    auto dense_run = [&] {
      for (std::size_t i = 0; i < o->points; ++i) {
        glm::vec3 dir;
        const glm::vec3 rgb = trilinear(grid, gn, v[i], dir);
        guard += rgb.x + dir.y;
      }
    };
    const std::vector<float> l = parseNumbers(o->light, 3, "--light");
    CausticFrame frames[3];
    const LookupMethod methods[3] = {LookupMethod::Rotated, LookupMethod::Blend, LookupMethod::Nearest};
    for (int m = 0; m < 3; ++m) {
      LookupOptions opt;
      opt.method = methods[m];
      opt.normal = o->normal == "cosine" ? NormalMode::Cosine : NormalMode::Direction;
      frames[m] = asset.prepare(glm::vec3(l[0], l[1], l[2]), glm::mat4(1.0f), opt);
    }
    // Lit points (wavefront assets): random points kept where the rotated lookup is non-zero.
    std::vector<glm::vec3> lit_p, lit_n;
    if (wavefront) {
      for (std::size_t i = 0; i < o->points && lit_p.size() < o->points / 8; ++i) {
        const glm::vec3 v = asset.lookup(frames[0], p[i], n[i]);
        if (v.x + v.y + v.z > 0.0f) lit_p.push_back(p[i]), lit_n.push_back(n[i]);
      }
    }
    std::vector<glm::vec3> lit_out(lit_p.size());
    // Rounds interleave the measurements, so that a shared machine's drift hits them alike; each
    // figure is the median over the rounds.
    std::vector<double> rates[6];
    for (int r = 0; r < o->repeats; ++r) {
      rates[0].push_back(medianRate(1, o->points, dense_run));
      rates[5].push_back(medianRate(1, o->points, [&] {
        for (std::size_t i = 0; i < o->points; ++i) out[i] = asset.lookup(frames[0], p[i], n[i]);
        guard += out[o->points / 2].x;
      }));
      for (int m = 0; m < 3; ++m)
        rates[m + 1].push_back(medianRate(1, o->points, [&] {
          asset.lookupBatch(frames[m], p.data(), n.data(), out.data(), o->points);
          guard += out[o->points / 2].x;
        }));
      if (!lit_p.empty())
        rates[4].push_back(medianRate(1, lit_p.size(), [&] {
          asset.lookupBatch(frames[0], lit_p.data(), lit_n.data(), lit_out.data(), lit_p.size());
          guard += lit_out[lit_p.size() / 2].x;
        }));
    }
    // prepare(): random unit light directions.
    std::vector<double> prepare_s;
    std::mt19937 lrng(2);
    for (int k = 0; k < 201; ++k) {
      const glm::vec3 L = glm::normalize(glm::vec3(u(lrng), u(lrng), u(lrng)) + glm::vec3(1e-3f));
      const auto a = std::chrono::steady_clock::now();
      const CausticFrame f = asset.prepare(L, glm::mat4(1.0f));
      prepare_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
      guard += f.weight[0];
    }
    auto median = [](std::vector<double> x) {
      std::sort(x.begin(), x.end());
      return x[x.size() / 2];
    };
    // Wavefront assets: the frame's point index (wavefront_point_index.h), built when the light
    // changes (random lights: each rebuilds its three samples), kept when it does not.
    nlohmann::ordered_json index_json;
    if (wavefront) {
      WavefrontPointIndex index;
      std::vector<double> build_s, build_one_s, same_s;
      for (int k = 0; k < 10; ++k) {
        const glm::vec3 L = glm::normalize(glm::vec3(u(lrng), u(lrng), u(lrng)) + glm::vec3(1e-3f));
        const CausticFrame f = asset.prepare(L, glm::mat4(1.0f));
        const auto a = std::chrono::steady_clock::now();
        if (k % 2 == 0) {  // its steps on every thread (TBB), as an engine's job system would
          const int steps = index.begin(asset, f);
          bool ok[WavefrontPointIndex::kMaxSteps];
          std::fill(std::begin(ok), std::end(ok), true);
          tbb::parallel_for(0, std::max(steps, 0), [&](int i) { ok[i] = index.buildStep(i); });
          if (steps < 0 || std::find(std::begin(ok), std::end(ok), false) != std::end(ok) || !index.finish())
            throw Error("cannot index a wavefront frame (out of memory?)");
        } else if (!index.prepare(asset, f)) {  // one thread
          throw Error("cannot index a wavefront frame (out of memory?)");
        }
        (k % 2 == 0 ? build_s : build_one_s).push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
      }
      if (!index.prepare(asset, frames[0])) throw Error("cannot index a wavefront frame (out of memory?)");
      for (int k = 0; k < 101; ++k) {
        const auto a = std::chrono::steady_clock::now();
        const bool same = index.prepare(asset, frames[0]);
        same_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
        guard += same ? 1.0f : 0.0f;
      }
      std::vector<glm::vec3> fast(o->points);
      const double random_rate = medianRate(o->repeats, o->points, [&] {
        for (std::size_t i = 0; i < o->points; ++i) fast[i] = index.lookup(p[i], n[i]);
        guard += fast[o->points / 2].x;
      });
      double lit_rate = 0.0;
      if (!lit_p.empty())
        lit_rate = medianRate(o->repeats, lit_p.size(), [&] {
          for (std::size_t i = 0; i < lit_p.size(); ++i) lit_out[i] = index.lookup(lit_p[i], lit_n[i]);
          guard += lit_out[lit_p.size() / 2].x;
        });
      // Against the asset's own lookups at the same points (`out`: the last scalar round's).
      double worst = 0.0;
      for (std::size_t i = 0; i < o->points; ++i) {
        const glm::vec3 slow = asset.lookup(frames[0], p[i], n[i]);
        const float scale = std::max({slow.x, slow.y, slow.z});
        for (int c = 0; c < 3; ++c)
          if (scale > 0.0f) worst = std::max(worst, double(std::fabs(fast[i][c] - slow[c]) / scale));
      }
      index_json["index_prepare_ms"] = median(build_s) * 1e3;
      index_json["index_prepare_one_thread_ms"] = median(build_one_s) * 1e3;
      index_json["index_prepare_unchanged_us"] = median(same_s) * 1e6;
      index_json["index_rotated_per_s"] = random_rate;
      if (!lit_p.empty()) index_json["index_lit_per_s"] = lit_rate;
      index_json["index_beams"] = index.beamCount();
      index_json["index_bytes"] = index.bytes();
      index_json["index_max_rel_diff"] = worst;
    }
    const double dense = median(rates[0]), rotated = median(rates[1]), blend = median(rates[2]), nearest = median(rates[3]);
    const double rotated_scalar = median(rates[5]);

    nlohmann::ordered_json j;
    j["asset"] = o->asset;
    j["volume_type"] = volumeTypeName(h.volume_type);
    j["points"] = o->points;
    j["normal"] = o->normal;
    j["dense_trilinear_per_s"] = dense;
    j["rotated_per_s"] = rotated;
    j["blend_per_s"] = blend;
    j["nearest_per_s"] = nearest;
    j["rotated_vs_dense"] = rotated / dense;
    j["rotated_scalar_per_s"] = rotated_scalar;
    j["rotated_scalar_vs_dense"] = rotated_scalar / dense;
    j["batch_vs_scalar"] = rotated / rotated_scalar;
    j["batch_simd"] = hasBatchPath(asset) && CausticAsset::lookupBatchIsSimd();
    if (!lit_p.empty()) j["lit_points"] = lit_p.size(), j["lit_rotated_per_s"] = median(rates[4]);
    j["prepare_us"] = median(prepare_s) * 1e6;
    for (const auto& [key, value] : index_json.items()) j[key] = value;
    if (wavefront) {
      std::vector<double> map_s;
      const glm::vec3 L = glm::normalize(glm::vec3(l[0], l[1], l[2]));
      ReceiverPlane plane;
      const glm::vec3 up_hint = std::fabs(L.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
      std::vector<double> fresh_s;
      if (ReceiverPlane::make(O - 2.0f * h.bounding_radius * L, L, up_hint, 2.0f * h.bounding_radius, 256, plane)) {
        // A new map each frame (its 36 MB of buffers allocated and faulted in again), then one
        // map kept from frame to frame as an engine keeps it (the first frame untimed: it sizes them).
        for (int r = 0; r < std::max(3, o->repeats); ++r) {
          const auto a = std::chrono::steady_clock::now();
          const std::vector<glm::vec3> img = exactWavefrontMeans(asset, frames[0], plane);
          fresh_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
          guard += img[img.size() / 2].x;
        }
        WavefrontLightMap kept;
        for (int r = -1; r < std::max(3, o->repeats); ++r) {
          const auto a = std::chrono::steady_clock::now();
          const std::vector<glm::vec3> img = exactWavefrontMeans(kept, asset, frames[0], plane);
          if (r >= 0) map_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
          guard += img[img.size() / 2].x;
        }
      }
      if (!map_s.empty()) {
        j["light_map_ms"] = median(map_s) * 1e3;
        j["light_map_fresh_ms"] = median(fresh_s) * 1e3;
        // The same square as a UV-mapped mesh of 16 x 16 quads (texel (i, j) on pixel (i, j)):
        // the mesh light map's cost and its largest texel difference from the plane's, over the peak.
        const int cuts = 16;
        std::vector<glm::vec3> positions;
        std::vector<glm::vec2> uvs;
        std::vector<std::uint32_t> indices;
        for (int y = 0; y <= cuts; ++y)
          for (int x = 0; x <= cuts; ++x) {
            const float s = float(x) / float(cuts), t = float(y) / float(cuts);
            positions.push_back(plane.centre + plane.extent * ((2.0f * s - 1.0f) * plane.right + (1.0f - 2.0f * t) * plane.up));
            uvs.emplace_back(s, t);
          }
        for (int y = 0; y < cuts; ++y)
          for (int x = 0; x < cuts; ++x) {
            const std::uint32_t a = std::uint32_t(y * (cuts + 1) + x), b = a + std::uint32_t(cuts + 1);
            indices.insert(indices.end(), {a, b, b + 1, a, b + 1, a + 1});
          }
        const ReceiverMesh mesh{positions.data(), uvs.data(), positions.size(), indices.data(), indices.size() / 3};
        const std::vector<glm::vec3> flat = exactWavefrontMeans(asset, frames[0], plane);
        std::vector<double> mesh_s;
        double worst = 0.0, peak = 0.0;
        for (int r = 0; r < std::max(3, o->repeats); ++r) {
          const auto a = std::chrono::steady_clock::now();
          const std::vector<glm::vec3> img = exactWavefrontMeshMeans(asset, frames[0], mesh, plane.res);
          mesh_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
          for (std::size_t i = 0; i < img.size(); ++i)
            worst = std::max(worst, double(std::fabs(img[i].x - flat[i].x))), peak = std::max(peak, double(flat[i].x));
        }
        j["mesh_light_map_ms"] = median(mesh_s) * 1e3;
        j["mesh_light_map_triangles"] = indices.size() / 3;
        j["mesh_light_map_vs_plane"] = median(mesh_s) / median(fresh_s);
        j["mesh_light_map_max_diff"] = peak > 0.0 ? worst / peak : 0.0;
      }
      if (!o->live_scene.empty() && !map_s.empty()) {
        // The live frame of the asset's scene: the same receiver, light, M, bounces and Fresnel.
        const SceneDesc scene = loadScene(o->live_scene);
        const Caster caster(scene.caster);
        live::LiveSettings s;
        s.rays = int(h.grid_resolution);
        s.max_bounces = h.max_bounces;
        s.fresnel = h.fresnel != 0;
        s.splat = live::Splat::Flux;
        std::vector<double> live_s;
        for (int r = 0; r < std::max(3, o->repeats); ++r) {
          const auto a = std::chrono::steady_clock::now();
          const std::vector<glm::vec3> img = live::renderLiveCpu(caster, L, plane, s);
          live_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
          guard += img[img.size() / 2].x;
        }
        j["live_frame_ms"] = median(live_s) * 1e3;
        j["light_map_vs_live"] = median(map_s) / median(live_s);
      }
      if (o->gpu && !map_s.empty()) {
        // The same light map on the GPU: the frame's beams on the CPU (decode, move, pose), then
        // their exact splat on the device (beam_splat.comp); both halves timed.
        live::VulkanLive device;
        device.initCompute();
        const live::MapReach reach = live::mapReach(asset, frames[0]);  // zero beyond it, as the CPU's map
        std::vector<double> beams_s, splat_s;
        double worst = 0.0, exact_sum = 0.0, splat_l1 = 0.0;
        const std::vector<glm::vec3> cpu_map = exactWavefrontMeans(asset, frames[0], plane);
        for (const glm::vec3& v : cpu_map) exact_sum += double(v.x) + double(v.y) + double(v.z);
        // The rasterised maps of the same beams: exact coverage (beam_cover.vert/.frag), then
        // caustic mapping with 4 samples a pixel (beam_raster.vert/.frag), plain and 4 x 4
        // supersampled; each timed (wall, with the upload and readback) and its rel. L1 off the CPU's.
        struct RasterVariant {
          const char* key;
          int supersample;
          live::RasterCoverage coverage;
          std::vector<double> wall_s, device_ms;
          double rel_l1 = 0.0, rel_l1_splat = 0.0;  // off the CPU's map, off the compute splat's
        };
        RasterVariant variants[3] = {{"raster", 1, live::RasterCoverage::Exact, {}, {}},
                                     {"raster_sampled", 1, live::RasterCoverage::Samples4, {}, {}},
                                     {"raster_sampled4", 4, live::RasterCoverage::Samples4, {}, {}}};
        for (int r = 0; r < std::max(3, o->repeats); ++r) {
          const auto a = std::chrono::steady_clock::now();
          std::vector<WaveBeam> beams;
          if (!asset.frameBlendedBeams(frames[0], beams)) throw Error("out of memory decoding a wavefront sample");
          const auto b = std::chrono::steady_clock::now();
          const std::vector<glm::vec3> img = device.splatBeams(beams, plane, reach);
          const auto c = std::chrono::steady_clock::now();
          beams_s.push_back(std::chrono::duration<double>(b - a).count());
          splat_s.push_back(std::chrono::duration<double>(c - b).count());
          splat_l1 = 0.0;
          for (std::size_t i = 0; i < img.size(); ++i) {
            worst = std::max(worst, double(glm::length(img[i] - cpu_map[i])));
            for (int ch = 0; ch < 3; ++ch) splat_l1 += std::fabs(double(img[i][ch]) - double(cpu_map[i][ch]));
          }
          for (RasterVariant& v : variants) {
            double device_ms = 0.0;
            const auto d = std::chrono::steady_clock::now();
            const std::vector<glm::vec3> raster = device.rasterBeams(beams, plane, {v.coverage, v.supersample, reach}, &device_ms);
            v.wall_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - d).count());
            v.device_ms.push_back(device_ms);
            double l1 = 0.0, l1_splat = 0.0;
            for (std::size_t i = 0; i < raster.size(); ++i)
              for (int ch = 0; ch < 3; ++ch)
                l1 += std::fabs(double(raster[i][ch]) - double(cpu_map[i][ch])), l1_splat += std::fabs(double(raster[i][ch]) - double(img[i][ch]));
            v.rel_l1 = exact_sum > 0.0 ? l1 / exact_sum : 0.0;
            v.rel_l1_splat = exact_sum > 0.0 ? l1_splat / exact_sum : 0.0;
          }
        }
        j["gpu_light_map_beams_ms"] = median(beams_s) * 1e3;
        j["gpu_light_map_splat_ms"] = median(splat_s) * 1e3;
        j["gpu_light_map_max_abs_diff"] = worst;
        j["gpu_light_map_splat_rel_l1"] = exact_sum > 0.0 ? splat_l1 / exact_sum : 0.0;
        for (RasterVariant& v : variants) {
          const std::string key = v.key;
          j["gpu_light_map_" + key + "_ms"] = median(v.wall_s) * 1e3;
          j["gpu_light_map_" + key + "_device_ms"] = median(v.device_ms);
          j["gpu_" + key + "_vs_splat"] = median(v.wall_s) / median(splat_s);
          j["gpu_light_map_" + key + "_rel_l1"] = v.rel_l1;
          j["gpu_light_map_" + key + "_rel_l1_splat"] = v.rel_l1_splat;
        }
        j["gpu_device"] = device.deviceName();
      }
    }
    if (o->gpu) {
      // The asset as an engine holds it (the C API), the frame as its shader reads it.
      caustica_asset* c_asset = nullptr;
      char message[256];
      if (caustica_asset_open_file(o->asset.c_str(), &c_asset, message, sizeof message) != CAUSTICA_OK) throw Error(message);
      struct Release {
        caustica_asset* a;
        ~Release() { caustica_asset_release(a); }
      } release{c_asset};
      caustica_frame c_frame;
      caustica_gpu_frame gpu_frame;
      const float identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
      const caustica_normal_mode mode = o->normal == "cosine" ? CAUSTICA_NORMAL_COSINE : CAUSTICA_NORMAL_DIRECTION;
      if (caustica_prepare(c_asset, l.data(), identity, CAUSTICA_METHOD_ROTATED, mode, &c_frame) != CAUSTICA_OK ||
          caustica_frame_gpu(c_asset, &c_frame, nullptr, &gpu_frame) != CAUSTICA_OK)
        throw Error("--gpu: cannot prepare the frame");
      live::VulkanLive device;
      device.initCompute();
      asset.lookupBatch(frames[0], p.data(), n.data(), out.data(), o->points);
      for (auto [language, key] : {std::pair{live::VulkanLive::ShaderLanguage::Glsl, "gpu_glsl_per_s"},
                                   std::pair{live::VulkanLive::ShaderLanguage::Hlsl, "gpu_hlsl_per_s"}}) {
        std::vector<double> per_s;
        double worst = 0.0;
        for (int r = 0; r < o->repeats; ++r) {
          double ms = 0.0;
          const std::vector<glm::vec3> g = device.lookupAsset(c_asset, gpu_frame, p, n, language, &ms);
          per_s.push_back(double(o->points) / (ms * 1e-3));
          for (std::size_t i = 0; i < o->points; ++i) worst = std::max(worst, double(glm::length(g[i] - out[i])));
        }
        j[key] = median(per_s);
        j["gpu_max_abs_diff"] = std::max(j.value("gpu_max_abs_diff", 0.0), worst);
      }
      j["gpu_device"] = device.deviceName();
    }
    j["bytes_per_sample"] = assetView(asset).payloadSize(0);
    j["guard"] = guard != 0.0f ? 1 : 0;
    std::printf("%s\n", j.dump().c_str());
    return 0;
  };
}

}  // namespace caustica::cli
