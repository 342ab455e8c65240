#include "caustica/baker/baker.h"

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

Baker::Baker(const SceneDesc& scene, const BakeOptions& options)
    : caster_(std::make_unique<Caster>(scene.caster)),
      plan_(planBake(scene, options, *caster_)),
      keep_partial_(options.keep_partial),
      samples_(makeSampleBaker(plan_, *caster_)) {
  if (!samples_) throw Error("bake.volume: a volume type this baker cannot bake");
  checkHarmonicPlan(plan_);
  sealPlan(plan_, *caster_);
}

Baker::~Baker() = default;

void Baker::bakeSample(std::uint32_t index, std::vector<format::Cell>& cells, PhotonStats& stats, BakeObserver* observer) {
  if (!samples_->bakeCells(index, cells, stats, observer))
    throw Error("bakeSample: a vdb or wavefront volume has no dense cells; use bakeSamplePayload");
}

void Baker::bakeSamplePayload(std::uint32_t index, std::vector<std::uint8_t>& payload, BakeSummary& summary,
                              BakeObserver* observer) {
  samples_->bake(index, payload, summary, observer);
}

std::vector<std::uint32_t> shardSamples(std::uint32_t total, const ShardSpec& spec) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = spec.index; spec.count > 0 && i < total; i += spec.count) out.push_back(i);
  return out;
}

BakeSummary Baker::bakeToFile(const std::string& path, BakeObserver* observer, const format::AssetView* reuse,
                              bool resume, const ShardSpec* shard) {
  if (plan_.adaptive && shard != nullptr)
    throw Error("--shard does not work with adaptive light samples (which samples a bake keeps depends on all of them)");
  if (format::harmonicOrder(plan_.header) > 0) {
    if (reuse != nullptr || resume || shard != nullptr)
      throw Error("--reuse, --resume and --shard do not work with \"encoding\": \"sh\" (its one payload is fitted from every "
                  "light sample); bake from scratch");
    return bakeHarmonics(path, observer);
  }
  if (plan_.adaptive) {
    if (reuse != nullptr || resume)
      throw Error("--reuse and --resume do not work with adaptive light samples yet (which samples an adaptive bake keeps "
                  "depends on all of them); bake from scratch");
    return bakeAdaptive(path, observer);
  }
  const auto start = std::chrono::steady_clock::now();
  // Samples of the old asset by geodesic index: the vertices of level k are the first vertices
  // of level k+1 ([003] §4.1), and a sample's photons depend only on its index.
  std::vector<const std::uint8_t*> reusable(plan_.lights.size(), nullptr);
  std::vector<std::uint64_t> reusable_size(plan_.lights.size(), 0);
  if (reuse != nullptr) {
    const format::AssetHeader& old = reuse->header();
    if (old.scene_hash != plan_.header.scene_hash || old.volume_type != plan_.header.volume_type || old.encoding != plan_.header.encoding ||
        cellsPerSample(old) != cellsPerSample(plan_.header) || old.grid_resolution != plan_.header.grid_resolution ||
        old.lod_levels != plan_.header.lod_levels) {
      char msg[200];
      std::snprintf(msg, sizeof msg,
                    "--reuse: the old asset was baked with a different caster, material, volume, photon count or seed "
                    "(scene hash %016llx, this bake %016llx); bake from scratch",
                    (unsigned long long)old.scene_hash, (unsigned long long)plan_.header.scene_hash);
      throw Error(msg);
    }
    for (std::size_t k = 0; k < reuse->sampleCount(); ++k)
      for (std::size_t i = 0; i < plan_.lights.size(); ++i)
        if (plan_.lights[i].geodesic_index == reuse->lights()[k].geodesic_index && plan_.lights[i].direction == reuse->lights()[k].direction) {
          if (format::Status s = reuse->verifySample(k); !s.ok()) throw Error("--reuse: " + s.message);
          reusable[i] = reuse->payloadBytes(k), reusable_size[i] = reuse->payloadSize(k);
        }
  }
  // The samples to write: all, or one shard's (written as its samples 0, 1, ...).
  std::vector<std::uint32_t> todo;
  format::AssetMetadata meta = metadata(plan_.lights);
  if (shard != nullptr) {
    if (shard->count == 0 || shard->index >= shard->count)
      throw Error("--shard I/N needs 1 <= I <= N (the shards are numbered from 1)");
    todo = shardSamples(std::uint32_t(plan_.lights.size()), *shard);
    if (todo.empty())
      throw Error("--shard " + std::to_string(shard->index + 1) + "/" + std::to_string(shard->count) + ": the bake has " +
                  std::to_string(plan_.lights.size()) + " light samples, fewer than the shards, so this shard would hold none");
    meta.lights.clear();
    for (std::uint32_t i : todo) meta.lights.push_back(plan_.lights[i]);
    meta.shard = format::ShardRecord{true, shard->index, shard->count, std::uint32_t(plan_.lights.size()), todo};
  } else {
    todo.resize(plan_.lights.size());
    for (std::uint32_t i = 0; i < todo.size(); ++i) todo[i] = i;
  }
  format::AssetWriter writer;
  writer.keepPartial(keep_partial_);
  if (format::Status s = writer.open(path, meta, resume ? format::WriteMode::Resume : format::WriteMode::Fresh); !s.ok())
    throw Error(s.message, Error::Kind::Io);
  BakeSummary summary;
  summary.resumed = writer.resumedSamples();
  summary.samples = std::uint32_t(todo.size());
  summary.photons_per_sample = plan_.photons;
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

}  // namespace caustica
