#pragma once
// Text files written whole or not at all: beside the target, then renamed into place.
#include <string>

namespace caustica::cli {

// Writes `text` to `path` atomically. Throws Error naming the file.
void writeTextFile(const std::string& path, const std::string& text);

// The whole file; Error naming it when it cannot be read.
[[nodiscard]] std::string readTextFile(const std::string& path);

}  // namespace caustica::cli
