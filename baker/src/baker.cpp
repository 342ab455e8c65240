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
#include <mutex>

#include "caustica/baker/grid_deposit.h"
#include "caustica/baker/input_error.h"
#include "caustica/baker/shell_deposit.h"
#include "caustica/baker/symmetry.h"
#include "caustica/baker/vdb_deposit.h"
#include "caustica/format/asset_writer.h"
#include "caustica/format/cell_encoding.h"
#include "caustica/geodesic_sphere.h"
#include "caustica/light_domain.h"

namespace caustica {
namespace {

constexpr std::uint64_t kPhotonBlock = 2048;  // photons per task: the unit of progress

struct NullSink {
  void segment(const glm::vec3&, const glm::vec3&, float, const glm::vec3&) {}
};

// Records the segments that would be deposited (for the deposition-only benchmark).
struct RecordingSink {
  std::vector<RayRecord>* segments;
  std::vector<float>* lengths;
  void segment(const glm::vec3& o, const glm::vec3& d, float len, const glm::vec3&) {
    segments->push_back(RayRecord{o, d});
    lengths->push_back(len);
  }
};

class Fnv1a {
 public:
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ b[i]) * 0x100000001B3ull;
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
  [[nodiscard]] std::uint64_t digest() const { return h_; }

 private:
  std::uint64_t h_ = 0xCBF29CE484222325ull;
};

// Traces photon `i` of `source` (three single-channel paths when the IOR is dispersive).
template <class Sink>
void tracePhoton(const CasterScene& scene, const PathSettings& path, const PhotonSource& source, std::uint64_t seed,
                 std::uint32_t geodesic_index, std::uint64_t i, Sink& sink, PhotonStats& stats,
                 std::vector<RayRecord>* rays = nullptr) {
  glm::vec3 origin, dir;
  source.photon(i, origin, dir);
  Pcg32 rng(hashIds(seed, geodesic_index, i));
  if (path.material.dispersive()) {
    for (int c = 0; c < 3; ++c) {
      glm::vec3 w(0.0f);
      w[c] = 1.0f;
      tracePhotonPath(scene, path, origin, dir, w, c, rng, sink, stats, rays);
    }
  } else {
    tracePhotonPath(scene, path, origin, dir, glm::vec3(1.0f), 3, rng, sink, stats, rays);
  }
}

}  // namespace

std::uint64_t sceneHash(const CasterGeometry& caster, const SceneDesc& scene, std::uint64_t photons, float roulette) {
  Fnv1a h;
  h.value(caster.analytic_sphere);
  if (caster.analytic_sphere) {
    h.value(caster.sphere_centre);
    h.value(caster.sphere_radius);
  } else {
    h.bytes(caster.mesh.positions.data(), caster.mesh.positions.size() * sizeof(glm::vec3));
    h.bytes(caster.mesh.normals.data(), caster.mesh.normals.size() * sizeof(glm::vec3));
    h.bytes(caster.mesh.triangles.data(), caster.mesh.triangles.size() * sizeof(glm::uvec3));
  }
  const MaterialDesc& m = scene.caster.material;
  h.value(m.type), h.value(m.ior), h.value(m.absorption), h.value(m.reflectance);
  const VolumeDesc& v = scene.bake.volume;
  h.value(v.type), h.value(v.radius), h.value(v.encoding);
  if (v.type == format::VolumeType::Grid) h.value(v.resolution);
  else if (v.type == format::VolumeType::Shells) h.value(v.shells), h.value(v.level);
  else h.value(v.voxel), h.value(v.tolerance), h.value(v.coarsen), h.value(v.levels);
  h.value(photons), h.value(scene.bake.seed), h.value(scene.bake.max_bounces), h.value(scene.bake.fresnel);
  h.value(roulette);
  return h.digest();
}

struct Baker::Accumulators {
  std::unique_ptr<GeodesicSphere> shell_sphere;
  std::unique_ptr<GridDeposit> grid_total;
  std::unique_ptr<ShellDeposit> shell_total;
  std::unique_ptr<VdbDeposit> vdb_total;
  tbb::enumerable_thread_specific<std::unique_ptr<GridDeposit>> grid_local;
  tbb::enumerable_thread_specific<std::unique_ptr<ShellDeposit>> shell_local;
  tbb::enumerable_thread_specific<std::unique_ptr<VdbDeposit>> vdb_local;
};

