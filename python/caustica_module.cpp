// `import caustica`: the runtime for Python (pybind11), for the people who compare and script.
//
//   asset = caustica.Asset("bunny.caustic")                  # caustica.Error: one line, as the CLI's
//   asset.info                                                # the header as a dict (caustica info's names)
//   frame = asset.prepare((-1, 1.1, -0.7), method="rotated")  # pose: a 4 x 4 object-to-world matrix
//   rgb = asset.lookup(frame, points, normals)                # (N, 3) arrays in, (N, 3) float32 out
//   image = asset.light_map(frame, centre, normal, up, extent, res)   # caustica render's map
//   truth = caustica.reference("scene.json", light, centre, normal, up, extent, res, photons=10**7)
//   caustica.compare(image, truth, block=4)                   # caustica compare's metrics
//
// Lookups are CausticAsset::lookupBatch (equal to lookup() to the bit, so to `caustica query`'s
// printed values: python/tests/test_caustica.py), on float32 copies of the inputs with each normal
// normalised as `caustica query` does, with the GIL released (the runtime's lookups are
// thread-safe: several Python threads may look up at once). `reference` is the baker's brute force
// (it links the baker, as the command line does); `compare` compiles tools/image_metrics.cpp.
#include <cmath>
#include <stdexcept>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include "caustica/format/volume_kind.h"
#include "caustica/receiver_plane.h"
#include "caustica/runtime.h"
#include "caustica/wavefront_light_map.h"
#include "caustica/baker/caster.h"
#include "caustica/baker/error.h"
#include "caustica/baker/receiver_reference.h"
#include "caustica/baker/scene.h"
#include "image_metrics.h"  // tools/: caustica compare's metrics, the one implementation

namespace py = pybind11;

