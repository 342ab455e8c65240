#include "view_layers.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "caustica/internal/asset_view.h"
#include "caustica/baker/error.h"
#include "caustica/baker/inscatter_reference.h"
#include "caustica/baker/receiver_reference.h"
#include "caustica/live/beam_pass.h"
#include "caustica/live/cpu_tracer.h"
#include "lookup_options.h"

namespace caustica::cli {

const char* methodName(ViewMethod m) {
  switch (m) {
    case ViewMethod::Baked: return "baked";
    case ViewMethod::Beams: return "beams";
    case ViewMethod::Reference: return "reference";
  }
  return "?";
}

std::vector<glm::vec3> floorLayer(ViewMethod method, const ViewSources& src, const ReceiverPlane& floor) {
  const PathSettings path{src.scene.bake.fresnel, src.scene.bake.max_bounces};
  switch (method) {
    case ViewMethod::Baked: {
      const CausticAsset& asset = *src.asset;
      if (asset.hasBeams())
        return exactWavefrontMeans(asset, src.frame, floor);
      // A volume: the lookup at each texel centre, as an engine bakes its light map.
      std::vector<glm::vec3> texels(std::size_t(floor.res) * std::size_t(floor.res));
      tbb::parallel_for(tbb::blocked_range<int>(0, floor.res), [&](const tbb::blocked_range<int>& rows) {
        for (int j = rows.begin(); j != rows.end(); ++j)
          for (int i = 0; i < floor.res; ++i)
            texels[std::size_t(j) * std::size_t(floor.res) + std::size_t(i)] = asset.lookup(src.frame, floor.pixelCentre(i, j), floor.normal);
      });
      return texels;
    }
    case ViewMethod::Beams: return live::renderLiveCpu(src.caster, src.light, floor, src.live);
    case ViewMethod::Reference: return traceReference(src.caster, path, src.light, floor, src.photons, src.seed).pixels;
  }
  return {};
}

std::vector<glm::vec3> inscatterLayer(ViewMethod method, const ViewSources& src, const PinholeCamera& camera, const Medium& medium,
                                      const std::vector<float>& depth) {
  const std::size_t n = std::size_t(camera.res) * std::size_t(camera.res);
  if (depth.size() != n) throw Error("view: the depth buffer does not match the camera");
  switch (method) {
    case ViewMethod::Baked: {
      const CausticAsset& asset = *src.asset;
      if (asset.hasBeams()) {
        // A wavefront asset: its frame's beams, as `render --inscatter` integrates them.
        std::vector<WaveBeam> beams;
        if (!asset.frameBlendedBeams(src.frame, beams)) throw Error("view: cannot build the frame's beams (out of memory?)");
        BeamInscatterSettings s;
        s.integral = src.integral;
        s.centre = src.frame.centre_world;
        s.reach = asset.frameReach(src.frame);
        std::vector<glm::vec3> image(n, glm::vec3(0.0f));
        (void)live::inscatterBeamsBands(beams, camera, medium, s, image, depth.data());
        return image;
      }
      if (!assetView(asset).hasFluence())
        throw Error("view: the asset has no fluence channel (bake it from a scene with a \"medium\", or bake.volume.fluence)");
      std::vector<glm::vec3> image(n);
      tbb::parallel_for(tbb::blocked_range<int>(0, camera.res), [&](const tbb::blocked_range<int>& rows) {
        for (int j = rows.begin(); j != rows.end(); ++j)
          for (int i = 0; i < camera.res; ++i) {
            const std::size_t p = std::size_t(j) * std::size_t(camera.res) + std::size_t(i);
            image[p] = asset.inscatter(src.frame, camera.eye, camera.direction(float(i) + 0.5f, float(j) + 0.5f), depth[p], medium,
                                       src.march);
          }
      });
      return image;
    }
    case ViewMethod::Beams:
      return live::renderBeamsCpu(src.caster, src.light, camera, medium, src.live, src.integral, src.reach, nullptr, 0, depth.data());
    case ViewMethod::Reference: {
      InscatterSettings settings;
      settings.reach = src.reach;
      settings.depth = depth.data();
      const PathSettings path{src.scene.bake.fresnel, src.scene.bake.max_bounces};
      return traceInscatterReference(src.caster, path, src.light, camera, medium, src.photons, src.seed, settings).pixels;
    }
  }
  return {};
}

}  // namespace caustica::cli
