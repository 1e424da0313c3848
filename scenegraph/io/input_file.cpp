#include "scenegraph/io/input_file.h"

#include "core/error.h"

namespace baryon::scene {

void check_openable(const std::filesystem::path& path, const std::string& where) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (status.type() == fs::file_type::not_found)
        throw Error(where + ": cannot open (no such file)");
    if (ec) throw Error(where + ": cannot open (" + ec.message() + ")");
    if (fs::is_directory(status)) throw Error(where + ": cannot open (it is a directory)");
    if (!fs::is_regular_file(status)) throw Error(where + ": cannot open (not a regular file)");
}

}  // namespace baryon::scene