Baker::Baker(const SceneDesc& scene, const BakeOptions& options)
    : desc_(scene),
      threads_(options.threads > 0 ? options.threads : tbb::info::default_concurrency()),
      photons_(options.photons > 0 ? options.photons : scene.bake.photons),
      keep_partial_(options.keep_partial),
      caster_(buildCaster(scene.caster)),
      acc_(std::make_unique<Accumulators>()) {
  if (scene.bake.volume.radius_auto)
    throw InputError("bake.volume.radius is 'auto': run the pilot pass (live::resolveAutoRadius) first");
  scene_ = std::make_unique<CasterScene>(caster_);
  // Symmetry: detected ("auto") or taken from the scene (symmetry.h states the rules).
  DetectedSymmetry sym;
  if (scene.bake.symmetry == "sphere") {
    sym.type = format::Symmetry::Sphere;
  } else if (scene.bake.symmetry == "auto" || scene.bake.symmetry == "axial") {
    sym = detectSymmetry(caster_);
    if (scene.bake.symmetry == "axial" && sym.type == format::Symmetry::Sphere) sym.type = format::Symmetry::Axial;
    if (scene.bake.symmetry == "axial" && sym.type != format::Symmetry::Axial)
      throw InputError("bake.symmetry is 'axial' but the caster has no symmetry axis (rings of >= 16 vertices within 1e-4 r_b)");
  }
  // A symmetric caster's frame is centred on its symmetry centre (on the axis), so that the
  // lookup's rotations about it are exact.
  if (sym.type != format::Symmetry::None && !caster_.analytic_sphere) {
    caster_.bound_centre = sym.centre;
    float r2 = 0.0f;
    for (const glm::uvec3& t : caster_.mesh.triangles)
      for (int k = 0; k < 3; ++k) {
        const glm::vec3 d = caster_.mesh.positions[t[k]] - sym.centre;
        r2 = std::max(r2, glm::dot(d, d));
      }
    caster_.bound_radius = std::sqrt(r2);
  }
  const float r_b = caster_.bound_radius;
  const glm::vec3 O = caster_.bound_centre;

  // Path settings: offsets scale with the scene so that 1e-3 m and 1e4 m scenes behave alike.
  path_.material = scene.caster.material;
  path_.fresnel = scene.bake.fresnel;
  path_.max_bounces = scene.bake.max_bounces;
  if (!options.roulette) path_.roulette_threshold = 0.0f;
  path_.ray_offset = 1e-5f * (r_b + std::max({std::fabs(O.x), std::fabs(O.y), std::fabs(O.z)}));

  // Header: the caster's frame, material, light samples and volume.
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
  h.volume_type = scene.bake.volume.type;
  h.volume_radius = scene.bake.volume.radius * r_b;
  h.encoding = scene.bake.volume.encoding;
  if (h.volume_type == format::VolumeType::Grid) {
    h.grid_resolution = scene.bake.volume.resolution;
  } else if (h.volume_type == format::VolumeType::Sparse) {
    // The finest voxel h = voxel * r_b; the cube covers at least the radius asked for, in whole
    // tiles of the coarsest bricks.
    const VolumeDesc& v = scene.bake.volume;
    h.lod_levels = v.levels;
    const std::uint32_t align = format::brickAlignment(v.levels);
    const double cells = std::ceil(2.0 * double(v.radius) / double(v.voxel) / align) * align;
    if (cells > 4096)
      throw InputError("bake.volume: radius / voxel needs " + std::to_string(std::uint64_t(cells)) +
                       " voxels a side, more than 4096; use a larger voxel");
    h.grid_resolution = std::uint32_t(cells);
    h.volume_radius = 0.5f * float(cells) * v.voxel * r_b;
  } else {
    h.shell_count = scene.bake.volume.shells;
    h.shell_level = scene.bake.volume.level;
    radii_ = caustica::shellRadii(r_b, scene.bake.volume.radius, h.shell_count);
  }
  h.photons_per_sample = photons_;
  h.seed = scene.bake.seed;
  h.max_bounces = scene.bake.max_bounces;
  h.fresnel = scene.bake.fresnel ? 1u : 0u;
  h.scene_hash = sceneHash(caster_, scene, photons_, path_.roulette_threshold);

  h.symmetry = sym.type;
  if (sym.type == format::Symmetry::Sphere) {
    // One sample serves every light direction: the lookup rotates onto it exactly.
    lights_.push_back(format::LightSample{0, {0.0f, 0.0f, 1.0f}});
  } else if (sym.type == format::Symmetry::Axial) {
    // Polar angles in the half-plane of (axis, reference); the lookup rotates about the axis.
    const glm::vec3 a = glm::normalize(sym.axis);
    const glm::vec3 e = glm::normalize(std::fabs(a.x) < 0.9f ? glm::cross(a, glm::vec3(1, 0, 0)) : glm::cross(a, glm::vec3(0, 1, 0)));
    axis_ = format::SymmetryAxis{{a.x, a.y, a.z}, {e.x, e.y, e.z}};
    const std::uint32_t K = axialSampleCount(scene.bake.light_level);
    // With a light domain, keep the polar samples whose rings (all azimuths) meet it, and their
    // neighbours, so that every direction of the domain has both samples it blends.
    const format::LightDomain& dom = scene.bake.domain;
    std::vector<bool> keep(K, dom.type == format::DomainType::Sphere);
    const double step = M_PI / double(K - 1);
    auto mark = [&](double theta) {  // the two samples around polar angle theta
      const std::uint32_t k0 = std::min<std::uint32_t>(std::uint32_t(theta / step), K - 2);
      keep[k0] = keep[k0 + 1] = true;
    };
    if (dom.type == format::DomainType::Cone) {
      const double beta = std::acos(std::clamp(double(glm::dot(a, glm::vec3(dom.axis[0], dom.axis[1], dom.axis[2]))), -1.0, 1.0));
      const double alpha = std::acos(std::clamp(double(dom.cos_angle), -1.0, 1.0));
      for (std::uint32_t k = 0; k < K; ++k)  // the ring at theta_k comes within |theta_k - beta| of the cone's axis
        if (std::fabs(step * k - beta) <= alpha + 1e-6) mark(std::min(step * k, M_PI - 1e-9)), mark(std::max(0.0, step * k - 1e-9));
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
  }
  if (sym.type != format::Symmetry::None) return;

  // Light samples: the vertices of the geodesic triangles that touch the light domain (all of
  // them for the whole sphere), in geodesic order.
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

Baker::~Baker() = default;

template <class Deposit>
void Baker::traceSample(std::uint32_t index, std::uint64_t count, Deposit& total, PhotonStats& stats,
                        BakeObserver* observer, std::uint32_t samples_done) {
  const format::LightSample& light = lights_[index];
  const PhotonSource source(glm::vec3(light.direction[0], light.direction[1], light.direction[2]),
                            caster_.bound_centre, caster_.bound_radius, photons_, desc_.bake.seed,
                            light.geodesic_index);
  auto& locals = [this]() -> auto& {
    if constexpr (std::is_same_v<Deposit, GridDeposit>) return acc_->grid_local;
    else if constexpr (std::is_same_v<Deposit, VdbDeposit>) return acc_->vdb_local;
    else return acc_->shell_local;
  }();
  for (auto& l : locals)
    if (l) l->clear();

  tbb::enumerable_thread_specific<PhotonStats> local_stats;
  std::atomic<std::uint64_t> done{0};
  tbb::task_arena arena(threads_);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::uint64_t>(0, count, kPhotonBlock), [&](const auto& r) {
      if (cancelled_.load(std::memory_order_relaxed)) return;
      std::unique_ptr<Deposit>& mine = locals.local();
      if (!mine) mine = std::make_unique<Deposit>(total), mine->clear();
      PhotonStats& st = local_stats.local();
      for (std::uint64_t i = r.begin(); i != r.end(); ++i)
        tracePhoton(*scene_, path_, source, desc_.bake.seed, light.geodesic_index, i, *mine, st);
      const std::uint64_t now = done.fetch_add(r.size()) + r.size();
      if (observer != nullptr &&
          !observer->progress(std::uint64_t(samples_done) * photons_ + now, std::uint64_t(lights_.size()) * photons_,
                              samples_done, std::uint32_t(lights_.size())))
        cancelled_ = true;
    });
  });
  if (cancelled_) throw BakeCancelled();
  // Integer sums: the order of this reduction does not change a bit.
  total.clear();
  for (auto& l : locals)
    if (l) total.add(*l);
  for (const PhotonStats& s : local_stats) stats += s;
}

