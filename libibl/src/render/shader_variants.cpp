#include "shader_variants.hpp"

#include <utility>

#include "ibl/error.hpp"

namespace ibl::detail {

ShaderVariants::ShaderVariants(std::string vertex_file, std::string fragment_file, std::vector<std::string> flags)
    : vertex_file_(std::move(vertex_file)), fragment_file_(std::move(fragment_file)), flags_(std::move(flags)) {
    if (flags_.size() > 8) throw Error("ShaderVariants: at most 8 flags, " + fragment_file_ + " has " + std::to_string(flags_.size()));
    program(0);  // a broken shader fails when the renderer is made, not on its first frame
}

const GLProgram& ShaderVariants::program(unsigned variant) const {
    variant &= (1u << flags_.size()) - 1u;
    std::unique_ptr<GLProgram>& p = programs_[variant];
    if (!p) {
        std::string defines;
        for (std::size_t k = 0; k < flags_.size(); ++k)
            if (variant & (1u << k)) defines += "#define " + flags_[k] + "\n";
        p = std::make_unique<GLProgram>(vertex_file_, fragment_file_, defines);
    }
    return *p;
}

}  // namespace ibl::detail
