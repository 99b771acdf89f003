#pragma once
// Internal: the cameras of a 3DS file, read from its own chunks. Assimp 5.2's 3DS loader puts the
// camera's position both in its node and in the camera (so it lands twice as far out) and loses
// the target, and it takes the lens in millimetres for the angle; the chunk has all of it plainly.
#include <filesystem>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace ibl::detail {

/// A camera as a 3DS file's editor chunk (0x4700) stores it, in the file's +Z-up frame.
struct ThreeDsCamera {
    std::string name;
    glm::dvec3 position{0.0};
    glm::dvec3 target{0.0};
    double bank_degrees = 0.0;  ///< Roll about the view direction.
    double lens_mm = 0.0;       ///< 3DS writers relate lens and angle as fov = 2400 / lens degrees.
};

/// The cameras of a 3DS file; empty when it has none or its chunks cannot be walked (the model
/// importer reports unreadable files).
std::vector<ThreeDsCamera> read_3ds_cameras(const std::filesystem::path& path);

}  // namespace ibl::detail
