#include "scenegraph/io/input_file.h"

#include <system_error>

#include "core/error.h"

namespace baryon::scene {

namespace fs = std::filesystem;

std::optional<InputProblem> input_problem(const fs::path& path) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (status.type() == fs::file_type::not_found)
        return InputProblem{InputProblem::Kind::missing, {}};
    if (ec) return InputProblem{InputProblem::Kind::unknown_status, ec.message()};
    if (fs::is_directory(status)) return InputProblem{InputProblem::Kind::directory, {}};
    if (!fs::is_regular_file(status)) return InputProblem{InputProblem::Kind::not_regular, {}};
    return std::nullopt;
}

void check_openable(const fs::path& path, const std::string& where) {
    const std::optional<InputProblem> problem = input_problem(path);
    if (!problem) return;
    switch (problem->kind) {
        case InputProblem::Kind::missing:
            throw Error(Place{where}, "cannot open (no such file)");
        case InputProblem::Kind::unknown_status:
            throw Error(Place{where}, "cannot open (" + problem->detail + ")");
        case InputProblem::Kind::directory:
            throw Error(Place{where}, "cannot open (it is a directory)");
        case InputProblem::Kind::not_regular:
            throw Error(Place{where}, "cannot open (not a regular file)");
    }
}

InputFile::InputFile(const fs::path& path, std::string where) : where_(std::move(where)) {
    check_openable(path, where_);
    std::error_code ec;
    size_ = fs::file_size(path, ec);
    if (ec) throw Error(Place{where_}, "cannot open (" + ec.message() + ")");
    in_.open(path, std::ios::binary);
    if (!in_) throw Error(Place{where_}, "cannot open");
}

std::string InputFile::read(const char* failure) {
    std::string bytes(static_cast<std::size_t>(size_), '\0');
    read_into(bytes, failure);
    return bytes;
}

void InputFile::read_into(std::span<char> out, const char* failure) {
    in_.read(out.data(), static_cast<std::streamsize>(out.size()));
    if (in_.gcount() != static_cast<std::streamsize>(out.size()))
        throw Error(Place(where_), failure);
}

std::string read_input_file(const fs::path& path, const std::string& where) {
    return InputFile(path, where).read();
}

}  // namespace baryon::scene
