#pragma once
#include <filesystem>
#include <string>

#include "ibl/export.hpp"

namespace ibl {

/// SHA-256 of a file's bytes, as 64 lower-case hex digits. Throws ibl::Error naming the file.
IBL_API std::string sha256_file(const std::filesystem::path& path);

}  // namespace ibl
