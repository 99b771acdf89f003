// Form factors for progressive radiosity.
//
// The unoccluded part is exact: by Nusselt's analogue F(dA_x → A) = (1/π) ∫_A cos θ_x dω, and for a
// polygon Stokes' theorem turns that integral into a sum over its edges (Lambert 1760; Baum,
// Rushmeier & Winget 1989, "Improving Radiosity Solutions Through the Use of Analytically
// Determined Form-Factors", SIGGRAPH '89):
//     F = (1 / 2π) Σ_k β_k  n · (R_k × R_{k+1}) / |R_k × R_{k+1}|,
// R_k the vectors from x to the corners, β_k the angle between R_k and R_{k+1}.
// Visibility is estimated as in Wallace, Elmquist & Haines 1989 ("A Ray Tracing Algorithm for
// Progressive Radiosity", SIGGRAPH '89): rays from the receiver's point to sample points on the
// shooter, each sample standing for a disc of area ΔA = A / samples whose factor is
//     ΔF_k = cos θ_x cos θ_k ΔA / (π r_k² + ΔA),
// and the visible share is Σ ΔF_k v_k / Σ ΔF_k. Taking only the share from the samples keeps the
// estimator exact where nothing occludes: an empty enclosure's factors sum to 1 to rounding.
#include "form_factors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>

namespace ibl::detail {

namespace {

using glm::dvec3;

constexpr int max_split = 6;

/// Barycentric centroids of the m² sub-triangles of a triangle split m times along each edge.
struct SampleTables {
    std::array<std::vector<dvec3>, max_split + 1> weights;
    SampleTables() {
        for (int m = 1; m <= max_split; ++m)
            for (int j = 0; j < m; ++j)
                for (int i = 0; i + j < m; ++i) {
                    weights[m].push_back(dvec3(m - i - j - 2.0 / 3.0, i + 1.0 / 3.0, j + 1.0 / 3.0) / double(m));
                    if (i + j + 1 < m)
                        weights[m].push_back(dvec3(m - i - j - 4.0 / 3.0, i + 2.0 / 3.0, j + 2.0 / 3.0) / double(m));
                }
    }
};

const SampleTables& sample_tables() {
    static const SampleTables tables;
    return tables;
}

}  // namespace

double point_polygon_form_factor(const dvec3& x, const dvec3& n, const dvec3* corners, int count) {
    // Clip to the half-space in front of x (Sutherland & Hodgman 1974, one plane): a triangle
    // becomes at most a quadrilateral.
    dvec3 clipped[4];
    int m = 0;
    for (int k = 0; k < count; ++k) {
        const dvec3& p = corners[k];
        const dvec3& q = corners[(k + 1) % count];
        const double sp = glm::dot(n, p - x), sq = glm::dot(n, q - x);
        if (sp >= 0.0) clipped[m++] = p;
        if ((sp >= 0.0) != (sq >= 0.0)) clipped[m++] = p + (q - p) * (sp / (sp - sq));
    }
    if (m < 3) return 0.0;
    double sum = 0.0;
    for (int k = 0; k < m; ++k) {
        const dvec3 r0 = clipped[k] - x, r1 = clipped[(k + 1) % m] - x;
        const dvec3 c = glm::cross(r0, r1);
        const double s = glm::length(c);
        if (!(s > 0.0)) continue;  // An edge pointing at x subtends nothing.
        const double beta = std::atan2(s, glm::dot(r0, r1));
        sum += beta * glm::dot(n, c) / s;
    }
    return std::abs(sum) / (2.0 * std::numbers::pi);
}

double patch_form_factor(const FormFactorScene& scene, std::uint32_t receiver, std::uint32_t shooter) {
    if (receiver == shooter) return 0.0;
    const RadiosityPatch& r = scene.mesh.patches[receiver];
    const RadiosityPatch& s = scene.mesh.patches[shooter];
    const dvec3& x = r.centroid;
    // A one-sided shooter sends nothing behind its plane.
    if (glm::dot(s.normal, x - s.centroid) <= 0.0) return 0.0;
    const dvec3 corners[3] = {scene.mesh.vertices[s.vertices[0]], scene.mesh.vertices[s.vertices[1]],
                              scene.mesh.vertices[s.vertices[2]]};
    const double f = point_polygon_form_factor(x, r.normal, corners, 3);
    if (f <= 0.0) return 0.0;

    // More samples where the shooter is large for its distance: that is where a partial shadow
    // changes across it (Wallace et al. 1989 split the source by the same test).
    const double longest = std::max({glm::distance(corners[0], corners[1]), glm::distance(corners[1], corners[2]),
                                     glm::distance(corners[2], corners[0])});
    const double distance = glm::distance(x, s.centroid);
    const int split = std::clamp(int(std::ceil(2.0 * longest / distance)), 1, max_split);
    const double sample_area = s.area / double(split * split);
    double weight = 0.0, visible = 0.0;
    for (const dvec3& b : sample_tables().weights[split]) {
        const dvec3 y = b.x * corners[0] + b.y * corners[1] + b.z * corners[2];
        const dvec3 d = y - x;
        const double r2 = glm::dot(d, d);
        const double cos_x = glm::dot(r.normal, d), cos_y = -glm::dot(s.normal, d);
        if (cos_x <= 0.0 || cos_y <= 0.0) continue;
        const double w = cos_x * cos_y / r2 * sample_area / (std::numbers::pi * r2 + sample_area);
        weight += w;
        if (!scene.bvh.occluded(x, y, receiver, shooter, scene.excluded_groups, scene.margin)) visible += w;
    }
    if (weight > 0.0) return f * visible / weight;
    // Every sample lies behind x's plane though a sliver of the shooter is in front: one ray to
    // the shooter's centroid decides.
    return scene.bvh.occluded(x, s.centroid, receiver, shooter, scene.excluded_groups, scene.margin) ? 0.0 : f;
}

}  // namespace ibl::detail
