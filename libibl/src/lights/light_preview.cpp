// A picture of a light set a user can judge at a glance: the probe unrolled to a world lat-long
// map, each light's region outlined in magenta and each light marked in yellow on a black halo
// (visible on the white of a sun as on a dark sky), the mark growing with the light's share.
#include "ibl/light_preview.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "ibl/color.hpp"
#include "ibl/error.hpp"
#include "ibl/image_io.hpp"
#include "core/parallel_for.hpp"

namespace ibl {

namespace {

constexpr double pi = std::numbers::pi;
constexpr float outline_colour[3] = {1.0f, 0.0f, 1.0f};
constexpr float mark_colour[3] = {1.0f, 1.0f, 0.0f};
constexpr float halo_colour[3] = {0.0f, 0.0f, 0.0f};
// Tone mapping puts the median luminance at middle grey.
constexpr double middle_grey = 0.18;

// The lat-long convention of DESIGN.md, in continuous pixel units of a width x height map.
glm::dvec3 latlong_direction(double x, double y, int width, int height) noexcept {
    const double phi = (x / width - 0.5) * 2.0 * pi;
    const double theta = y / height * pi;
    return {std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)};
}

glm::dvec2 latlong_position(const glm::dvec3& d, int width, int height) noexcept {
    double u = 0.5 + std::atan2(d.x, -d.z) / (2.0 * pi);
    u -= std::floor(u);
    const double v = std::acos(std::clamp(d.y, -1.0, 1.0)) / pi;
    return {u * width, v * height};
}

// Each pixel averages 2x2 radiance lookups in world directions, so the picture is in world
// orientation whatever the probe's layout and rotation.
Image world_latlong(const Probe& probe, int width, int height) {
    Image image(width, height, 3);
    detail::parallel_for(height, [&](std::int64_t begin, std::int64_t end) {
        for (int y = int(begin); y < int(end); ++y)
            for (int x = 0; x < width; ++x) {
                glm::dvec3 sum(0.0);
                for (int sy = 0; sy < 2; ++sy)
                    for (int sx = 0; sx < 2; ++sx)
                        sum += probe.radiance_at(latlong_direction(x + 0.25 + 0.5 * sx, y + 0.25 + 0.5 * sy, width, height));
                float* p = image.pixel(x, y);
                for (int c = 0; c < 3; ++c) p[c] = float(sum[c] / 4.0);
            }
    }, 8);
    return image;
}

void tone_map(Image& image) {
    std::vector<float> lum(image.pixel_count());
    for (std::size_t i = 0; i < lum.size(); ++i) {
        const float* p = image.data() + 3 * i;
        lum[i] = float(luminance(p[0], p[1], p[2]));
    }
    const auto middle = lum.begin() + std::ptrdiff_t(lum.size() / 2);
    std::nth_element(lum.begin(), middle, lum.end());
    double key = *middle;
    // A probe more than half black (a night sky, a masked ground) has no median to expose for.
    if (!(key > 0.0)) {
        double sum = 0.0;
        for (float l : lum) sum += l;
        key = sum / double(lum.size());
    }
    const double exposure = key > 0.0 ? middle_grey / key : 1.0;
    const std::size_t values = image.pixel_count() * 3;
    float* data = image.data();
    for (std::size_t i = 0; i < values; ++i)
        data[i] = float(linear_to_srgb(std::clamp(double(data[i]) * exposure, 0.0, 1.0)));
}

void put(Image& image, int x, int y, const float colour[3]) noexcept {
    if (y < 0 || y >= image.height()) return;
    x = ((x % image.width()) + image.width()) % image.width();  // lat-long wraps around
    float* p = image.pixel(x, y);
    for (int c = 0; c < 3; ++c) p[c] = colour[c];
}

void fill_square(Image& image, int cx, int cy, int half, const float colour[3]) noexcept {
    for (int dy = -half; dy <= half; ++dy)
        for (int dx = -half; dx <= half; ++dx) put(image, cx + dx, cy + dy, colour);
}

// A cross of arm `arm` inside a circle of radius `arm`, strokes `half` pixels either side of
// their centre line.
void draw_mark(Image& image, int cx, int cy, int arm, int half, const float colour[3]) noexcept {
    for (int k = -arm; k <= arm; ++k) {
        fill_square(image, cx + k, cy, half, colour);
        fill_square(image, cx, cy + k, half, colour);
    }
    const int steps = std::max(16, int(2.0 * pi * arm));
    for (int s = 0; s < steps; ++s) {
        const double a = 2.0 * pi * s / steps;
        fill_square(image, cx + int(std::lround(arm * std::cos(a))), cy + int(std::lround(arm * std::sin(a))), half,
                    colour);
    }
}

void outline_rect(Image& image, const LatLongRect& rect, int thickness) noexcept {
    const int w = image.width(), h = image.height();
    // Shared edges of neighbouring regions land on the same pixels and are drawn once.
    const int x0 = std::clamp(int(std::lround(rect.u0 * w)), 0, w - 1);
    const int x1 = std::clamp(int(std::lround(rect.u1 * w)), 0, w - 1);
    const int y0 = std::clamp(int(std::lround(rect.v0 * h)), 0, h - 1);
    const int y1 = std::clamp(int(std::lround(rect.v1 * h)), 0, h - 1);
    for (int t = 0; t < thickness; ++t) {
        for (int x = x0; x <= x1; ++x) {
            put(image, x, y0 + t, outline_colour);
            put(image, x, y1 - t, outline_colour);
        }
        for (int y = y0; y <= y1; ++y) {
            put(image, x0 + t, y, outline_colour);
            put(image, x1 - t, y, outline_colour);
        }
    }
}

// Lights without a rectangle stand for the pixels nearer to them than to any other light: draw
// where the nearest light changes.
void outline_voronoi_cells(Image& image, const std::vector<glm::dvec3>& sites) {
    const int w = image.width(), h = image.height();
    std::vector<int> nearest(image.pixel_count());
    detail::parallel_for(h, [&](std::int64_t begin, std::int64_t end) {
        for (int y = int(begin); y < int(end); ++y)
            for (int x = 0; x < w; ++x) {
                const glm::dvec3 d = latlong_direction(x + 0.5, y + 0.5, w, h);
                int best = 0;
                double best_dot = -2.0;
                for (std::size_t i = 0; i < sites.size(); ++i)
                    if (const double dot = glm::dot(d, sites[i]); dot > best_dot) {
                        best_dot = dot;
                        best = int(i);
                    }
                nearest[std::size_t(y) * w + x] = best;
            }
    }, 8);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int here = nearest[std::size_t(y) * w + x];
            const int right = nearest[std::size_t(y) * w + (x + 1) % w];
            const int below = y + 1 < h ? nearest[std::size_t(y + 1) * w + x] : here;
            if (here != right || here != below) put(image, x, y, outline_colour);
        }
}

