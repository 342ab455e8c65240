// caustica-viewer SCENE.json ASSET.caustic [--light X,Y,Z] [--orbit DEG] [--frames N --screenshot OUT.png]
// A real-time Vulkan view of a caster and its baked caustic, as an engine would draw it: the
// caster as glass, a checkered floor and two walls lit per pixel by caustica_lookup on the GPU
// (runtime/shaders/caustica_lookup.glsl) while the light orbits (the arrow keys turn it too).
// Wavefront assets light the receivers through light maps instead: each frame the exact texel
// means of every receiver plane within the asset's reach (caustica_light_map_*, threaded), which
// the shader filters; --lookups draws them with per-pixel lookups as the other kinds.
// The camera and the floor are `caustica view`'s, so the same frame can be compared with the CPU
// picture. Every frame logs its time on the device and the receivers' (the lookups') share.
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "caustica/baker/caster.h"
#include "caustica/baker/error.h"
#include "caustica/baker/scene.h"
#include "caustica/geodesic_sphere.h"
#include "viewer_renderer.h"

namespace {

using caustica::viewer::Vertex;

// Two triangles of the quad centre +- a +- b with normal n.
void quad(std::vector<Vertex>& out, const glm::vec3& centre, const glm::vec3& a, const glm::vec3& b, const glm::vec3& n) {
  const glm::vec3 c[4] = {centre - a - b, centre + a - b, centre + a + b, centre - a + b};
  for (int i : {0, 1, 2, 0, 2, 3}) out.push_back(Vertex{c[i], n});
}

// The world: the caster at its own coordinates (y up), the floor under its lowest point (as
// `caustica view` puts it), walls behind it on -x and -z.
caustica::viewer::ViewerScene buildScene(const caustica::Caster& caster) {
  const caustica::CasterGeometry& g = caster.geometry();
  caustica::viewer::ViewerScene s;
  const glm::vec3 O = g.bound_centre;
  const float r = g.bound_radius;
  if (g.analytic_sphere) {
    // A geodesic sphere of level 4 (5120 triangles), smooth normals.
    const caustica::GeodesicSphere sphere(4);
    for (const auto& f : sphere.faces())
      for (std::uint32_t v : f) {
        const glm::vec3 n = sphere.vertices()[v];
        s.caster.push_back(Vertex{g.sphere_centre + g.sphere_radius * n, n});
      }
    s.sphere_centre = g.sphere_centre;
    s.sphere_radius = g.sphere_radius;
    s.floor_y = O.y - r;
  } else {
    s.floor_y = INFINITY;
    for (const glm::vec3& p : g.mesh.positions) s.floor_y = std::min(s.floor_y, p.y);
    for (const glm::uvec3& t : g.mesh.triangles)
      for (int k = 0; k < 3; ++k) s.caster.push_back(Vertex{g.mesh.positions[t[k]], g.mesh.normals[t[k]]});
  }
  s.checker = 0.5f * r;
  s.bound_centre = O;
  s.bound_radius = r;
  const float half = 6.0f * r;
  const glm::vec3 floor_centre(O.x, s.floor_y, O.z);
  quad(s.receivers, floor_centre, glm::vec3(half, 0, 0), glm::vec3(0, 0, half), glm::vec3(0, 1, 0));
  quad(s.receivers, floor_centre + glm::vec3(-half, half, 0), glm::vec3(0, half, 0), glm::vec3(0, 0, half), glm::vec3(1, 0, 0));
  quad(s.receivers, floor_centre + glm::vec3(0, half, -half), glm::vec3(half, 0, 0), glm::vec3(0, half, 0), glm::vec3(0, 0, 1));
  return s;
}

// The light map squares of the receivers (floor, walls) that the asset's reach (a ball of radius
// `reach` about O) crosses: each the square about O's foot on the plane holding the ball's disc there,
// no larger than the receiver's quad (half-width `half`); and each as caustica_light_map takes it.
std::vector<caustica_plane_desc> addLightMapPlanes(caustica::viewer::ViewerScene& s, const glm::vec3& O, float reach, float half, int res) {
  std::vector<caustica_plane_desc> descs;
  const glm::vec3 floor_centre(O.x, s.floor_y, O.z);
  const struct {
    glm::vec3 point, normal, up;
  } planes[3] = {{floor_centre, {0, 1, 0}, {0, 0, -1}},
                 {floor_centre + glm::vec3(-half, half, 0), {1, 0, 0}, {0, 1, 0}},
                 {floor_centre + glm::vec3(0, half, -half), {0, 0, 1}, {0, 1, 0}}};
  s.light_map_res = res;
  for (const auto& p : planes) {
    const float d = glm::dot(O - p.point, p.normal);
    if (!(std::fabs(d) < reach)) continue;  // the reach does not reach it: no caustic there
    caustica::viewer::LightMapPlane m;
    m.centre = O - d * p.normal;
    m.extent = std::min(std::sqrt(reach * reach - d * d), half);
    caustica_plane_desc desc{};
    for (int c = 0; c < 3; ++c) desc.centre[c] = m.centre[c], desc.normal[c] = p.normal[c], desc.up_hint[c] = p.up[c];
    desc.extent = m.extent, desc.resolution = std::uint32_t(res);
    float right[3], up[3];
    if (caustica_plane_axes(&desc, right, up) != CAUSTICA_OK) throw std::runtime_error("a receiver plane the light map refuses");
    m.right = glm::vec3(right[0], right[1], right[2]), m.up = glm::vec3(up[0], up[1], up[2]);
    s.light_maps.push_back(m);
    descs.push_back(desc);
  }
  return descs;
}

// One plane's light map of the frame, its steps on `threads` threads (caustica_light_map_begin ..
// splat_band): the samples at once, then the bands shared out.
void renderLightMap(caustica_light_map* map, const caustica_asset* asset, const caustica_frame* frame, const caustica_plane_desc& desc,
                    unsigned threads, float* rgb) {
  std::uint32_t steps = 0, bands = 0;
  if (caustica_light_map_begin(map, asset, frame, &desc, 4 * threads, &steps, &bands) != CAUSTICA_OK)
    throw std::runtime_error("caustica_light_map_begin refused the frame");
  std::vector<caustica_status> status(steps, CAUSTICA_OK);
  std::vector<std::thread> pool;
  for (std::uint32_t k = 0; k < steps; ++k) pool.emplace_back([&, k] { status[k] = caustica_light_map_add_sample(map, k); });
  for (std::thread& t : pool) t.join();
  for (caustica_status st : status)
    if (st != CAUSTICA_OK) throw std::runtime_error("a light sample of the frame fails its checksum (or memory ran out)");
  if (caustica_light_map_bin(map) != CAUSTICA_OK) throw std::runtime_error("out of memory binning the light map's beams");
  pool.clear();
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (std::uint32_t b = t; b < bands; b += threads) caustica_light_map_splat_band(map, b, rgb);
    });
  for (std::thread& t : pool) t.join();
}