// The volume accumulators, made on first use: the live mode, the reference and the view build a
// Baker for its caster alone and never pay for them.
void Baker::ensureAccumulators() {
  if (acc_->grid_total || acc_->shell_total || acc_->vdb_total) return;
  const format::AssetHeader& h = header_;
  const float r_b = caster_.bound_radius;
  const double flux = M_PI * double(r_b) * r_b / double(photons_);
  if (h.volume_type == format::VolumeType::Grid) {
    acc_->grid_total = std::make_unique<GridDeposit>(caster_.bound_centre, h.volume_radius, h.grid_resolution, flux);
  } else if (h.volume_type == format::VolumeType::Sparse) {
    const float voxel = 2.0f * h.volume_radius / float(h.grid_resolution);
    acc_->vdb_total = std::make_unique<VdbDeposit>(caster_.bound_centre - glm::vec3(h.volume_radius), voxel,
                                                   h.grid_resolution, caster_.bound_centre, flux);
  } else {
    acc_->shell_sphere = std::make_unique<GeodesicSphere>(h.shell_level);
    acc_->shell_total =
        std::make_unique<ShellDeposit>(caster_.bound_centre, r_b, radii_, *acc_->shell_sphere, M_PI / double(photons_));
  }
}

void Baker::bakeSample(std::uint32_t index, std::vector<format::Cell>& cells, PhotonStats& stats,
                       std::uint64_t& cell_updates, BakeObserver* observer) {
  ensureAccumulators();
  if (acc_->vdb_total) throw InputError("bakeSample: a vdb volume has no dense cells; use bakeSamplePayload");
  if (acc_->grid_total) {
    traceSample(index, photons_, *acc_->grid_total, stats, observer, index);
    acc_->grid_total->finalize(cells);
    cell_updates += acc_->grid_total->cellUpdates();
  } else {
    traceSample(index, photons_, *acc_->shell_total, stats, observer, index);
    acc_->shell_total->finalize(cells);
    cell_updates += acc_->shell_total->cellUpdates();
  }
}

