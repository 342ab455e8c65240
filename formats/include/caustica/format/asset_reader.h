#pragma once
// Validating reader for asset formats v1 to v5 (formats/SPEC.md). It checks magic, version,
// bounds, sizes, checksums and the header's consistency, and reports a Status; it never throws,
// never aborts and never reads outside the buffer.
//
// Checksums of the metadata sections are always verified when an asset is opened. Those of the
// payloads (most of the file) are verified up front by default, or deferred: then the structure
// of every payload is still validated at once (sizes, sparse indices, a wavefront's sections
// inside its payload), and verifySample(i) checks sample i's checksum, and a wavefront's every
// record, block and tree link, when its user asks (the runtime does so once per sample, on first
// use), so that opening a large memory-mapped asset reads only what is looked up.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "caustica/format/asset.h"
#include "caustica/format/brick_layout.h"
#include "caustica/format/cell_encoding.h"
#include "caustica/format/file_io.h"
#include "caustica/format/wavefront_layout.h"

namespace caustica::format {

namespace detail {
class PayloadCodec;  // formats/src/payloads: each volume kind's payload rules
}

enum class PayloadCheck { UpFront, Deferred };

// A validated view over an asset held in memory by someone else.
class AssetView {
 public:
  [[nodiscard]] const AssetHeader& header() const noexcept { return header_; }
  [[nodiscard]] const std::vector<LightSample>& lights() const noexcept { return lights_; }
  [[nodiscard]] const std::vector<float>& shellRadii() const noexcept { return radii_; }
  [[nodiscard]] const LightDomain& domain() const noexcept { return domain_; }
  [[nodiscard]] const LightHierarchy& hierarchy() const noexcept { return hierarchy_; }
  [[nodiscard]] const SymmetryAxis& symmetryAxis() const noexcept { return axis_; }
  [[nodiscard]] std::size_t sampleCount() const noexcept { return lights_.size(); }
  // The payload of light sample i as float cells (cellsPerSample() of them); null unless the
  // encoding is Float32RgbOct16 and the volume dense.
  [[nodiscard]] const Cell* payload(std::size_t i) const noexcept {
    return header_.encoding == Encoding::Float32RgbOct16 && cells_per_sample_ > 0
               ? reinterpret_cast<const Cell*>(payloads_[i]) : nullptr;
  }
  // The byte size of payload i, and (sparse volumes only) its validated brick layout.
  [[nodiscard]] std::uint64_t payloadSize(std::size_t i) const noexcept { return payload_sizes_[i]; }
  [[nodiscard]] const BrickPayload& bricks(std::size_t i) const noexcept { return bricks_[i]; }
  // Wavefront assets only: payload i's validated layout.
  [[nodiscard]] const WavefrontPayload& wavefront(std::size_t i) const noexcept { return waves_[i]; }
  // The encoded bytes of light sample i (dense: cellsPerSample() * cellBytes(encoding)) and one
  // value of a dense payload.
  [[nodiscard]] const std::uint8_t* payloadBytes(std::size_t i) const noexcept { return payloads_[i]; }
  // The fluence channel (header channels & kChannelFluence): whether the asset has it, and dense
  // payload i's fluence cells (cellsPerSample() of them, after its g cells; null without the
  // channel or for a sparse volume, whose bricks(i).fluence holds them).
  [[nodiscard]] bool hasFluence() const noexcept { return (header_.channels & kChannelFluence) != 0; }
  [[nodiscard]] const std::uint8_t* fluenceBytes(std::size_t i) const noexcept {
    return hasFluence() && cells_per_sample_ > 0 ? payloads_[i] + cells_per_sample_ * cellBytes(header_.encoding) : nullptr;
  }
  [[nodiscard]] Cell cell(std::size_t i, std::size_t index) const noexcept;
  [[nodiscard]] std::uint64_t cellsPerSample() const noexcept { return cells_per_sample_; }
  [[nodiscard]] std::size_t totalBytes() const noexcept { return total_bytes_; }
  [[nodiscard]] std::uint32_t version() const noexcept { return version_; }
  // The caster's mesh report (v2 assets of mesh casters); null when absent.
  [[nodiscard]] const MeshRecord* mesh() const noexcept { return has_mesh_ ? &mesh_ : nullptr; }
  // A shard of a bake (SHRD, `caustica bake --shard`): which samples of the whole asset it holds.
  [[nodiscard]] const ShardRecord& shard() const noexcept { return shard_; }
  // Checks payload i against its checksum, and a wavefront payload's whole structure (cheap to
  // call again: it recomputes). With PayloadCheck::Deferred a wavefront payload must pass it
  // before wavefront(i) is followed past its section pointers.
  [[nodiscard]] Status verifySample(std::size_t i) const;
  // Payload i's checksum alone (the runtime then decodes a compact payload, which checks the rest).
  [[nodiscard]] Status verifyChecksum(std::size_t i) const;

 private:
  friend Status parseAsset(const std::uint8_t*, std::size_t, AssetView&, PayloadCheck);
  friend class detail::PayloadCodec;  // fills bricks_ and waves_
  AssetHeader header_;
  std::vector<LightSample> lights_;
  std::vector<float> radii_;
  LightDomain domain_;
  LightHierarchy hierarchy_;
  SymmetryAxis axis_;
  std::vector<const std::uint8_t*> payloads_;
  std::vector<std::uint64_t> payload_sizes_;
  std::vector<std::uint32_t> payload_crcs_;
  MeshRecord mesh_;
  bool has_mesh_ = false;
  ShardRecord shard_;
  std::uint32_t version_ = 0;
  std::vector<BrickPayload> bricks_;
  std::vector<WavefrontPayload> waves_;
  std::uint64_t cells_per_sample_ = 0;
  std::size_t total_bytes_ = 0;
};

// Validates `data` (which must outlive `out`) and fills `out`. The buffer must be 4-byte aligned.
[[nodiscard]] Status parseAsset(const std::uint8_t* data, std::size_t size, AssetView& out,
                                PayloadCheck check = PayloadCheck::UpFront);

// An asset that owns its bytes: a file memory-mapped (file_io.h), or a copy of a buffer.
class AssetFile {
 public:
  [[nodiscard]] static Status open(const std::string& path, AssetFile& out, PayloadCheck check = PayloadCheck::UpFront);
  [[nodiscard]] static Status fromBytes(std::vector<std::uint8_t> bytes, AssetFile& out,
                                        PayloadCheck check = PayloadCheck::UpFront);
  [[nodiscard]] const AssetView& view() const noexcept { return view_; }

 private:
  MappedFile mapped_;
  std::vector<std::uint8_t> bytes_;
  AssetView view_;
};

}  // namespace caustica::format
