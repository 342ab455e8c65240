#pragma once
// What the format knows of one volume kind: its header fields, its dense cells (if any), and how
// a light sample's payload is validated when read and before it is written. One class per kind
// (grid_payload.cpp, shell_payload.cpp, sparse_payload.cpp, wavefront_payload.cpp), chosen by the
// one registry, payloadCodec(); the reader and the writer ask it and never test the kind
// themselves. Private to formats/src (docs/DESIGN.md "Layout": a kind's layers).
#include <cstdint>
#include <vector>

#include "caustica/format/asset.h"
#include "caustica/format/asset_reader.h"
#include "caustica/format/volume_kind.h"

namespace caustica::format::detail {

class PayloadCodec {
 public:
  virtual ~PayloadCodec() = default;

  // The kind's name in messages and scenes ("grid", "shells", "vdb", "wavefront").
  [[nodiscard]] virtual const char* name() const noexcept = 0;
  // The header fields that are this kind's, in range (the reader checks the common ones).
  [[nodiscard]] virtual Status checkHeader(const AssetHeader& h) const = 0;
  // Dense cells of one light sample (0: the kind stores none, its payloads are encoded).
  [[nodiscard]] virtual std::uint64_t cellsPerSample(const AssetHeader&) const noexcept { return 0; }
  // Whether the asset holds shell radii (the RADI section), a fluence channel may be stored, the
  // samples are beams (not cells), the header gives levels of detail, and the oldest format version that has the kind.
  [[nodiscard]] virtual bool storesShellRadii() const noexcept { return false; }
  [[nodiscard]] virtual bool carriesFluence() const noexcept { return true; }
  [[nodiscard]] virtual bool holdsBeams() const noexcept { return false; }
  [[nodiscard]] virtual bool hasLevelsOfDetail() const noexcept { return false; }
  [[nodiscard]] virtual std::uint32_t oldestVersion() const noexcept { return 1; }

  // Reader: sizes the view's per-sample layouts for `samples` light samples.
  virtual void prepareView(AssetView&, std::size_t /*samples*/) const {}
  // Reader: validates the payload of light sample `index` (`size` bytes at `data`, at file offset
  // `offset`) and records its layout in `out`; `deep`: every record now, not on first use.
  [[nodiscard]] virtual Status readPayload(const std::uint8_t* data, std::uint64_t size, std::uint64_t offset, std::size_t index,
                                           std::uint32_t version, bool deep, AssetView& out) const = 0;
  // AssetView::verifySample(): what was deferred at open, beyond the checksum.
  [[nodiscard]] virtual Status verifyPayload(const AssetView&, std::size_t /*index*/) const { return Status::success(); }

  // Writer: whether a sample may be handed as float cells (AssetWriter::writeSample), and the
  // checks of an encoded payload before it is written (its structure; no non-finite value).
  [[nodiscard]] virtual bool writesCells() const noexcept { return false; }
  [[nodiscard]] virtual Status checkEncoded(const std::uint8_t* bytes, std::uint64_t size, const AssetHeader& h) const = 0;

  // describePayloads() (volume_kind.h): the kind's facts, appended to `out`.
  virtual void describe(const AssetView& view, std::vector<PayloadFact>& out) const = 0;

 protected:
  // The view's per-kind tables, which only the codecs fill.
  static std::vector<BrickPayload>& bricksOf(AssetView& v) noexcept { return v.bricks_; }
  static std::vector<WavefrontPayload>& wavesOf(AssetView& v) noexcept { return v.waves_; }
};

// The registry: the codec of `type`, or null for a value no kind has.
[[nodiscard]] const PayloadCodec* payloadCodec(VolumeType type) noexcept;

// A status of `code` whose message is `message`.
[[nodiscard]] inline Status payloadError(ErrorCode code, std::string message) { return Status{code, std::move(message)}; }

// No non-finite value among `count` encoded cells at `bytes` (payload `index`'s message).
[[nodiscard]] Status checkFiniteCells(Encoding encoding, const std::uint8_t* bytes, std::uint64_t count);

// A fact of one number, or of a list.
[[nodiscard]] inline PayloadFact fact(std::string key, double value, PayloadFact::Type type = PayloadFact::Type::Integer) {
  return PayloadFact{std::move(key), {value}, type, false};
}
[[nodiscard]] inline PayloadFact factList(std::string key, std::vector<double> values, PayloadFact::Type type) {
  return PayloadFact{std::move(key), std::move(values), type, true};
}

}  // namespace caustica::format::detail
