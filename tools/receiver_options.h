#pragma once
// Options shared by render, reference, live and view: the light, the receiver square and the
// object's pose, parsed from "X,Y,Z" style arguments.
#include <istream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "caustica/receiver_plane.h"

namespace caustica::cli {

struct ReceiverOptions {
  std::string light, light_position, plane, up = "0,1,0", pose;
  float extent = 0.0f;
  int res = 256;
  int spp = 1;  // sub-samples per pixel (render, live): see subPixelOffsets()
  std::string output;

  // Registers --light (or, with point_lights, --light-position instead), --plane, --up,
  // --extent, --res, -o, --pose on `app`.
  void add(CLI::App& app, bool with_plane = true, bool plane_required = true, bool point_lights = false);
  [[nodiscard]] glm::vec3 lightDirection() const;  // unit, world space; Error when --light-position was given
  [[nodiscard]] bool pointLight() const { return !light_position.empty(); }
  [[nodiscard]] glm::vec3 lightPosition() const;  // world space
  [[nodiscard]] std::string describeLight() const;  // for image metadata
  [[nodiscard]] ReceiverPlane receiver() const;   // world space
  [[nodiscard]] glm::mat4 objectToWorld() const;  // from --pose, identity by default
  [[nodiscard]] std::string describePlane() const;
  // For commands whose receiver square is optional (--inscatter draws a camera's view instead):
  // Error unless --plane and --extent were given; and unless -o was.
  void requirePlane() const;
  void requireOutput() const;
  // Registers --spp (render's lookups, live's vertex splat).
  void addSpp(CLI::App& app);
};

// subPixelOffsets(spp): caustica/receiver_plane.h (the Python module's light maps take it too).

// One number filling the whole of `text` (surrounding white space allowed; "nan" and "inf" parse,
// the caller decides about them). False for anything else, such as "1.5x".
[[nodiscard]] bool parseNumber(const std::string& text, float& out);

// "X,Y,Z[,...]" with exactly `count` finite numbers; throws Error naming `what`.
[[nodiscard]] std::vector<float> parseNumbers(const std::string& text, std::size_t count, const std::string& what);
void addPoseOption(CLI::App& app, std::string& pose);

// Receiver points from lines "px py pz nx ny nz" (blank lines skipped; normals made unit).
// Throws Error naming the line of a malformed entry or a zero normal.
void readReceiverPoints(std::istream& in, std::vector<glm::vec3>& points, std::vector<glm::vec3>& normals);
[[nodiscard]] glm::mat4 parsePose(const std::string& pose);

}  // namespace caustica::cli
