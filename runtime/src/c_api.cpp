// The C99 interface over CausticAsset: no exception crosses it.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>
#include <new>

#include <glm/gtc/type_ptr.hpp>

#include "caustica/internal/asset_view.h"
#include "caustica/format/cell_encoding.h"
#include "caustica/octahedral.h"
#include "caustica/receiver_plane.h"
#include "caustica/runtime.h"
#include "caustica/wavefront_light_map.h"
#include "caustica/wavefront_mesh_light_map.h"
#include "caustica_runtime.h"
#include "caustic_asset_access.h"

struct caustica_asset {
  caustica::CausticAsset asset;
};

static_assert(sizeof(caustica::CausticFrame) <= sizeof(caustica_frame), "caustica_frame too small");
static_assert(alignof(caustica::CausticFrame) <= alignof(caustica_frame), "caustica_frame misaligned");
static_assert(CAUSTICA_FORMAT_VERSION == caustica::format::kFormatVersion, "version.h.in and asset.h disagree");
// The C enums carry the format's and the runtime's values unchanged.
static_assert(int(CAUSTICA_VOLUME_WAVEFRONT) == int(caustica::format::VolumeType::Wavefront), "volume types");
static_assert(int(CAUSTICA_ENCODING_RGB9E5) == int(caustica::format::Encoding::Rgb9e5Oct16), "encodings");
static_assert(int(CAUSTICA_ENCODING_COMPACT) == int(caustica::format::Encoding::CompactWave), "encodings");
static_assert(int(CAUSTICA_ENCODING_SH) == int(caustica::format::Encoding::HarmonicHalf), "encodings");
static_assert(int(CAUSTICA_DOMAIN_LIST) == int(caustica::format::DomainType::List), "domain types");
static_assert(int(CAUSTICA_SYMMETRY_AXIAL) == int(caustica::format::Symmetry::Axial), "symmetries");
static_assert(int(CAUSTICA_WAVE_BLEND_PER_RAY) == int(caustica::WaveBlend::PerRay), "wave blends");

namespace {

caustica_status toC(const caustica::Status& s, char* message, std::size_t size) {
  if (message != nullptr && size > 0) {
    const std::size_t n = std::min(size - 1, s.message.size());
    std::memcpy(message, s.message.data(), n);
    message[n] = '\0';
  }
  return static_cast<caustica_status>(s.code);
}

template <class Open>
caustica_status openWith(caustica_asset** out, char* message, std::size_t size, Open&& open) {
  if (out == nullptr) return toC({caustica::format::ErrorCode::InvalidArgument, "null output handle"}, message, size);
  *out = nullptr;
  auto* handle = new (std::nothrow) caustica_asset;
  if (handle == nullptr) return toC({caustica::format::ErrorCode::IoError, "out of memory"}, message, size);
  const caustica::Status s = open(handle->asset);
  if (!s.ok()) {
    delete handle;
    return toC(s, message, size);
  }
  *out = handle;
  return toC(s, message, size);
}

caustica::OpenOptions options(caustica_verify verify) {
  caustica::OpenOptions o;
  o.verify = verify == CAUSTICA_VERIFY_ON_FIRST_USE ? caustica::PayloadVerification::OnFirstUse
                                                    : caustica::PayloadVerification::UpFront;
  return o;
}

const caustica::CausticFrame* frameOf(const caustica_frame* f) {
  return reinterpret_cast<const caustica::CausticFrame*>(f->opaque);
}

void copy3(const std::array<float, 3>& from, float to[3]) { std::copy(from.begin(), from.end(), to); }

caustica_lookup_options toC(const caustica::LookupOptions& o) {
  caustica_lookup_options c;
  c.method = static_cast<caustica_method>(o.method);
  c.normal_mode = static_cast<caustica_normal_mode>(o.normal);
  c.delta = o.delta;
  c.wave_blend = static_cast<caustica_wave_blend>(o.wave_blend);
  return c;
}

bool validOptions(const caustica_lookup_options* o) {
  return o != nullptr && unsigned(o->method) <= CAUSTICA_METHOD_ROTATED && unsigned(o->normal_mode) <= CAUSTICA_NORMAL_DIRECTION &&
         unsigned(o->wave_blend) <= CAUSTICA_WAVE_BLEND_PER_RAY && o->delta > 0.0f && o->delta <= 1.0f;
}
caustica::LookupOptions fromC(const caustica_lookup_options& c) {
  caustica::LookupOptions o;
  o.method = static_cast<caustica::LookupMethod>(c.method);
  o.normal = static_cast<caustica::NormalMode>(c.normal_mode);
  o.delta = c.delta;
  o.wave_blend = static_cast<caustica::WaveBlend>(c.wave_blend);
  return o;
}
caustica_status frameStatus(const caustica::CausticFrame& f) {
  if (f.valid) return CAUSTICA_OK;
  return f.corrupted ? CAUSTICA_ERROR_CORRUPTED : CAUSTICA_ERROR_INVALID_ARGUMENT;
}
}  // namespace