namespace {

// caustica.Error: bad input (a file, a light, an array), its one-line message.
PyObject* error_type = nullptr;
[[noreturn]] void fail(const std::string& message) {
  PyErr_SetString(error_type, message.c_str());
  throw py::error_already_set();
}

// The header as `caustica info` names it (its fields that the header holds).
py::dict infoOf(const caustica::CausticAsset& a) {
  const caustica::format::AssetHeader& h = a.header();
  py::dict d;
  d["light_samples"] = a.sampleCount();
  d["geodesic_level"] = h.geodesic_level;
  d["volume_type"] = caustica::format::volumeTypeName(h.volume_type);
  d["encoding"] = caustica::format::encodingName(h.encoding);
  if (const std::uint32_t order = caustica::format::harmonicOrder(h); order > 0) d["sh_order"] = order;
  d["centre"] = py::make_tuple(h.centre[0], h.centre[1], h.centre[2]);
  d["bounding_radius"] = h.bounding_radius;
  d["metres_per_unit"] = h.metres_per_unit;
  d["material"] = h.material == caustica::format::MaterialType::Metal ? "metal" : "dielectric";
  d["ior"] = py::make_tuple(h.ior[0], h.ior[1], h.ior[2]);
  d["absorption"] = py::make_tuple(h.absorption[0], h.absorption[1], h.absorption[2]);
  d["volume_radius"] = h.volume_radius;
  d["beams"] = a.hasBeams();
  if (h.volume_type == caustica::format::VolumeType::Wavefront) d["rays"] = h.grid_resolution, d["sheets"] = h.shell_count;
  else d["resolution"] = h.grid_resolution;
  d["max_bounces"] = h.max_bounces;
  d["fresnel"] = h.fresnel != 0;
  d["seed"] = h.seed;
  return d;
}

caustica::LookupOptions lookupOptions(const std::string& method, const std::string& normal) {
  caustica::LookupOptions o;
  if (method == "nearest") o.method = caustica::LookupMethod::Nearest;
  else if (method == "blend") o.method = caustica::LookupMethod::Blend;
  else if (method == "rotated") o.method = caustica::LookupMethod::Rotated;
  else fail("method must be nearest, blend or rotated, not '" + method + "'");
  if (normal == "cosine") o.normal = caustica::NormalMode::Cosine;
  else if (normal == "direction") o.normal = caustica::NormalMode::Direction;
  else fail("normal must be cosine or direction, not '" + normal + "'");
  return o;
}

// An array as float32 (a copy where it is not already one, C-contiguous); null where it is none.
using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;
// An (N, 3) one.
FloatArray rows3(const py::handle& in, const char* what) {
  FloatArray a = FloatArray::ensure(in);
  if (!a || a.ndim() != 2 || a.shape(1) != 3) fail(std::string(what) + " must be an (N, 3) array of numbers");
  return a;
}

// A res x res x 3 float32 array of an image's pixels (row by row from the top).
py::array_t<float> imageArray(const std::vector<glm::vec3>& pixels, int res) {
  py::array_t<float> out({py::ssize_t(res), py::ssize_t(res), py::ssize_t(3)});
  std::copy(&pixels[0].x, &pixels[0].x + 3 * pixels.size(), out.mutable_data());
  return out;
}
caustica::cli::Image imageOf(const py::handle& in, const char* what) {
  const FloatArray a = FloatArray::ensure(in);
  if (!a || a.ndim() != 3 || a.shape(2) != 3) fail(std::string(what) + " must be an (H, W, 3) array of numbers");
  caustica::cli::Image im;
  im.height = int(a.shape(0)), im.width = int(a.shape(1));
  im.pixels.resize(std::size_t(im.width) * std::size_t(im.height));
  std::copy(a.data(), a.data() + 3 * im.pixels.size(), &im.pixels[0].x);
  return im;
}

// `caustica render`'s map of the square receiver (receiver_plane.h), world space: a wavefront
// asset's exact mean of the lookup over each pixel (the runtime's WavefrontLightMap, its steps in
// order: the same bits as the CLI's threads give), else the mean of point lookups at the pixel's
// `spp` sub-samples (`point_lookups` takes those for a wavefront asset too). Runs without the GIL:
// a failure is returned, for the caller to raise.
std::string lightMap(const caustica::CausticAsset& a, const caustica::CausticFrame& frame, const caustica::ReceiverPlane& plane, int spp,
                     bool point_lookups, std::vector<glm::vec3>& image) {
  image.assign(std::size_t(plane.res) * std::size_t(plane.res), glm::vec3(0.0f));
  if (a.hasBeams() && !point_lookups) {
    caustica::WavefrontLightMap map;
    if (!map.begin(a, frame, plane)) return "not a wavefront frame of this asset";
    for (int k = 0; k < map.sampleSteps(); ++k)
      if (!map.addSample(k)) return "out of memory decoding a wavefront sample";
    if (!map.bin()) return "out of memory binning a wavefront frame's beams";
    for (int b = 0; b < map.bands(); ++b) map.splatBand(b, image.data());
    return {};
  }
  const std::vector<glm::vec2> sub = caustica::subPixelOffsets(spp);
  const float px = 2.0f * plane.extent / float(plane.res);
  for (int j = 0; j < plane.res; ++j)
    for (int i = 0; i < plane.res; ++i) {
      glm::vec3 sum(0.0f);
      for (const glm::vec2& d : sub) sum += a.lookup(frame, plane.pixelCentre(i, j) + px * (d.x * plane.right - d.y * plane.up), plane.normal);
      image[std::size_t(j) * std::size_t(plane.res) + std::size_t(i)] = sum / float(sub.size());
    }
  return {};
}

}  // namespace

