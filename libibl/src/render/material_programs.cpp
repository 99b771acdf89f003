#include "material_programs.hpp"

#include <utility>

namespace ibl::detail {
namespace {

constexpr int diffuse_map = 1, specular_map = 2, bump_map = 4, normal_map = 8;

}  // namespace

MaterialPrograms::MaterialPrograms(std::string fragment_file, bool maps_read, std::string defines)
    : fragment_file_(std::move(fragment_file)), defines_(std::move(defines)), maps_read_(maps_read) {
    program(0);  // a broken shader fails when the renderer is made, not on its first frame
}

int MaterialPrograms::variant(const Material& m, std::size_t texture_count) const {
    if (!maps_read_) return 0;
    const auto present = [&](int index) { return index >= 0 && std::size_t(index) < texture_count; };
    return (present(m.diffuse_texture) ? diffuse_map : 0) | (present(m.specular_texture) ? specular_map : 0) |
           (present(m.bump_texture) ? bump_map : 0) | (present(m.normal_texture) ? normal_map : 0);
}

const GLProgram& MaterialPrograms::program(int variant) const {
    std::unique_ptr<GLProgram>& p = programs_.at(std::size_t(variant));
    if (!p) {
        std::string defines = defines_;
        if (variant & diffuse_map) defines += "#define IBL_DIFFUSE_MAP\n";
        if (variant & specular_map) defines += "#define IBL_SPECULAR_MAP\n";
        if (variant & bump_map) defines += "#define IBL_BUMP_MAP\n";
        if (variant & normal_map) defines += "#define IBL_NORMAL_MAP\n";
        p = std::make_unique<GLProgram>("render/blinn_phong.vert", fragment_file_, defines);
    }
    return *p;
}

}  // namespace ibl::detail