extern "C" {

caustica_status caustica_asset_open(const caustica_open_desc* desc, caustica_asset** out, char* message, size_t message_size) {
  if (desc == nullptr) return toC({caustica::format::ErrorCode::InvalidArgument, "null open descriptor"}, message, message_size);
  if (unsigned(desc->verify) > CAUSTICA_VERIFY_ON_FIRST_USE)
    return toC({caustica::format::ErrorCode::InvalidArgument, "unknown verification mode"}, message, message_size);
  const caustica::OpenOptions o = options(desc->verify);
  switch (desc->source) {
    case CAUSTICA_SOURCE_FILE:
      if (desc->path == nullptr) return toC({caustica::format::ErrorCode::InvalidArgument, "null path"}, message, message_size);
      return openWith(out, message, message_size, [&](caustica::CausticAsset& a) { return a.openFile(desc->path, o); });
    case CAUSTICA_SOURCE_MEMORY:
      return openWith(out, message, message_size, [&](caustica::CausticAsset& a) { return a.openMemory(desc->data, desc->size, o); });
    case CAUSTICA_SOURCE_BORROWED:
      return openWith(out, message, message_size, [&](caustica::CausticAsset& a) { return a.openBorrowed(desc->data, desc->size, o); });
  }
  if (out != nullptr) *out = nullptr;
  return toC({caustica::format::ErrorCode::InvalidArgument, "unknown asset source"}, message, message_size);
}

caustica_status caustica_asset_open_file(const char* path, caustica_asset** out, char* message, size_t message_size) {
  if (path == nullptr) return toC({caustica::format::ErrorCode::InvalidArgument, "null path"}, message, message_size);
  return openWith(out, message, message_size, [&](caustica::CausticAsset& a) { return a.openFile(path); });
}

caustica_status caustica_asset_open_file_verify(const char* path, caustica_verify verify, caustica_asset** out,
                                                char* message, size_t message_size) {
  if (path == nullptr) return toC({caustica::format::ErrorCode::InvalidArgument, "null path"}, message, message_size);
  if (unsigned(verify) > CAUSTICA_VERIFY_ON_FIRST_USE)
    return toC({caustica::format::ErrorCode::InvalidArgument, "unknown verification mode"}, message, message_size);
  return openWith(out, message, message_size, [&](caustica::CausticAsset& a) { return a.openFile(path, options(verify)); });
}

caustica_status caustica_asset_open_memory(const void* data, size_t size, caustica_asset** out, char* message,
                                           size_t message_size) {
  return openWith(out, message, message_size, [&](caustica::CausticAsset& a) { return a.openMemory(data, size); });
}

caustica_status caustica_asset_open_borrowed(const void* data, size_t size, caustica_verify verify, caustica_asset** out,
                                             char* message, size_t message_size) {
  if (unsigned(verify) > CAUSTICA_VERIFY_ON_FIRST_USE)
    return toC({caustica::format::ErrorCode::InvalidArgument, "unknown verification mode"}, message, message_size);
  return openWith(out, message, message_size, [&](caustica::CausticAsset& a) { return a.openBorrowed(data, size, options(verify)); });
}

void caustica_asset_release(caustica_asset* asset) { delete asset; }

uint32_t caustica_asset_light_samples(const caustica_asset* asset) {
  return asset != nullptr ? uint32_t(asset->asset.sampleCount()) : 0u;
}

const char* caustica_version(void) { return CAUSTICA_VERSION_STRING; }
uint32_t caustica_version_number(void) {
  return uint32_t(CAUSTICA_VERSION_MAJOR) * 10000u + uint32_t(CAUSTICA_VERSION_MINOR) * 100u + uint32_t(CAUSTICA_VERSION_PATCH);
}
uint32_t caustica_format_version(void) { return caustica::format::kFormatVersion; }

caustica_status caustica_asset_get_info(const caustica_asset* asset, caustica_asset_info* info, size_t info_size) {
  if (asset == nullptr || info == nullptr || info_size == 0) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  const caustica::format::AssetView& v = assetView(asset->asset);
  const caustica::format::AssetHeader& h = v.header();
  caustica_asset_info c;
  std::memset(&c, 0, sizeof c);
  c.format_version = v.version();
  c.volume_type = static_cast<caustica_volume_type>(h.volume_type);
  c.encoding = static_cast<caustica_encoding>(h.encoding);
  c.light_samples = uint32_t(v.sampleCount());
  c.geodesic_level = h.geodesic_level;
  c.adaptive = v.hierarchy().adaptive ? 1u : 0u;
  c.base_level = v.hierarchy().adaptive ? v.hierarchy().base_level : h.geodesic_level;
  c.symmetry = static_cast<caustica_symmetry>(h.symmetry);
  copy3(v.symmetryAxis().axis, c.symmetry_axis);
  copy3(h.centre, c.centre);
  c.bounding_radius = h.bounding_radius;
  c.volume_radius = h.volume_radius;
  c.resolution = h.grid_resolution;
  c.shells = h.shell_count;
  c.shell_level = h.shell_level;
  c.wavefront_derivatives = h.volume_type == caustica::format::VolumeType::Wavefront && v.sampleCount() > 0 &&
                                    v.wavefront(0).derivatives ? 1u : 0u;
  c.domain = static_cast<caustica_domain_type>(v.domain().type);
  copy3(v.domain().axis, c.domain_axis);
  c.domain_cos_angle = v.domain().cos_angle;
  c.domain_directions = uint32_t(v.domain().directions.size());
  c.metres_per_unit = h.metres_per_unit;
  c.file_bytes = v.totalBytes();
  std::memcpy(info, &c, std::min(info_size, sizeof c));
  return CAUSTICA_OK;
}

caustica_status caustica_asset_light_sample(const caustica_asset* asset, uint32_t index, float direction[3],
                                            uint32_t* geodesic_index) {
  if (asset == nullptr || direction == nullptr || index >= asset->asset.sampleCount()) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  const caustica::format::LightSample& l = assetView(asset->asset).lights()[index];
  copy3(l.direction, direction);
  if (geodesic_index != nullptr) *geodesic_index = l.geodesic_index;
  return CAUSTICA_OK;
}

caustica_status caustica_asset_domain_direction(const caustica_asset* asset, uint32_t index, float direction[3]) {
  if (asset == nullptr || direction == nullptr || index >= assetView(asset->asset).domain().directions.size())
    return CAUSTICA_ERROR_INVALID_ARGUMENT;
  copy3(assetView(asset->asset).domain().directions[index], direction);
  return CAUSTICA_OK;
}

caustica_status caustica_asset_shell_radius(const caustica_asset* asset, uint32_t index, float* radius) {
  if (asset == nullptr || radius == nullptr || index >= assetView(asset->asset).shellRadii().size()) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  *radius = assetView(asset->asset).shellRadii()[index];
  return CAUSTICA_OK;
}

caustica_status caustica_asset_payload(const caustica_asset* asset, uint32_t index, const void** data, uint64_t* size) {
  if (data != nullptr) *data = nullptr;
  if (size != nullptr) *size = 0;
  if (asset == nullptr || data == nullptr || size == nullptr || index >= asset->asset.sampleCount())
    return CAUSTICA_ERROR_INVALID_ARGUMENT;
  // The bytes leave the runtime's checks here: a deferred checksum is taken now (a compact
  // sample's decoded form is what leaves).
  const caustica::Status s = asset->asset.verifySample(index);
  if (!s.ok()) return toC(s, nullptr, 0);
  const std::uint8_t* bytes = nullptr;
  if (!caustica::CausticAssetAccess::payload(asset->asset, index, bytes, *size)) return CAUSTICA_ERROR_CORRUPTED;
  *data = bytes;
  return CAUSTICA_OK;
}

caustica_status caustica_asset_pack_payloads(const caustica_asset* asset, uint32_t* out, uint64_t* words, uint32_t* base_words) {
  if (asset == nullptr || words == nullptr) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  const caustica::format::AssetView& v = assetView(asset->asset);
  // 1. Where each sample goes (and its checksum, before its bytes leave the runtime; a compact
  //    sample is decoded, and its decoded form is what goes).
  uint64_t need = 0;
  const std::uint8_t* bytes = nullptr;
  uint64_t size = 0;
  for (uint32_t s = 0; s < v.sampleCount(); ++s) {
    const caustica::Status st = asset->asset.verifySample(s);
    if (!st.ok()) return toC(st, nullptr, 0);
    if (!caustica::CausticAssetAccess::payload(asset->asset, s, bytes, size)) return CAUSTICA_ERROR_CORRUPTED;
    if (need > UINT32_MAX) return CAUSTICA_ERROR_INVALID_ARGUMENT;  // word offsets are 32-bit on the GPU
    if (base_words != nullptr) base_words[s] = uint32_t(need);
    need += (size + 3) / 4;
  }
  if (out == nullptr) {
    *words = need;
    return CAUSTICA_OK;
  }
  if (*words < need) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  // 2. The bytes, each sample's last word zero-padded.
  uint64_t at = 0;
  for (uint32_t s = 0; s < v.sampleCount(); ++s) {
    if (!caustica::CausticAssetAccess::payload(asset->asset, s, bytes, size)) return CAUSTICA_ERROR_CORRUPTED;
    const uint64_t padded = (size + 3) / 4;
    if (padded > 0) out[at + padded - 1] = 0;
    std::memcpy(out + at, bytes, size);
    at += padded;
  }
  *words = need;
  return CAUSTICA_OK;
}

caustica_lookup_options caustica_lookup_options_default(void) { return toC(caustica::LookupOptions{}); }


caustica_status caustica_prepare_options(const caustica_asset* asset, const float light_dir_world[3],
                                         const float object_to_world[16], const caustica_lookup_options* options,
                                         caustica_frame* frame) {
  if (frame == nullptr) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  auto* f = new (frame->opaque) caustica::CausticFrame();
  if (asset == nullptr || light_dir_world == nullptr || object_to_world == nullptr || !validOptions(options))
    return CAUSTICA_ERROR_INVALID_ARGUMENT;
  *f = asset->asset.prepare(glm::make_vec3(light_dir_world), glm::make_mat4(object_to_world), fromC(*options));
  return frameStatus(*f);
}

caustica_status caustica_prepare_point(const caustica_asset* asset, const float light_position_world[3],
                                       const float object_to_world[16], const caustica_lookup_options* options,
                                       const caustica_spot* spot, caustica_frame* frame) {
  if (frame == nullptr) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  auto* f = new (frame->opaque) caustica::CausticFrame();
  if (asset == nullptr || light_position_world == nullptr || object_to_world == nullptr || !validOptions(options))
    return CAUSTICA_ERROR_INVALID_ARGUMENT;
  caustica::SpotCone cone;
  if (spot != nullptr) {
    cone.axis = glm::make_vec3(spot->axis);
    cone.cos_inner = spot->cos_inner, cone.cos_outer = spot->cos_outer;
    if (!(glm::length(cone.axis) > 0.0f) || !(cone.cos_inner > cone.cos_outer)) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  }
  *f = asset->asset.preparePoint(glm::make_vec3(light_position_world), glm::make_mat4(object_to_world), fromC(*options),
                                 spot != nullptr ? &cone : nullptr);
  return frameStatus(*f);
}

caustica_status caustica_prepare(const caustica_asset* asset, const float light_dir_world[3],
                                 const float object_to_world[16], caustica_method method,
                                 caustica_normal_mode normal_mode, caustica_frame* frame) {
  caustica_lookup_options o = caustica_lookup_options_default();
  o.method = method;
  o.normal_mode = normal_mode;
  return caustica_prepare_options(asset, light_dir_world, object_to_world, &o, frame);
}

caustica_status caustica_frame_get_info(const caustica_frame* frame, caustica_frame_info* info) {
  if (frame == nullptr || info == nullptr) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  const caustica::CausticFrame& f = *frameOf(frame);
  std::memset(info, 0, sizeof *info);
  info->valid = f.valid ? 1u : 0u;
  info->clamped = f.clamped ? 1u : 0u;
  info->corrupted = f.corrupted ? 1u : 0u;
  info->non_uniform = f.non_uniform ? 1u : 0u;
  info->count = uint32_t(std::clamp(f.count, 0, caustica::CausticFrame::kMaxSamples));
  for (uint32_t k = 0; k < info->count; ++k) info->sample[k] = f.sample[k], info->weight[k] = f.weight[k];
  info->options = toC(f.options);
  info->falloff = f.falloff;
  return CAUSTICA_OK;
}

void caustica_lookup(const caustica_asset* asset, const caustica_frame* frame, const float p[3], const float n[3],
                     float rgb[3]) {
  if (rgb == nullptr) return;
  rgb[0] = rgb[1] = rgb[2] = 0.0f;
  if (asset == nullptr || frame == nullptr || p == nullptr || n == nullptr) return;
  const glm::vec3 v = asset->asset.lookup(*frameOf(frame), glm::make_vec3(p), glm::make_vec3(n));
  rgb[0] = v.x, rgb[1] = v.y, rgb[2] = v.z;
}

void caustica_lookup_batch(const caustica_asset* asset, const caustica_frame* frame, size_t count, const float* p,
                           const float* n, float* rgb) {
  if (rgb == nullptr || p == nullptr || n == nullptr) return;
  if (asset == nullptr || frame == nullptr) {
    std::fill(rgb, rgb + 3 * count, 0.0f);
    return;
  }
  // Three packed floats per point are glm::vec3's layout: lookupBatch (eight at a time on grids).
  static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "glm::vec3 is three packed floats");
  asset->asset.lookupBatch(*frameOf(frame), reinterpret_cast<const glm::vec3*>(p), reinterpret_cast<const glm::vec3*>(n),
                           reinterpret_cast<glm::vec3*>(rgb), count);
}

