#include "inscatter_options.h"

#include "caustica/baker/error.h"
#include "receiver_options.h"

namespace caustica::cli {

void InscatterChoice::add(CLI::App& app, bool beams) {
  app.add_flag("--inscatter", on,
               "the caustic's in-scattered radiance in the medium, seen by --camera (per unit E0), instead of a receiver square");
  app.add_option("--camera", camera, "EX,EY,EZ,TX,TY,TZ,FOV: eye, target, field of view in degrees (square image of --res pixels)");
  app.add_option("--medium", medium,
                 "the medium as JSON, overriding the scene's: {\"scattering\": [r,g,b], \"absorption\": [r,g,b], \"g\": 0, "
                 "\"region\": {\"type\": \"everywhere\"}} (per metre)");
  app.add_option("--step", step, "in-scattering: the march or point spacing (render: in volume cells, default 0.5; "
                                 "reference: object units, default r_b / 32)")
      ->check(CLI::PositiveNumber);
  if (beams)
    app.add_option("--beam-integral", integral,
                   "--inscatter with beams (live, wavefront assets): each beam integrated along the view ray (paper 002 eq. 4) or "
                   "from one sample (eq. 5)")
        ->check(CLI::IsMember({"integrated", "one-sample"}));
}

PinholeCamera InscatterChoice::pinhole(int res) const {
  if (camera.empty()) throw Error("--inscatter needs --camera EX,EY,EZ,TX,TY,TZ,FOV");
  const std::vector<float> v = parseNumbers(camera, 7, "--camera");
  PinholeCamera c;
  if (!PinholeCamera::make(glm::vec3(v[0], v[1], v[2]), glm::vec3(v[3], v[4], v[5]), v[6], res, c))
    throw Error("--camera: the target must differ from the eye and the field of view be in (0, 179) degrees");
  return c;
}

Medium InscatterChoice::resolve(const SceneDesc* scene) const {
  if (!medium.empty()) {
    try {
      return parseMedium(medium);
    } catch (const Error& e) {
      throw Error(std::string("--medium: ") + e.what());
    }
  }
  if (scene != nullptr && scene->has_medium) return scene->medium;
  throw Error(scene != nullptr ? "--inscatter needs a medium: the scene has no \"medium\" key and no --medium was given"
                               : "--inscatter needs --medium JSON (an asset holds no medium)");
}

std::string InscatterChoice::describe() const {
  return "camera " + camera + (medium.empty() ? std::string(" medium of the scene") : " medium " + medium);
}

}  // namespace caustica::cli
