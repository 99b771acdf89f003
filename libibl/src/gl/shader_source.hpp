#pragma once
#include <string>
#include <string_view>

namespace ibl::detail {

/// The text of a shader file from libibl/shaders/ (e.g. "render/lighting.frag"), embedded into the
/// library at build time by cmake/embed_shaders.cmake. Throws ibl::Error for an unknown name.
std::string_view shader_source(std::string_view file_name);

}  // namespace ibl::detail