caustica_status caustica_frame_gpu(const caustica_asset* asset, const caustica_frame* frame, const uint32_t* sample_base_words,
                                   caustica_gpu_frame* out) {
  if (asset == nullptr || frame == nullptr || out == nullptr) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  std::memset(out, 0, sizeof *out);
  const caustica::format::AssetHeader& h = asset->asset.header();
  const caustica::SampleVolume* volume = caustica::CausticAssetAccess::volume(asset->asset);
  if (volume == nullptr) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  if (caustica::format::harmonicOrder(h) > 0) return CAUSTICA_ERROR_INVALID_ARGUMENT;  // no shader evaluates the fit yet
  const caustica::GpuLattice lattice = volume->gpuLattice();
  const caustica::CausticFrame& f = *frameOf(frame);
  const bool usable = f.valid && f.asset == asset->asset.id();
  out->info[0] = usable ? uint32_t(std::clamp(f.count, 0, caustica::CausticFrame::kMaxSamples)) : 0u;
  out->info[1] = uint32_t(h.volume_type);
  out->info[2] = uint32_t(f.options.normal);
  out->info[3] = uint32_t(caustica::format::recordEncoding(h.encoding));  // a compact payload's decoded form
  out->lattice[0] = f.options.delta;
  out->lattice[1] = lattice.resolution;
  out->lattice[2] = lattice.spacing;
  out->lattice[3] = lattice.reach;
  for (uint32_t k = 0; k < out->info[0]; ++k) {
    out->samples[k] = f.sample[k];
    out->weight[k] = f.weight[k] * f.falloff;  // the shader's blend weights carry a point light's falloff
    out->base[k] = sample_base_words != nullptr ? sample_base_words[f.sample[k]] : 0u;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) out->volume_from_world[k][c][r] = f.point[k][c][r], out->normal_from_world[k][c][r] = f.normal[k][c][r];
    for (int r = 0; r < 3; ++r) out->offset[k][r] = f.offset[k][r];
    // A volume that follows the light (wavefronts): the slot's derivative angles in the normal
    // map's spare w components.
    if (volume->followsTheLight()) out->normal_from_world[k][0][3] = f.angle[k][0], out->normal_from_world[k][1][3] = f.angle[k][1];
  }
  return CAUSTICA_OK;
}

