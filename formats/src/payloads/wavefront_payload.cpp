// The wavefront kind in the format: a light sample's exit rays, their derivatives, ghosts and
// tree (wavefront_layout.h), 16-byte aligned; no fluence channel (its beams are the light).
#include <algorithm>
#include <string>

#include "caustica/format/wavefront_layout.h"
#include "payload_codec.h"

namespace caustica::format::detail {
namespace {

// The payload's rays and sheets are the header's.
Status matchesHeader(const WavefrontPayload& w, const AssetHeader& h, ErrorCode code, const std::string& what) {
  if (w.rays != h.grid_resolution || w.sheets != h.shell_count) return payloadError(code, what + " disagrees with the header");
  return Status::success();
}

class WavefrontPayloadCodec final : public PayloadCodec {
 public:
  [[nodiscard]] const char* name() const noexcept override { return "wavefront"; }
  [[nodiscard]] Status checkHeader(const AssetHeader& h) const override {
    if (h.grid_resolution < 2 || h.grid_resolution > kMaxWavefrontRays || h.shell_count < 1 || h.shell_count > kMaxSheets ||
        h.shell_level != 0)
      return payloadError(ErrorCode::Corrupted, "wavefront rays or sheets out of range");
    if (h.encoding == Encoding::Rgb9e5Oct16) return payloadError(ErrorCode::Corrupted, "wavefront samples are float or half");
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
    if (Status s = parseWavefrontPayload(data, size, out.header(), w, version, deep); !s.ok()) return s;
    return matchesHeader(w, out.header(), ErrorCode::Corrupted, "corrupted: wavefront payload " + std::to_string(index));
  }
  [[nodiscard]] Status verifyPayload(const AssetView& view, std::size_t index) const override {
    WavefrontPayload deep;  // every record, block and tree link
    return parseWavefrontPayload(view.payloadBytes(index), view.payloadSize(index), view.header(), deep, view.version());
  }
  [[nodiscard]] Status checkEncoded(const std::uint8_t* bytes, std::uint64_t size, const AssetHeader& h) const override {
    WavefrontPayload wave;  // validates every index, link and float field
    if (Status s = parseWavefrontPayload(bytes, size, h, wave); !s.ok()) return payloadError(ErrorCode::InvalidArgument, s.message);
    return matchesHeader(wave, h, ErrorCode::InvalidArgument, "its rays or sheets");
  }
  // Rays, sheets, derivatives, and what the samples hold on average.
  void describe(const AssetView& view, std::vector<PayloadFact>& out) const override {
    const AssetHeader& h = view.header();
    out.push_back(fact("rays", h.grid_resolution));
    out.push_back(fact("sheets", h.shell_count));
    out.push_back(fact("derivatives", view.sampleCount() > 0 && view.wavefront(0).derivatives ? 1.0 : 0.0, PayloadFact::Type::Boolean));
    std::uint64_t rays = 0, ghosts = 0, nodes = 0;
    for (std::size_t i = 0; i < view.sampleCount(); ++i)
      for (std::uint32_t s = 0; s < view.wavefront(i).sheets; ++s) {
        const WaveSheet& sheet = view.wavefront(i).sheet[s];
        rays += sheet.ray_count, ghosts += sheet.ghost_count, nodes += sheet.node_count;
      }
    const double n = double(std::max<std::size_t>(1, view.sampleCount()));
    out.push_back(fact("rays_per_sample", double(rays) / n, PayloadFact::Type::Real));
    out.push_back(fact("ghosts_per_sample", double(ghosts) / n, PayloadFact::Type::Real));
    out.push_back(fact("tree_nodes_per_sample", double(nodes) / n, PayloadFact::Type::Real));
  }
};

}  // namespace

const PayloadCodec& wavefrontPayloadCodec() noexcept {
  static const WavefrontPayloadCodec codec;
  return codec;
}

}  // namespace caustica::format::detail
