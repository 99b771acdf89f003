#include "ibl/probe_mapping.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>

#include "ibl/error.hpp"
#include "core/parallel_for.hpp"

namespace ibl {

using glm::dvec2;
using glm::dvec3;
using std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// Conventions (DESIGN.md; docs/probes.md shows each as a picture).
//
// Lat-long: u = x / width, v = y / height; the direction at (u, v) is
//   d = (sin φ sin θ, cos θ, -cos φ sin θ),  φ = 2π (u - 1/2),  θ = π v,
// the inverse of u = 1/2 + atan2(d.x, -d.z) / 2π, v = acos(d.y) / π: the centre of the image
// looks down -Z, three quarters across is +X, row 0 is straight up. Debevec's lat-long pages.
//
// Angular map (Debevec's light probe gallery): image coordinates a = 2x/w - 1 (right) and
// b = 1 - 2y/h (up); the radius r = |(a, b)| <= 1 is proportional to the angle θ = π r from -Z, so
// the centre looks down -Z, right is +X, up is +Y, and the rim is +Z:
//   d = (a/r sin θ, b/r sin θ, -cos θ).
// (Checked against Debevec's own cross of the same probe: tests/cpp/probe/test_probe.cpp.)
//
// Mirror ball: the same disc and orientation with the radial law of a mirror sphere seen from
// far away, r = sin(θ/2) (the normal at r makes θ/2 with the view axis, the reflection θ). This
// is how HDRShop and pfstools' pfspanoramic turn a ball into an angular map: radius only.
//
// Cube layouts: each face cell is a square of side f; face-local s = 2 cx/f - 1 (right) and
// t = 2 cy/f - 1 (down) give d = normalize(C + s R + t D) with the face's centre direction C and
// its image-right R and image-down D axes below.
// ---------------------------------------------------------------------------------------------

namespace {

struct CubeFace {
    int column, row;  // cell in the image, in face sizes
    dvec3 center, right, down;
};
using CubeFaces = std::array<CubeFace, 6>;

constexpr dvec3 px{1, 0, 0}, nx{-1, 0, 0}, py{0, 1, 0}, ny{0, -1, 0}, pz{0, 0, 1}, nz{0, 0, -1};

// HDRShop's vertical cross, 3 x 4 cells: +Y above the front, -X | -Z | +X across, -Y below, and
// +Z at the bottom, reached by folding on over -Y, so it is stored rotated 180°.
const CubeFaces kVerticalCross = {{
    {1, 1, nz, px, ny}, {0, 1, nx, nz, ny}, {2, 1, px, pz, ny},
    {1, 0, py, px, nz}, {1, 2, ny, px, pz}, {1, 3, pz, px, py},
}};

// Horizontal cross, 4 x 3 cells: -X | -Z | +X | +Z across the middle, +Y above and -Y below -Z.
const CubeFaces kHorizontalCross = {{
    {0, 1, nx, nz, ny}, {1, 1, nz, px, ny}, {2, 1, px, pz, ny},
    {3, 1, pz, nx, ny}, {1, 0, py, px, nz}, {1, 2, ny, px, pz},
}};

// OpenEXR's cube map (ImfEnvmap.h): faces +X, -X, +Y, -Y, +Z, -Z stacked top to bottom, each
// oriented as OpenEXR's CubeMap::direction orients it. OpenEXR puts pixel centres on the cube's
// edges (position / (size - 1)); we keep pixel centres at (i + 1/2) / size like every other
// layout here, so faces tile the sphere without overlap and solid angles sum to 4π.
const CubeFaces kCubeStrip = {{
    {0, 0, px, pz, ny}, {0, 1, nx, nz, ny}, {0, 2, py, px, nz},
    {0, 3, ny, px, pz}, {0, 4, pz, nx, ny}, {0, 5, nz, px, ny},
}};

const CubeFaces* cube_faces(ProbeLayout layout) {
    switch (layout) {
        case ProbeLayout::VerticalCross: return &kVerticalCross;
        case ProbeLayout::HorizontalCross: return &kHorizontalCross;
        case ProbeLayout::CubeStrip: return &kCubeStrip;
        default: return nullptr;
    }
}

int face_size(ProbeLayout layout, int width) { return width / layout_aspect(layout).width; }

// Solid angle of the face-plane rectangle [s0,s1] x [t0,t1] at unit distance:
// Ω = F(s1,t1) - F(s0,t1) - F(s1,t0) + F(s0,t0), F(s,t) = atan(s t / sqrt(s² + t² + 1)).
double face_rect_solid_angle(double s0, double t0, double s1, double t1) {
    auto F = [](double s, double t) { return std::atan2(s * t, std::sqrt(s * s + t * t + 1.0)); };
    return F(s1, t1) - F(s0, t1) - F(s1, t0) + F(s0, t0);
}

// Angle from -Z at disc radius r, and the solid angle per unit disc area dω/dA there.
double disc_theta(ProbeLayout layout, double r) {
    return layout == ProbeLayout::Angular ? pi * r : 2.0 * std::asin(std::min(r, 1.0));
}
double disc_radius(ProbeLayout layout, double theta) {
    return layout == ProbeLayout::Angular ? theta / pi : std::sin(theta / 2.0);
}
// Angular: dω = sin θ dθ dφ with θ = π r and dA = r dr dφ, so dω/dA = π sin(π r) / r.
// Mirror ball: r = sin(θ/2), dA = r dr dφ = sin θ / 4 dθ dφ, so dω/dA = 4 everywhere.
double disc_jacobian(ProbeLayout layout, double r) {
    if (layout == ProbeLayout::MirrorBall) return 4.0;
    return r < 1e-12 ? pi * pi : pi * std::sin(pi * r) / r;
}

}  // namespace

ProbeMapping::ProbeMapping(ProbeLayout layout, int width, int height)
    : layout_(layout), width_(width), height_(height) {
    check_layout_size(layout, width, height, "probe mapping");
}

std::optional<dvec3> ProbeMapping::direction(dvec2 p) const noexcept {
    if (!(p.x >= 0.0 && p.y >= 0.0 && p.x <= width_ && p.y <= height_)) return std::nullopt;
    switch (layout_) {
        case ProbeLayout::LatLong: {
            const double phi = 2.0 * pi * (p.x / width_ - 0.5);
            const double theta = pi * p.y / height_;
            return dvec3(std::sin(phi) * std::sin(theta), std::cos(theta), -std::cos(phi) * std::sin(theta));
        }
        case ProbeLayout::Angular:
        case ProbeLayout::MirrorBall: {
            const double a = 2.0 * p.x / width_ - 1.0;
            const double b = 1.0 - 2.0 * p.y / height_;
            const double r = std::sqrt(a * a + b * b);
            if (r > 1.0) return std::nullopt;
            if (r == 0.0) return nz;
            const double theta = disc_theta(layout_, r);
            const double s = std::sin(theta) / r;
            return dvec3(a * s, b * s, -std::cos(theta));
        }
        default: {
            const int f = face_size(layout_, width_);
            const int column = std::min(int(p.x / f), width_ / f - 1);
            const int row = std::min(int(p.y / f), height_ / f - 1);
            for (const CubeFace& face : *cube_faces(layout_)) {
                if (face.column != column || face.row != row) continue;
                const double s = 2.0 * (p.x - column * f) / f - 1.0;
                const double t = 2.0 * (p.y - row * f) / f - 1.0;
                return glm::normalize(face.center + s * face.right + t * face.down);
            }
            return std::nullopt;
        }
    }
}

dvec2 ProbeMapping::position(const dvec3& d_in) const noexcept {
    const dvec3 d = glm::normalize(d_in);
    switch (layout_) {
        case ProbeLayout::LatLong: {
            double u = 0.5 + std::atan2(d.x, -d.z) / (2.0 * pi);
            if (u >= 1.0) u -= 1.0;
            if (u < 0.0) u += 1.0;
            const double v = std::acos(std::clamp(d.y, -1.0, 1.0)) / pi;
            return {u * width_, v * height_};
        }
        case ProbeLayout::Angular:
        case ProbeLayout::MirrorBall: {
            const double theta = std::acos(std::clamp(-d.z, -1.0, 1.0));
            const double s = std::hypot(d.x, d.y);
            const double r = disc_radius(layout_, theta);
            // Straight back (+Z) is the whole rim; any point of it will do.
            const double a = s > 0.0 ? d.x / s * r : r;
            const double b = s > 0.0 ? d.y / s * r : 0.0;
            return {(a + 1.0) * 0.5 * width_, (1.0 - b) * 0.5 * height_};
        }
        default: {
            const CubeFace* best = nullptr;
            double best_dot = -2.0;
            for (const CubeFace& face : *cube_faces(layout_)) {
                const double c = glm::dot(d, face.center);
                if (c > best_dot) best_dot = c, best = &face;
            }
            const double s = glm::dot(d, best->right) / best_dot;
            const double t = glm::dot(d, best->down) / best_dot;
            const int f = face_size(layout_, width_);
            return {(best->column + (s + 1.0) * 0.5) * f, (best->row + (t + 1.0) * 0.5) * f};
        }
    }
}

std::vector<double> ProbeMapping::solid_angles() const {
    std::vector<double> omega(std::size_t(width_) * std::size_t(height_), 0.0);
    const int w = width_, h = height_;
    switch (layout_) {
        case ProbeLayout::LatLong:
            for (int j = 0; j < h; ++j) {
                const double row = 2.0 * pi / w * (std::cos(pi * j / h) - std::cos(pi * (j + 1) / h));
                std::fill_n(omega.begin() + std::ptrdiff_t(j) * w, w, row);
            }
            break;
        case ProbeLayout::Angular:
        case ProbeLayout::MirrorBall: {
            // Midpoint rule over sub-pixels; pixels the rim cuts get a finer grid, since their
            // coverage, not the smooth Jacobian, is what decides their solid angle.
            const double da = 2.0 / w, db = 2.0 / h;
            detail::parallel_for(h, [&](std::int64_t j0, std::int64_t j1) {
                for (std::int64_t j = j0; j < j1; ++j)
                    for (int i = 0; i < w; ++i) {
                        const double a0 = i * da - 1.0, b0 = 1.0 - (j + 1) * db;
                        const double far = std::hypot(std::max(std::abs(a0), std::abs(a0 + da)),
                                                      std::max(std::abs(b0), std::abs(b0 + db)));
                        const double near_a = (a0 <= 0.0 && a0 + da >= 0.0) ? 0.0 : std::min(std::abs(a0), std::abs(a0 + da));
                        const double near_b = (b0 <= 0.0 && b0 + db >= 0.0) ? 0.0 : std::min(std::abs(b0), std::abs(b0 + db));
                        if (std::hypot(near_a, near_b) >= 1.0) continue;
                        const int n = far > 1.0 ? 64 : 4;
                        double sum = 0.0;
                        for (int sj = 0; sj < n; ++sj)
                            for (int si = 0; si < n; ++si) {
                                const double a = a0 + (si + 0.5) * da / n;
                                const double b = b0 + (sj + 0.5) * db / n;
                                const double r = std::sqrt(a * a + b * b);
                                if (r <= 1.0) sum += disc_jacobian(layout_, r);
                            }
                        omega[std::size_t(j) * w + i] = sum * da * db / (n * n);
                    }
            }, 8);
            break;
        }
        default: {
            const int f = face_size(layout_, w);
            for (const CubeFace& face : *cube_faces(layout_))
                for (int y = 0; y < f; ++y)
                    for (int x = 0; x < f; ++x) {
                        const double s0 = 2.0 * x / f - 1.0, s1 = 2.0 * (x + 1) / f - 1.0;
                        const double t0 = 2.0 * y / f - 1.0, t1 = 2.0 * (y + 1) / f - 1.0;
                        const std::size_t index = std::size_t(face.row * f + y) * w + std::size_t(face.column * f + x);
                        omega[index] = face_rect_solid_angle(s0, t0, s1, t1);
                    }
            break;
        }
    }
    return omega;
}

}  // namespace ibl