caustica_status caustica_shell_tables(const caustica_asset* asset, void* out, uint64_t* bytes) {
  if (asset == nullptr || bytes == nullptr) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  const caustica::SampleVolume* volume = caustica::CausticAssetAccess::volume(asset->asset);
  try {
    std::vector<std::uint32_t> w;
    if (volume == nullptr || !volume->shellTables(w)) return CAUSTICA_ERROR_INVALID_ARGUMENT;  // no shells
    const std::uint64_t need = 4ull * w.size();
    if (out == nullptr) {
      *bytes = need;
      return CAUSTICA_OK;
    }
    if (*bytes < need) return CAUSTICA_ERROR_INVALID_ARGUMENT;
    std::memcpy(out, w.data(), need);
    *bytes = need;
    return CAUSTICA_OK;
  } catch (const std::bad_alloc&) {
    return CAUSTICA_ERROR_IO;
  }
}

caustica_status caustica_grid_texture_layout(const caustica_asset* asset, caustica_grid_textures* out) {
  if (asset == nullptr || out == nullptr) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  const caustica::format::AssetHeader& h = asset->asset.header();
  const caustica::SampleVolume* volume = caustica::CausticAssetAccess::volume(asset->asset);
  if (volume == nullptr || !volume->denseTextures()) return CAUSTICA_ERROR_INVALID_ARGUMENT;  // not a dense grid
  const uint64_t texels = assetView(asset->asset).cellsPerSample();
  out->resolution = h.grid_resolution;
  switch (h.encoding) {
    case caustica::format::Encoding::HalfRgbOct16: out->rgb_format = CAUSTICA_TEXEL_RGBA16F, out->rgb_bytes = 8 * texels; break;
    case caustica::format::Encoding::Rgb9e5Oct16: out->rgb_format = CAUSTICA_TEXEL_RGB9E5, out->rgb_bytes = 4 * texels; break;
    default: out->rgb_format = CAUSTICA_TEXEL_RGBA32F, out->rgb_bytes = 16 * texels; break;
  }
  out->dir_format = CAUSTICA_TEXEL_RGBA16F;
  out->dir_bytes = 8 * texels;
  return CAUSTICA_OK;
}

