#pragma once
#include <array>
#include <memory>
#include <string>

#include "gl/gl_program.hpp"
#include "ibl/scene.hpp"

namespace ibl::detail {

/// One scene pass's program (blinn_phong.vert and a fragment shader that includes material.glsl)
/// in a variant for each set of texture maps a material has: material.glsl reads a map only
/// where IBL_DIFFUSE_MAP, IBL_SPECULAR_MAP, IBL_BUMP_MAP or IBL_NORMAL_MAP is defined. A uniform
/// flag would not do: a CPU driver (llvmpipe) runs both sides of every branch, so each pixel paid
/// for seven texture reads and a tangent frame whether the material had maps or not (the G-buffer
/// pass cost six times as much). Variants are compiled when a material first needs one.
class MaterialPrograms {
public:
    /// `maps_read`: whether the pass reads a material's maps at all; without, one variant serves
    /// every material (the MSAA samples' pass takes its colours from the G-buffer).
    MaterialPrograms(std::string fragment_file, bool maps_read, std::string defines = {});

    /// Which variant a material needs, by the maps it names that exist among `texture_count`.
    int variant(const Material& material, std::size_t texture_count) const;
    /// The program of a variant, compiled on first use (throws ibl::Error as GLProgram does).
    const GLProgram& program(int variant) const;

private:
    std::string fragment_file_, defines_;
    bool maps_read_;
    mutable std::array<std::unique_ptr<GLProgram>, 16> programs_;
};

}  // namespace ibl::detail
