#include "caustica/baker/baker.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "caustica/baker/error.h"
#include "caustica/baker/fnv1a.h"
#include "caustica/baker/symmetry.h"
#include "caustica/basis.h"
#include "caustica/constants.h"
#include "caustica/format/asset_writer.h"
#include "caustica/format/byte_io.h"
#include "caustica/geodesic_sphere.h"
#include "caustica/light_domain.h"

namespace caustica {
namespace {

constexpr std::uint64_t kPhotonBlock = 2048;  // photons per task: the unit of progress
constexpr std::uint64_t kSparsePasses = 16;    // a sparse volume's photons in this many passes (traceSample)

struct NullSink {
  void beginPath() {}
  void segment(const glm::vec3&, const glm::vec3&, float, const glm::vec3&) {}
};

// Records the segments that would be deposited (for the deposition-only benchmark).
struct RecordingSink {
  std::vector<RayRecord>* segments;
  std::vector<float>* lengths;
  void beginPath() {}
  void segment(const glm::vec3& o, const glm::vec3& d, float len, const glm::vec3&) {
    segments->push_back(RayRecord{o, d});
    lengths->push_back(len);
  }
};

// Traces photon `i` of `source` (three single-channel paths when the IOR is dispersive).
template <class Sink>
void tracePhoton(const Caster& caster, const PathSettings& path, const PhotonSource& source, std::uint64_t seed,
                 std::uint32_t geodesic_index, std::uint64_t i, Sink& sink, PhotonStats& stats,
                 std::vector<RayRecord>* rays = nullptr) {
  glm::vec3 origin, dir;
  source.photon(i, origin, dir);
  Pcg32 rng(hashIds(seed, geodesic_index, i));
  if (caster.material().dispersive()) {
    for (int c = 0; c < 3; ++c) {
      glm::vec3 w(0.0f);
      w[c] = 1.0f;
      sink.beginPath();
      tracePhotonPath(caster, path, origin, dir, w, c, rng, sink, stats, rays);
    }
  } else {
    sink.beginPath();
    tracePhotonPath(caster, path, origin, dir, glm::vec3(1.0f), 3, rng, sink, stats, rays);
  }
}

// A builder as a photon sink (the virtual call per segment costs nothing beside its cell walk),
// with the scene medium's attenuation of the light along its path for the fluence channel.
struct BuilderSink {
  VolumeBuilder& builder;
  LightPathMedium medium;
  void beginPath() { medium.beginPath(); }
  void segment(const glm::vec3& o, const glm::vec3& d, float len, const glm::vec3& w) {
    if (!medium.on()) return builder.segment(o, d, len, w);
    const SegmentMedium s = medium.segment(o, d, len);
    builder.segment(o, d, len, w, &s);
  }
};

}  // namespace

std::uint64_t sceneHash(const CasterGeometry& caster, const SceneDesc& scene, const format::AssetHeader& resolved,
                        const format::SymmetryAxis& axis, const std::vector<float>& shell_radii, float roulette) {
  Fnv1a h;
  // 1. The resolved header, as the asset stores it: the frame (O, r_b) the symmetry chose, the
  //    symmetry, material, volume, photons, seed, bounces, Fresnel, channels. All but its own hash
  //    and the geodesic level (vertex i of level k is vertex i of every finer level: --reuse takes
  //    a coarser bake's samples).
  format::AssetHeader canonical = resolved;
  canonical.scene_hash = 0;
  canonical.geodesic_level = 0;
  std::vector<std::uint8_t> bytes;
  format::encodeHeader(canonical, bytes);
  h.bytes(bytes.data(), bytes.size());
  // 2. What places the samples and shells in that frame.
  for (float f : axis.axis) h.value(f);
  for (float f : axis.reference) h.value(f);
  h.value(std::uint64_t(shell_radii.size()));
  h.bytes(shell_radii.data(), shell_radii.size() * sizeof(float));
  // 3. The caster's geometry and the scene's settings that the header does not hold.
  h.value(caster.analytic_sphere);
  if (caster.analytic_sphere) {
    h.value(caster.sphere_centre);
    h.value(caster.sphere_radius);
  } else if (caster.free_form) {
    const FreeFormDesc& f = caster.free_form_desc;
    h.value(f.A), h.value(f.b), h.value(f.c), h.value(f.bounds_min), h.value(f.bounds_max), h.value(f.time), h.value(f.open_interior);
    h.value(f.bound_centre), h.value(f.bound_radius);
    for (const Perturbation& p : f.perturbations)
      h.value(p.centre), h.value(p.radius), h.value(p.amplitude), h.value(p.velocity), h.value(p.frequency), h.value(p.phase);
  } else {
    h.bytes(caster.mesh.positions.data(), caster.mesh.positions.size() * sizeof(glm::vec3));
    h.bytes(caster.mesh.normals.data(), caster.mesh.normals.size() * sizeof(glm::vec3));
    h.bytes(caster.mesh.triangles.data(), caster.mesh.triangles.size() * sizeof(glm::uvec3));
  }
  const MaterialDesc& m = scene.caster.material;
  h.value(m.type), h.value(m.ior), h.value(m.absorption), h.value(m.reflectance);
  // Every volume parameter (those of other types keep their defaults, so this is per type).
  const VolumeDesc& v = scene.bake.volume;
  h.value(v.type), h.value(v.radius), h.value(v.encoding), h.value(v.resolution), h.value(v.shells), h.value(v.level);
  h.value(v.voxel), h.value(v.prune), h.value(v.coarsen), h.value(v.levels);
  if (v.type == format::VolumeType::Wavefront)  // (hashed for wavefronts only: volume hashes stay as they were)
    h.value(v.rays), h.value(v.sheets), h.value(v.derivatives), h.value(v.derivative_step_deg);
  h.value(resolved.photons_per_sample), h.value(scene.bake.seed), h.value(scene.bake.max_bounces), h.value(scene.bake.fresnel);
  h.value(roulette);
  if (v.fluence) {  // (hashed only when on: assets without it keep their hashes)
    h.value(v.fluence), h.value(scene.has_medium);
    if (scene.has_medium) {
      const Medium& m = scene.medium;
      h.value(m.scattering), h.value(m.absorption), h.value(m.region.type), h.value(m.region.min), h.value(m.region.max);
      h.value(m.region.point), h.value(m.region.normal);
    }
  }
  return h.digest();
}

Baker::Baker(const SceneDesc& scene, const BakeOptions& options)
    : desc_(scene),
      threads_(options.threads > 0 ? options.threads : tbb::info::default_concurrency()),
      photons_(options.photons > 0 ? options.photons : scene.bake.photons),
      keep_partial_(options.keep_partial),
      caster_(std::make_unique<Caster>(scene.caster)) {
  const CasterGeometry& g = caster_->geometry();
  path_.fresnel = scene.bake.fresnel;
  path_.max_bounces = scene.bake.max_bounces;
  if (!options.roulette) path_.roulette_threshold = 0.0f;

  // 1. Symmetry: detected ("auto") or taken from the scene (symmetry.h states the rules).
  DetectedSymmetry sym;
  if (scene.bake.symmetry == "sphere") {
    // Asserted, not detected; but the centre is still the caster's own (the analytic sphere's,
    // or a mesh's vertex centroid): the lookup rotates about it.
    sym = detectSymmetry(g);
    sym.type = format::Symmetry::Sphere;
  } else if (scene.bake.symmetry == "auto" || scene.bake.symmetry == "axial") {
    sym = detectSymmetry(g);
    if (scene.bake.symmetry == "axial" && sym.type == format::Symmetry::Sphere) sym.type = format::Symmetry::Axial;
    if (scene.bake.symmetry == "axial" && sym.type != format::Symmetry::Axial)
      throw Error("bake.symmetry is 'axial' but the caster has no symmetry axis (rings of >= 16 vertices within 1e-4 r_b)");
  }

  // 2. The frame (O, r_b): the bounding sphere, centred on the symmetry centre of a symmetric
  //    mesh so that the lookup's rotations about it are exact.
  glm::vec3 O = g.bound_centre;
  float r_b = g.bound_radius;
  if (sym.type != format::Symmetry::None && g.isMesh()) {
    O = sym.centre;
    float r2 = 0.0f;
    for (const glm::vec3& p : g.mesh.positions) r2 = std::max(r2, glm::dot(p - O, p - O));
    r_b = std::sqrt(r2);
  }

  // 3. Header: the caster's frame and material.
  format::AssetHeader& h = header_;
  h.centre = {O.x, O.y, O.z};
  h.bounding_radius = r_b;
  h.material = scene.caster.material.type;
  for (int c = 0; c < 3; ++c) {
    h.ior[c] = scene.caster.material.ior[c];
    h.absorption[c] = scene.caster.material.absorption[c];
    h.reflectance[c] = scene.caster.material.reflectance[c];
  }
  h.geodesic_level = scene.bake.light_level;
  h.photons_per_sample = photons_;
  h.seed = scene.bake.seed;
  h.max_bounces = scene.bake.max_bounces;
  h.fresnel = scene.bake.fresnel ? 1u : 0u;
  h.symmetry = sym.type;

  // 4. Light samples.
  if (sym.type == format::Symmetry::Sphere) {
    // One sample serves every light direction: the lookup rotates onto it exactly.
    lights_.push_back(format::LightSample{0, {0.0f, 0.0f, 1.0f}});
  } else if (sym.type == format::Symmetry::Axial) {
    // Polar angles in the half-plane of (axis, reference); the lookup rotates about the axis.
    const glm::vec3 a = glm::normalize(sym.axis);
    const glm::vec3 e = perpendicular(a);
    axis_ = format::SymmetryAxis{{a.x, a.y, a.z}, {e.x, e.y, e.z}};
    const std::uint32_t K = axialSampleCount(scene.bake.light_level);
    // With a light domain, keep the polar samples whose rings (all azimuths) meet it, and their
    // neighbours, so that every direction of the domain has both samples it blends.
    const format::LightDomain& dom = scene.bake.domain;
    std::vector<bool> keep(K, dom.type == format::DomainType::Sphere);
    const double step = kPi / double(K - 1);
    auto mark = [&](double theta) {  // the two samples around polar angle theta
      const std::uint32_t k0 = std::min<std::uint32_t>(std::uint32_t(theta / step), K - 2);
      keep[k0] = keep[k0 + 1] = true;
    };
    if (dom.type == format::DomainType::Cone) {
      const double beta = std::acos(std::clamp(double(glm::dot(a, glm::vec3(dom.axis[0], dom.axis[1], dom.axis[2]))), -1.0, 1.0));
      const double alpha = std::acos(std::clamp(double(dom.cos_angle), -1.0, 1.0));
      for (std::uint32_t k = 0; k < K; ++k)  // the ring at theta_k comes within |theta_k - beta| of the cone's axis
        if (std::fabs(step * k - beta) <= alpha + 1e-6) mark(std::min(step * k, kPi - 1e-9)), mark(std::max(0.0, step * k - 1e-9));
    } else if (dom.type == format::DomainType::List) {
      for (const auto& v : dom.directions)
        mark(std::acos(std::clamp(double(glm::dot(a, glm::vec3(v[0], v[1], v[2]))), -1.0, 1.0)));
    }
    for (std::uint32_t k = 0; k < K; ++k) {
      if (!keep[k]) continue;
      const double theta = step * double(k);
      const glm::vec3 d = glm::normalize(float(std::cos(theta)) * a + float(std::sin(theta)) * e);
      lights_.push_back(format::LightSample{k, {d.x, d.y, d.z}});
    }
  } else {
    // Adaptive (bake.lights.adaptive): every vertex is a candidate; bakeAdaptive() keeps some.
    adaptive_ = scene.bake.adaptive.on;
    if (adaptive_ && scene.bake.light_level < 1)
      throw Error("adaptive light samples start from level 1 and refine down to bake.lights.level; set a level of 1 or more");
    // The vertices of the geodesic triangles that touch the light domain (all of them for the
    // whole sphere), in geodesic order.
    const GeodesicSphere lights(scene.bake.light_level);
    std::vector<bool> keep(lights.vertices().size(), scene.bake.domain.type == format::DomainType::Sphere);
    for (const GeodesicSphere::Face& f : lights.faces())
      if (!keep[f[0]] || !keep[f[1]] || !keep[f[2]])
        if (triangleTouchesDomain(scene.bake.domain, lights.vertices()[f[0]], lights.vertices()[f[1]], lights.vertices()[f[2]]))
          keep[f[0]] = keep[f[1]] = keep[f[2]] = true;
    for (std::uint32_t i = 0; i < lights.vertices().size(); ++i) {
      if (!keep[i]) continue;
      const glm::vec3& d = lights.vertices()[i];
      lights_.push_back(format::LightSample{i, {d.x, d.y, d.z}});
    }
  }

  // 5. The pilot pass sizes a volume of radius "auto" from these light samples.
  if (desc_.bake.volume.radius_auto) {
    radius_auto_ = true;
    pilot_ = runPilot(*caster_, lights_, O, r_b, desc_.bake.volume.auto_tolerance,
                      ExitRaySettings{48, scene.bake.max_bounces, scene.bake.fresnel}, threads_);
    desc_.bake.volume.radius = pilot_.radius;
    desc_.bake.volume.radius_auto = false;
  }

  // 6. The volume (its header fields) and the hash of all that shapes a sample's payload.
  if (desc_.bake.volume.type == format::VolumeType::Wavefront) {
    if (scene.caster.material.dispersive())
      throw Error("a wavefront volume traces one ray grid for all channels, and the material's IOR is dispersive; bake a "
                  "grid, shells or vdb volume");
    wavefront_ = true;
    wave_ = wavefrontSettings(desc_.bake.volume, desc_.bake);
    h.volume_type = format::VolumeType::Wavefront;
    h.encoding = wave_.encoding;
    h.grid_resolution = wave_.rays;
    h.shell_count = wave_.sheets;
    h.volume_radius = desc_.bake.volume.radius * r_b;
  } else {
    total_ = makeVolumeBuilder(desc_.bake.volume, VolumeFrame{O, r_b, photons_}, h, radii_);
  }
  // 7. The medium's attenuation of the light along its path, in the fluence channel (and named in
  //    the header, so that the runtime does not apply it again).
  if (format::cellSets(h) > 1 && scene.has_medium) {
    light_medium_ = LightPathMedium(scene.medium);
    const glm::vec3 ce = scene.medium.extinction();
    h.light_extinction = {ce.x, ce.y, ce.z};
  }
  h.scene_hash = sceneHash(g, desc_, h, axis_, radii_, path_.roulette_threshold);
}

Baker::~Baker() = default;

void Baker::traceSample(std::uint32_t index, PhotonStats& stats, BakeObserver* observer) {
  if (wavefront_) throw Error("a wavefront volume traces ray grids, not photons");
  const format::LightSample& light = lights_[index];
  const PhotonSource source(glm::vec3(light.direction[0], light.direction[1], light.direction[2]), frameCentre(),
                            frameRadius(), photons_, desc_.bake.seed, light.geodesic_index);
  tbb::task_arena arena(threads_);
  locals_.resize(std::size_t(arena.max_concurrency()));
  for (auto& l : locals_)
    if (l) l->clear();

  tbb::enumerable_thread_specific<PhotonStats> local_stats;
  std::atomic<std::uint64_t> done{0};
  auto tracePass = [&](std::uint64_t first, std::uint64_t last) {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::uint64_t>(first, last, kPhotonBlock), [&](const auto& r) {
        if (cancelled_.load(std::memory_order_relaxed)) return;
        // Each worker slot of the arena has a builder of its own, made on its first block.
        std::unique_ptr<VolumeBuilder>& mine = locals_[std::size_t(tbb::this_task_arena::current_thread_index())];
        if (!mine) mine = total_->emptyCopy();
        BuilderSink sink{*mine, light_medium_};
        PhotonStats& st = local_stats.local();
        for (std::uint64_t i = r.begin(); i != r.end(); ++i)
          tracePhoton(*caster_, path_, source, desc_.bake.seed, light.geodesic_index, i, sink, st);
        const std::uint64_t now = done.fetch_add(r.size()) + r.size();
        if (observer != nullptr && !observer->progress(std::uint64_t(index) * photons_ + now,
                                                       std::uint64_t(lights_.size()) * photons_, index,
                                                       std::uint32_t(lights_.size())))
          cancelled_ = true;
      });
    });
  };
  // A sparse builder grows with the voxels its photons cross: the photons go in passes, and
  // after each the threads' builders are merged into the total and emptied, so that a thread
  // holds one pass's voxels (consecutive photons start in one strip of the disk: their paths
  // make a sheet, not the volume). A dense builder is its whole lattice anyway: one pass.
  // Integer sums: neither the passes nor the order of the merges change a bit.
  const bool sparse = total_->sparse();
  const std::uint64_t per_pass = sparse ? (photons_ + kSparsePasses - 1) / kSparsePasses : photons_;
  total_->clear();
  for (std::uint64_t first = 0; first < photons_ && !cancelled_; first += per_pass) {
    tracePass(first, std::min(photons_, first + per_pass));
    for (const auto& l : locals_)
      if (l) {
        total_->add(*l);
        if (sparse) l->clear();
      }
  }
  if (cancelled_) throw Error("bake cancelled", Error::Kind::Cancelled);
  for (const PhotonStats& s : local_stats) stats += s;
}

