#include "ibl/probe.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "ibl/error.hpp"
#include "ibl/image_io.hpp"
#include "ibl/log.hpp"
#include "rotation.hpp"

namespace ibl {

using glm::dvec2;
using glm::dvec3;

namespace {

Image to_rgb(Image image, const std::string& name) {
    if (image.empty()) throw Error(name + ": image has no pixels");
    if (image.channels() == 3) return image;
    if (image.channels() != 1)
        throw Error(name + ": probe images need 1 or 3 channels, not " + std::to_string(image.channels()));
    Image rgb(image.width(), image.height(), 3);
    for (std::size_t i = 0; i < image.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c) rgb.data()[3 * i + c] = image.data()[i];
    return rgb;
}

void flip_rows(Image& image) {
    const std::size_t row = std::size_t(image.width()) * std::size_t(image.channels());
    for (int top = 0, bottom = image.height() - 1; top < bottom; ++top, --bottom)
        std::swap_ranges(image.pixel(0, top), image.pixel(0, top) + row, image.pixel(0, bottom));
}

// Rejects pixels no light can come from (NaN, infinity) and zeroes negative ones: sensor noise
// and half-float rounding leave small negatives in real probes, and they carry no light.
void sanitise(Image& radiance, const std::vector<double>& solid_angles, const std::string& name) {
    long long non_finite = 0, negative = 0, lit = 0;
    int first_x = -1, first_y = -1;
    for (int y = 0; y < radiance.height(); ++y)
        for (int x = 0; x < radiance.width(); ++x) {
            float* p = radiance.pixel(x, y);
            for (int c = 0; c < 3; ++c) {
                if (!std::isfinite(p[c])) {
                    if (non_finite++ == 0) first_x = x, first_y = y;
                } else if (p[c] < 0.0f) {
                    p[c] = 0.0f;
                    ++negative;
                }
            }
            const bool valid = solid_angles[std::size_t(y) * radiance.width() + x] > 0.0;
            if (valid && (p[0] > 0.0f || p[1] > 0.0f || p[2] > 0.0f)) ++lit;
        }
    if (non_finite > 0)
        throw Error(name + ": " + std::to_string(non_finite) +
                    " pixel values are NaN or infinite (first at x=" + std::to_string(first_x) +
                    ", y=" + std::to_string(first_y) + "); a probe needs finite radiance everywhere");
    if (negative > 0)
        warn(name + ": " + std::to_string(negative) + " negative pixel values set to 0");
    if (lit == 0) throw Error(name + ": probe is black everywhere: it holds no light");
}

}  // namespace

Probe::Probe(Image radiance, ProbeLayout layout, double rotation_degrees, std::string name)
    : Probe(std::move(radiance), layout, rotation_degrees, 0.0, std::move(name), {}) {}

Probe::Probe(Image radiance, ProbeLayout layout, double rotation_degrees, double convention_degrees,
             std::string name, std::filesystem::path path)
    : radiance_(to_rgb(std::move(radiance), name)),
      mapping_((check_layout_size(layout, radiance_.width(), radiance_.height(), name), layout),
               radiance_.width(), radiance_.height()),
      convention_degrees_(convention_degrees),
      name_(std::move(name)),
      path_(std::move(path)) {
    set_rotation_degrees(rotation_degrees);
    solid_angles_ = mapping_.solid_angles();
    sanitise(radiance_, solid_angles_, name_);
}

Probe Probe::load(const std::filesystem::path& path, const ProbeLoadOptions& options) {
    ImageFile file = read_image(path);
    const std::string name = path.string();
    if (options.flip_vertical) flip_rows(file.image);
    const int w = file.image.width(), h = file.image.height();
    const ProbeLayout layout = options.layout ? *options.layout : detect_layout(w, h, file.texture_format, name);
    // OpenEXR's lat-long envmaps put +Z at the image centre (ImfEnvmap.h), ours -Z.
    const double convention =
        (layout == ProbeLayout::LatLong && file.texture_format == "LatLong Environment") ? 180.0 : 0.0;
    Probe probe(std::move(file.image), layout, options.rotation_degrees, convention, name, path);
    if (options.intensity != 1.0) return probe.scaled(options.intensity);
    return probe;  // moved out, where the conditional operator would have copied it
}

Probe Probe::scaled(double intensity) const {
    if (!(intensity > 0.0) || !std::isfinite(intensity))
        throw Error(name_ + ": probe intensity must be a positive number, not " + std::to_string(intensity));
    Probe out = *this;
    float* v = out.radiance_.data();
    for (std::size_t i = 0; i < out.radiance_.pixel_count() * std::size_t(out.radiance_.channels()); ++i)
        v[i] = float(v[i] * intensity);
    return out;
}

void Probe::set_rotation_degrees(double degrees) {
    if (!std::isfinite(degrees)) throw Error(name_ + ": rotation must be a finite number of degrees");
    // fmod is exact, so a huge angle keeps its true remainder (its sine would not be exact).
    rotation_degrees_ = std::fmod(degrees, 360.0);
}

glm::dmat3 Probe::to_world() const noexcept { return detail::rotation_y(rotation_degrees_ + convention_degrees_); }
glm::dmat3 Probe::from_world() const noexcept { return detail::rotation_y(-(rotation_degrees_ + convention_degrees_)); }

std::optional<dvec3> Probe::pixel_direction(int x, int y) const noexcept {
    auto d = mapping_.direction(dvec2(x + 0.5, y + 0.5));
    if (!d || solid_angles_[std::size_t(y) * width() + x] <= 0.0) return std::nullopt;
    return to_world() * *d;
}

dvec2 Probe::pixel_position(const dvec3& world_direction) const noexcept {
    return mapping_.position(from_world() * world_direction);
}

dvec3 Probe::radiance_at(const dvec3& world_direction) const noexcept {
    const dvec2 p = pixel_position(world_direction);
    const int w = width(), h = height();
    const bool wraps = layout() == ProbeLayout::LatLong;
    // Cube layouts interpolate within a face only: the neighbour across a face edge in the image
    // is not the neighbour on the sphere.
    const bool faces = !wraps && layout() != ProbeLayout::Angular && layout() != ProbeLayout::MirrorBall;
    const int cell = w / layout_aspect(layout()).width;  // a cube face's side
    const int home_x = std::clamp(int(p.x), 0, w - 1), home_y = std::clamp(int(p.y), 0, h - 1);

    const double fx = p.x - 0.5, fy = p.y - 0.5;
    const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
    const double tx = fx - x0, ty = fy - y0;
    dvec3 sum(0.0);
    double weight = 0.0;
    for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
            int x = x0 + dx, y = y0 + dy;
            if (wraps) x = ((x % w) + w) % w;
            if (y < 0 || y >= h || x < 0 || x >= w) continue;
            if (faces && (x / cell != home_x / cell || y / cell != home_y / cell)) continue;
            if (solid_angles_[std::size_t(y) * w + x] <= 0.0) continue;
            const double k = (dx ? tx : 1.0 - tx) * (dy ? ty : 1.0 - ty);
            const float* v = radiance_.pixel(x, y);
            sum += k * dvec3(v[0], v[1], v[2]);
            weight += k;
        }
    if (weight > 0.0) return sum / weight;
    const float* v = radiance_.pixel(home_x, home_y);
    return dvec3(v[0], v[1], v[2]);
}

dvec3 Probe::total_power() const noexcept {
    dvec3 sum(0.0);
    const float* p = radiance_.data();
    for (std::size_t i = 0; i < radiance_.pixel_count(); ++i)
        sum += solid_angles_[i] * dvec3(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
    return sum;
}

}  // namespace ibl
