// The GPU checks' harness (gpu_harness.h): one BufferPass per shader on a device of its own.
#include "gpu_harness.h"

#include <cstring>
#include <string>

#include <glm/vec4.hpp>

#include "buffer_pass.h"
#include "caustica/baker/error.h"
#include "vulkan_device.h"

namespace caustica::testing {
namespace {

const std::uint32_t kBricksSpv[] = {
#include "bricks.spv.inc"
};
const std::uint32_t kEventsSpv[] = {
#include "events.spv.inc"
};
const std::uint32_t kFrameLayoutSpv[] = {
#include "frame_layout.spv.inc"
};
const std::uint32_t kFrameLayoutHlslSpv[] = {
#include "frame_layout_hlsl.spv.inc"
};

void check(const std::string& e) {
  if (!e.empty()) throw Error("vulkan: " + e, Error::Kind::Device);
}

}  // namespace

struct GpuHarness::Impl : live::VulkanDevice {
  // The passes go before the device (members before the base).
  std::unique_ptr<live::BufferPass> bricks, events, frame_glsl, frame_hlsl;

  live::BufferPass& pass(std::unique_ptr<live::BufferPass>& p, const std::uint32_t* code, std::size_t bytes,
                         std::initializer_list<live::BufferPass::Binding> bindings) {
    if (!p) {
      p = std::make_unique<live::BufferPass>(*this);
      if (std::string e = p->create(code, bytes, bindings); !e.empty()) {
        p.reset();
        check(e);
      }
    }
    return *p;
  }
};

GpuHarness::GpuHarness() = default;
GpuHarness::~GpuHarness() = default;

void GpuHarness::init() {
  auto impl = std::make_unique<Impl>();
  check(impl->create());
  impl_ = std::move(impl);
}

void GpuHarness::sampleBricks(const format::AssetView& asset, std::size_t sample, const std::vector<glm::vec3>& points,
                              std::vector<glm::vec3>& rgb, std::vector<glm::vec3>& dir) {
  if (!impl_) throw Error("vulkan: not initialised");
  if (sample >= asset.sampleCount() || asset.header().lod_levels == 0) throw Error("vulkan: not a sample of a vdb asset");
  // bricks.comp: 0 the payload's words, 2 the points, 3 (slots, encoding, count), 6 (rgb, dir) pairs.
  live::BufferPass& p = impl_->pass(impl_->bricks, kBricksSpv, sizeof kBricksSpv, {{0, false}, {2, false}, {3, true}, {6, false}});
  const std::size_t n = points.size(), bytes = std::size_t(asset.payloadSize(sample));
  for (auto [binding, size] : {std::pair{0u, (bytes + 3) / 4 * 4}, std::pair{2u, n * 16}, std::pair{3u, std::size_t(16)},
                               std::pair{6u, n * 32}})
    check(p.reserve(binding, size));
  auto* words = p.mapped<std::uint8_t>(0);
  std::memset(words, 0, (bytes + 3) / 4 * 4);
  std::memcpy(words, asset.payloadBytes(sample), bytes);
  auto* q = p.mapped<glm::vec4>(2);
  for (std::size_t k = 0; k < n; ++k) q[k] = glm::vec4(points[k], 0.0f);
  const std::uint32_t info[4] = {asset.bricks(sample).slots_per_axis, std::uint32_t(asset.header().encoding), std::uint32_t(n), 0};
  std::memcpy(p.mapped<std::uint32_t>(3), info, sizeof info);
  check(p.dispatch(std::uint32_t((n + 63) / 64)));
  const auto* v = p.mapped<glm::vec4>(6);
  rgb.resize(n), dir.resize(n);
  for (std::size_t k = 0; k < n; ++k) rgb[k] = glm::vec3(v[2 * k]), dir[k] = glm::vec3(v[2 * k + 1]);
}

std::vector<SurfaceEvent> GpuHarness::surfaceEvents(const std::vector<SurfaceEventCase>& cases) {
  if (!impl_) throw Error("vulkan: not initialised");
  std::vector<SurfaceEvent> out;
  if (cases.empty()) return out;
  // events.comp: 0 six vec4 a case, 2 three vec4 an event, 3 the count.
  live::BufferPass& p = impl_->pass(impl_->events, kEventsSpv, sizeof kEventsSpv, {{0, false}, {2, false}, {3, true}});
  const std::size_t n = cases.size();
  for (auto [binding, size] : {std::pair{0u, n * 96}, std::pair{2u, n * 48}, std::pair{3u, std::size_t(16)}}) check(p.reserve(binding, size));
  auto* c = p.mapped<glm::vec4>(0);
  for (std::size_t k = 0; k < n; ++k) {
    const SurfaceEventCase& e = cases[k];
    float mode_bits;
    const std::uint32_t mode = std::uint32_t(e.mode);
    std::memcpy(&mode_bits, &mode, 4);
    c[6 * k] = glm::vec4(e.origin, e.hit.t);
    c[6 * k + 1] = glm::vec4(e.dir, e.u);
    c[6 * k + 2] = glm::vec4(e.hit.geometric_normal, e.ior);
    c[6 * k + 3] = glm::vec4(e.hit.shading_normal, mode_bits);
    c[6 * k + 4] = glm::vec4(e.material.absorption, e.material.type == format::MaterialType::Metal ? 1.0f : 0.0f);
    c[6 * k + 5] = glm::vec4(e.material.reflectance, e.offset);
  }
  const std::uint32_t info[4] = {std::uint32_t(n), 0, 0, 0};
  std::memcpy(p.mapped<std::uint32_t>(3), info, sizeof info);
  check(p.dispatch(std::uint32_t((n + 63) / 64)));
  const auto* v = p.mapped<glm::vec4>(2);
  out.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    std::uint32_t kind;
    std::memcpy(&kind, &v[3 * k].w, 4);
    out[k].origin = glm::vec3(v[3 * k]);
    out[k].kind = SurfaceEventKind(kind);
    out[k].direction = glm::vec3(v[3 * k + 1]);
    out[k].inside = v[3 * k + 1].w > 0.5f;
    out[k].weight = glm::vec3(v[3 * k + 2]);
    out[k].geometric = v[3 * k + 2].w > 0.5f;
  }
  return out;
}

std::vector<std::uint32_t> GpuHarness::frameLayout(const caustica_gpu_frame& gpu, bool hlsl) {
  if (!impl_) throw Error("vulkan: not initialised");
  // frame_layout.comp / .hlsl: 0 the frame (uniform), 2 the words read back.
  live::BufferPass& p = hlsl ? impl_->pass(impl_->frame_hlsl, kFrameLayoutHlslSpv, sizeof kFrameLayoutHlslSpv, {{0, true}, {2, false}})
                             : impl_->pass(impl_->frame_glsl, kFrameLayoutSpv, sizeof kFrameLayoutSpv, {{0, true}, {2, false}});
  const std::size_t words = sizeof gpu / 4;
  check(p.reserve(0, sizeof gpu));
  check(p.reserve(2, 4 * words));
  std::memcpy(p.mapped<std::uint8_t>(0), &gpu, sizeof gpu);
  std::memset(p.mapped<std::uint8_t>(2), 0xFF, 4 * words);
  check(p.dispatch(1));
  const auto* w = p.mapped<std::uint32_t>(2);
  return std::vector<std::uint32_t>(w, w + words);
}

std::uint32_t GpuHarness::subTexelPrecisionBits() const {
  if (!impl_) return 0;
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(impl_->physical, &props);
  return props.limits.subTexelPrecisionBits;
}

}  // namespace caustica::testing
