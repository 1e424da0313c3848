// The one exception type of the project. Library code throws it at the edges (loaders, option
// checks) with a message that names the file and the place; the CLI prints it and exits 1.
#pragma once

#include <stdexcept>
#include <string>

namespace baryon {

class Error : public std::runtime_error {
  public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace baryon
