#pragma once
// The one error type of the baker and the tools for bad user input: a scene, a mesh, an option.
// The command line turns it into a one-line message and exit code 2.
#include <stdexcept>
#include <string>

namespace caustica {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace caustica
