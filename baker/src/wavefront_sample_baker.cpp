// The wavefront's sample baker (sample_baker.h): no photons; per light sample the exit rays of
// ray grids and their tree (wavefront_sampler.h), the header saying how many rays and sheets.
#include "caustica/baker/baker.h"
#include "caustica/baker/error.h"
#include "caustica/baker/sample_baker.h"

namespace caustica {
namespace {

class WavefrontSampleBaker final : public SampleBaker {
 public:
  WavefrontSampleBaker(BakePlan& plan, const Caster& caster) : plan_(plan), caster_(caster) {
    if (plan.scene.caster.material.dispersive())
      throw Error("a wavefront volume traces one ray grid for all channels, and the material's IOR is dispersive; bake a "
                  "grid, shells or vdb volume");
    settings_ = wavefrontSettings(plan.scene.bake.volume, plan.scene.bake);
    format::AssetHeader& h = plan.header;
    h.volume_type = format::VolumeType::Wavefront;
    h.encoding = settings_.encoding;
    h.grid_resolution = settings_.rays;
    h.shell_count = settings_.sheets;
    h.volume_radius = plan.scene.bake.volume.radius * plan.radius();
    plan.shell_radii.clear();
  }

  void bake(std::uint32_t index, std::vector<std::uint8_t>& payload, BakeSummary& summary, BakeObserver* observer) override {
    const format::LightSample& light = plan_.lights[index];
    bakeWavefrontSample(caster_, plan_.centre(), plan_.radius(), glm::vec3(light.direction[0], light.direction[1], light.direction[2]),
                        settings_, plan_.threads, payload, summary.wave);
    // Progress in rays of the grid (BakeObserver: "photons" are a wavefront bake's rays).
    const std::uint64_t grid = workPerSample();
    const std::uint32_t samples = std::uint32_t(plan_.lights.size());
    if (observer != nullptr && !observer->progress(std::uint64_t(index + 1) * grid, std::uint64_t(samples) * grid, index, samples))
      throw Error("bake cancelled", Error::Kind::Cancelled);
  }

  bool bakeCells(std::uint32_t, std::vector<format::Cell>&, PhotonStats&, BakeObserver*) override { return false; }

  [[nodiscard]] std::uint64_t workPerSample() const noexcept override { return std::uint64_t(settings_.rays) * settings_.rays; }

 private:
  const BakePlan& plan_;
  const Caster& caster_;
  WavefrontSettings settings_;
};

}  // namespace

std::unique_ptr<SampleBaker> makeWavefrontSampleBaker(BakePlan& plan, const Caster& caster) {
  return std::make_unique<WavefrontSampleBaker>(plan, caster);
}

}  // namespace caustica
