// caustica query ASSET --light X,Y,Z [--method M] [--normal N] [--pose ...] < points
// caustica render ASSET --light ... --plane ... --up ... --extent E --res N -o OUT [...]
// caustica render ASSET --light ... --inscatter --camera EX,EY,EZ,TX,TY,TZ,FOV --res N --medium JSON -o OUT
#include <cstdio>
#include <iostream>
#include <sstream>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "caustica/internal/asset_view.h"
#include "caustica/baker/error.h"
#include "caustica/beam_inscatter.h"
#include "caustica/live/beam_pass.h"
#include "caustica/wavefront_light_map.h"
#include "caustica/wavefront_mesh_light_map.h"
#include "caustica/wavefront_splat.h"
#include "caustica/runtime.h"
#include "commands.h"
#include "image_io.h"
#include "lookup_options.h"
#include "inscatter_options.h"
#include "receiver_options.h"

namespace caustica::cli {
namespace {

CausticAsset openAsset(const std::string& path) {
  CausticAsset asset;
  if (Status s = asset.openFile(path, toolOpenOptions()); !s.ok()) throw Error(s.message);
  return asset;
}

// render --inscatter: the runtime's march of the fluence channel (CausticAsset::inscatter) along
// each pixel's rays, the mean over --spp sub-samples.
int renderInscatter(const CausticAsset& asset, const ReceiverOptions& receiver, const LookupChoice& lookup,
                    const InscatterChoice& inscatter, const std::string& source) {
  receiver.requireOutput();
  const bool beams = asset.hasBeams();
  if (!beams && !assetView(asset).hasFluence())
    throw Error("the asset has no fluence channel: bake it from a scene with a \"medium\" or with bake.volume.fluence true");
  const PinholeCamera camera = inscatter.pinhole(receiver.res);
  const Medium medium = inscatter.resolve(nullptr);
  const CausticFrame frame = receiver.pointLight()
                                 ? asset.preparePoint(receiver.lightPosition(), receiver.objectToWorld(), lookup.options())
                                 : asset.prepare(receiver.lightDirection(), receiver.objectToWorld(), lookup.options());
  if (receiver.pointLight() && !frame.valid && !frame.corrupted) throw Error("--light-position is inside the caster's bounding sphere");
  checkFrame(frame);
  caustica::InscatterOptions march;
  if (inscatter.step > 0.0f) march.step = inscatter.step;
  const std::vector<glm::vec2> sub = subPixelOffsets(receiver.spp);
  Image image;
  image.width = image.height = camera.res;
  image.pixels.resize(std::size_t(camera.res) * camera.res);
  if (beams) {
    // A wavefront asset: the frame's beams (its samples blended as --wave-blend says), each
    // integrated along the pixel rays, out to the asset's reach.
    if (receiver.spp > 1) throw Error("render --inscatter of a wavefront asset takes one ray per pixel (no --spp)");
    std::vector<WaveBeam> frame_beams;
    if (!asset.frameBlendedBeams(frame, frame_beams)) throw Error("cannot build the frame's beams (out of memory?)");
    BeamInscatterSettings s;
    s.integral = inscatter.beamIntegral();
    s.centre = frame.centre_world;
    s.reach = asset.frameReach(frame);
    (void)live::inscatterBeamsBands(frame_beams, camera, medium, s, image.pixels);
  } else tbb::parallel_for(tbb::blocked_range<int>(0, camera.res), [&](const tbb::blocked_range<int>& rows) {
    for (int j = rows.begin(); j != rows.end(); ++j)
      for (int i = 0; i < camera.res; ++i) {
        glm::vec3 sum(0.0f);
        for (const glm::vec2& d : sub)
          sum += asset.inscatter(frame, camera.eye, camera.direction(float(i) + 0.5f + d.x, float(j) + 0.5f + d.y), INFINITY,
                                 medium, march);
        image.pixels[std::size_t(j) * camera.res + i] = sum / float(sub.size());
      }
  });
  writeImage(receiver.output, image,
             {{"source", source}, {"command", "render --inscatter"}, {"light", receiver.describeLight()},
              {"pose", receiver.pose.empty() ? "identity" : receiver.pose}, {"method", lookup.method},
              {"inscatter", inscatter.describe()}, {"spp", std::to_string(receiver.spp)},
              {"integral", beams ? "beams, " + inscatter.integral : "fluence channel marched"}});
  return 0;
}

}  // namespace

void checkFrame(const CausticFrame& frame) {
  if (frame.corrupted) throw Error("a light sample this light direction needs fails its checksum: the asset is corrupted");
  if (frame.non_uniform) throw Error("--pose must be a rotation, translation and one uniform scale");
  if (!frame.valid) throw Error("--light must be a non-zero, finite direction");
  if (frame.clamped)
    std::fprintf(stderr, "caustica: warning: the light direction is outside the asset's light domain; clamped to its edge\n");
}

Run addQuery(CLI::App& app) {
  struct Options {
    std::string asset, light, pose;
    LookupChoice lookup;
  };
  auto o = std::make_shared<Options>();
  app.add_option("asset", o->asset, "asset file (.caustic)")->required();
  app.add_option("--light", o->light, "direction towards the light, world space: X,Y,Z")->required();
  o->lookup.add(app);
  addPoseOption(app, o->pose);
  return [o]() {
    const CausticAsset asset = openAsset(o->asset);
    const std::vector<float> l = parseNumbers(o->light, 3, "--light");
    const CausticFrame frame = asset.prepare(glm::vec3(l[0], l[1], l[2]), parsePose(o->pose), o->lookup.options());
    checkFrame(frame);
    std::vector<glm::vec3> p, n;
    readReceiverPoints(std::cin, p, n);
    for (std::size_t k = 0; k < p.size(); ++k) {
      const glm::vec3 rgb = asset.lookup(frame, p[k], n[k]);
      std::printf("%.9g %.9g %.9g\n", rgb.x, rgb.y, rgb.z);
    }
    return 0;
  };
}

namespace {

// A begun light map's steps on TBB's threads (a plane's or a mesh's: the same three steps):
// its res x res image.
template <class Map>
std::vector<glm::vec3> runLightMapSteps(Map& map, int res) {
  bool ok[CausticFrame::kMaxSamples] = {};
  tbb::parallel_for(0, map.sampleSteps(), [&](int k) { ok[k] = map.addSample(k); });
  for (int k = 0; k < map.sampleSteps(); ++k)
    if (!ok[k]) throw Error("out of memory decoding a wavefront sample");
  if (!map.bin()) throw Error("out of memory binning a wavefront frame's beams");
  std::vector<glm::vec3> image(std::size_t(res) * std::size_t(res));
  tbb::parallel_for(0, map.bands(), [&](int b) { map.splatBand(b, image.data()); });
  return image;
}

}  // namespace

std::vector<glm::vec3> exactWavefrontMeans(const CausticAsset& asset, const CausticFrame& frame, const ReceiverPlane& plane,
                                           double* fell_back) {
  // The runtime's light map (wavefront_light_map.h), a new one.
  WavefrontLightMap map;
  std::vector<glm::vec3> image = exactWavefrontMeans(map, asset, frame, plane);
  if (fell_back != nullptr) *fell_back = map.crossFaded();
  return image;
}

std::vector<glm::vec3> exactWavefrontMeans(WavefrontLightMap& map, const CausticAsset& asset, const CausticFrame& frame,
                                           const ReceiverPlane& plane) {
  if (!map.begin(asset, frame, plane)) throw Error("not a wavefront frame of this asset");
  return runLightMapSteps(map, plane.res);
}

std::vector<glm::vec3> exactWavefrontMeshMeans(const CausticAsset& asset, const CausticFrame& frame, const ReceiverMesh& mesh, int res) {
  WavefrontMeshLightMap map;
  switch (map.begin(asset, frame, mesh, res)) {
    case WavefrontMeshLightMap::Begin::Ok: break;
    case WavefrontMeshLightMap::Begin::NotAWavefrontFrame: throw Error("not a wavefront frame of this asset");
    case WavefrontMeshLightMap::Begin::BadMesh: throw Error("the receiver mesh has an index out of range or a position or UV that is not finite");
    case WavefrontMeshLightMap::Begin::OutOfMemory: throw Error("out of memory making a receiver mesh's light map");
  }
  return runLightMapSteps(map, res);
}

Run addRender(CLI::App& app) {
  struct Options {
    std::string asset;
    ReceiverOptions receiver;
    LookupChoice lookup;
    bool points = false;
    InscatterChoice inscatter;
  };
  auto o = std::make_shared<Options>();
  app.add_option("asset", o->asset, "asset file (.caustic)")->required();
  o->receiver.add(app, true, false, true);
  o->inscatter.add(app, true);
  o->receiver.addSpp(app);
  o->lookup.add(app);
  o->lookup.addWaveBlend(app);
  app.add_flag("--point-lookups", o->points,
               "wavefront assets: point lookups at --spp sub-samples per pixel, as a game's shader takes them, instead of "
               "the exact mean of the lookup over each pixel");
  return [o]() {
    const CausticAsset asset = openAsset(o->asset);
    if (o->inscatter.on) return renderInscatter(asset, o->receiver, o->lookup, o->inscatter, o->asset);
    o->receiver.requirePlane();
    const ReceiverPlane plane = o->receiver.receiver();
    const std::vector<glm::vec2> sub = subPixelOffsets(o->receiver.spp);
    const float px = 2.0f * plane.extent / float(plane.res);
    // A point light: the runtime's approximation (CausticAsset::preparePoint), E / I.
    const CausticFrame frame = o->receiver.pointLight()
                                   ? asset.preparePoint(o->receiver.lightPosition(), o->receiver.objectToWorld(), o->lookup.options())
                                   : asset.prepare(o->receiver.lightDirection(), o->receiver.objectToWorld(), o->lookup.options());
    if (o->receiver.pointLight() && !frame.valid && !frame.corrupted) throw Error("--light-position is inside the caster's bounding sphere");
    checkFrame(frame);
    Image image;
    image.width = image.height = plane.res;
    image.pixels.resize(std::size_t(plane.res) * plane.res);
    const bool exact = asset.hasBeams() && !o->points;
    if (!exact && o->lookup.wave_blend == "per-ray") throw Error("--wave-blend per-ray needs the exact means of a wavefront asset (no --point-lookups)");
    if (exact && o->receiver.spp > 1)
      throw Error("--spp takes point lookups (--point-lookups): a wavefront asset's map is already the exact mean over each pixel");
    double fell_back = 0.0;
    if (exact) image.pixels = exactWavefrontMeans(asset, frame, plane, &fell_back);
    if (exact && o->lookup.wave_blend == "per-ray")
      std::fprintf(stderr, "per-ray blend: %.1f %% of the flux cross-faded (the samples disagree on the path there)\n", 100.0 * fell_back);
    if (!exact) tbb::parallel_for(tbb::blocked_range<int>(0, plane.res), [&](const tbb::blocked_range<int>& rows) {
      for (int j = rows.begin(); j != rows.end(); ++j)
        for (int i = 0; i < plane.res; ++i) {
          // The mean over the pixel's sub-samples (one at its centre by default).
          glm::vec3 sum(0.0f);
          for (const glm::vec2& d : sub)
            sum += asset.lookup(frame, plane.pixelCentre(i, j) + px * (d.x * plane.right - d.y * plane.up), plane.normal);
          image.pixels[std::size_t(j) * plane.res + i] = sum / float(sub.size());
        }
    });
    writeImage(o->receiver.output, image,
               {{"source", o->asset}, {"command", "render"}, {"light", o->receiver.describeLight()},
                {"pose", o->receiver.pose.empty() ? "identity" : o->receiver.pose}, {"method", o->lookup.method},
                {"normal", o->lookup.normal}, {"wave_blend", o->lookup.wave_blend}, {"receiver", o->receiver.describePlane()},
                {"pixels", exact ? "exact means (wavefront beams clipped to each pixel)" : "point lookups"}});
    return 0;
  };
}

}  // namespace caustica::cli
