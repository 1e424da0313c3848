// The check every loader makes before it reads a file: it exists, it is not a folder, and it is
// a regular file (loaders may read a file twice, which a pipe or a device would not survive).
#pragma once

#include <filesystem>
#include <string>

namespace baryon::scene {

// Throws baryon::Error "`where`: cannot open (...)" otherwise.
void check_openable(const std::filesystem::path& path, const std::string& where);

}  // namespace baryon::scene
