#pragma once
// Internal: the separable geometry of a lat-long probe, for passes that visit every pixel.
#include <algorithm>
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
        x_.resize(width_), z_.resize(width_), xx_.resize(width_), xz_.resize(width_);
        for (int i = 0; i < width_; ++i) {
            const glm::dvec3 d = *m.direction({i + 0.5, 0.5 * height_});
            column_x_[i] = d.x, column_z_[i] = d.z;
            x_[i] = float(d.x), z_[i] = float(d.z), xx_[i] = float(d.x * d.x), xz_[i] = float(d.x * d.z);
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
    /// They run in independent float lanes, which the compiler vectorises (a single running sum
    /// would be a serial chain it may not reorder), flushed to double every `block` pixels so
    /// that rounding stays near 1e-6 relative however long the row.
    void add_row_moments(const float* row, int j, int x0, int x1, RadianceMoments& sum) const noexcept {
        constexpr int lanes = 8, block = 256;
        double s[5][3] = {};  // Σ L, Σ L x, Σ L z, Σ L x², Σ L x z
        for (int b0 = x0; b0 < x1; b0 += block) {
            const int b1 = std::min(x1, b0 + block);
            float acc[5][3][lanes] = {};
            int i = b0;
            for (; i + lanes <= b1; i += lanes)
                for (int l = 0; l < lanes; ++l) {
                    const float* p = row + 3 * std::size_t(i + l);
                    const float x = x_[i + l], z = z_[i + l], xx = xx_[i + l], xz = xz_[i + l];
                    for (int c = 0; c < 3; ++c) {
                        acc[0][c][l] += p[c];
                        acc[1][c][l] += x * p[c];
                        acc[2][c][l] += z * p[c];
                        acc[3][c][l] += xx * p[c];
                        acc[4][c][l] += xz * p[c];
                    }
                }
            for (; i < b1; ++i) {
                const float* p = row + 3 * std::size_t(i);
                for (int c = 0; c < 3; ++c) {
                    acc[0][c][0] += p[c];
                    acc[1][c][0] += x_[i] * p[c];
                    acc[2][c][0] += z_[i] * p[c];
                    acc[3][c][0] += xx_[i] * p[c];
                    acc[4][c][0] += xz_[i] * p[c];
                }
            }
            for (int k = 0; k < 5; ++k)
                for (int c = 0; c < 3; ++c)
                    for (int l = 0; l < lanes; ++l) s[k][c] += acc[k][c][l];
        }
        const double st = sin_theta_[j], ct = cos_theta_[j], dw = solid_angle_[j];
        for (int c = 0; c < 3; ++c) {
            const double s1 = s[0][c], sx = s[1][c], sz = s[2][c], sxx = s[3][c], sxz = s[4][c];
            // z² = 1 - x² on the equator, so Σ L z_i² = Σ L - Σ L x_i².
            sum.m0[c] += dw * s1;
            sum.m1[0][c] += dw * st * sx;
            sum.m1[1][c] += dw * ct * s1;
            sum.m1[2][c] += dw * st * sz;
            sum.m2[0][c] += dw * st * st * sxx;
            sum.m2[1][c] += dw * ct * ct * s1;
            sum.m2[2][c] += dw * st * st * (s1 - sxx);
            sum.m2[3][c] += dw * st * ct * sx;
            sum.m2[4][c] += dw * st * ct * sz;
            sum.m2[5][c] += dw * st * st * sxz;
        }
    }

private:
    int width_, height_;
    glm::dmat3 to_world_;
    double u_shift_ = 0.0;
    std::vector<double> column_x_, column_z_;
    std::vector<float> x_, z_, xx_, xz_;  // the same, for the vectorised sums
    std::vector<double> sin_theta_, cos_theta_, solid_angle_;
};

}  // namespace ibl::detail
