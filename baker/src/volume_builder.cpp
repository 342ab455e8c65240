#include "caustica/baker/volume_builder.h"

#include "caustica/format/cell_encoding.h"

namespace caustica {

void DenseVolumeBuilder::payload(std::vector<std::uint8_t>& out, VolumeStats& stats) const {
  std::vector<format::Cell> c;
  (void)cells(c);
  format::encodeCells(encoding_, c.data(), c.size(), out);
  stats.cell_updates += updates_;
}

std::unique_ptr<VolumeBuilder> makeVolumeBuilder(const VolumeDesc& desc, const VolumeFrame& frame, format::AssetHeader& header,
                                                 std::vector<float>& shell_radii) {
  header.volume_type = desc.type;
  header.encoding = desc.encoding;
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
