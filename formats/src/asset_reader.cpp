#include "caustica/format/asset_reader.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "caustica/format/brick_layout.h"
#include "caustica/format/byte_io.h"
#include "caustica/format/cell_encoding.h"
#include "caustica/format/crc32.h"
#include "caustica/format/wavefront_layout.h"
#include "payloads/payload_codec.h"

namespace caustica::format {

std::uint64_t cellsPerSample(const AssetHeader& h) noexcept {
  const detail::PayloadCodec* codec = detail::payloadCodec(h.volume_type);
  return codec != nullptr ? codec->cellsPerSample(h) : 0;
}

namespace {

Status fail(ErrorCode code, std::string message) { return Status{code, std::move(message)}; }

bool finitePositive(float v) { return std::isfinite(v) && v > 0.0f; }

Status checkHeader(const AssetHeader& h) {
  if (h.material != MaterialType::Dielectric && h.material != MaterialType::Metal)
    return fail(ErrorCode::Corrupted, "unknown material type " + std::to_string(unsigned(h.material)));
  if (h.encoding != Encoding::Float32RgbOct16 && h.encoding != Encoding::HalfRgbOct16 &&
      h.encoding != Encoding::Rgb9e5Oct16 && h.encoding != Encoding::CompactWave && h.encoding != Encoding::HarmonicHalf)
    return fail(ErrorCode::UnsupportedVersion,
                "unknown payload encoding " + std::to_string(unsigned(h.encoding)));
  if (h.encoding == Encoding::CompactWave && h.volume_type != VolumeType::Wavefront)
    return fail(ErrorCode::Corrupted, "the compact encoding is for wavefront payloads only");
  if (!finitePositive(h.bounding_radius) || !finitePositive(h.volume_radius) ||
      !finitePositive(h.metres_per_unit))
    return fail(ErrorCode::Corrupted, "header has a non-positive or non-finite radius or unit");
  for (float c : h.centre)
    if (!std::isfinite(c)) return fail(ErrorCode::Corrupted, "header centre is not finite");
  if (h.geodesic_level > kMaxLightLevel)
    return fail(ErrorCode::Corrupted, "geodesic level above " + std::to_string(kMaxLightLevel));
  if ((h.channels & ~kChannelFluence) != 0) return fail(ErrorCode::Corrupted, "unknown channels in the header");
  for (float k : h.light_extinction)
    if (!(std::isfinite(k) && k >= 0.0f)) return fail(ErrorCode::Corrupted, "header light extinction is negative or not finite");
  if (h.channels == 0 && (h.light_extinction[0] != 0.0f || h.light_extinction[1] != 0.0f || h.light_extinction[2] != 0.0f))
    return fail(ErrorCode::Corrupted, "header light extinction without a fluence channel");
  // The kind's own fields (payloads/): its codec.
  const detail::PayloadCodec* codec = detail::payloadCodec(h.volume_type);
  if (codec == nullptr) return fail(ErrorCode::Corrupted, "unknown volume type " + std::to_string(unsigned(h.volume_type)));
  if (h.channels != 0 && !codec->carriesFluence())
    return fail(ErrorCode::Corrupted, std::string("a ") + codec->name() + " asset has no fluence channel (its beams are the light)");
  if (h.encoding == Encoding::HarmonicHalf) {
    // One payload for all light directions: a dense volume of a caster without symmetry.
    if (h.volume_type != VolumeType::Grid && h.volume_type != VolumeType::Shells)
      return fail(ErrorCode::Corrupted, "the spherical-harmonic encoding is for grid and shell volumes only");
    if (h.lod_levels < 1 || h.lod_levels > kMaxHarmonicOrder)
      return fail(ErrorCode::Corrupted, "spherical-harmonic order out of range [1, " + std::to_string(kMaxHarmonicOrder) + "]");
    if (h.symmetry != Symmetry::None || h.channels != 0)
      return fail(ErrorCode::Corrupted, "a spherical-harmonic asset has no symmetry and no fluence channel");
  } else if (codec->hasLevelsOfDetail() != (h.lod_levels != 0)) {
    return fail(ErrorCode::Corrupted, "levels of detail given for a dense volume or missing for a sparse one");
  }
  if (Status s = codec->checkHeader(h); !s.ok()) return s;
  return Status::success();
}

// True when [offset, offset + size) lies inside a buffer of `total` bytes, without overflow.
bool inBounds(std::uint64_t offset, std::uint64_t size, std::uint64_t total) {
  return offset <= total && size <= total - offset;
}

}  // namespace

Status parseAsset(const std::uint8_t* data, std::size_t size, AssetView& out, PayloadCheck check) {
  out = AssetView{};
  if (size == 0) return fail(ErrorCode::NotAnAsset, "not a Caustica asset (empty)");
  if (data == nullptr) return fail(ErrorCode::InvalidArgument, "null buffer");
  if (reinterpret_cast<std::uintptr_t>(data) % alignof(Cell) != 0)
    return fail(ErrorCode::InvalidArgument, "asset buffer is not 4-byte aligned");

  // 1. Preamble: magic, version, where the table of contents is.
  if (size < 8 || std::memcmp(data, kMagic, 8) != 0)
    return fail(ErrorCode::NotAnAsset, "not a Caustica asset (bad magic)");
  if (size < kPreambleBytes) return fail(ErrorCode::Truncated, "truncated: preamble incomplete");
  const std::uint32_t version = loadU32(data + 8);
  if (version < kOldestReadableVersion || version > kFormatVersion)
    return fail(ErrorCode::UnsupportedVersion, "unsupported format version " + std::to_string(version) + " (this reader reads " +
                                                   std::to_string(kOldestReadableVersion) + " to " +
                                                   std::to_string(kFormatVersion) + ")");
  out.version_ = version;
  const std::uint64_t toc_offset = loadU64(data + 16);
  const std::uint32_t toc_count = loadU32(data + 24);
  const std::uint32_t toc_crc = loadU32(data + 28);
  if (toc_count > size / kTocEntryBytes ||
      !inBounds(toc_offset, std::uint64_t(toc_count) * kTocEntryBytes, size))
    return fail(ErrorCode::Truncated, "truncated: table of contents lies outside the file");
  if (crc32(data + toc_offset, toc_count * kTocEntryBytes) != toc_crc)
    return fail(ErrorCode::Corrupted, "corrupted: table of contents checksum mismatch");

  // 2. Table of contents: every section in bounds and matching its checksum.
  std::vector<TocEntry> toc(toc_count);
  const TocEntry* head = nullptr;
  const TocEntry* ldir = nullptr;
  const TocEntry* radi = nullptr;
  const TocEntry* domn = nullptr;
  const TocEntry* axis = nullptr;
  const TocEntry* mesh = nullptr;
  const TocEntry* lhie = nullptr;
  const TocEntry* shrd = nullptr;
  for (std::uint32_t i = 0; i < toc_count; ++i) {
    toc[i] = decodeTocEntry(data + toc_offset + std::uint64_t(i) * kTocEntryBytes);
    const TocEntry& e = toc[i];
    if (e.offset < kPreambleBytes || !inBounds(e.offset, e.size, size))
      return fail(ErrorCode::Truncated, "truncated: section " + std::to_string(i) + " lies outside the file");
    // Payload checksums may wait for verifySample(); metadata is always checked here.
    if ((e.tag != kTagSample || check == PayloadCheck::UpFront) && crc32(data + e.offset, e.size) != e.crc)
      return fail(ErrorCode::Corrupted, "corrupted: checksum mismatch in section " + std::to_string(i));
    const TocEntry** slot = e.tag == kTagHeader ? &head : e.tag == kTagLights ? &ldir
                          : e.tag == kTagRadii  ? &radi : e.tag == kTagDomain ? &domn : e.tag == kTagAxis ? &axis
                          : e.tag == kTagMesh && version >= 2 ? &mesh : e.tag == kTagHierarchy && version >= 3 ? &lhie
                          : e.tag == kTagShard && version >= 5 ? &shrd
                                                               : nullptr;
    if (slot != nullptr) {
      if (*slot != nullptr) return fail(ErrorCode::Corrupted, "corrupted: duplicate section");
      *slot = &e;
    } else if (e.tag != kTagSample) {
      return fail(ErrorCode::Corrupted, "corrupted: unknown section tag");
    }
  }
  if (head == nullptr || ldir == nullptr)
    return fail(ErrorCode::Corrupted, "corrupted: header or light table missing");

  // 3. Header and light samples.
  if (head->size != (version >= 5 ? kHeaderBytes : kHeaderBytesV4)) return fail(ErrorCode::Corrupted, "corrupted: header size");
  out.header_ = decodeHeader(data + head->offset, version >= 5);
  if (Status s = checkHeader(out.header_); !s.ok()) return s;
  const AssetHeader& h = out.header_;
  const detail::PayloadCodec& codec = *detail::payloadCodec(h.volume_type);  // checkHeader() knew it
  if (ldir->size == 0 || ldir->size % kLightSampleBytes != 0)
    return fail(ErrorCode::Corrupted, "corrupted: light table size");
  const std::size_t n_lights = ldir->size / kLightSampleBytes;
  if (h.encoding == Encoding::HarmonicHalf && n_lights != 1)
    return fail(ErrorCode::Corrupted, "corrupted: a spherical-harmonic asset holds one payload (one light table entry)");
  const std::uint64_t geodesic_vertices = geodesicVertexCount(h.geodesic_level);
  out.lights_.resize(n_lights);
  for (std::size_t i = 0; i < n_lights; ++i) {
    LightSample s = decodeLightSample(data + ldir->offset + i * kLightSampleBytes);
    const float len2 = s.direction[0] * s.direction[0] + s.direction[1] * s.direction[1] +
                       s.direction[2] * s.direction[2];
    if (s.geodesic_index >= geodesic_vertices || !(std::fabs(len2 - 1.0f) < 1e-3f))
      return fail(ErrorCode::Corrupted, "corrupted: light sample " + std::to_string(i));
    out.lights_[i] = s;
  }

  // 4. Shell radii: positive and strictly increasing, the last equal to volume_radius.
  if (codec.storesShellRadii()) {
    if (radi == nullptr || radi->size != std::uint64_t(h.shell_count) * 4)
      return fail(ErrorCode::Corrupted, "corrupted: shell radii missing or of the wrong size");
    out.radii_.resize(h.shell_count);
    for (std::uint32_t i = 0; i < h.shell_count; ++i) {
      out.radii_[i] = loadF32(data + radi->offset + 4ull * i);
      if (!finitePositive(out.radii_[i]) || (i > 0 && !(out.radii_[i] > out.radii_[i - 1])))
        return fail(ErrorCode::Corrupted, "corrupted: shell radii not increasing");
    }
  } else if (radi != nullptr) {
    return fail(ErrorCode::Corrupted, "corrupted: shell radii in a grid asset");
  }

  // 5. Light domain (optional; absent means the whole sphere).
  if (domn != nullptr) {
    const std::uint8_t* d = data + domn->offset;
    if (domn->size < 24) return fail(ErrorCode::Corrupted, "corrupted: light domain size");
    LightDomain& dom = out.domain_;
    dom.type = DomainType(loadU32(d));
    dom.axis = {loadF32(d + 4), loadF32(d + 8), loadF32(d + 12)};
    dom.cos_angle = loadF32(d + 16);
    const std::uint32_t count = loadU32(d + 20);
    if ((dom.type != DomainType::Cone && dom.type != DomainType::List) || domn->size != 24 + 12ull * count ||
        !std::isfinite(dom.cos_angle) || dom.cos_angle < -1.0f || dom.cos_angle > 1.0f)
      return fail(ErrorCode::Corrupted, "corrupted: light domain");
    for (std::uint32_t k = 0; k < count; ++k)
      dom.directions.push_back({loadF32(d + 24 + 12 * k), loadF32(d + 28 + 12 * k), loadF32(d + 32 + 12 * k)});
    for (const auto& v : dom.directions)
      if (!(std::fabs(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] - 1.0f) < 1e-3f)) return fail(ErrorCode::Corrupted, "corrupted: light domain");
    const auto& a = dom.axis;
    if (!(std::fabs(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] - 1.0f) < 1e-3f) || (dom.type == DomainType::List && count == 0))
      return fail(ErrorCode::Corrupted, "corrupted: light domain");
  }

  // 6. Symmetry: an axial asset names its axis and reference direction.
  if (h.symmetry != Symmetry::None && h.symmetry != Symmetry::Sphere && h.symmetry != Symmetry::Axial)
    return fail(ErrorCode::Corrupted, "corrupted: unknown symmetry");
  if ((h.symmetry == Symmetry::Axial) != (axis != nullptr) || (axis != nullptr && axis->size != 24))
    return fail(ErrorCode::Corrupted, "corrupted: symmetry axis missing or misplaced");
  if (axis != nullptr) {
    const std::uint8_t* d = data + axis->offset;
    out.axis_.axis = {loadF32(d), loadF32(d + 4), loadF32(d + 8)};
    out.axis_.reference = {loadF32(d + 12), loadF32(d + 16), loadF32(d + 20)};
    const auto& a = out.axis_.axis;
    const auto& r = out.axis_.reference;
    if (!(std::fabs(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] - 1.0f) < 1e-3f) ||
        !(std::fabs(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] - 1.0f) < 1e-3f) ||
        !(std::fabs(a[0] * r[0] + a[1] * r[1] + a[2] * r[2]) < 1e-3f))
      return fail(ErrorCode::Corrupted, "corrupted: symmetry axis");
  }

  // 6b. Adaptive light samples (v3, optional): geodesic samples of the whole sphere, each vertex
  //     once, every vertex of the base level among them (format/asset.h LightHierarchy).
  if (lhie != nullptr) {
    if (lhie->size != 8) return fail(ErrorCode::Corrupted, "corrupted: light hierarchy size");
    const std::uint8_t* d = data + lhie->offset;
    out.hierarchy_.adaptive = true;
    out.hierarchy_.base_level = loadU32(d);
    if (loadU32(d + 4) != 0 || out.hierarchy_.base_level > h.geodesic_level || h.symmetry != Symmetry::None || domn != nullptr)
      return fail(ErrorCode::Corrupted, "corrupted: light hierarchy");
    std::vector<bool> seen(geodesic_vertices, false);
    for (const LightSample& s : out.lights_) {
      if (seen[s.geodesic_index]) return fail(ErrorCode::Corrupted, "corrupted: light hierarchy repeats a vertex");
      seen[s.geodesic_index] = true;
    }
    for (std::uint64_t v = 0; v < geodesicVertexCount(out.hierarchy_.base_level); ++v)
      if (!seen[v]) return fail(ErrorCode::Corrupted, "corrupted: light hierarchy lacks a vertex of its base level");
  }

  // 7. The caster's mesh report (v2, optional).
  if (mesh != nullptr) {
    if (mesh->size != kMeshRecordBytes) return fail(ErrorCode::Corrupted, "corrupted: mesh record size");
    out.mesh_ = decodeMeshRecord(data + mesh->offset);
    out.has_mesh_ = true;
  }

  // 7b. A shard's record (v5, optional): one whole-asset index per light sample, increasing.
  if (shrd != nullptr) {
    const std::uint8_t* d = data + shrd->offset;
    if (shrd->size != 16 + 4ull * n_lights) return fail(ErrorCode::Corrupted, "corrupted: shard record size");
    if (lhie != nullptr) return fail(ErrorCode::Corrupted, "corrupted: a shard of adaptive light samples");
    ShardRecord& r = out.shard_;
    r.present = true;
    r.index = loadU32(d), r.count = loadU32(d + 4), r.total = loadU32(d + 8);
    if (r.count == 0 || r.index >= r.count || r.total < n_lights || loadU32(d + 12) != 0)
      return fail(ErrorCode::Corrupted, "corrupted: shard record");
    r.indices.resize(n_lights);
    for (std::size_t k = 0; k < n_lights; ++k) {
      r.indices[k] = loadU32(d + 16 + 4 * k);
      if (r.indices[k] >= r.total || (k > 0 && r.indices[k] <= r.indices[k - 1]))
        return fail(ErrorCode::Corrupted, "corrupted: shard record's sample indices");
    }
  }

  // 8. One payload per light sample, of exactly the expected size.
  out.cells_per_sample_ = cellsPerSample(h);
  out.payloads_.assign(n_lights, nullptr);
  out.payload_sizes_.assign(n_lights, 0);
  out.payload_crcs_.assign(n_lights, 0);
  if (version < codec.oldestVersion())
    return fail(ErrorCode::Corrupted, std::string("corrupted: a ") + codec.name() + " asset of format version " + std::to_string(version));
  codec.prepareView(out, n_lights);
  for (const TocEntry& e : toc) {
    if (e.tag != kTagSample) continue;
    if (e.index >= n_lights || out.payloads_[e.index] != nullptr)
      return fail(ErrorCode::Corrupted, "corrupted: payload index");
    out.payload_sizes_[e.index] = e.size;
    out.payload_crcs_[e.index] = e.crc;
    if (Status s = codec.readPayload(data + e.offset, e.size, e.offset, e.index, version, check == PayloadCheck::UpFront, out); !s.ok())
      return s;
    out.payloads_[e.index] = data + e.offset;
  }
  for (std::size_t i = 0; i < n_lights; ++i)
    if (out.payloads_[i] == nullptr)
      return fail(ErrorCode::Truncated, "truncated: payload of light sample " + std::to_string(i) + " missing");
  out.total_bytes_ = size;
  return Status::success();
}