PYBIND11_MODULE(caustica, m) {
  m.doc() = "Caustica's runtime: open a caustic asset, prepare a frame for a light, look caustics up (docs/DESIGN.md).";
  static py::exception<std::runtime_error> error(m, "Error", PyExc_ValueError);
  error_type = error.ptr();

  py::class_<caustica::CausticFrame>(m, "Frame", "A light direction and pose, prepared by Asset.prepare")
      .def_readonly("valid", &caustica::CausticFrame::valid)
      .def_readonly("clamped", &caustica::CausticFrame::clamped, "the light was outside the asset's light domain and moved to its edge")
      .def_property_readonly("samples", [](const caustica::CausticFrame& f) {
        py::list s;
        for (int k = 0; k < f.count; ++k) s.append(f.sample[k]);
        return s;
      }, "the light samples it blends")
      .def_property_readonly("weights", [](const caustica::CausticFrame& f) {
        py::list w;
        for (int k = 0; k < f.count; ++k) w.append(f.weight[k]);
        return w;
      });

  py::class_<caustica::CausticAsset>(m, "Asset", "A caustic asset (.caustic), memory-mapped; each light sample verified on its first use")
      .def(py::init([](const std::string& path) {
             auto a = std::make_unique<caustica::CausticAsset>();
             caustica::OpenOptions o;
             o.verify = caustica::PayloadVerification::OnFirstUse;  // as the tools open assets
             if (caustica::Status s = a->openFile(path, o); !s.ok()) fail(s.message);
             return a;
           }),
           py::arg("path"))
      .def_property_readonly("info", &infoOf, "the header as a dict (the names of `caustica info`)")
      .def_property_readonly("sample_count", &caustica::CausticAsset::sampleCount)
      .def(
          "prepare",
          [](const caustica::CausticAsset& a, std::array<float, 3> light, py::object pose, const std::string& method,
             const std::string& normal) {
            glm::mat4 object_to_world(1.0f);
            if (!pose.is_none()) {
              const FloatArray p = FloatArray::ensure(pose);
              if (!p || p.ndim() != 2 || p.shape(0) != 4 || p.shape(1) != 4) fail("pose must be a 4 x 4 object-to-world matrix");
              for (int r = 0; r < 4; ++r)
                for (int c = 0; c < 4; ++c) object_to_world[c][r] = p.at(r, c);  // numpy rows, glm columns
            }
            const caustica::CausticFrame f = a.prepare(glm::vec3(light[0], light[1], light[2]), object_to_world, lookupOptions(method, normal));
            // The CLI's refusals (tools/cmd_lookup.cpp checkFrame).
            if (f.corrupted) fail("a light sample this light direction needs fails its checksum: the asset is corrupted");
            if (f.non_uniform) fail("pose must be a rotation, translation and one uniform scale");
            if (!f.valid) fail("light must be a non-zero, finite direction");
            return f;
          },
          py::arg("light"), py::arg("pose") = py::none(), py::arg("method") = "rotated", py::arg("normal") = "direction",
          "A frame for the direction towards the light (world space) and the object's pose")
      .def(
          "lookup",
          [](const caustica::CausticAsset& a, const caustica::CausticFrame& frame, const py::handle& points_in, const py::handle& normals_in) {
            const FloatArray points = rows3(points_in, "points"), normals = rows3(normals_in, "normals");
            if (points.shape(0) != normals.shape(0)) fail("points and normals must have as many rows");
            const std::size_t n = std::size_t(points.shape(0));
            const glm::vec3* p = reinterpret_cast<const glm::vec3*>(points.data());
            std::vector<glm::vec3> unit(n);
            for (std::size_t k = 0; k < n; ++k) {
              const glm::vec3 v(normals.at(py::ssize_t(k), 0), normals.at(py::ssize_t(k), 1), normals.at(py::ssize_t(k), 2));
              if (!(glm::length(v) > 0.0f) || !std::isfinite(v.x + v.y + v.z)) fail("normal " + std::to_string(k) + " is zero or not finite");
              unit[k] = glm::normalize(v);
            }
            py::array_t<float> out({py::ssize_t(n), py::ssize_t(3)});
            glm::vec3* rgb = reinterpret_cast<glm::vec3*>(out.mutable_data());
            {
              py::gil_scoped_release unlocked;
              a.lookupBatch(frame, p, unit.data(), rgb, n);
            }
            return out;
          },
          py::arg("frame"), py::arg("points"), py::arg("normals"),
          "E/E0 at each point (world space) on a surface of that normal: an (N, 3) float32 array (RGB)")
      .def(
          "light_map",
          [](const caustica::CausticAsset& a, const caustica::CausticFrame& frame, std::array<float, 3> centre, std::array<float, 3> normal,
             std::array<float, 3> up, float extent, int res, int spp, bool point_lookups) {
            caustica::ReceiverPlane plane;
            if (res < 1 || res > 16384) fail("res must be 1 to 16384 pixels");
            if (spp < 1 || spp > 4096) fail("spp must be 1 to 4096");
            if (spp > 1 && a.hasBeams() && !point_lookups)
              fail("spp takes point lookups (point_lookups=True): a wavefront asset's map is already the exact mean over each pixel");
            if (!caustica::ReceiverPlane::make(glm::vec3(centre[0], centre[1], centre[2]), glm::vec3(normal[0], normal[1], normal[2]),
                                               glm::vec3(up[0], up[1], up[2]), extent, res, plane))
              fail("the plane's normal must be non-zero, up not parallel to it, extent > 0");
            std::vector<glm::vec3> image;
            std::string failed;
            {
              py::gil_scoped_release unlocked;
              failed = lightMap(a, frame, plane, spp, point_lookups, image);
            }
            if (!failed.empty()) fail(failed);
            return imageArray(image, res);
          },
          py::arg("frame"), py::arg("centre"), py::arg("normal"), py::arg("up"), py::arg("extent"), py::arg("res"), py::arg("spp") = 1,
          py::arg("point_lookups") = false,
          "caustica render's map of the square receiver (centre, normal facing the light, up, half-width extent, res x res "
          "pixels, world space): a (res, res, 3) float32 array, row 0 at the top");

  m.def(
      "reference",
      [](const std::string& scene_path, std::array<float, 3> light, std::array<float, 3> centre, std::array<float, 3> normal,
         std::array<float, 3> up, float extent, int res, std::uint64_t photons, std::uint64_t seed, int threads) {
        caustica::ReceiverPlane plane;
        if (res < 1 || res > 16384) fail("res must be 1 to 16384 pixels");
        if (photons < 1) fail("photons must be at least 1");
        if (threads < 0) fail("threads must be >= 0 (0: all cores)");
        if (!caustica::ReceiverPlane::make(glm::vec3(centre[0], centre[1], centre[2]), glm::vec3(normal[0], normal[1], normal[2]),
                                           glm::vec3(up[0], up[1], up[2]), extent, res, plane))
          fail("the plane's normal must be non-zero, up not parallel to it, extent > 0");
        const glm::vec3 L(light[0], light[1], light[2]);
        if (!(glm::length(L) > 0.0f) || !std::isfinite(L.x + L.y + L.z)) fail("light must be a non-zero, finite direction");
        std::vector<glm::vec3> image;
        std::string failed;
        {
          // `caustica reference` without a pose: the scene's caster, a directional light.
          py::gil_scoped_release unlocked;
          try {
            const caustica::SceneDesc scene = caustica::loadScene(scene_path);
            const caustica::Caster caster(scene.caster);
            image = caustica::traceReference(caster, caustica::PathSettings{scene.bake.fresnel, scene.bake.max_bounces}, glm::normalize(L),
                                             plane, photons, seed != 0 ? seed : scene.bake.seed, threads)
                        .pixels;
          } catch (const std::exception& e) {
            failed = e.what();
          }
        }
        if (!failed.empty()) fail(failed);
        return imageArray(image, res);
      },
      py::arg("scene"), py::arg("light"), py::arg("centre"), py::arg("normal"), py::arg("up"), py::arg("extent"), py::arg("res"),
      py::arg("photons") = 10000000, py::arg("seed") = 0, py::arg("threads") = 0,
      "caustica reference: brute-force photons of a scene (JSON) through its caster onto the receiver, E/E0 per pixel as a (res, "
      "res, 3) float32 array; seed 0 takes the scene's; the same for any thread count");

  m.def(
      "compare",
      [](const py::handle& image, const py::handle& reference, int block) {
        caustica::cli::Image a = imageOf(image, "image"), b = imageOf(reference, "reference");
        if (a.width != b.width || a.height != b.height) fail("image and reference must have the same size");
        try {
          a = caustica::cli::blockMeans(a, block), b = caustica::cli::blockMeans(b, block);
        } catch (const std::exception& e) {
          fail(e.what());
        }
        const caustica::cli::ImageMetrics q = caustica::cli::measureImage(a.pixels, b.pixels);
        py::dict d;
        d["rel_l1"] = q.rel_l1, d["rel_l2"] = q.rel_l2, d["max_abs"] = q.max_abs, d["psnr"] = q.psnr, d["energy_ratio"] = q.energy_ratio;
        return d;
      },
      py::arg("image"), py::arg("reference"), py::arg("block") = 1,
      "caustica compare's metrics of an image against a reference (after block x block means): rel_l1, rel_l2, max_abs, psnr, "
      "energy_ratio");
}
