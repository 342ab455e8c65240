// The wavefront kind in the format: a light sample's exit rays, their derivatives, ghosts and
// tree (wavefront_layout.h), 16-byte aligned; no fluence channel (its beams are the light). A
// compact payload (encoding 4, wavefront_compact.h) is checked here as integers; the runtime
// decodes it into the layout above.
#include <algorithm>
#include <string>

#include "caustica/format/wavefront_compact.h"
#include "caustica/format/wavefront_layout.h"
#include "payload_codec.h"

namespace caustica::format::detail {
namespace {

// The payload's rays and sheets are the header's.
Status matchesHeader(const WavefrontPayload& w, const AssetHeader& h, ErrorCode code, const std::string& what) {
  if (w.rays != h.grid_resolution || w.sheets != h.shell_count) return payloadError(code, what + " disagrees with the header");
  return Status::success();
}

// A compact payload: its layout (deep: every stream decoded and checked), and in `w` what the
// view tells of it without decoding (rays, sheets, derivatives; no section pointers).
Status readCompact(const std::uint8_t* data, std::uint64_t size, const AssetHeader& h, bool deep, WavefrontPayload& w) {
  CompactWavefront decoded;
  if (Status s = parseCompactWavefront(data, size, h, deep ? &decoded : nullptr); !s.ok()) return s;
  w = WavefrontPayload{};
  w.rays = loadU32(data);
  w.sheets = loadU32(data + 4);
  w.derivatives = (loadU32(data + 8) & kWavefrontDerivatives) != 0;
  w.position_scale = loadF32(data + 12);
  w.encoding = Encoding::CompactWave;
  return Status::success();
}

class WavefrontPayloadCodec final : public PayloadCodec {
 public:
  [[nodiscard]] const char* name() const noexcept override { return "wavefront"; }
  [[nodiscard]] Status checkHeader(const AssetHeader& h) const override {
    if (h.grid_resolution < 2 || h.grid_resolution > kMaxWavefrontRays || h.shell_count < 1 || h.shell_count > kMaxSheets ||
        h.shell_level != 0)
      return payloadError(ErrorCode::Corrupted, "wavefront rays or sheets out of range");
    if (h.encoding == Encoding::Rgb9e5Oct16) return payloadError(ErrorCode::Corrupted, "wavefront samples are float, half or compact");
    return Status::success();
  }
  [[nodiscard]] bool carriesFluence() const noexcept override { return false; }
  [[nodiscard]] bool holdsBeams() const noexcept override { return true; }
  [[nodiscard]] std::uint32_t oldestVersion() const noexcept override { return 3; }
  void prepareView(AssetView& out, std::size_t samples) const override { wavesOf(out).assign(samples, WavefrontPayload{}); }
  [[nodiscard]] Status readPayload(const std::uint8_t* data, std::uint64_t size, std::uint64_t offset, std::size_t index,
                                   std::uint32_t version, bool deep, AssetView& out) const override {
    WavefrontPayload& w = wavesOf(out)[index];
    if (offset % 16 != 0) return payloadError(ErrorCode::Corrupted, "corrupted: wavefront payload alignment");
    if (out.header().encoding == Encoding::CompactWave) return readCompact(data, size, out.header(), deep, w);
    if (Status s = parseWavefrontPayload(data, size, out.header(), w, version, deep); !s.ok()) return s;
    return matchesHeader(w, out.header(), ErrorCode::Corrupted, "corrupted: wavefront payload " + std::to_string(index));
  }
  [[nodiscard]] Status verifyPayload(const AssetView& view, std::size_t index) const override {
    WavefrontPayload deep;  // every record, block and tree link; a compact payload's every stream
    if (view.header().encoding == Encoding::CompactWave)
      return readCompact(view.payloadBytes(index), view.payloadSize(index), view.header(), true, deep);
    return parseWavefrontPayload(view.payloadBytes(index), view.payloadSize(index), view.header(), deep, view.version());
  }
  [[nodiscard]] Status checkEncoded(const std::uint8_t* bytes, std::uint64_t size, const AssetHeader& h) const override {
    WavefrontPayload wave;  // validates every index, link and float field
    const Status s = h.encoding == Encoding::CompactWave ? readCompact(bytes, size, h, true, wave) : parseWavefrontPayload(bytes, size, h, wave);
    if (!s.ok()) return payloadError(ErrorCode::InvalidArgument, s.message);
    return matchesHeader(wave, h, ErrorCode::InvalidArgument, "its rays or sheets");
  }
  // Rays, sheets, derivatives, and what the samples hold on average.
  void describe(const AssetView& view, std::vector<PayloadFact>& out) const override {
    const AssetHeader& h = view.header();
    out.push_back(fact("rays", h.grid_resolution));
    out.push_back(fact("sheets", h.shell_count));
    out.push_back(fact("derivatives", view.sampleCount() > 0 && view.wavefront(0).derivatives ? 1.0 : 0.0, PayloadFact::Type::Boolean));
    // Bytes by part: rays (records without derivatives, signatures, block tables, headers),
    // derivatives, ghosts (records and their block tables), tree. A compact payload stores no
    // tree and only the ghosts the baker traced; the runtime rebuilds the rest.
    std::uint64_t rays = 0, ghosts = 0, nodes = 0, part[4] = {0, 0, 0, 0};
    const bool compact = h.encoding == Encoding::CompactWave;
    for (std::size_t i = 0; i < view.sampleCount(); ++i) {
      if (compact) {
        CompactSummary c;
        if (!parseCompactWavefront(view.payloadBytes(i), view.payloadSize(i), h, nullptr, &c).ok()) continue;
        rays += c.rays, ghosts += c.ghost_traces;
        part[0] += c.ray_bytes, part[1] += c.derivative_bytes, part[2] += c.ghost_bytes;
        continue;
      }
      const WavefrontPayload& w = view.wavefront(i);
      const std::uint64_t base = waveRayBytes(w.encoding, false), tables = kBlockEntryBytes * std::uint64_t(waveBlocksPerSide(w.rays)) * waveBlocksPerSide(w.rays);
      part[0] += kWavefrontHeaderBytes + kSheetRecordBytes * w.sheets;
      for (std::uint32_t s = 0; s < w.sheets; ++s) {
        const WaveSheet& sheet = w.sheet[s];
        rays += sheet.ray_count, ghosts += sheet.ghost_count, nodes += sheet.node_count;
        part[0] += sheet.ray_count * base + 4ull * sheet.signature_count + tables;
        part[1] += w.derivatives ? sheet.ray_count * kDerivativeBytes : 0u;
        part[2] += sheet.ghost_count * w.ghost_bytes + tables;
        part[3] += sheet.node_count * kWaveNodeBytes;
      }
    }
    const double n = double(std::max<std::size_t>(1, view.sampleCount()));
    out.push_back(fact("rays_per_sample", double(rays) / n, PayloadFact::Type::Real));
    out.push_back(fact(compact ? "ghost_traces_per_sample" : "ghosts_per_sample", double(ghosts) / n, PayloadFact::Type::Real));
    if (!compact) out.push_back(fact("tree_nodes_per_sample", double(nodes) / n, PayloadFact::Type::Real));
    // (alignment padding is in none of the parts)
    const char* key[4] = {"bytes_per_sample_rays", "bytes_per_sample_derivatives", "bytes_per_sample_ghosts", "bytes_per_sample_tree"};
    for (int k = 0; k < 4; ++k) out.push_back(fact(key[k], double(part[k]) / n, PayloadFact::Type::Real));
  }
};

}  // namespace

const PayloadCodec& wavefrontPayloadCodec() noexcept {
  static const WavefrontPayloadCodec codec;
  return codec;
}

}  // namespace caustica::format::detail
