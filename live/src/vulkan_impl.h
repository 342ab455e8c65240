#pragma once
// The compute passes of VulkanLive (private to live/src) on a VulkanDevice (vulkan_device.h: the
// instance, device, queue, command buffer, buffers and pipelines): one descriptor set for the live
// passes and their host-side records, each a struct static_asserted against its shader's.
// vulkan_live.cpp runs the live passes; vulkan_lookup.cpp the runtime's GPU lookups
// (runtime/shaders/caustica_lookup.*).
#include <vulkan/vulkan.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <tuple>
#include <chrono>
#include <vector>

#include <glm/vec4.hpp>

#include "caustica/baker/light_plane.h"
#include "caustica/constants.h"
#include "caustica/live/gpu_bvh.h"
#include "caustica/live/vulkan_live.h"
#include "caustica/wavefront_lookup.h"
#include "buffer_pass.h"
#include "raster_pass.h"
#include "vulkan_device.h"

namespace caustica::live {

// SPIR-V compiled by glslc at build time (live/CMakeLists.txt), defined in vulkan_live.cpp.
extern const std::uint32_t kTraceSpv[];
extern const std::size_t kTraceSpvBytes;
extern const std::uint32_t kIntensitySpv[];
extern const std::size_t kIntensitySpvBytes;
extern const std::uint32_t kSplatSpv[];
extern const std::size_t kSplatSpvBytes;
extern const std::uint32_t kCurvatureSpv[];
extern const std::size_t kCurvatureSpvBytes;
extern const std::uint32_t kBeamSplatSpv[];
extern const std::size_t kBeamSplatSpvBytes;
extern const std::uint32_t kInscatterBeamsSpv[];
extern const std::size_t kInscatterBeamsSpvBytes;

// std140 mirror of `Camera` in live/shaders/curvature.comp.
struct GpuCamera {
  glm::vec4 eye, forward, right, up;
};

// std140 mirror of `Params` in live/shaders/common.glsl.
struct GpuParams {
  glm::vec4 light, basis_u, basis_v, centre, sphere, absorption, reflectance;
  glm::ivec4 grid;
  glm::vec4 misc, plane_centre, plane_normal, plane_right, plane_up;
  glm::vec4 point_light;  // xyz: position, w: 1 for a point light
};
struct GpuRay {
  glm::vec4 origin, dir, T;
};
static_assert(sizeof(GpuParams) == 14 * 16, "GpuParams must match common.glsl");
static_assert(sizeof(GpuRay) == 48, "GpuRay must match common.glsl");
static_assert(sizeof(GpuCamera) == 4 * 16, "GpuCamera must match curvature.comp");

// std430 mirror of `Beam` in live/shaders/beam_splat.comp: a wavefront beam to splat.
struct GpuSplatBeam {
  glm::vec4 x[3];  // exit points (w 1)
  glm::vec4 w[3];  // unit directions
  glm::vec4 flux;  // Phi (world units)
};
static_assert(sizeof(GpuSplatBeam) == kGpuSplatBeamBytes, "GpuSplatBeam must match beam_splat.comp");
// The records of `beams` (beam_splat.comp and beam_raster.vert read them).
inline void writeSplatBeams(const std::vector<WaveBeam>& beams, GpuSplatBeam* out) {
  for (std::size_t k = 0; k < beams.size(); ++k) {
    for (int c = 0; c < 3; ++c) out[k].x[c] = glm::vec4(beams[k].x[c], 1.0f), out[k].w[c] = glm::vec4(beams[k].w[c], 0.0f);
    out[k].flux = glm::vec4(beams[k].flux, 0.0f);
  }
}
// The live parameters of a beam pass: the receiver plane (plane_normal.w its resolution `res`).
inline GpuParams beamPassParams(const ReceiverPlane& plane, int res, std::size_t beam_count) {
  GpuParams p{};
  p.grid = glm::ivec4(int(beam_count), 0, 0, 0);
  p.plane_centre = glm::vec4(plane.centre, plane.extent);
  p.plane_normal = glm::vec4(plane.normal, float(res));
  p.plane_right = glm::vec4(plane.right, 0);
  p.plane_up = glm::vec4(plane.up, 0);
  return p;
}

// std430 mirror of `Beam` in live/shaders/inscatter_beams.comp: a beam in a medium and where on
// the screen it can be.
struct GpuInscatterBeam {
  glm::vec4 x[3];     // exit points (w 1)
  glm::vec4 w[3];     // unit directions
  glm::vec4 flux;     // xyz Phi / E0, w the footprint's corner count (0: its box alone)
  glm::vec4 rect;     // pixel columns x..y, rows z..w it can reach (inclusive)
  glm::vec4 hull[3];  // the footprint's corners (xy, zw), counter-clockwise, in pixel coordinates
};
static_assert(sizeof(GpuInscatterBeam) == kGpuInscatterBeamBytes, "GpuInscatterBeam must match inscatter_beams.comp");

// std140 mirror of `Inscatter` in live/shaders/inscatter_beams.comp: the camera, medium and chunk.
struct GpuInscatterParams {
  glm::vec4 eye_tan, forward_res, right_end, up_integral, scattering_g, absorption_region, region_a, region_b, centre_reach,
      pieces_first;
};
static_assert(sizeof(GpuInscatterParams) == 10 * 16, "GpuInscatterParams must match inscatter_beams.comp");

// The bindings of the beam passes (beam_splat.comp, inscatter_beams.comp).
enum BeamBinding : std::uint32_t { kBeamsBinding = 2, kBeamParamsBinding = 3, kBeamImageBinding = 6 };

// The live passes on a device: their descriptor layout (the bindings of common.glsl), pipelines
// and buffers, and the caster's BVH.
struct VulkanLive::Impl : VulkanDevice {
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkPipeline trace = VK_NULL_HANDLE, intensity = VK_NULL_HANDLE, splat = VK_NULL_HANDLE, curvature = VK_NULL_HANDLE;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VkDescriptorSet set = VK_NULL_HANDLE;
  Buffer nodes, tris, rays, params, hits, intensity_buf, image;
  const CasterGeometry* caster = nullptr;
  const Caster* live_caster = nullptr;  // null when only curvature images or lookups are made
  CasterGeometry no_caster;             // initCompute(): an empty analytic caster, no BVH
  // The beam passes, each over buffers of its own (made on first use; before the device goes).
  std::unique_ptr<BufferPass> beam_splat_pass, inscatter_pass;
  std::unique_ptr<RasterPass> raster_pass;       // the graphics pipeline of the rasterised light map (4x samples)
  std::unique_ptr<RasterPass> cover_raster;      // the same with exact coverage
  std::unique_ptr<RasterPass> inscatter_raster;  // and of the beams in a medium drawn