glm::dvec3 unit_direction(const Light& light, std::size_t index) {
    const double length = glm::length(light.direction);
    if (!(length > 0.0) || !std::isfinite(length))
        throw Error("light preview: light " + std::to_string(index) + " has no direction");
    return light.direction / length;
}

}  // namespace

Image draw_light_preview(const Probe& probe, const LightSet& lights, int width) {
    if (width < 64 || width > 16384 || width % 2 != 0)
        throw Error("light preview: width must be an even number from 64 to 16384, got " + std::to_string(width));
    const int height = width / 2;
    Image image = world_latlong(probe, width, height);
    tone_map(image);

    std::vector<glm::dvec3> directions;
    std::vector<glm::dvec3> voronoi_sites;
    double total_luminance = 0.0;
    for (std::size_t i = 0; i < lights.lights.size(); ++i) {
        const Light& light = lights.lights[i];
        directions.push_back(unit_direction(light, i));
        if (light.region.empty()) voronoi_sites.push_back(directions.back());
        total_luminance += std::max(0.0, luminance(light.irradiance));
    }

    const int stroke = std::max(1, width / 1024);
    if (!voronoi_sites.empty()) outline_voronoi_cells(image, voronoi_sites);
    for (const Light& light : lights.lights)
        for (const LatLongRect& rect : light.region) outline_rect(image, rect, stroke);

    // Marks last, so outlines never hide them, and all halos before any mark, so that one light's
    // halo never covers another's mark. The arm grows with the square root of the share, so a
    // mark's area follows the light's energy.
    struct Mark {
        int x, y, arm;
    };
    std::vector<Mark> marks;
    const int base_arm = std::max(3, width / 256);
    for (std::size_t i = 0; i < lights.lights.size(); ++i) {
        const double share =
            total_luminance > 0.0 ? std::max(0.0, luminance(lights.lights[i].irradiance)) / total_luminance : 0.0;
        const glm::dvec2 p = latlong_position(directions[i], width, height);
        marks.push_back({std::min(int(p.x), width - 1), std::min(int(p.y), height - 1),
                         base_arm + int(std::lround(width / 20.0 * std::sqrt(share)))});
    }
    for (const Mark& m : marks) draw_mark(image, m.x, m.y, m.arm, stroke, halo_colour);
    for (const Mark& m : marks) draw_mark(image, m.x, m.y, m.arm, stroke / 2, mark_colour);
    return image;
}

void write_light_preview(const Probe& probe, const LightSet& lights, const std::filesystem::path& path, int width) {
    // The preview already holds display (sRGB) values: write them as they are.
    write_image(draw_light_preview(probe, lights, width), path, ImageEncoding::Encoded);
}

}  // namespace ibl