caustica_status caustica_grid_texture_fill(const caustica_asset* asset, uint32_t index, void* rgb, void* dir) {
  caustica_grid_textures layout;
  if (caustica_grid_texture_layout(asset, &layout) != CAUSTICA_OK || index >= asset->asset.sampleCount())
    return CAUSTICA_ERROR_INVALID_ARGUMENT;
  const caustica::Status s = asset->asset.verifySample(index);
  if (!s.ok()) return toC(s, nullptr, 0);
  namespace format = caustica::format;
  const format::AssetView& v = assetView(asset->asset);
  const format::Encoding e = v.header().encoding;
  const std::uint8_t* cells = v.payloadBytes(index);
  auto* rgb_out = static_cast<std::uint8_t*>(rgb);
  auto* dir_out = static_cast<std::uint16_t*>(dir);
  const std::size_t bytes = format::cellBytes(e);
  for (std::size_t i = 0; i < v.cellsPerSample(); ++i) {
    const std::uint8_t* p = cells + i * bytes;
    // g: the payload's own bits (half or float channels, or the rgb9e5 word), alpha zero.
    if (rgb_out != nullptr) {
      if (e == format::Encoding::Rgb9e5Oct16) {
        std::memcpy(rgb_out + 4 * i, p, 4);
      } else {
        const std::size_t channel = e == format::Encoding::HalfRgbOct16 ? 2 : 4;
        std::memcpy(rgb_out + 4 * channel * i, p, 3 * channel);
        std::memset(rgb_out + 4 * channel * i + 3 * channel, 0, channel);
      }
    }
    // lum x direction, what gridValue() sums per corner.
    if (dir_out != nullptr) {
      const format::Cell c = format::decodeCell(e, cells, i);
      const float lum = (c.rgb[0] + c.rgb[1] + c.rgb[2]) * (1.0f / 3.0f);
      const glm::vec3 d = lum * caustica::decodeOctahedral(c.dir[0], c.dir[1]);
      for (int k = 0; k < 3; ++k) dir_out[4 * i + std::size_t(k)] = format::floatToHalf(d[k]);
      dir_out[4 * i + 3] = 0;
    }
  }
  return CAUSTICA_OK;
}

}  // extern "C"

