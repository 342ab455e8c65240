#pragma once
// Options of the in-scattering images (render, reference, live --inscatter): the pinhole camera
// (caustica/pinhole_camera.h) and the medium (caustica/medium.h), the scene's "medium" key or
// --medium JSON, which overrides it.
#include <string>

#include <CLI/CLI.hpp>

#include "caustica/baker/scene.h"
#include "caustica/beam_inscatter.h"
#include "caustica/medium.h"
#include "caustica/pinhole_camera.h"

namespace caustica::cli {

struct InscatterChoice {
  bool on = false;
  std::string camera;  // EX,EY,EZ,TX,TY,TZ,FOV
  std::string medium;  // JSON, as the scene key
  float step = 0.0f;   // render: cells per step (0: the runtime's default); reference: object units (0: r_b / 32)
  std::string integral = "integrated";  // beams (live, wavefront assets): integrated (eq. 4) or one-sample (eq. 5)

  // Registers --inscatter, --camera, --medium, --step and (with beams) --beam-integral.
  void add(CLI::App& app, bool beams = false);
  [[nodiscard]] BeamIntegral beamIntegral() const {
    return integral == "one-sample" ? BeamIntegral::OneSample : BeamIntegral::Integrated;
  }
  // The camera with `res` pixels a side; Error without --camera or for a bad one.
  [[nodiscard]] PinholeCamera pinhole(int res) const;
  // --medium, else the scene's (null when there is none); Error when neither has one.
  [[nodiscard]] Medium resolve(const SceneDesc* scene) const;
  [[nodiscard]] std::string describe() const;  // for image metadata
};

}  // namespace caustica::cli
