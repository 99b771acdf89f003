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

// Hot loops are compiled twice, for AVX2 and for baseline x86-64, and the loader picks one
// (GCC function multiversioning); the library itself is built for any x86-64.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define IBL_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define IBL_VECTOR_CLONES
#endif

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
        x3_.resize(3 * std::size_t(width_)), z3_.resize(x3_.size());
        xx3_.resize(x3_.size()), xz3_.resize(x3_.size());
        for (int i = 0; i < width_; ++i) {
            const glm::dvec3 d = *m.direction({i + 0.5, 0.5 * height_});
            column_x_[i] = d.x, column_z_[i] = d.z;
            for (std::size_t k = 3 * std::size_t(i); k < 3 * std::size_t(i) + 3; ++k)
                x3_[k] = float(d.x), z3_[k] = float(d.z), xx3_[k] = float(d.x * d.x), xz3_[k] = float(d.x * d.z);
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
    /// The row is read as a flat run of floats R G B R G B …: 8 pixels are 24 floats whose
    /// channels repeat in the same order every 8 pixels, so 24 independent float lanes (three
    /// 8-wide vectors) sum each of the five without pulling the channels apart, and the column
    /// factors are stored once per float for the same reason. A single running sum would be a
    /// serial chain the compiler may not reorder; the lanes are flushed to double every `block`
    /// pixels so that rounding stays near 1e-6 relative however long the row. Built for AVX2 as
    /// well as baseline x86-64 and picked at load time; without FMA contraction (ISO C++ mode)
    /// both give the same sums.
    IBL_VECTOR_CLONES void add_row_moments(const float* row, int j, int x0, int x1, RadianceMoments& sum) const noexcept {
        constexpr int group = 24, block = 256;  // floats per 8 pixels; pixels per flush
        double s[5][3] = {};  // Σ L, Σ L x, Σ L z, Σ L x², Σ L x z
        for (int b0 = x0; b0 < x1; b0 += block) {
            const int n = 3 * (std::min(x1, b0 + block) - b0);
            const float* v = row + 3 * std::size_t(b0);
            const float *x = x3_.data() + 3 * std::size_t(b0), *z = z3_.data() + 3 * std::size_t(b0);
            const float *xx = xx3_.data() + 3 * std::size_t(b0), *xz = xz3_.data() + 3 * std::size_t(b0);
            float acc[5][group] = {};  // lane l sums channel l % 3
            int k = 0;
            for (; k + group <= n; k += group)
                for (int l = 0; l < group; ++l) {
                    const float L = v[k + l];
                    acc[0][l] += L;
                    acc[1][l] += L * x[k + l];
                    acc[2][l] += L * z[k + l];
                    acc[3][l] += L * xx[k + l];
                    acc[4][l] += L * xz[k + l];
                }
            for (; k < n; ++k) {
                const float L = v[k];
                acc[0][k % 3] += L;
                acc[1][k % 3] += L * x[k];
                acc[2][k % 3] += L * z[k];
                acc[3][k % 3] += L * xx[k];
                acc[4][k % 3] += L * xz[k];
            }
            for (int m = 0; m < 5; ++m)
                for (int l = 0; l < group; ++l) s[m][l % 3] += acc[m][l];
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
    std::vector<float> x3_, z3_, xx3_, xz3_;  // the same (and x², x z), once per channel: 3 a column
    std::vector<double> sin_theta_, cos_theta_, solid_angle_;
};

}  // namespace ibl::detail