Cell AssetView::cell(std::size_t i, std::size_t index) const noexcept {
  return decodeCell(header_.encoding, payloads_[i], index);
}

Status AssetView::verifyChecksum(std::size_t i) const {
  if (i >= payloads_.size()) return Status{ErrorCode::InvalidArgument, "no light sample " + std::to_string(i)};
  if (crc32(payloads_[i], std::size_t(payload_sizes_[i])) != payload_crcs_[i])
    return Status{ErrorCode::Corrupted, "corrupted: checksum mismatch in the payload of light sample " + std::to_string(i)};
  return Status::success();
}

Status AssetView::verifySample(std::size_t i) const {
  if (Status s = verifyChecksum(i); !s.ok()) return s;
  if (Status s = detail::payloadCodec(header_.volume_type)->verifyPayload(*this, i); !s.ok()) {
    s.message = "light sample " + std::to_string(i) + ": " + s.message;
    return s;
  }
  return Status::success();
}

Status AssetFile::fromBytes(std::vector<std::uint8_t> bytes, AssetFile& out, PayloadCheck check) {
  out.mapped_ = MappedFile{};
  out.bytes_ = std::move(bytes);
  return parseAsset(out.bytes_.data(), out.bytes_.size(), out.view_, check);
}

Status AssetFile::open(const std::string& path, AssetFile& out, PayloadCheck check) {
  out.bytes_.clear();
  out.view_ = AssetView{};
  if (Status s = out.mapped_.open(path); !s.ok()) return s;
  Status s = parseAsset(out.mapped_.data(), out.mapped_.size(), out.view_, check);
  if (!s.ok()) s.message = path + ": " + s.message;
  return s;
}

}  // namespace caustica::format