  ~Impl() {  // the passes' objects; the device goes after them (~VulkanDevice)
    if (device) {
      vkDeviceWaitIdle(device);
      for (Buffer* b : {&nodes, &tris, &rays, &params, &hits, &intensity_buf, &image}) release(*b);
      vkDestroyDescriptorPool(device, pool, nullptr);
      for (VkPipeline p : {trace, intensity, splat, curvature})
        vkDestroyPipeline(device, p, nullptr);
      vkDestroyPipelineLayout(device, layout, nullptr);
      vkDestroyDescriptorSetLayout(device, set_layout, nullptr);
    }
  }

  // A compute pipeline of `code` with the live passes' layout, or `with`.
  std::string pipeline(const std::uint32_t* code, std::size_t bytes, VkPipeline& out, VkPipelineLayout with = VK_NULL_HANDLE) {
    return computePipeline(code, bytes, with != VK_NULL_HANDLE ? with : layout, out);
  }

  void bindAll() {
    Buffer* bufs[7] = {&nodes, &tris, &rays, &params, &hits, &intensity_buf, &image};
    VkDescriptorBufferInfo info[7];
    VkWriteDescriptorSet writes[7];
    for (std::uint32_t b = 0; b < 7; ++b) {
      info[b] = VkDescriptorBufferInfo{bufs[b]->buffer, 0, VK_WHOLE_SIZE};
      writes[b] = VkWriteDescriptorSet{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
      writes[b].dstSet = set;
      writes[b].dstBinding = b;
      writes[b].descriptorCount = 1;
      writes[b].descriptorType = b == 3 ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      writes[b].pBufferInfo = &info[b];
    }
    vkUpdateDescriptorSets(device, 7, writes, 0, nullptr);
  }

  std::string init(const CasterGeometry& g, const Caster* live) {
    caster = &g;
    live_caster = live;
    // 1. The device (vulkan_device.h).
    if (std::string e = create(); !e.empty()) return e;

    // 2. One descriptor layout for the three pipelines (bindings of common.glsl).
    VkDescriptorSetLayoutBinding bindings[7];
    for (std::uint32_t k = 0; k < 7; ++k)
      bindings[k] = VkDescriptorSetLayoutBinding{k, k == 3 ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                                 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    li.bindingCount = 7;
    li.pBindings = bindings;
    vkCreateDescriptorSetLayout(device, &li, nullptr, &set_layout);
    VkPipelineLayoutCreateInfo pli{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pli.setLayoutCount = 1;
    pli.pSetLayouts = &set_layout;
    vkCreatePipelineLayout(device, &pli, nullptr, &layout);
    for (auto [code, bytes, out] : {std::tuple{&kTraceSpv[0], kTraceSpvBytes, &trace},
                                    std::tuple{&kIntensitySpv[0], kIntensitySpvBytes, &intensity},
                                    std::tuple{&kSplatSpv[0], kSplatSpvBytes, &splat},
                                    std::tuple{&kCurvatureSpv[0], kCurvatureSpvBytes, &curvature}})
      if (std::string e = pipeline(code, bytes, *out); !e.empty()) return "cannot create a pipeline: " + e;
    const VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 6}, {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1}};
    VkDescriptorPoolCreateInfo dpi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpi.maxSets = 1;
    dpi.poolSizeCount = 2;
    dpi.pPoolSizes = sizes;
    vkCreateDescriptorPool(device, &dpi, nullptr, &pool);
    VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    dai.descriptorPool = pool;
    dai.descriptorSetCount = 1;
    dai.pSetLayouts = &set_layout;
    vkAllocateDescriptorSets(device, &dai, &set);

    // 3. The caster: BVH nodes and triangles (one dummy element each for the analytic sphere).
    GpuBvh bvh;
    if (!g.analytic_sphere) bvh = buildGpuBvh(g.mesh);
    const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    for (auto [buf, bytes] : {std::pair{&nodes, bvh.nodes.size() * sizeof(GpuNode)},
                              std::pair{&tris, bvh.triangles.size() * sizeof(GpuTriangle)}})
      if (std::string e = ensure(*buf, bytes, storage); !e.empty()) return e;
    if (!bvh.nodes.empty()) std::memcpy(nodes.mapped, bvh.nodes.data(), bvh.nodes.size() * sizeof(GpuNode));
    if (!bvh.triangles.empty()) std::memcpy(tris.mapped, bvh.triangles.data(), bvh.triangles.size() * sizeof(GpuTriangle));
    return ensure(params, sizeof(GpuParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  }

  // Command recording with the descriptor set bound (VulkanDevice: barriers, the blocking submit).
  void beginCommands() {
    beginCommandsUnbound();
    vkCmdBindDescriptorSets(commands, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0, nullptr);
  }

  // Records and runs one frame: trace; then (when `plane` is set) intensities and the splat.
  std::string run(const glm::vec3& light, const ReceiverPlane* plane, const LiveSettings& s, int channel) {
    if (live_caster == nullptr) return "no caster: initialised for curvature images or lookups only";
    const CasterGeometry& g = *caster;
    const MaterialDesc& material = live_caster->material();
    const std::size_t n_rays = std::size_t(s.rays) * s.rays;
    const int res = plane ? plane->res : 1;
    const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    for (auto [buf, bytes] : {std::pair{&rays, n_rays * sizeof(GpuRay)}, std::pair{&hits, n_rays * 16},
                              std::pair{&intensity_buf, n_rays * 16}, std::pair{&image, std::size_t(res) * res * 12}})
      if (std::string e = ensure(*buf, bytes, storage); !e.empty()) return e;
    bindAll();

    GpuParams p{};
    const LightPlane light_plane(light, g.bound_centre, g.bound_radius);
    p.light = glm::vec4(-light_plane.direction, 0);
    p.basis_u = glm::vec4(light_plane.u, 0);
    p.basis_v = glm::vec4(light_plane.v, 0);
    p.centre = glm::vec4(light_plane.centre, light_plane.half_width);
    p.sphere = g.analytic_sphere ? glm::vec4(g.sphere_centre, g.sphere_radius) : glm::vec4(0.0f);
    p.absorption = glm::vec4(material.absorption, material.ior[channel < 3 ? channel : 0]);
    p.reflectance = glm::vec4(material.reflectance, material.type == format::MaterialType::Metal ? 1.0f : 0.0f);
    p.grid = glm::ivec4(s.rays, int(s.max_bounces), s.fresnel ? 1 : 0, int(g.mesh.triangles.size()));
    p.misc = glm::vec4(2.0f * g.bound_radius / float(s.rays), live_caster->rayOffset(), s.epsilon, s.splat == Splat::Flux ? 1.0f : 0.0f);
    p.point_light = glm::vec4(s.light_position, s.point_light ? 1.0f : 0.0f);
    if (plane) {
      p.plane_centre = glm::vec4(plane->centre, plane->extent);
      p.plane_normal = glm::vec4(plane->normal, float(plane->res));
      p.plane_right = glm::vec4(plane->right, 0);
      p.plane_up = glm::vec4(plane->up, 0);
    }
    std::memcpy(params.mapped, &p, sizeof p);

    beginCommands();
    auto groups = [](std::size_t n) { return std::uint32_t((n + 63) / 64); };
    vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_COMPUTE, trace);
    vkCmdDispatch(commands, groups(n_rays), 1, 1);
    if (plane) {
      vkCmdFillBuffer(commands, image.buffer, 0, VK_WHOLE_SIZE, 0);
      barrier();
      vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_COMPUTE, intensity);
      vkCmdDispatch(commands, groups(n_rays), 1, 1);
      barrier();
      vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_COMPUTE, splat);
      vkCmdDispatch(commands, groups(std::size_t(s.rays - 1) * (s.rays - 1) * 2), 1, 1);
    }
    barrier();
    return submitAndWait();
  }

std::string curvatureImage(const glm::vec3& eye, const glm::vec3& target, float fov_deg, int width, int height,
                           std::vector<glm::vec3>& out) {
  Impl& I = *this;
  if (caster->analytic_sphere) return "curvature images need a triangle mesh";
  const std::size_t n = std::size_t(width) * height;
  for (auto [buf, bytes] : {std::pair{&rays, n * sizeof(GpuRay)}, std::pair{&hits, std::size_t(16)},
                            std::pair{&intensity_buf, std::size_t(16)}, std::pair{&image, n * 12}})
    if (std::string e = ensure(*buf, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT); !e.empty()) return e;
  if (std::string e = ensure(params, sizeof(GpuParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT); !e.empty()) return e;
  bindAll();
  const glm::vec3 fwd = glm::normalize(target - eye);
  glm::vec3 right = glm::cross(fwd, glm::vec3(0, 1, 0));
  if (glm::length(right) < 1e-6f) right = glm::cross(fwd, glm::vec3(1, 0, 0));
  right = glm::normalize(right);
  const glm::vec3 up = glm::cross(right, fwd);
  for (int mode = 0; mode < 2; ++mode) {
    GpuCamera cam{glm::vec4(eye, float(mode)), glm::vec4(fwd, std::tan(fov_deg * 0.5f * kPiF / 180.0f)),
                  glm::vec4(right, float(width)), glm::vec4(up, float(height))};
    std::memcpy(params.mapped, &cam, sizeof cam);
    beginCommands();
    vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_COMPUTE, I.curvature);
    vkCmdDispatch(commands, std::uint32_t((n + 63) / 64), 1, 1);
    barrier();
    if (std::string e = submitAndWait(); !e.empty()) return e;
  }
  out.resize(n);
  const auto* px = static_cast<const float*>(image.mapped);
  for (std::size_t p = 0; p < n; ++p) out[p] = glm::vec3(px[3 * p], px[3 * p + 1], px[3 * p + 2]);
  return {};
}

// A beam pass (made on first use): the shader over its beams, parameters and image.
std::string beamPass(std::unique_ptr<BufferPass>& pass, const std::uint32_t* code, std::size_t bytes) {
  if (pass) return {};
  pass = std::make_unique<BufferPass>(*this);
  std::string e = pass->create(code, bytes, {{kBeamsBinding, false}, {kBeamParamsBinding, true}, {kBeamImageBinding, false}});
  if (!e.empty()) pass.reset();
  return e;
}

// A wavefront frame's beams splatted exactly onto the receiver (beam_splat.comp).
std::string splatBeams(const std::vector<WaveBeam>& beams, const ReceiverPlane& plane, std::vector<glm::vec3>& out) {
  const std::size_t n = beams.size(), px = std::size_t(plane.res) * std::size_t(plane.res);
  if (std::string e = beamPass(beam_splat_pass, kBeamSplatSpv, kBeamSplatSpvBytes); !e.empty()) return e;
  BufferPass& pass = *beam_splat_pass;
  for (auto [binding, size] : {std::pair{kBeamsBinding, std::max<std::size_t>(n, 1) * sizeof(GpuSplatBeam)},
                               std::pair{kBeamParamsBinding, sizeof(GpuParams)}, std::pair{kBeamImageBinding, px * 12}})
    if (std::string e = pass.reserve(binding, size); !e.empty()) return e;
  writeSplatBeams(beams, pass.mapped<GpuSplatBeam>(kBeamsBinding));
  *pass.mapped<GpuParams>(kBeamParamsBinding) = beamPassParams(plane, plane.res, n);
  float* image_words = pass.mapped<float>(kBeamImageBinding);
  std::memset(image_words, 0, px * 12);
  if (std::string e = pass.dispatch(std::uint32_t((n + 63) / 64)); !e.empty()) return e;
  out.resize(px);
  for (std::size_t k = 0; k < px; ++k) out[k] = glm::vec3(image_words[3 * k], image_words[3 * k + 1], image_words[3 * k + 2]);
  return {};
}

// A wavefront frame's beams rasterised onto the receiver (raster_pass.h), at `supersample` times
// its resolution a side, each texel the mean of its supersample^2 pixels.
std::string rasterBeams(const std::vector<WaveBeam>& beams, const ReceiverPlane& plane, int supersample, RasterCoverage coverage,
                        std::vector<glm::vec3>& out, double* device_ms) {
  if (supersample < 1 || plane.res * supersample > 16384) return "supersampling of 1 to 16384 / res";
  const bool exact = coverage == RasterCoverage::Exact;
  std::unique_ptr<RasterPass>& pass = exact ? cover_raster : raster_pass;
  if (!pass) pass = std::make_unique<RasterPass>(*this, exact ? kLightMapCoverRaster : kLightMapRaster);
  void* records = nullptr;
  if (std::string e = pass->beams(std::max<std::size_t>(beams.size(), 1) * sizeof(GpuSplatBeam), records); !e.empty()) return e;
  writeSplatBeams(beams, static_cast<GpuSplatBeam*>(records));
  const int fine = plane.res * supersample;
  const GpuParams p = beamPassParams(plane, fine, beams.size());
  std::vector<float> rgba;
  // Exact: each beam's grown footprint (a fan of 7 corners). Sampled: triangles (3 vertices a beam), then
  // the footprints under a quarter pixel as points (1 a beam).
  const std::uint32_t n = std::uint32_t(beams.size());
  const std::vector<RasterPass::Draw> draws = exact ? std::vector<RasterPass::Draw>{{0, n, 7}} : std::vector<RasterPass::Draw>{{0, 3 * n, 0}, {1, n, 0}};
  if (std::string e = pass->draw(draws, std::uint32_t(fine), &p, sizeof p, rgba, device_ms); !e.empty()) return e;
  const std::size_t res = std::size_t(plane.res), s = std::size_t(supersample);
  out.assign(res * res, glm::vec3(0.0f));
  for (std::size_t y = 0; y < res * s; ++y)
    for (std::size_t x = 0; x < res * s; ++x) {
      const float* t = &rgba[4 * (y * res * s + x)];
      out[(y / s) * res + x / s] += glm::vec3(t[0], t[1], t[2]) / float(s * s);
    }
  return {};
}

// Beams integrated along a camera's pixel rays through a medium (inscatter_beams.comp; the CPU's
// inscatterBeamsImage()): each beam with its screen box and footprint, one invocation per pixel.
// inscatter_beam.glsl's records of `beams`: each with its screen box and footprint.
static void writeInscatterBeams(const std::vector<WaveBeam>& beams, const PinholeCamera& camera, const BeamInscatterSettings& s,
                                GpuInscatterBeam* out) {
  for (std::size_t k = 0; k < beams.size(); ++k) {
    GpuInscatterBeam& beam = out[k];
    for (int c = 0; c < 3; ++c) beam.x[c] = glm::vec4(beams[k].x[c], 1.0f), beam.w[c] = glm::vec4(beams[k].w[c], 0.0f);
    int rect[4];
    beamScreenRect(beams[k], camera, s, rect);
    beam.rect = glm::vec4(float(rect[0]), float(rect[1]), float(rect[2]), float(rect[3]));
    // The footprint's polygon (an empty or everywhere one, or one of more than the record's six
    // corners: the box alone decides).
    const BeamFootprint f = beamFootprint(beams[k], camera, s.centre, s.reach);
    const int corners = f.everywhere || f.count > 6 ? 0 : f.count;
    beam.flux = glm::vec4(beams[k].flux, float(corners));
    for (int c = 0; c < 3; ++c)
      beam.hull[c] = glm::vec4(f.corner[2 * c].x, f.corner[2 * c].y, f.corner[2 * c + 1].x, f.corner[2 * c + 1].y);
  }
}

// inscatter_beam.glsl's parameters, for beams [first, end).
static GpuInscatterParams inscatterParams(const PinholeCamera& camera, const Medium& medium, const BeamInscatterSettings& s,
                                          std::size_t first, std::size_t end) {
  GpuInscatterParams u;
  u.eye_tan = glm::vec4(camera.eye, camera.tan_half);
  u.forward_res = glm::vec4(camera.forward, float(camera.res));
  u.right_end = glm::vec4(camera.right, float(end));  // (exact below 2^24)
  u.up_integral = glm::vec4(camera.up, s.integral == BeamIntegral::Integrated ? 1.0f : 0.0f);
  u.scattering_g = glm::vec4(medium.scattering, medium.g);
  u.absorption_region = glm::vec4(medium.absorption, float(unsigned(medium.region.type)));
  u.region_a = glm::vec4(medium.region.type == MediumRegion::Type::Box ? medium.region.min : medium.region.point, 0.0f);
  u.region_b = glm::vec4(medium.region.type == MediumRegion::Type::Box ? medium.region.max : medium.region.normal, 0.0f);
  u.centre_reach = glm::vec4(s.centre, s.reach);
  u.pieces_first = glm::vec4(float(s.pieces), float(first), 0.0f, 0.0f);
  return u;
}

// Beams integrated along a camera's pixel rays through a medium, computed (inscatter_beams.comp;
// the CPU's inscatterBeamsImage()): one invocation per pixel looping over the beams.
std::string inscatterBeams(const std::vector<WaveBeam>& beams, const PinholeCamera& camera, const Medium& medium,
                           const BeamInscatterSettings& s, std::vector<glm::vec3>& out, double* device_ms) {
  const std::size_t n = beams.size(), px = std::size_t(camera.res) * std::size_t(camera.res);
  if (n >= (1u << 24)) return "more than 2^24 beams";
  if (std::string e = beamPass(inscatter_pass, kInscatterBeamsSpv, kInscatterBeamsSpvBytes); !e.empty()) return e;
  BufferPass& pass = *inscatter_pass;
  for (auto [binding, size] : {std::pair{kBeamsBinding, std::max<std::size_t>(n, 1) * sizeof(GpuInscatterBeam)},
                               std::pair{kBeamParamsBinding, sizeof(GpuInscatterParams)}, std::pair{kBeamImageBinding, px * 12}})
    if (std::string e = pass.reserve(binding, size); !e.empty()) return e;
  writeInscatterBeams(beams, camera, s, pass.mapped<GpuInscatterBeam>(kBeamsBinding));
  // Beams in chunks of 1024, one submission each, adding into the image: lavapipe ends an
  // invocation's loop early past some 3000 heavy iterations (the pixels then came out low).
  float* image_words = pass.mapped<float>(kBeamImageBinding);
  std::memset(image_words, 0, px * 12);
  constexpr std::size_t kChunk = 1024;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t first = 0; first < std::max<std::size_t>(n, 1); first += kChunk) {
    *pass.mapped<GpuInscatterParams>(kBeamParamsBinding) = inscatterParams(camera, medium, s, first, std::min(n, first + kChunk));
    const std::uint32_t groups = std::uint32_t((camera.res + 7) / 8);
    if (std::string e = pass.dispatch(groups, groups); !e.empty()) return e;
  }
  // (Submissions waited on one by one: their wall time is the device's, the records' writing aside.)
  if (device_ms != nullptr) *device_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  out.resize(px);
  for (std::size_t k = 0; k < px; ++k) out[k] = glm::vec3(image_words[3 * k], image_words[3 * k + 1], image_words[3 * k + 2]);
  return {};
}

// The same drawn (raster_pass.h, kInscatterRaster): each beam's footprint four triangles, each
// fragment that beam's share of its pixel, summed in the beams' order by additive blending.
std::string rasterInscatterBeams(const std::vector<WaveBeam>& beams, const PinholeCamera& camera, const Medium& medium,
                                 const BeamInscatterSettings& s, std::vector<glm::vec3>& out, double* device_ms) {
  const std::size_t n = beams.size(), px = std::size_t(camera.res) * std::size_t(camera.res);
  if (n >= (1u << 24)) return "more than 2^24 beams";
  if (!inscatter_raster) inscatter_raster = std::make_unique<RasterPass>(*this, kInscatterRaster);
  void* records = nullptr;
  if (std::string e = inscatter_raster->beams(std::max<std::size_t>(n, 1) * sizeof(GpuInscatterBeam), records); !e.empty()) return e;
  writeInscatterBeams(beams, camera, s, static_cast<GpuInscatterBeam*>(records));
  const GpuInscatterParams u = inscatterParams(camera, medium, s, 0, n);
  std::vector<float> rgba;
  if (std::string e = inscatter_raster->draw({{0, std::uint32_t(12 * n)}}, std::uint32_t(camera.res), &u, sizeof u, rgba, device_ms); !e.empty())
    return e;
  out.resize(px);
  for (std::size_t k = 0; k < px; ++k) out[k] = glm::vec3(rgba[4 * k], rgba[4 * k + 1], rgba[4 * k + 2]);
  return {};
}

};

}  // namespace caustica::live
