// Wavefront samples (volume type wavefront, docs/DESIGN.md "Wavefront samples"): the exit rays of
// each light sample and their beams, evaluated by the characteristic equation ([000]) at a point
// (wavefront_lookup.h), or posed whole for an exact splat (frameBeams) and the per-ray blend
// (wavefront_blend.h). Each sample's rays move with the light by their derivatives. A compact
// asset's samples are decoded on first use into the half form (wavefront_compact.h) and kept.
#include <atomic>
#include <cmath>
#include <memory>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "caustica/wavefront_blend.h"
#include "caustica/wavefront_compact.h"
#include "caustica/wavefront_lookup.h"
#include "caustica/wavefront_rays.h"
#include "volumes/sample_volume.h"

namespace caustica {
namespace {

class WavefrontVolume final : public BlendOfSamples<WavefrontVolume> {
 public:
  explicit WavefrontVolume(const format::AssetView& view)
      : view_(view),
        centre_(view.header().centre[0], view.header().centre[1], view.header().centre[2]),
        ray_spacing_(2.0f * view.header().bounding_radius / float(view.header().grid_resolution)),
        reach_(view.header().volume_radius) {
    if (view.header().encoding == format::Encoding::CompactWave) {
      decoded_ = std::make_unique<std::atomic<Decoded*>[]>(view.sampleCount());
      for (std::size_t s = 0; s < view.sampleCount(); ++s) decoded_[s].store(nullptr);
    }
  }
  ~WavefrontVolume() override {
    if (decoded_)
      for (std::size_t s = 0; s < view_.sampleCount(); ++s) delete decoded_[s].load();
  }
  WavefrontVolume(const WavefrontVolume&) = delete;
  WavefrontVolume& operator=(const WavefrontVolume&) = delete;

  [[nodiscard]] bool preparesSamples() const noexcept override { return decoded_ != nullptr; }
  // Decodes compact sample s (two threads may both decode it; the first to publish wins, the
  // other's copy is dropped): the half payload, checked whole as the reader checks a file's.
  [[nodiscard]] bool prepareSample(std::uint32_t s) const noexcept override {
    if (!decoded_ || decoded_[s].load(std::memory_order_acquire) != nullptr) return true;
    try {
      auto d = std::make_unique<Decoded>();
      format::AssetHeader half = view_.header();
      half.encoding = format::Encoding::HalfRgbOct16;
      if (!decodeCompactWavefront(view_.payloadBytes(s), view_.payloadSize(s), view_.header(), d->bytes).ok() ||
          !format::parseWavefrontPayload(d->bytes.data(), d->bytes.size(), half, d->view).ok())
        return false;
      Decoded* none = nullptr;
      if (decoded_[s].compare_exchange_strong(none, d.get(), std::memory_order_acq_rel)) d.release();
      return true;
    } catch (...) {  // out of memory: not decoded
      return false;
    }
  }
  [[nodiscard]] const format::WavefrontPayload* wavefront(std::uint32_t s) const noexcept override {
    if (!decoded_) return &view_.wavefront(s);
    const Decoded* d = decoded_[s].load(std::memory_order_acquire);
    return d != nullptr ? &d->view : nullptr;
  }
  [[nodiscard]] bool decodedPayload(std::uint32_t s, const std::uint8_t*& data, std::uint64_t& size) const noexcept override {
    const Decoded* d = decoded_ ? decoded_[s].load(std::memory_order_acquire) : nullptr;
    if (d == nullptr) return false;
    data = d->bytes.data(), size = d->bytes.size();
    return true;
  }

  [[nodiscard]] bool followsTheLight() const noexcept override { return true; }
  [[nodiscard]] bool hasBeams() const noexcept override { return true; }

  // The beams of sample s holding rel = p' - O in its frame, moved by `angle` when it has derivatives.
  [[nodiscard]] glm::vec3 value(std::uint32_t s, const glm::vec3& rel, const glm::vec3& n_s, const LookupOptions& o,
                                const float* angle) const noexcept {
    (void)o;
    if (!(glm::dot(rel, rel) <= reach_ * reach_)) return glm::vec3(0.0f);
    WavefrontQuery q;
    q.p = rel;
    q.n = n_s;
    q.a = glm::vec2(angle[0], angle[1]);
    q.spacing = ray_spacing_;
    return wavefrontValue(payload(s), q);
  }