void Baker::bakeSamplePayload(std::uint32_t index, std::vector<std::uint8_t>& payload, BakeSummary& summary,
                              BakeObserver* observer) {
  ensureAccumulators();
  if (acc_->vdb_total) {
    traceSample(index, photons_, *acc_->vdb_total, summary.stats, observer, index);
    summary.cell_updates += acc_->vdb_total->cellUpdates();
    const VolumeDesc& v = desc_.bake.volume;
    SparseCookStats cooked;
    acc_->vdb_total->cook(SparseCookSettings{v.tolerance, v.coarsen, v.levels, header_.encoding}, payload, cooked);
    for (std::size_t l = 0; l < cooked.bricks.size(); ++l) summary.bricks[l] += cooked.bricks[l];
    summary.active_voxels += cooked.active_voxels;
    return;
  }
  std::vector<format::Cell> cells;
  bakeSample(index, cells, summary.stats, summary.cell_updates, observer);
  format::encodeCells(header_.encoding, cells.data(), cells.size(), payload);
}

BakeSummary Baker::bakeToFile(const std::string& path, BakeObserver* observer, const format::AssetView* reuse,
                              bool resume) {
  const auto start = std::chrono::steady_clock::now();
  // Samples of the old asset by geodesic index: the vertices of level k are the first vertices
  // of level k+1 (paper 003 §4.1), and a sample's photons depend only on its index.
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
      throw InputError(msg);
    }
    for (std::size_t k = 0; k < reuse->sampleCount(); ++k)
      for (std::size_t i = 0; i < lights_.size(); ++i)
        if (lights_[i].geodesic_index == reuse->lights()[k].geodesic_index && lights_[i].direction == reuse->lights()[k].direction)
          reusable[i] = reuse->payloadBytes(k), reusable_size[i] = reuse->payloadSize(k);
  }
  format::AssetWriter writer;
  writer.keepPartial(keep_partial_);
  if (format::Status s = writer.open(path, header_, lights_, radii_,
                                     header_.symmetry == format::Symmetry::Sphere ? format::LightDomain{} : desc_.bake.domain,
                                     axis_, resume ? format::WriteMode::Resume : format::WriteMode::Fresh);
      !s.ok())
    throw InputError(s.message);
  BakeSummary summary;
  summary.resumed = writer.resumedSamples();
  summary.samples = std::uint32_t(lights_.size());
  summary.photons_per_sample = photons_;
  std::vector<format::Cell> cells;
  std::vector<std::uint8_t> payload;
  for (std::uint32_t i = 0; i < lights_.size(); ++i) {
    if (writer.hasSample(i)) continue;  // finished before the interruption (resume)
    if (reusable[i] != nullptr) {
      ++summary.reused;
      if (format::Status s = writer.writeEncodedSample(i, reusable[i], reusable_size[i]); !s.ok())
        throw InputError(s.message);
      continue;
    }
    if (header_.volume_type == format::VolumeType::Sparse) {
      bakeSamplePayload(i, payload, summary, observer);
      if (format::Status s = writer.writeEncodedSample(i, payload.data(), payload.size()); !s.ok()) throw InputError(s.message);
      continue;
    }
    bakeSample(i, cells, summary.stats, summary.cell_updates, observer);
    if (format::Status s = writer.writeSample(i, cells.data(), cells.size()); !s.ok()) throw InputError(s.message);
  }
  if (format::Status s = writer.finish(); !s.ok()) throw InputError(s.message);
  summary.bytes = writer.bytesWritten();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

