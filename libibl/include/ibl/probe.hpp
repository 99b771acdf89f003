#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "ibl/export.hpp"
#include "ibl/image.hpp"
#include "ibl/probe_layout.hpp"
#include "ibl/probe_mapping.hpp"

namespace ibl {

/// Options for Probe::load.
struct ProbeLoadOptions {
    std::optional<ProbeLayout> layout;  ///< Overrides detection (envmap attribute, aspect ratio).
    double rotation_degrees = 0.0;      ///< Rotation about +Y, counter-clockwise seen from above.
    /// The file stores its bottom row first (OpenGL read-backs, pbrt-v2's grace_latlong.exr):
    /// flip it so row 0 is the top, as every layout here expects.
    bool flip_vertical = false;
    /// Scales the radiance: a probe photographed at another exposure than the scene, or one whose
    /// units are not the scene's. Positive and finite.
    double intensity = 1.0;
};

/// A light probe: linear RGB radiance over the sphere of directions, its layout, and where it
/// sits in the world. World directions follow DESIGN.md: right-handed, +Y up;
/// d_world = R_y(rotation) * R_y(file convention) * d_layout. Files that declare OpenEXR's
/// lat-long envmap use OpenEXR's orientation (image centre +Z), a 180° turn from ours; that turn
/// is the "file convention" rotation and is kept apart from the user's rotation.
class IBL_API Probe {
public:
    /// Loads a probe file. Throws ibl::Error naming the file for unreadable or truncated files,
    /// zero-sized images, NaN or infinite pixels, a layout the size cannot hold, or a probe that
    /// is black everywhere. Negative pixels (camera noise, half-float rounding) are set to zero
    /// with a warning that counts them.
    static Probe load(const std::filesystem::path& path, const ProbeLoadOptions& options = {});

    /// A probe from pixels in memory (3 channels, linear RGB). `name` is used in messages.
    /// The same checks as load() apply.
    Probe(Image radiance, ProbeLayout layout, double rotation_degrees = 0.0,
          std::string name = "probe");

    const Image& radiance() const noexcept { return radiance_; }
    const ProbeMapping& mapping() const noexcept { return mapping_; }
    ProbeLayout layout() const noexcept { return mapping_.layout(); }
    int width() const noexcept { return radiance_.width(); }
    int height() const noexcept { return radiance_.height(); }

    /// The file it was loaded from (empty for probes made in memory) and the name used in messages.
    const std::filesystem::path& path() const noexcept { return path_; }
    const std::string& name() const noexcept { return name_; }

    /// The turn about +Y, in (-360, 360): set_rotation_degrees keeps the remainder of a whole
    /// number of turns (exactly: 1e308 is a turn like any other). Throws ibl::Error for a
    /// non-finite angle.
    double rotation_degrees() const noexcept { return rotation_degrees_; }
    void set_rotation_degrees(double degrees);
    /// The fixed turn about +Y from the file's orientation convention to ours (180 for OpenEXR
    /// lat-long envmaps, 0 otherwise).
    double convention_degrees() const noexcept { return convention_degrees_; }

    /// Layout frame -> world frame, and back.
    glm::dmat3 to_world() const noexcept;
    glm::dmat3 from_world() const noexcept;

    /// Solid angle of every pixel (steradians, row by row; 0 outside the layout's valid region).
    const std::vector<double>& solid_angles() const noexcept { return solid_angles_; }

    /// World direction through the centre of pixel (x, y); empty outside the valid region.
    std::optional<glm::dvec3> pixel_direction(int x, int y) const noexcept;
    /// Continuous pixel position that sees world direction d.
    glm::dvec2 pixel_position(const glm::dvec3& world_direction) const noexcept;

    /// Radiance arriving from world direction d, bilinearly interpolated between pixels that hold
    /// directions (lat-long wraps around; cube faces do not blend across edges).
    glm::dvec3 radiance_at(const glm::dvec3& world_direction) const noexcept;

    /// The same environment in another layout and size: each target pixel averages
    /// oversampling x oversampling bilinear lookups. The result keeps this probe's world
    /// orientation (its rotation is carried over; its file convention is baked in).
    Probe resampled(ProbeLayout layout, int width, int height, int oversampling = 2) const;

    /// Radiance-weighted sums over the sphere: sum of L * dω (RGB), i.e. the irradiance a
    /// surface would get if every direction met it head on. Multiply by 1/(4π) for mean radiance.
    glm::dvec3 total_power() const noexcept;

    /// The same probe with its radiance times `intensity` (ProbeLoadOptions::intensity). Throws
    /// ibl::Error naming the probe unless it is positive and finite.
    Probe scaled(double intensity) const;

private:
    Probe(Image radiance, ProbeLayout layout, double rotation_degrees, double convention_degrees,
          std::string name, std::filesystem::path path);

    Image radiance_;
    ProbeMapping mapping_;
    double rotation_degrees_ = 0.0;
    double convention_degrees_ = 0.0;
    std::string name_;
    std::filesystem::path path_;
    std::vector<double> solid_angles_;
};

}  // namespace ibl
