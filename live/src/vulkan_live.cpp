#include "caustica/live/vulkan_live.h"

#include "caustica/baker/error.h"
#include "vulkan_impl.h"

namespace caustica::live {

// SPIR-V compiled by glslc at build time (live/CMakeLists.txt).
const std::uint32_t kTraceSpv[] = {
#include "trace.spv.inc"
};
const std::size_t kTraceSpvBytes = sizeof kTraceSpv;
const std::uint32_t kIntensitySpv[] = {
#include "intensity.spv.inc"
};
const std::size_t kIntensitySpvBytes = sizeof kIntensitySpv;
const std::uint32_t kSplatSpv[] = {
#include "splat.spv.inc"
};
const std::size_t kSplatSpvBytes = sizeof kSplatSpv;
const std::uint32_t kCurvatureSpv[] = {
#include "curvature.spv.inc"
};
const std::size_t kCurvatureSpvBytes = sizeof kCurvatureSpv;
const std::uint32_t kBeamSplatSpv[] = {
#include "beam_splat.spv.inc"
};
const std::size_t kBeamSplatSpvBytes = sizeof kBeamSplatSpv;
const std::uint32_t kInscatterBeamsSpv[] = {
#include "inscatter_beams.spv.inc"
};
const std::size_t kInscatterBeamsSpvBytes = sizeof kInscatterBeamsSpv;

namespace {
// The library's error convention (error.h): a device failure becomes Error (Kind::Device).
void check(const std::string& error) {
  if (!error.empty()) throw Error("vulkan: " + error, Error::Kind::Device);
}
}  // namespace

VulkanLive::VulkanLive() = default;
VulkanLive::~VulkanLive() = default;

void VulkanLive::init(const Caster& caster) {
  if (caster.geometry().free_form)
    throw Error("the Vulkan tracer takes spheres and meshes; trace a free_form shape with --device cpu", Error::Kind::Input);
  impl_ = std::make_unique<Impl>();
  std::string e = impl_->init(caster.geometry(), &caster);
  if (!e.empty()) impl_.reset();
  check(e);
}

void VulkanLive::initMesh(const CasterGeometry& mesh) {
  impl_ = std::make_unique<Impl>();
  std::string e = impl_->init(mesh, nullptr);
  if (!e.empty()) impl_.reset();
  check(e);
}

void VulkanLive::initCompute() {
  impl_ = std::make_unique<Impl>();
  impl_->no_caster.analytic_sphere = true;
  std::string e = impl_->init(impl_->no_caster, nullptr);
  if (!e.empty()) impl_.reset();
  check(e);
}

namespace {
void requireInit(const void* impl) {
  if (impl == nullptr) throw Error("vulkan: not initialised");
}
}  // namespace

std::vector<glm::vec3> VulkanLive::curvatureImage(const glm::vec3& eye, const glm::vec3& target, float fov_deg, int width,
                                                  int height) {
  requireInit(impl_.get());
  std::vector<glm::vec3> out;
  check(impl_->curvatureImage(eye, target, fov_deg, width, height, out));
  return out;
}

std::vector<glm::vec3> VulkanLive::inscatterBeams(const std::vector<WaveBeam>& beams, const PinholeCamera& camera,
                                                  const Medium& medium, const BeamInscatterSettings& settings, double* device_ms) {
  requireInit(impl_.get());
  std::vector<glm::vec3> out;
  check(impl_->inscatterBeams(beams, camera, medium, settings, out, device_ms));
  return out;
}

std::vector<glm::vec3> VulkanLive::rasterInscatterBeams(const std::vector<WaveBeam>& beams, const PinholeCamera& camera,
                                                        const Medium& medium, const BeamInscatterSettings& settings,
                                                        double* device_ms) {
  requireInit(impl_.get());
  std::vector<glm::vec3> out;
  check(impl_->rasterInscatterBeams(beams, camera, medium, settings, out, device_ms));
  return out;
}

std::vector<glm::vec3> VulkanLive::splatBeams(const std::vector<WaveBeam>& beams, const ReceiverPlane& plane, const MapReach& reach) {
  requireInit(impl_.get());
  std::vector<glm::vec3> out;
  check(impl_->splatBeams(beams, plane, out));
  if (reach.radius > 0.0f) plane.zeroBeyond(reach.centre, reach.radius, out.data(), 0, plane.res);
  return out;
}

std::vector<glm::vec3> VulkanLive::rasterBeams(const std::vector<WaveBeam>& beams, const ReceiverPlane& plane,
                                               const RasterSettings& settings, double* device_ms) {
  requireInit(impl_.get());
  std::vector<glm::vec3> out;
  check(impl_->rasterBeams(beams, plane, settings.supersample, settings.coverage, out, device_ms));
  if (settings.reach.radius > 0.0f) plane.zeroBeyond(settings.reach.centre, settings.reach.radius, out.data(), 0, plane.res);
  return out;
}

std::string VulkanLive::deviceName() const { return impl_ ? impl_->name : std::string(); }

std::vector<glm::vec3> VulkanLive::render(const glm::vec3& light, const ReceiverPlane& plane, const LiveSettings& s) {
  requireInit(impl_.get());
  if (!impl_->live_caster) throw Error("vulkan: initialised for curvature images or lookups only");
  const bool dispersive = impl_->live_caster->material().dispersive();
  std::vector<glm::vec3> out(std::size_t(plane.res) * std::size_t(plane.res), glm::vec3(0.0f));
  for (int c = dispersive ? 0 : 3; c < (dispersive ? 3 : 4); ++c) {
    check(impl_->run(light, &plane, s, c));
    const auto* px = static_cast<const float*>(impl_->image.mapped);
    for (std::size_t p = 0; p < out.size(); ++p)
      for (int k = 0; k < 3; ++k)
        if (c == 3 || c == k) out[p][k] = px[3 * p + std::size_t(k)];
  }
  return out;
}

RayGrid VulkanLive::traceOnly(const glm::vec3& light, const LiveSettings& s, int channel) {
  requireInit(impl_.get());
  check(impl_->run(light, nullptr, s, channel));
  RayGrid grid;
  grid.m = s.rays;
  grid.spacing = 2.0f * impl_->caster->bound_radius / float(s.rays);
  grid.rays.resize(std::size_t(s.rays) * std::size_t(s.rays));
  const auto* rays = static_cast<const GpuRay*>(impl_->rays.mapped);
  for (std::size_t k = 0; k < grid.rays.size(); ++k) {
    std::uint32_t sig;
    std::memcpy(&sig, &rays[k].origin.w, 4);
    grid.rays[k] = ExitRay{glm::vec3(rays[k].origin), glm::vec3(rays[k].dir), glm::vec3(rays[k].T), sig};
  }
  return grid;
}

}  // namespace caustica::live
