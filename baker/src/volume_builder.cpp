#include "caustica/baker/volume_builder.h"

#include "caustica/baker/error.h"
#include "caustica/format/cell_encoding.h"

namespace caustica {

void DenseVolumeBuilder::payload(std::vector<std::uint8_t>& out, VolumeStats& stats) const {
  // A spherical-harmonic bake takes each sample's float cells into its fit (Baker::bakeHarmonics).
  if (encoding_ == format::Encoding::HarmonicHalf) throw Error("a spherical-harmonic volume has no per-sample payloads");
  std::vector<format::Cell> c;
  (void)cells(c);
  format::encodeCells(encoding_, c.data(), c.size(), out);
  stats.cell_updates += updates_;
}

std::unique_ptr<VolumeBuilder> makeVolumeBuilder(const VolumeDesc& desc, const VolumeFrame& frame, format::AssetHeader& header,
                                                 std::vector<float>& shell_radii) {
  header.volume_type = desc.type;
  header.encoding = desc.encoding;
  if (desc.encoding == format::Encoding::HarmonicHalf) header.lod_levels = desc.harmonic_order;  // format/asset.h harmonicOrder
  header.channels = desc.fluence ? format::kChannelFluence : 0u;
  shell_radii.clear();
  switch (desc.type) {
    case format::VolumeType::Grid: return makeGridBuilder(desc, frame, header);
    case format::VolumeType::Shells: return makeShellBuilder(desc, frame, header, shell_radii);
    case format::VolumeType::Sparse: return makeVdbBuilder(desc, frame, header);
    case format::VolumeType::Wavefront: break;  // no photons: wavefront_sampler.h
  }
  return nullptr;
}

}  // namespace caustica
