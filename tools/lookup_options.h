#pragma once
// --method and --normal for the runtime lookup.
#include <string>

#include <CLI/CLI.hpp>

#include "caustica/runtime.h"

namespace caustica::cli {

struct LookupChoice {
  std::string method = "rotated", normal = "direction";
  void add(CLI::App& app) {
    app.add_option("--method", method, "light-sample blending: nearest, blend or rotated")
        ->check(CLI::IsMember({"nearest", "blend", "rotated"}));
    app.add_option("--normal", normal, "receiver normal handling: cosine or direction")
        ->check(CLI::IsMember({"cosine", "direction"}));
  }
  [[nodiscard]] LookupOptions options() const {
    LookupOptions o;
    o.method = method == "nearest" ? LookupMethod::Nearest : method == "blend" ? LookupMethod::Blend : LookupMethod::Rotated;
    o.normal = normal == "cosine" ? NormalMode::Cosine : NormalMode::Direction;
    return o;
  }
};

// Says on stderr that a frame's light direction was clamped to the asset's light domain.
void warnIfClamped(const CausticFrame& frame);

}  // namespace caustica::cli