glm::vec3 parseVector(const std::string& text, const char* what) {
  float v[3];
  if (std::sscanf(text.c_str(), "%f,%f,%f", &v[0], &v[1], &v[2]) != 3) throw std::runtime_error(std::string(what) + ": expected X,Y,Z");
  return glm::vec3(v[0], v[1], v[2]);
}

int run(int argc, char** argv) {
  CLI::App app{"caustica-viewer: a baked caustic in real time (Vulkan, GPU lookups)"};
  std::string scene_path, asset_path, light_text = "0.4,1,0.3", screenshot;
  int frames = 0, width = 640, light_map_res = 512;
  float orbit = -1.0f;
  bool lookups = false;
  app.add_option("scene", scene_path, "scene file (JSON) of the caster")->required();
  app.add_option("asset", asset_path, "its baked asset (.caustic)")->required();
  app.add_option("--light", light_text, "direction towards the light, world space (y up): X,Y,Z");
  app.add_option("--orbit", orbit, "degrees the light turns about the vertical each frame (default 0.5; 0 with --screenshot)");
  app.add_option("--frames", frames, "render this many frames, then exit (0: until the window closes)")->check(CLI::NonNegativeNumber);
  app.add_option("--screenshot", screenshot, "with --frames: write the last frame here (PNG)");
  app.add_option("--width", width, "window width (height is 3/4 of it)")->check(CLI::Range(64, 4096));
  CLI::Option* res_option =
      app.add_option("--light-map-res", light_map_res, "wavefront assets: light map texels a side")->check(CLI::Range(16, 4096));
  CLI::Option* lookups_option = app.add_flag("--lookups", lookups, "wavefront assets: per-pixel lookups on the GPU instead of light maps");
  lookups_option->excludes(res_option);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (!screenshot.empty() && frames == 0) throw std::invalid_argument("--screenshot needs --frames N");
  if (orbit < 0.0f) orbit = screenshot.empty() ? 0.5f : 0.0f;

  // The caster from the scene (as the baker reads it) and the asset through the C API.
  const caustica::SceneDesc desc = caustica::loadScene(scene_path);
  const caustica::Caster caster(desc.caster);
  caustica_asset* asset = nullptr;
  char message[256];
  if (caustica_asset_open_file(asset_path.c_str(), &asset, message, sizeof message) != CAUSTICA_OK)
    throw std::invalid_argument(asset_path + ": " + message);
  struct Release {
    caustica_asset* a;
    ~Release() { caustica_asset_release(a); }
  } release{asset};
  caustica::viewer::ViewerScene world = buildScene(caster);
  caustica_asset_info info;
  if (caustica_asset_get_info(asset, &info, sizeof info) != CAUSTICA_OK) throw std::runtime_error("no asset info");
  const bool wavefront = info.volume_type == CAUSTICA_VOLUME_WAVEFRONT;
  if (!wavefront && (res_option->count() > 0 || lookups_option->count() > 0))
    throw std::invalid_argument(std::string(res_option->count() > 0 ? "--light-map-res" : "--lookups") +
                                " is for wavefront assets; " + asset_path + " is lit by per-pixel lookups");
  const bool light_maps = wavefront && !lookups;
  const std::vector<caustica_plane_desc> planes =
      light_maps ? addLightMapPlanes(world, glm::vec3(info.centre[0], info.centre[1], info.centre[2]), info.volume_radius,
                                     6.0f * world.bound_radius, light_map_res)
                 : std::vector<caustica_plane_desc>();
  std::vector<caustica_light_map*> maps(planes.size(), nullptr);
  struct ReleaseMaps {
    std::vector<caustica_light_map*>& m;
    ~ReleaseMaps() {
      for (caustica_light_map* p : m) caustica_light_map_release(p);
    }
  } release_maps{maps};
  for (caustica_light_map*& m : maps)
    if (caustica_light_map_create(&m) != CAUSTICA_OK) throw std::runtime_error("out of memory");
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  const int height = width * 3 / 4;
  caustica::viewer::ViewerRenderer renderer(width, height, asset, world);
  std::fprintf(stderr, "caustica-viewer: %s, caustica %s\n", renderer.deviceName().c_str(), caustica_version());

  // `caustica view`'s camera.
  const caustica::CasterGeometry& g = caster.geometry();
  const glm::vec3 O = g.bound_centre;
  const float r = g.bound_radius;
  const glm::vec3 eye = O + r * glm::vec3(2.6f, 2.0f, 3.4f), target = O - glm::vec3(0, 0.35f * r, 0);
  glm::mat4 projection = glm::perspectiveRH_ZO(glm::radians(40.0f), float(width) / float(height), 0.05f * r, 60.0f * r);
  projection[1][1] *= -1.0f;  // Vulkan's y points down
  const glm::mat4 view = glm::lookAt(eye, target, glm::vec3(0, 1, 0));
  glm::vec3 light = glm::normalize(parseVector(light_text, "--light"));
  std::vector<double> frame_ms, lookup_ms, map_ms;
  glm::vec3 mapped_light(0.0f);
  for (int frame = 0; (frames == 0 || frame < frames) && !glfwWindowShouldClose(renderer.window()); ++frame) {
    glfwPollEvents();
    // The light orbits about the vertical; the arrow keys turn it (left/right) and tilt it.
    float turn = glm::radians(orbit), tilt = 0.0f;
    if (glfwGetKey(renderer.window(), GLFW_KEY_LEFT) == GLFW_PRESS) turn -= glm::radians(2.0f);
    if (glfwGetKey(renderer.window(), GLFW_KEY_RIGHT) == GLFW_PRESS) turn += glm::radians(2.0f);
    if (glfwGetKey(renderer.window(), GLFW_KEY_UP) == GLFW_PRESS) tilt += 0.02f;
    if (glfwGetKey(renderer.window(), GLFW_KEY_DOWN) == GLFW_PRESS) tilt -= 0.02f;
    if (frame > 0 || tilt != 0.0f) {
      light = glm::vec3(glm::rotate(glm::mat4(1.0f), turn, glm::vec3(0, 1, 0)) * glm::vec4(light, 0.0f));
      light.y = std::clamp(light.y + tilt, 0.05f, 1.0f);
      light = glm::normalize(light);
    }
    // Per frame: prepare (CPU, microseconds) and the frame struct the shader reads.
    caustica::viewer::ViewerFrame f;
    f.view_projection = projection * view;
    f.eye = eye;
    f.light = light;
    caustica_frame cf;
    const glm::mat4 identity(1.0f);
    if (caustica_prepare(asset, glm::value_ptr(light), glm::value_ptr(identity), CAUSTICA_METHOD_ROTATED, CAUSTICA_NORMAL_DIRECTION, &cf) !=
        CAUSTICA_OK)
      throw std::runtime_error("caustica_prepare refused the light (a corrupted light sample?)");
    const std::vector<std::uint32_t>& base = renderer.payloadBase();
    if (caustica_frame_gpu(asset, &cf, base.empty() ? nullptr : base.data(), &f.caustic) != CAUSTICA_OK)
      throw std::runtime_error("caustica_frame_gpu failed");
    // Light maps: the frame's texel means of each plane (CPU), written where the shader reads them,
    // when the light moved (the caster does not move here): an unchanged frame keeps its maps.
    const bool remap = frame == 0 || light != mapped_light;
    mapped_light = light;
    const auto map_start = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < maps.size() && remap; ++k) renderLightMap(maps[k], asset, &cf, planes[k], threads, renderer.lightMapTexels(k));
    const double map_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - map_start).count() * 1e3;
    const bool last = frames > 0 && frame == frames - 1;
    const caustica::viewer::FrameTimes t = renderer.draw(f, last ? screenshot : std::string());
    frame_ms.push_back(t.frame_ms);
    lookup_ms.push_back(t.lookup_ms);
    if (light_maps) {
      if (remap) map_ms.push_back(map_time);
      std::fprintf(stderr, "frame %d: %.2f ms on the device, receivers (light maps) %.2f ms; light maps %.1f ms on the CPU%s\n", frame,
                   t.frame_ms, t.lookup_ms, map_time, remap ? "" : " (unchanged)");
    } else {
      std::fprintf(stderr, "frame %d: %.2f ms on the device, receivers (lookups) %.2f ms\n", frame, t.frame_ms, t.lookup_ms);
    }
  }
  if (!frame_ms.empty()) {
    std::sort(frame_ms.begin(), frame_ms.end());
    std::sort(lookup_ms.begin(), lookup_ms.end());
    std::printf("{\"device\":\"%s\",\"frames\":%zu,\"width\":%d,\"height\":%d,\"median_frame_ms\":%.3f,\"median_lookup_ms\":%.3f",
                renderer.deviceName().c_str(), frame_ms.size(), width, height, frame_ms[frame_ms.size() / 2], lookup_ms[lookup_ms.size() / 2]);
    if (!map_ms.empty()) {
      std::sort(map_ms.begin(), map_ms.end());
      std::printf(",\"light_maps\":%zu,\"light_map_res\":%d,\"median_light_map_ms\":%.3f", maps.size(), world.light_map_res,
                  map_ms[map_ms.size() / 2]);
    }
    std::printf("}\n");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const caustica::Error& e) {
    std::fprintf(stderr, "caustica-viewer: error: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "caustica-viewer: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "caustica-viewer: error: %s\n", e.what());
    return 1;
  }
}
