// The one exception type of the project. Library code throws it at the edges (loaders, option
// checks) with the place of the problem (file, JSON or node path, line) and what is wrong, kept
// apart so that a caller can name the place its own way; what() is the two joined.
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace baryon {

// Where a problem is: any part may be absent. `path` is a JSON path ("nodes[3].mesh"), a node
// path or an element of a file ("vertex 4", "meshes[0] primitives[1]").
struct Place {
    Place() = default;
    explicit Place(std::string file_name, std::string path_in_file = {},
                   std::optional<std::size_t> line_number = {})
        : file(std::move(file_name)), path(std::move(path_in_file)), line(line_number) {}

    std::string file;                 // as the user named it
    std::string path;                 //
    std::optional<std::size_t> line;  // 1-based

    bool empty() const { return file.empty() && path.empty() && !line; }

    // "file: path (line 7)", "file: line 7", "file", or "" when nothing is known.
    std::string str() const {
        std::string out = file;
        std::string inside = path;
        if (line)
            inside += inside.empty() ? "line " + std::to_string(*line)
                                     : " (line " + std::to_string(*line) + ")";
        if (!inside.empty()) out += (out.empty() ? "" : ": ") + inside;
        return out;
    }
};

// "place: problem", or the problem alone when the place is empty.
inline std::string compose(const Place& place, const std::string& problem) {
    const std::string where = place.str();
    return where.empty() ? problem : where + ": " + problem;
}

// `place` in `file` when it names no file of its own; a place in another file is kept as a
// place in `file` ("scene.json: meshes.arm.file: arm.obj: line 3").
inline Place in_file(const Place& place, const std::string& file) {
    if (place.file.empty()) return Place(file, place.path, place.line);
    return Place(file, place.str());
}

class Error : public std::runtime_error {
  public:
    // A message that carries its own place, if any, in its text.
    explicit Error(const std::string& message) : std::runtime_error(message), problem_(message) {}
    Error(Place place, std::string problem)
        : std::runtime_error(compose(place, problem)),
          place_(std::move(place)),
          problem_(std::move(problem)) {}

    const Place& place() const { return place_; }
    // What is wrong, without the place.
    const std::string& problem() const { return problem_; }

  private:
    Place place_;
    std::string problem_;
};

}  // namespace baryon
