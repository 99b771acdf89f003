#pragma once
// Internal: VRML 2.0 through VTK's vtkVRMLImporter (Assimp 5.2 cannot read VRML). Built only
// when CMake finds VTK (IBL_HAVE_VTK).
#include <filesystem>

#include <glm/mat4x4.hpp>

#include "ibl/scene.hpp"

namespace ibl::detail {

/// Reads a VRML 2.0 file into a Scene: one mesh a VTK actor (a VRML Shape), world transforms
/// applied, then `correction` (up axis and scale). Throws ibl::Error naming the file when VTK
/// reports an error or the file holds no faces.
Scene import_vrml(const std::filesystem::path& path, const SceneLoadOptions& options,
                  const glm::dmat4& correction);

}  // namespace ibl::detail