void Baker::bakeSample(std::uint32_t index, std::vector<format::Cell>& cells, PhotonStats& stats, BakeObserver* observer) {
  traceSample(index, stats, observer);
  if (!total_->cells(cells)) throw Error("bakeSample: a vdb volume has no dense cells; use bakeSamplePayload");
}

void Baker::bakeSamplePayload(std::uint32_t index, std::vector<std::uint8_t>& payload, BakeSummary& summary,
                              BakeObserver* observer) {
  if (wavefront_) {
    const format::LightSample& light = lights_[index];
    bakeWavefrontSample(*caster_, frameCentre(), frameRadius(), glm::vec3(light.direction[0], light.direction[1], light.direction[2]),
                        wave_, threads_, payload, summary.wave);
    // Progress in rays of the grid (BakeObserver: "photons" are a wavefront bake's rays).
    const std::uint64_t grid = std::uint64_t(wave_.rays) * wave_.rays;
    if (observer != nullptr && !observer->progress(std::uint64_t(index + 1) * grid, std::uint64_t(lights_.size()) * grid,
                                                   index, std::uint32_t(lights_.size())))
      throw Error("bake cancelled", Error::Kind::Cancelled);
    return;
  }
  traceSample(index, summary.stats, observer);
  total_->payload(payload, summary.volume);
}

