#pragma once
// Internal: a file's kind as libibl reads it from its name.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace ibl::detail {

/// The extension with its dot, in lower case (".EXR" and ".exr" name the same format).
inline std::string lower_extension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

}  // namespace ibl::detail
