#include "receiver_options.h"

#include <cmath>
#include <sstream>

#include <glm/geometric.hpp>

#include "caustica/baker/error.h"
#include "caustica/baker/scene.h"

namespace caustica::cli {

bool parseNumber(const std::string& text, float& out) {
  char* end = nullptr;
  out = std::strtof(text.c_str(), &end);  // skips leading white space
  if (end == text.c_str()) return false;
  while (*end == ' ' || *end == '\t' || *end == '\r') ++end;
  return *end == '\0';
}

std::vector<float> parseNumbers(const std::string& text, std::size_t count, const std::string& what) {
  std::vector<float> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    float f = 0.0f;
    if (!parseNumber(item, f) || !std::isfinite(f))
      throw Error(what + " must be " + std::to_string(count) + " comma-separated numbers, got '" + text + "'");
    v.push_back(f);
  }
  if (v.size() != count)
    throw Error(what + " must be " + std::to_string(count) + " comma-separated numbers, got '" + text + "'");
  return v;
}

void readReceiverPoints(std::istream& input, std::vector<glm::vec3>& points, std::vector<glm::vec3>& normals) {
  std::string line;
  std::size_t number = 0;
  while (std::getline(input, line)) {
    ++number;
    std::istringstream in(line);
    float v[6];
    int k = 0;
    while (k < 6 && in >> v[k]) ++k;
    std::string rest;
    if (k == 0 && !(in.clear(), in >> rest)) continue;  // blank line
    if (k != 6 || (in >> rest) || !std::isfinite(v[0] + v[1] + v[2] + v[3] + v[4] + v[5]))
      throw Error("stdin line " + std::to_string(number) + ": expected 'px py pz nx ny nz'");
    const glm::vec3 n(v[3], v[4], v[5]);
    if (!(glm::length(n) > 0.0f)) throw Error("stdin line " + std::to_string(number) + ": zero normal");
    points.emplace_back(v[0], v[1], v[2]);
    normals.push_back(glm::normalize(n));
  }
}

void addPoseOption(CLI::App& app, std::string& pose) {
  app.add_option("--pose", pose, "object pose in the world: TX,TY,TZ,RX,RY,RZ,S (translate, rotate XYZ degrees, scale)");
}

glm::mat4 parsePose(const std::string& pose) {
  if (pose.empty()) return glm::mat4(1.0f);
  const std::vector<float> v = parseNumbers(pose, 7, "--pose");
  if (!(v[6] > 0.0f)) throw Error("--pose scale must be > 0");
  TransformDesc t;
  t.translate = glm::vec3(v[0], v[1], v[2]);
  t.rotate_deg = glm::vec3(v[3], v[4], v[5]);
  t.scale = v[6];
  return t.matrix();
}

void ReceiverOptions::add(CLI::App& app, bool with_plane, bool plane_required, bool point_lights) {
  CLI::Option* dir = app.add_option("--light", light, "direction towards the light, world space: X,Y,Z");
  if (point_lights) {
    CLI::Option* pos = app.add_option("--light-position", light_position,
                                      "a point light instead, at X,Y,Z (world space; results are E / I for its intensity I)");
    dir->excludes(pos);  // one of the two: lightDirection() refuses neither
  } else {
    dir->required();
  }
  if (with_plane) {
    app.add_option("--plane", plane, "receiver centre and normal (facing the light): CX,CY,CZ,NX,NY,NZ")
        ->required(plane_required);
    app.add_option("--up", up, "receiver up direction: UX,UY,UZ");
    app.add_option("--extent", extent, "receiver half-width")->required(plane_required);
    app.add_option("--res", res, "pixels per side")->check(CLI::Range(1, 8192));
  }
  app.add_option("-o,--output", output, "output image: .exr, .png or .csv")->required(plane_required);
  addPoseOption(app, pose);
}

glm::vec3 ReceiverOptions::lightDirection() const {
  if (light.empty()) throw Error(pointLight() ? "this command takes a directional --light, not --light-position" : "--light or --light-position is required");
  const std::vector<float> v = parseNumbers(light, 3, "--light");
  const glm::vec3 d(v[0], v[1], v[2]);
  if (!(glm::length(d) > 0.0f)) throw Error("--light must not be zero");
  return glm::normalize(d);
}

glm::vec3 ReceiverOptions::lightPosition() const {
  const std::vector<float> v = parseNumbers(light_position, 3, "--light-position");
  return glm::vec3(v[0], v[1], v[2]);
}

std::string ReceiverOptions::describeLight() const { return pointLight() ? "point at " + light_position : light; }

ReceiverPlane ReceiverOptions::receiver() const {
  const std::vector<float> p = parseNumbers(plane, 6, "--plane");
  const std::vector<float> u = parseNumbers(up, 3, "--up");
  if (!(extent > 0.0f) || !std::isfinite(extent)) throw Error("--extent must be > 0");
  ReceiverPlane r;
  if (!ReceiverPlane::make(glm::vec3(p[0], p[1], p[2]), glm::vec3(p[3], p[4], p[5]), glm::vec3(u[0], u[1], u[2]), extent,
                           res, r))
    throw Error("--plane normal must be non-zero and --up not parallel to it");
  return r;
}

glm::mat4 ReceiverOptions::objectToWorld() const { return parsePose(pose); }

void ReceiverOptions::requirePlane() const {
  if (plane.empty() || !(extent > 0.0f)) throw Error("--plane and --extent are required (or --inscatter with --camera)");
  requireOutput();
}

void ReceiverOptions::requireOutput() const {
  if (output.empty()) throw Error("-o,--output is required");
}

std::string ReceiverOptions::describePlane() const {
  std::ostringstream s;
  s << "plane " << plane << " up " << up << " extent " << extent << " res " << res;
  if (spp > 1) s << " spp " << spp;
  return s.str();
}

void ReceiverOptions::addSpp(CLI::App& app) {
  app.add_option("--spp", spp,
                 "sub-samples per pixel, averaged (a square number: a k x k grid; else a Hammersley set); compare maps with "
                 "references, which average over pixels, at --spp 16 or more")
      ->check(CLI::Range(1, 4096));
}

}  // namespace caustica::cli
