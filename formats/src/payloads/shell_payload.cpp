// The shells kind in the format: shell_count concentric shells of a geodesic sphere's vertices
// each ([003] §4.2), their radii in the RADI section.
#include "dense_payload.h"

namespace caustica::format::detail {
namespace {

class ShellPayloadCodec final : public DensePayloadCodec {
 public:
  [[nodiscard]] const char* name() const noexcept override { return "shells"; }
  [[nodiscard]] Status checkHeader(const AssetHeader& h) const override {
    if (h.shell_count < 1 || h.shell_count > kMaxShells || h.shell_level > kMaxShellLevel)
      return payloadError(ErrorCode::Corrupted, "shell count or level out of range");
    return Status::success();
  }
  [[nodiscard]] std::uint64_t cellsPerSample(const AssetHeader& h) const noexcept override {
    return std::uint64_t(h.shell_count) * geodesicVertexCount(h.shell_level);
  }
  [[nodiscard]] bool storesShellRadii() const noexcept override { return true; }
  void describe(const AssetView& view, std::vector<PayloadFact>& out) const override {
    out.push_back(fact("shells", view.header().shell_count));
    out.push_back(fact("shell_level", view.header().shell_level));
    out.push_back(factList("shell_radii", std::vector<double>(view.shellRadii().begin(), view.shellRadii().end()), PayloadFact::Type::Float));
  }
};

}  // namespace

const PayloadCodec& shellPayloadCodec() noexcept {
  static const ShellPayloadCodec codec;
  return codec;
}

}  // namespace caustica::format::detail
