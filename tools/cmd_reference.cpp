// caustica reference SCENE.json --light ... --plane ... --up ... --extent ... --res N --photons P -o OUT
// The ground truth by brute force: the baker's physics onto the explicit receiver square.
#include <cstdio>

#include <glm/matrix.hpp>

#include "caustica/baker/baker.h"
#include "caustica/baker/input_error.h"
#include "caustica/baker/receiver_reference.h"
#include "commands.h"
#include "image_io.h"
#include "progress_bar.h"
#include "receiver_options.h"

namespace caustica::cli {

Run addReference(CLI::App& app) {
  struct Options {
    std::string scene;
    ReceiverOptions receiver;
    std::uint64_t photons = 10000000;
    std::uint64_t seed = 0;
    int threads = 0;
    bool quiet = false;
  };
  auto o = std::make_shared<Options>();
  app.add_option("scene", o->scene, "scene file (JSON)")->required();
  o->receiver.add(app);
  app.add_option("--photons", o->photons, "photons traced")->check(CLI::Range(std::uint64_t(1), std::uint64_t(1) << 40));
  app.add_option("--seed", o->seed, "random seed (default: the scene's)");
  app.add_option("--threads", o->threads, "worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  app.add_flag("--quiet", o->quiet, "no progress output");
  return [o]() {
    const SceneDesc scene = loadScene(o->scene);
    const ReceiverPlane plane_world = o->receiver.receiver();
    const glm::mat4 object_to_world = o->receiver.objectToWorld();
    const glm::mat4 world_to_object = glm::inverse(object_to_world);
    const glm::vec3 light_object = glm::normalize(glm::mat3(world_to_object) * o->receiver.lightDirection());
    Baker baker(scene, BakeOptions{o->threads, 1});
    ProgressBar progress(o->quiet);
    const ReferenceImage ref = traceReference(baker, light_object, plane_world.transformed(world_to_object), o->photons,
                                              o->seed ? o->seed : scene.bake.seed, &progress);
    progress.finish();
    Image image;
    image.width = image.height = plane_world.res;
    image.pixels = ref.pixels;
    writeImage(o->receiver.output, image,
               {{"source", o->scene}, {"command", "reference"}, {"light", o->receiver.light},
                {"pose", o->receiver.pose.empty() ? "identity" : o->receiver.pose},
                {"photons", std::to_string(o->photons)}, {"receiver", o->receiver.describePlane()}});
    if (!o->quiet)
      std::fprintf(stderr, "reference: %llu photons, %llu on the receiver\n", (unsigned long long)o->photons,
                   (unsigned long long)ref.photons_on_receiver);
    return 0;
  };
}

}  // namespace caustica::cli