format::AssetMetadata Baker::metadata(const std::vector<format::LightSample>& lights) const {
  format::AssetMetadata meta;
  meta.header = header_;
  meta.lights = lights;
  meta.shell_radii = radii_;
  meta.domain = header_.symmetry == format::Symmetry::Sphere ? format::LightDomain{} : desc_.bake.domain;
  meta.axis = axis_;
  meta.hierarchy.adaptive = adaptive_;
  meta.hierarchy.base_level = adaptive_ ? 1u : 0u;
  if (caster_->geometry().isMesh()) {
    meta.has_mesh = true;
    meta.mesh = toMeshRecord(caster_->geometry().report);
  }
  return meta;
}

std::vector<std::uint32_t> shardSamples(std::uint32_t total, const ShardSpec& spec) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = spec.index; spec.count > 0 && i < total; i += spec.count) out.push_back(i);
  return out;
}

BakeSummary Baker::bakeToFile(const std::string& path, BakeObserver* observer, const format::AssetView* reuse,
                              bool resume, const ShardSpec* shard) {
  if (adaptive_ && shard != nullptr)
    throw Error("--shard does not work with adaptive light samples (which samples a bake keeps depends on all of them)");
  if (adaptive_) {
    if (reuse != nullptr || resume)
      throw Error("--reuse and --resume do not work with adaptive light samples yet (which samples an adaptive bake keeps "
                  "depends on all of them); bake from scratch");
    return bakeAdaptive(path, observer);
  }
  const auto start = std::chrono::steady_clock::now();
  // Samples of the old asset by geodesic index: the vertices of level k are the first vertices
  // of level k+1 ([003] §4.1), and a sample's photons depend only on its index.
  std::vector<const std::uint8_t*> reusable(lights_.size(), nullptr);
  std::vector<std::uint64_t> reusable_size(lights_.size(), 0);
  if (reuse != nullptr) {
    const format::AssetHeader& old = reuse->header();
    if (old.scene_hash != header_.scene_hash || old.volume_type != header_.volume_type || old.encoding != header_.encoding ||
        cellsPerSample(old) != cellsPerSample(header_) || old.grid_resolution != header_.grid_resolution ||
        old.lod_levels != header_.lod_levels) {
      char msg[200];
      std::snprintf(msg, sizeof msg,
                    "--reuse: the old asset was baked with a different caster, material, volume, photon count or seed "
                    "(scene hash %016llx, this bake %016llx); bake from scratch",
                    (unsigned long long)old.scene_hash, (unsigned long long)header_.scene_hash);
      throw Error(msg);
    }
    for (std::size_t k = 0; k < reuse->sampleCount(); ++k)
      for (std::size_t i = 0; i < lights_.size(); ++i)
        if (lights_[i].geodesic_index == reuse->lights()[k].geodesic_index && lights_[i].direction == reuse->lights()[k].direction) {
          if (format::Status s = reuse->verifySample(k); !s.ok()) throw Error("--reuse: " + s.message);
          reusable[i] = reuse->payloadBytes(k), reusable_size[i] = reuse->payloadSize(k);
        }
  }
  // The samples to write: all, or one shard's (written as its samples 0, 1, ...).
  std::vector<std::uint32_t> todo;
  format::AssetMetadata meta = metadata(lights_);
  if (shard != nullptr) {
    if (shard->count == 0 || shard->index >= shard->count)
      throw Error("--shard I/N needs 1 <= I <= N (the shards are numbered from 1)");
    todo = shardSamples(std::uint32_t(lights_.size()), *shard);
    if (todo.empty())
      throw Error("--shard " + std::to_string(shard->index + 1) + "/" + std::to_string(shard->count) + ": the bake has " +
                  std::to_string(lights_.size()) + " light samples, fewer than the shards, so this shard would hold none");
    meta.lights.clear();
    for (std::uint32_t i : todo) meta.lights.push_back(lights_[i]);
    meta.shard = format::ShardRecord{true, shard->index, shard->count, std::uint32_t(lights_.size()), todo};
  } else {
    todo.resize(lights_.size());
    for (std::uint32_t i = 0; i < todo.size(); ++i) todo[i] = i;
  }
  format::AssetWriter writer;
  writer.keepPartial(keep_partial_);
  if (format::Status s = writer.open(path, meta, resume ? format::WriteMode::Resume : format::WriteMode::Fresh); !s.ok())
    throw Error(s.message, Error::Kind::Io);
  BakeSummary summary;
  summary.resumed = writer.resumedSamples();
  summary.samples = std::uint32_t(todo.size());
  summary.photons_per_sample = photons_;
  std::vector<std::uint8_t> payload;
  for (std::uint32_t k = 0; k < todo.size(); ++k) {
    const std::uint32_t i = todo[k];
    if (writer.hasSample(k)) continue;  // finished before the interruption (resume)
    if (reusable[i] != nullptr) {
      ++summary.reused;
      if (format::Status s = writer.writeEncodedSample(k, reusable[i], reusable_size[i]); !s.ok()) throw Error(s.message, Error::Kind::Io);
      continue;
    }
    bakeSamplePayload(i, payload, summary, observer);
    if (format::Status s = writer.writeEncodedSample(k, payload.data(), payload.size()); !s.ok()) throw Error(s.message, Error::Kind::Io);
  }
  if (format::Status s = writer.finish(); !s.ok()) throw Error(s.message, Error::Kind::Io);
  summary.bytes = writer.bytesWritten();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

PhotonStats Baker::traceOnly(std::uint32_t index, std::uint64_t count, std::vector<RayRecord>* rays,
                             std::vector<RayRecord>* deposit_segments, std::vector<float>* deposit_lengths) {
  const format::LightSample& light = lights_[index];
  const PhotonSource source(glm::vec3(light.direction[0], light.direction[1], light.direction[2]), frameCentre(),
                            frameRadius(), photons_, desc_.bake.seed, light.geodesic_index);
  if (rays != nullptr || deposit_segments != nullptr) {  // recording: one thread, in photon order
    PhotonStats stats;
    RecordingSink rec{deposit_segments, deposit_lengths};
    NullSink null;
    for (std::uint64_t i = 0; i < count; ++i) {
      if (deposit_segments != nullptr)
        tracePhoton(*caster_, path_, source, desc_.bake.seed, light.geodesic_index, i, rec, stats, rays);
      else
        tracePhoton(*caster_, path_, source, desc_.bake.seed, light.geodesic_index, i, null, stats, rays);
    }
    return stats;
  }
  tbb::enumerable_thread_specific<PhotonStats> local_stats;
  tbb::task_arena arena(threads_);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::uint64_t>(0, count, kPhotonBlock), [&](const auto& r) {
      NullSink null;
      PhotonStats& st = local_stats.local();
      for (std::uint64_t i = r.begin(); i != r.end(); ++i)
        tracePhoton(*caster_, path_, source, desc_.bake.seed, light.geodesic_index, i, null, st);
    });
  });
  PhotonStats stats;
  for (const PhotonStats& s : local_stats) stats += s;
  return stats;
}

std::uint64_t Baker::depositOnly(const std::vector<RayRecord>& segments, const std::vector<float>& lengths) {
  if (wavefront_) throw Error("a wavefront volume has no deposits");
  tbb::task_arena arena(threads_);
  locals_.resize(std::size_t(arena.max_concurrency()));
  for (auto& l : locals_)
    if (l) l->clear();
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, segments.size(), 4096), [&](const auto& r) {
      std::unique_ptr<VolumeBuilder>& mine = locals_[std::size_t(tbb::this_task_arena::current_thread_index())];
      if (!mine) mine = total_->emptyCopy();
      for (std::size_t i = r.begin(); i != r.end(); ++i)
        mine->segment(segments[i].origin, segments[i].direction, lengths[i], glm::vec3(1.0f));
    });
  });
  std::uint64_t updates = 0;
  for (const auto& l : locals_)
    if (l) updates += l->cellUpdates();
  return updates;
}

}  // namespace caustica