PhotonStats Baker::traceOnly(std::uint32_t index, std::uint64_t count, std::vector<RayRecord>* rays,
                             std::vector<RayRecord>* deposit_segments, std::vector<float>* deposit_lengths) {
  const format::LightSample& light = lights_[index];
  const PhotonSource source(glm::vec3(light.direction[0], light.direction[1], light.direction[2]),
                            caster_.bound_centre, caster_.bound_radius, photons_, desc_.bake.seed,
                            light.geodesic_index);
  if (rays != nullptr || deposit_segments != nullptr) {  // recording: one thread, in photon order
    PhotonStats stats;
    RecordingSink rec{deposit_segments, deposit_lengths};
    NullSink null;
    for (std::uint64_t i = 0; i < count; ++i) {
      if (deposit_segments != nullptr)
        tracePhoton(*scene_, path_, source, desc_.bake.seed, light.geodesic_index, i, rec, stats, rays);
      else
        tracePhoton(*scene_, path_, source, desc_.bake.seed, light.geodesic_index, i, null, stats, rays);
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
        tracePhoton(*scene_, path_, source, desc_.bake.seed, light.geodesic_index, i, null, st);
    });
  });
  PhotonStats stats;
  for (const PhotonStats& s : local_stats) stats += s;
  return stats;
}

std::uint64_t Baker::depositOnly(const std::vector<RayRecord>& segments, const std::vector<float>& lengths) {
  auto run = [&](auto& total, auto& locals) {
    for (auto& l : locals)
      if (l) l->clear();
    tbb::task_arena arena(threads_);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, segments.size(), 4096), [&](const auto& r) {
        auto& mine = locals.local();
        if (!mine) mine = std::make_unique<std::remove_reference_t<decltype(total)>>(total), mine->clear();
        for (std::size_t i = r.begin(); i != r.end(); ++i)
          mine->segment(segments[i].origin, segments[i].direction, lengths[i], glm::vec3(1.0f));
      });
    });
    std::uint64_t updates = 0;
    for (auto& l : locals)
      if (l) updates += l->cellUpdates();
    return updates;
  };
  ensureAccumulators();
  if (acc_->vdb_total) return run(*acc_->vdb_total, acc_->vdb_local);
  return acc_->grid_total ? run(*acc_->grid_total, acc_->grid_local) : run(*acc_->shell_total, acc_->shell_local);
}

}  // namespace caustica
