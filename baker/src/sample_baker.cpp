// The one registry of sample bakers (sample_baker.h): a new kind of volume is a file beside
// photon_sample_baker.cpp and wavefront_sample_baker.cpp and one line here.
#include "caustica/baker/sample_baker.h"

namespace caustica {

std::unique_ptr<SampleBaker> makeSampleBaker(BakePlan& plan, const Caster& caster) {
  switch (plan.scene.bake.volume.type) {
    case format::VolumeType::Grid:
    case format::VolumeType::Shells:
    case format::VolumeType::Sparse: return makePhotonSampleBaker(plan, caster);  // their builders: volume_builder.h
    case format::VolumeType::Wavefront: return makeWavefrontSampleBaker(plan, caster);
  }
  return nullptr;
}

}  // namespace caustica