  [[nodiscard]] glm::vec3 sampleValue(std::uint32_t s, const glm::vec3& p_object, const glm::vec3& n_object,
                                      const LookupOptions& options) const noexcept override {
    const float no_angle[2] = {0.0f, 0.0f};
    return value(s, p_object - centre_, glm::normalize(n_object), options, no_angle);
  }

  [[nodiscard]] float reach() const noexcept override { return reach_; }
  // Rays, not a field: its value at a point depends on the receiver's normal.
  [[nodiscard]] bool storesField() const noexcept override { return false; }
  [[nodiscard]] GpuLattice gpuLattice() const noexcept override {
    return GpuLattice{float(view_.header().grid_resolution), ray_spacing_, reach_};
  }

  [[nodiscard]] bool beams(const CausticFrame& frame, int k, std::vector<WaveBeam>& out) const override {
    const format::WavefrontPayload& w = payload(frame.sample[k]);
    // World from the sample's frame: the inverse of rel = point p + offset.
    WaveBeamPose pose;
    pose.world = glm::inverse(frame.point[k]);
    const float scale = std::cbrt(std::fabs(glm::determinant(pose.world)));
    pose.offset = frame.offset[k];
    pose.flux_scale = frame.weight[k] * scale * scale * frame.falloff;
    for (std::uint32_t sheet = 0; sheet < w.sheets; ++sheet)
      wavefrontBeams(w, sheet, ray_spacing_, glm::vec2(frame.angle[k][0], frame.angle[k][1]), out, &pose);  // posed ray by ray
    return true;
  }

  [[nodiscard]] bool blendedBeams(const CausticFrame& frame, std::vector<WaveBeam>& out, double* fell_back) const override {
    if (fell_back != nullptr) *fell_back = 0.0;
    if (frame.options.wave_blend != WaveBlend::PerRay) {
      for (int k = 0; k < frame.count; ++k)
        if (!beams(frame, k, out)) return false;
      return true;
    }
    BlendSample s[CausticFrame::kMaxSamples];
    for (int k = 0; k < frame.count; ++k) {
      s[k].payload = &payload(frame.sample[k]);
      s[k].angle = glm::vec2(frame.angle[k][0], frame.angle[k][1]);
      s[k].world = glm::inverse(frame.point[k]);
      s[k].offset = frame.offset[k];
      s[k].weight = frame.weight[k];
      const auto& d = view_.lights()[frame.sample[k]].direction;
      wavefrontDiskFrame(glm::vec3(d[0], d[1], d[2]), s[k].u, s[k].v);
    }
    const float scale = frame.count > 0 ? std::cbrt(std::fabs(glm::determinant(s[0].world))) : 1.0f;  // one pose for all samples
    BlendStats stats;
    const std::size_t first = out.size();
    blendWavefronts(s, frame.count, ray_spacing_, scale, out, stats);
    for (std::size_t b = first; b < out.size(); ++b) out[b].flux *= frame.falloff;
    const double all = stats.blended_flux + stats.fallback_flux;
    if (fell_back != nullptr) *fell_back = all > 0.0 ? stats.fallback_flux / all : 0.0;
    return true;
  }

 private:
  // A decoded compact sample: the half payload's bytes and the view over them.
  struct Decoded {
    std::vector<std::uint8_t> bytes;
    format::WavefrontPayload view;
  };
  // Sample s as the lookups read it; only called for samples that passed prepareSample.
  [[nodiscard]] const format::WavefrontPayload& payload(std::uint32_t s) const noexcept { return *wavefront(s); }

  const format::AssetView& view_;
  std::unique_ptr<std::atomic<Decoded*>[]> decoded_;  // compact assets: per sample, null until decoded
  glm::vec3 centre_;
  float ray_spacing_;  // delta = 2 r_b / M
  float reach_;        // lookups beyond this distance from O are zero
};

}  // namespace

std::unique_ptr<SampleVolume> makeWavefrontVolume(const format::AssetView& view) { return std::make_unique<WavefrontVolume>(view); }

}  // namespace caustica