// ---- Light maps (wavefront_light_map.h).

struct caustica_light_map {
  caustica::WavefrontLightMap map;
  int res = 0;
  const caustica::CausticAsset* asset = nullptr;
  caustica::CausticFrame frame;
};

namespace {

bool planeOf(const caustica_plane_desc* d, caustica::ReceiverPlane& out) {
  if (d == nullptr || d->resolution < 1 || d->resolution > 8192) return false;
  const glm::vec3 c = glm::make_vec3(d->centre), n = glm::make_vec3(d->normal), up = glm::make_vec3(d->up_hint);
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(c[k]) || !std::isfinite(n[k]) || !std::isfinite(up[k])) return false;
  return caustica::ReceiverPlane::make(c, n, up, d->extent, int(d->resolution), out);
}

// Why a step failed: a sample of the frame that fails its checksum, else memory.
caustica_status stepFailure(const caustica::CausticAsset& asset, const caustica::CausticFrame& frame) {
  for (int k = 0; k < frame.count; ++k)
    if (!caustica::CausticAssetAccess::sampleGood(asset, frame.sample[k])) return CAUSTICA_ERROR_CORRUPTED;
  return CAUSTICA_ERROR_IO;
}

}  // namespace

caustica_status caustica_light_map_create(caustica_light_map** out) {
  if (out == nullptr) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  *out = new (std::nothrow) caustica_light_map();
  return *out != nullptr ? CAUSTICA_OK : CAUSTICA_ERROR_IO;
}

