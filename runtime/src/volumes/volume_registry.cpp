// The one registry of representations: the volume type in an asset's header picks its
// SampleVolume (sample_volume.h). A new representation is a file beside the others and one line here.
#include "volumes/sample_volume.h"

namespace caustica {

std::unique_ptr<SampleVolume> makeSampleVolume(const format::AssetView& view) {
  if (format::harmonicOrder(view.header()) > 0) return makeHarmonicVolume(view);  // a fit over light directions
  switch (view.header().volume_type) {
    case format::VolumeType::Grid: return makeGridVolume(view);
    case format::VolumeType::Sparse: return makeSparseVolume(view);
    case format::VolumeType::Shells: return makeShellVolume(view);
    case format::VolumeType::Wavefront: return makeWavefrontVolume(view);
  }
  return nullptr;
}

}  // namespace caustica
