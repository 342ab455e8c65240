#pragma once
// The viewer's Vulkan renderer: a GLFW window and its swapchain, receivers (floor and walls) lit
// per pixel by caustica_lookup (runtime/shaders/caustica_lookup.glsl) and the caster drawn as
// simple glass. What an engine integration looks like: the asset's GPU data is uploaded once
// (grid: two 3D textures per light sample; the other kinds: every payload in one buffer), and
// each frame only caustica_prepare + caustica_frame_gpu and a uniform buffer change.
// Wavefront assets are drawn through light maps instead (ViewerScene::light_map_res > 0): the
// exact texel means of each receiver plane within the asset's reach (caustica_light_map_render),
// which the caller writes each frame into a host-visible buffer the receivers' shader filters.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "caustica_runtime.h"

struct GLFWwindow;

namespace caustica::viewer {

struct Vertex {
  glm::vec3 position, normal;
};

// A receiver plane's light map square: texel (i, j) (rows from the top) centred at
// centre + extent ((2 i + 1) / res - 1) right + extent (1 - (2 j + 1) / res) up (caustica_plane_axes).
struct LightMapPlane {
  glm::vec3 centre{0.0f}, right{1.0f, 0.0f, 0.0f}, up{0.0f, 1.0f, 0.0f};
  float extent = 1.0f;
};

// What the renderer draws, in world space (y up).
struct ViewerScene {
  std::vector<Vertex> receivers;  // triangles: the floor and the walls
  std::vector<Vertex> caster;     // triangles
  glm::vec3 sphere_centre{0.0f};  // the analytic caster's exact shadow (radius 0: the shadow map)
  float sphere_radius = 0.0f;
  glm::vec3 bound_centre{0.0f};   // the caster's bounding sphere: what the shadow map covers
  float bound_radius = 1.0f;
  float checker = 0.5f, floor_y = 0.0f;
  // Light maps (wavefront assets): their planes and texels a side; 0: per-pixel lookups.
  std::vector<LightMapPlane> light_maps;
  int light_map_res = 0;
};

// One frame's camera and light.
struct ViewerFrame {
  glm::mat4 view_projection{1.0f};
  glm::vec3 eye{0.0f}, light{0.0f, 1.0f, 0.0f};
  caustica_gpu_frame caustic{};
};

// Times of one frame on the device (timestamp queries), milliseconds.
struct FrameTimes {
  double frame_ms = 0.0;   // the whole command buffer
  double lookup_ms = 0.0;  // the receivers' draw: their per-pixel lookups
};

class ViewerRenderer {
 public:
  // The window (width x height), the device, and the asset's GPU data; throws std::runtime_error
  // with the reason (no Vulkan device, no window system).
  ViewerRenderer(int width, int height, const caustica_asset* asset, const ViewerScene& scene);
  ~ViewerRenderer();
  ViewerRenderer(const ViewerRenderer&) = delete;
  ViewerRenderer& operator=(const ViewerRenderer&) = delete;

  [[nodiscard]] GLFWwindow* window() const noexcept;
  [[nodiscard]] std::string deviceName() const;
  // Per light sample, where its payload lies in the payload buffer (32-bit words), for
  // caustica_frame_gpu (sparse and shells; empty for grids).
  [[nodiscard]] const std::vector<std::uint32_t>& payloadBase() const noexcept;

  // Light maps: plane k's texels (light_map_res^2 x 3 floats, rows from the top), to write
  // between draws (draw() returns with the device idle).
  [[nodiscard]] float* lightMapTexels(std::size_t k) noexcept;

  // Draws and presents one frame; with `screenshot`, also writes the picture (PNG) it presented.
  FrameTimes draw(const ViewerFrame& frame, const std::string& screenshot = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace caustica::viewer