void caustica_light_map_release(caustica_light_map* map) { delete map; }

caustica_status caustica_plane_axes(const caustica_plane_desc* plane, float right[3], float up[3]) {
  caustica::ReceiverPlane p;
  if (right == nullptr || up == nullptr || !planeOf(plane, p)) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  for (int k = 0; k < 3; ++k) right[k] = p.right[k], up[k] = p.up[k];
  return CAUSTICA_OK;
}

caustica_status caustica_light_map_begin(caustica_light_map* map, const caustica_asset* asset, const caustica_frame* frame,
                                         const caustica_plane_desc* plane, uint32_t bands, uint32_t* sample_steps, uint32_t* bands_out) {
  caustica::ReceiverPlane p;
  if (map == nullptr || asset == nullptr || frame == nullptr || !planeOf(plane, p)) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  map->asset = nullptr;
  const int band_count = int(std::min<uint32_t>(bands, 8192u));  // 0: WavefrontLightMap's default
  if (!map->map.begin(asset->asset, *frameOf(frame), p, band_count)) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  map->asset = &asset->asset, map->frame = *frameOf(frame), map->res = p.res;
  if (sample_steps != nullptr) *sample_steps = uint32_t(map->map.sampleSteps());
  if (bands_out != nullptr) *bands_out = uint32_t(map->map.bands());
  return CAUSTICA_OK;
}

caustica_status caustica_light_map_add_sample(caustica_light_map* map, uint32_t k) {
  if (map == nullptr || map->asset == nullptr || k >= uint32_t(map->map.sampleSteps())) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  return map->map.addSample(int(k)) ? CAUSTICA_OK : stepFailure(*map->asset, map->frame);
}

caustica_status caustica_light_map_bin(caustica_light_map* map) {
  if (map == nullptr || map->asset == nullptr) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  return map->map.bin() ? CAUSTICA_OK : CAUSTICA_ERROR_IO;
}

void caustica_light_map_splat_band(caustica_light_map* map, uint32_t band, float* rgb) {
  if (map == nullptr || map->asset == nullptr || rgb == nullptr || band >= uint32_t(map->map.bands())) return;
  map->map.splatBand(int(band), reinterpret_cast<glm::vec3*>(rgb));
}

caustica_status caustica_light_map_render(caustica_light_map* map, const caustica_asset* asset, const caustica_frame* frame,
                                          const caustica_plane_desc* plane, float* rgb) {
  if (rgb == nullptr) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  uint32_t steps = 0, bands = 0;
  if (caustica_status s = caustica_light_map_begin(map, asset, frame, plane, 0, &steps, &bands); s != CAUSTICA_OK) return s;
  caustica_status s = CAUSTICA_OK;
  for (uint32_t k = 0; k < steps && s == CAUSTICA_OK; ++k) s = caustica_light_map_add_sample(map, k);
  if (s == CAUSTICA_OK) s = caustica_light_map_bin(map);
  if (s != CAUSTICA_OK) {
    std::fill(rgb, rgb + 3 * std::size_t(map->res) * std::size_t(map->res), 0.0f);
    return s;
  }
  for (uint32_t b = 0; b < bands; ++b) caustica_light_map_splat_band(map, b, rgb);
  return CAUSTICA_OK;
}

