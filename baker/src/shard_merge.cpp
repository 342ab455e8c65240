// Joining the shards of a bake (shard_merge.h).
#include "caustica/baker/shard_merge.h"

#include <memory>

#include "caustica/baker/baker.h"
#include "caustica/baker/error.h"
#include "caustica/format/asset_reader.h"
#include "caustica/format/asset_writer.h"
#include "caustica/format/byte_io.h"

namespace caustica {
namespace {

std::string shardName(const format::ShardRecord& r) { return std::to_string(r.index + 1) + "/" + std::to_string(r.count); }

// The metadata every shard of one bake repeats, as bytes: header, shell radii, light domain,
// symmetry axis, mesh record, and the shard count and sample total.
std::vector<std::uint8_t> commonMetadata(const format::AssetView& v) {
  std::vector<std::uint8_t> b;
  format::encodeHeader(v.header(), b);
  for (float r : v.shellRadii()) format::putF32(b, r);
  const format::LightDomain& d = v.domain();
  format::putU32(b, std::uint32_t(d.type));
  for (float f : d.axis) format::putF32(b, f);
  format::putF32(b, d.cos_angle);
  for (const auto& dir : d.directions)
    for (float f : dir) format::putF32(b, f);
  for (float f : v.symmetryAxis().axis) format::putF32(b, f);
  for (float f : v.symmetryAxis().reference) format::putF32(b, f);
  if (v.mesh() != nullptr) format::encodeMeshRecord(*v.mesh(), b);
  format::putU32(b, v.shard().count);
  format::putU32(b, v.shard().total);
  return b;
}

}  // namespace

MergeSummary mergeShards(const std::vector<std::string>& parts, const std::string& output) {
  if (parts.empty()) throw Error("merge needs the shards of a bake");
  // 1. Every part opens intact and is a shard.
  std::vector<std::unique_ptr<format::AssetFile>> files;
  for (const std::string& p : parts) {
    auto f = std::make_unique<format::AssetFile>();
    if (format::Status s = format::AssetFile::open(p, *f, format::PayloadCheck::UpFront); !s.ok())
      throw Error("shard '" + p + "': " + s.message);
    if (!f->view().shard().present) throw Error("'" + p + "' is not a shard (a whole asset?): merge takes the files of bake --shard I/N");
    files.push_back(std::move(f));
  }
  // 2. All of one bake: the first shard's scene and metadata.
  const format::AssetView& first = files[0]->view();
  const std::vector<std::uint8_t> common = commonMetadata(first);
  const std::uint32_t count = first.shard().count, total = first.shard().total;
  std::vector<int> owner(count, -1);
  for (std::size_t k = 0; k < files.size(); ++k) {
    const format::AssetView& v = files[k]->view();
    const format::ShardRecord& r = v.shard();
    if (v.header().scene_hash != first.header().scene_hash) {
      char hash[64];
      std::snprintf(hash, sizeof hash, "%016llx, '%s''s %016llx", (unsigned long long)v.header().scene_hash, parts[0].c_str(),
                    (unsigned long long)first.header().scene_hash);
      throw Error("'" + parts[k] + "' is a shard of another bake (scene hash " + hash + ")");
    }
    if (commonMetadata(v) != common)
      throw Error("'" + parts[k] + "' was baked with other settings than '" + parts[0] + "' (header, volume or shard count differ)");
    if (owner[r.index] >= 0)
      throw Error("'" + parts[k] + "' and '" + parts[std::size_t(owner[r.index])] + "' are both shard " + shardName(r));
    owner[r.index] = int(k);
    if (r.indices != shardSamples(total, ShardSpec{r.index, r.count}))
      throw Error("'" + parts[k] + "' holds other light samples than shard " + shardName(r) + " does");
  }
  // 3. Every shard there.
  for (std::uint32_t i = 0; i < count; ++i)
    if (owner[i] < 0)
      throw Error("shard " + std::to_string(i + 1) + "/" + std::to_string(count) + " is missing (" + std::to_string(files.size()) +
                  " of " + std::to_string(count) + " shards given)");
  // 4. The whole asset: its light samples in order, each payload copied.
  format::AssetMetadata meta;
  meta.header = first.header();
  meta.shell_radii = first.shellRadii();
  meta.domain = first.domain();
  meta.axis = first.symmetryAxis();
  if (first.mesh() != nullptr) meta.has_mesh = true, meta.mesh = *first.mesh();
  struct Source {
    const format::AssetView* view;
    std::size_t k;
  };
  std::vector<Source> source(total);
  meta.lights.resize(total);
  for (const auto& f : files)
    for (std::size_t k = 0; k < f->view().sampleCount(); ++k) {
      const std::uint32_t i = f->view().shard().indices[k];
      meta.lights[i] = f->view().lights()[k];
      source[i] = Source{&f->view(), k};
    }
  format::AssetWriter writer;
  if (format::Status s = writer.open(output, meta); !s.ok()) throw Error(s.message, Error::Kind::Io);
  for (std::uint32_t i = 0; i < total; ++i)
    if (format::Status s = writer.writeEncodedSample(i, source[i].view->payloadBytes(source[i].k), source[i].view->payloadSize(source[i].k));
        !s.ok())
      throw Error(s.message, Error::Kind::Io);
  if (format::Status s = writer.finish(); !s.ok()) throw Error(s.message, Error::Kind::Io);
  return MergeSummary{count, total, writer.bytesWritten()};
}

}  // namespace caustica
