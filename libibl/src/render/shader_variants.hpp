#pragma once
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "gl/gl_program.hpp"

namespace ibl::detail {

/// One shader pair in variants chosen by #defines, compiled when a variant is first used. A
/// uniform flag would not do for what a pass may skip: a CPU driver (llvmpipe) runs both sides of
/// every branch, so a pixel paid for a material's seven texture reads and a tangent frame whether
/// it had maps or not (the G-buffer pass cost six times as much), and for the probe's reflection
/// with reflections off.
class ShaderVariants {
public:
    /// `flags`: the names a variant may define, bit k of a variant naming flags[k] (at most 8).
    ShaderVariants(std::string vertex_file, std::string fragment_file, std::vector<std::string> flags = {});

    /// The program defining the flags set in `variant`; bits beyond the shader's flags are
    /// ignored. Compiled on first use (throws ibl::Error as GLProgram does).
    const GLProgram& program(unsigned variant) const;

private:
    std::string vertex_file_, fragment_file_;
    std::vector<std::string> flags_;
    mutable std::array<std::unique_ptr<GLProgram>, 256> programs_;
};

}  // namespace ibl::detail