// ---- Light maps of receiver meshes (wavefront_mesh_light_map.h).

struct caustica_mesh_light_map {
  caustica::WavefrontMeshLightMap map;
  const caustica::CausticAsset* asset = nullptr;
  caustica::CausticFrame frame;
};

caustica_status caustica_mesh_light_map_create(caustica_mesh_light_map** out) {
  if (out == nullptr) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  *out = new (std::nothrow) caustica_mesh_light_map();
  return *out != nullptr ? CAUSTICA_OK : CAUSTICA_ERROR_IO;
}

void caustica_mesh_light_map_release(caustica_mesh_light_map* map) { delete map; }

caustica_status caustica_mesh_light_map_begin(caustica_mesh_light_map* map, const caustica_asset* asset, const caustica_frame* frame,
                                              const caustica_mesh_desc* mesh, uint32_t resolution, uint32_t bands, uint32_t* sample_steps,
                                              uint32_t* bands_out) {
  if (map == nullptr || asset == nullptr || frame == nullptr || mesh == nullptr || resolution == 0 || resolution > 16384)
    return CAUSTICA_ERROR_INVALID_ARGUMENT;
  map->asset = nullptr;
  const caustica::ReceiverMesh m{reinterpret_cast<const glm::vec3*>(mesh->positions), reinterpret_cast<const glm::vec2*>(mesh->uvs),
                                 mesh->vertex_count, mesh->indices, mesh->triangle_count};
  const int band_count = int(std::min<uint32_t>(bands, 16384u));  // 0: the default
  switch (map->map.begin(asset->asset, *frameOf(frame), m, int(resolution), band_count)) {
    case caustica::WavefrontMeshLightMap::Begin::Ok: break;
    case caustica::WavefrontMeshLightMap::Begin::OutOfMemory: return CAUSTICA_ERROR_IO;
    default: return CAUSTICA_ERROR_INVALID_ARGUMENT;
  }
  map->asset = &asset->asset, map->frame = *frameOf(frame);
  if (sample_steps != nullptr) *sample_steps = uint32_t(map->map.sampleSteps());
  if (bands_out != nullptr) *bands_out = uint32_t(map->map.bands());
  return CAUSTICA_OK;
}

caustica_status caustica_mesh_light_map_add_sample(caustica_mesh_light_map* map, uint32_t k) {
  if (map == nullptr || map->asset == nullptr || k >= uint32_t(map->map.sampleSteps())) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  return map->map.addSample(int(k)) ? CAUSTICA_OK : stepFailure(*map->asset, map->frame);
}

caustica_status caustica_mesh_light_map_bin(caustica_mesh_light_map* map) {
  if (map == nullptr || map->asset == nullptr) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  return map->map.bin() ? CAUSTICA_OK : CAUSTICA_ERROR_IO;
}

void caustica_mesh_light_map_splat_band(caustica_mesh_light_map* map, uint32_t band, float* rgb) {
  if (map == nullptr || map->asset == nullptr || rgb == nullptr || band >= uint32_t(map->map.bands())) return;
  map->map.splatBand(int(band), reinterpret_cast<glm::vec3*>(rgb));
}

caustica_status caustica_mesh_light_map_render(caustica_mesh_light_map* map, const caustica_asset* asset, const caustica_frame* frame,
                                               const caustica_mesh_desc* mesh, uint32_t resolution, float* rgb) {
  if (rgb == nullptr) return CAUSTICA_ERROR_INVALID_ARGUMENT;
  uint32_t steps = 0, bands = 0;
  if (caustica_status s = caustica_mesh_light_map_begin(map, asset, frame, mesh, resolution, 0, &steps, &bands); s != CAUSTICA_OK) return s;
  caustica_status s = CAUSTICA_OK;
  for (uint32_t k = 0; k < steps && s == CAUSTICA_OK; ++k) s = caustica_mesh_light_map_add_sample(map, k);
  if (s == CAUSTICA_OK) s = caustica_mesh_light_map_bin(map);
  if (s != CAUSTICA_OK) {
    std::fill(rgb, rgb + 3 * std::size_t(resolution) * std::size_t(resolution), 0.0f);
    return s;
  }
  for (uint32_t b = 0; b < bands; ++b) caustica_mesh_light_map_splat_band(map, b, rgb);
  return CAUSTICA_OK;
}
