#pragma once
// Files written whole or not at all: beside the target, then renamed into place.
#include <string>

namespace caustica::cli {

// Renames the finished temporary `tmp` onto `path`; on failure removes `tmp` and throws Error
// naming `path`. Every writer of the tools ends with it.
void moveIntoPlace(const std::string& tmp, const std::string& path);

// Writes `text` to `path` atomically. Throws Error naming the file.
void writeTextFile(const std::string& path, const std::string& text);

// The whole file; Error naming it when it cannot be read.
[[nodiscard]] std::string readTextFile(const std::string& path);

}  // namespace caustica::cli
