#pragma once
// Internal: the separable geometry of a lat-long probe, for passes that visit every pixel.
#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "ibl/probe.hpp"
#include "radiance_moments.hpp"

namespace ibl::detail {

/// A lat-long pixel's direction in the layout frame factors into a column part and a row part,
///   d(i, j) = (sin θ_j · x_i, cos θ_j, sin θ_j · z_i),
/// where (x_i, 0, z_i) is column i's direction on the equator; every pixel of a row has the same
/// solid angle. The tables are read off the probe's own mapping, so they follow its convention
/// whatever it is, and spare each pass its trigonometry.
class LatLongGrid {
public:
    /// `probe` must be lat-long.
    explicit LatLongGrid(const Probe& probe)
        : width_(probe.width()), height_(probe.height()), to_world_(probe.to_world()) {
        const ProbeMapping& m = probe.mapping();
        column_x_.resize(width_), column_z_.resize(width_);
        column_xx_.resize(width_), column_xz_.resize(width_);
        for (int i = 0; i < width_; ++i) {
            const glm::dvec3 d = *m.direction({i + 0.5, 0.5 * height_});
            column_x_[i] = d.x, column_z_[i] = d.z;
            column_xx_[i] = d.x * d.x, column_xz_[i] = d.x * d.z;
        }
        sin_theta_.resize(height_), cos_theta_.resize(height_), solid_angle_.resize(height_);
        for (int j = 0; j < height_; ++j) {
            const glm::dvec3 d = *m.direction({0.5, j + 0.5});
            cos_theta_[j] = d.y;
            sin_theta_[j] = std::hypot(d.x, d.z);
            solid_angle_[j] = probe.solid_angles()[std::size_t(j) * width_];
        }
        // Lat-long pixels keep their shape under the probe's turn about +Y; only u moves.
        const glm::dvec3 centre = to_world_ * glm::dvec3(0.0, 0.0, -1.0);
        u_shift_ = std::atan2(centre.x, -centre.z) / (2.0 * std::numbers::pi);
    }

    int width() const noexcept { return width_; }
    int height() const noexcept { return height_; }
    double solid_angle(int j) const noexcept { return solid_angle_[j]; }
    double sin_theta(int j) const noexcept { return sin_theta_[j]; }
    const glm::dmat3& to_world() const noexcept { return to_world_; }
    /// World u of a layout u: u_world = u + u_shift (mod 1), DESIGN.md's lat-long convention.
    double u_shift() const noexcept { return u_shift_; }

    /// Direction through the centre of pixel (i, j), layout frame.
    glm::dvec3 direction(int i, int j) const noexcept {
        return {sin_theta_[j] * column_x_[i], cos_theta_[j], sin_theta_[j] * column_z_[i]};
    }
    /// Adds the radiance moments of pixels [x0, x1) of row j (RGB floats, 3 a pixel) to `sum`,
    /// in the layout frame. Five column sums a channel give every moment of the row segment.
    void add_row_moments(const float* row, int j, int x0, int x1, RadianceMoments& sum) const noexcept {
        double s1[3] = {}, sx[3] = {}, sz[3] = {}, sxx[3] = {}, sxz[3] = {};
        for (int i = x0; i < x1; ++i) {
            const float* p = row + 3 * std::size_t(i);
            const double x = column_x_[i], z = column_z_[i], xx = column_xx_[i], xz = column_xz_[i];
            for (int c = 0; c < 3; ++c) {
                const double l = p[c];
                s1[c] += l;
                sx[c] += x * l;
                sz[c] += z * l;
                sxx[c] += xx * l;
                sxz[c] += xz * l;
            }
        }
        const double s = sin_theta_[j], co = cos_theta_[j], dw = solid_angle_[j];
        for (int c = 0; c < 3; ++c) {
            // z² = 1 - x² on the equator, so Σ L z_i² = s1 - sxx.
            sum.m0[c] += dw * s1[c];
            sum.m1[0][c] += dw * s * sx[c];
            sum.m1[1][c] += dw * co * s1[c];
            sum.m1[2][c] += dw * s * sz[c];
            sum.m2[0][c] += dw * s * s * sxx[c];
            sum.m2[1][c] += dw * co * co * s1[c];
            sum.m2[2][c] += dw * s * s * (s1[c] - sxx[c]);
            sum.m2[3][c] += dw * s * co * sx[c];
            sum.m2[4][c] += dw * s * co * sz[c];
            sum.m2[5][c] += dw * s * s * sxz[c];
        }
    }

private:
    int width_, height_;
    glm::dmat3 to_world_;
    double u_shift_ = 0.0;
    std::vector<double> column_x_, column_z_, column_xx_, column_xz_;
    std::vector<double> sin_theta_, cos_theta_, solid_angle_;
};

}  // namespace ibl::detail
