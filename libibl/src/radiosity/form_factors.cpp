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

constexpr int max_split = max_visibility_split;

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

std::uint32_t visibility_mask(std::uint32_t excluded_groups) noexcept {
    return excluded_groups | (1u << unsigned(SurfaceGroup::Hemisphere));
}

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

ShooterTriangle shooter_of(const PatchTreeNode& node, bool emits) {
    // At least one visibility sample at each patch of an emitter, so that a lamp's penumbra is as
    // fine as when its patches shoot one by one, and one for every 2 × 2 patches of a reflector:
    // floors, walls and objects send dimmer light, and rays are most of a solve's time.
    const int along = int(std::lround(std::sqrt(double(node.patch_count))));
    return {{node.corners[0], node.corners[1], node.corners[2]},
            node.normal,
            (node.corners[0] + node.corners[1] + node.corners[2]) / 3.0,
            node.area,
            {node.first_patch, node.first_patch + node.patch_count},
            emits ? along : (along + 1) / 2};
}

double unoccluded_form_factor(const dvec3& x, const dvec3& n, const ShooterTriangle& s) {
    // A one-sided shooter sends nothing behind its plane.
    if (glm::dot(s.normal, x - s.centroid) <= 0.0) return 0.0;
    return point_polygon_form_factor(x, n, s.corners, 3);
}

int visibility_split(const glm::dvec3& x, const ShooterTriangle& s) {
    // More samples where the shooter is large for its distance: that is where a partial shadow
    // changes across it (Wallace et al. 1989 split the source by the same test); never fewer than
    // the shooter asks for.
    const double longest = std::max({glm::distance(s.corners[0], s.corners[1]), glm::distance(s.corners[1], s.corners[2]),
                                     glm::distance(s.corners[2], s.corners[0])});
    const double distance = glm::distance(x, s.centroid);
    return std::clamp(std::max(int(std::ceil(2.0 * longest / distance)), s.min_split), 1, max_split);
}

double visible_share(const FormFactorScene& scene, const dvec3& x, const dvec3& n, IndexRange self, const ShooterTriangle& s,
                     int split) {
    const double sample_area = s.area / double(split * split);
    double weight = 0.0, visible = 0.0;
    for (const dvec3& b : sample_tables().weights[split]) {
        const dvec3 y = b.x * s.corners[0] + b.y * s.corners[1] + b.z * s.corners[2];
        const dvec3 d = y - x;
        const double r2 = glm::dot(d, d);
        const double cos_x = glm::dot(n, d), cos_y = -glm::dot(s.normal, d);
        if (cos_x <= 0.0 || cos_y <= 0.0) continue;
        const double w = cos_x * cos_y / r2 * sample_area / (std::numbers::pi * r2 + sample_area);
        weight += w;
        if (!scene.bvh.occluded(x, y, self, s.patches, scene.excluded_groups, scene.margin)) visible += w;
    }
    if (weight > 0.0) return visible / weight;
    // Every sample lies behind x's plane though a sliver of the shooter is in front: one ray to
    // the shooter's centroid decides.
    return scene.bvh.occluded(x, s.centroid, self, s.patches, scene.excluded_groups, scene.margin) ? 0.0 : 1.0;
}

double visible_share(const FormFactorScene& scene, std::uint32_t receiver, const ShooterTriangle& s, int split) {
    const RadiosityPatch& r = scene.mesh.patches[receiver];
    return visible_share(scene, r.centroid, r.normal, {receiver, receiver + 1}, s, split);
}

bool shaft_occupied(const FormFactorScene& scene, const PatchTreeNode& node, const ShooterTriangle& shooter) {
    // The corners moved `fraction` of the way to the triangle's centroid.
    auto shrink = [](const dvec3* corners, double fraction, dvec3 (&out)[3]) {
        const dvec3 centroid = (corners[0] + corners[1] + corners[2]) / 3.0;
        for (int k = 0; k < 3; ++k) out[k] = corners[k] + (centroid - corners[k]) * fraction;
    };
    dvec3 receiver[3], source[3];
    shrink(node.corners, 1.0 / std::sqrt(double(node.patch_count)), receiver);
    shrink(shooter.corners, 1.0 / max_visibility_split, source);
    return scene.bvh.shaft_occupied(receiver, node.normal, source, shooter.normal,
                                    {node.first_patch, node.first_patch + node.patch_count}, shooter.patches,
                                    scene.excluded_groups, scene.margin);
}

Facing facing(const PatchTreeNode& node, const ShooterTriangle& shooter) {
    bool node_ahead = true, node_behind = true, shooter_ahead = true, shooter_behind = true;
    for (int k = 0; k < 3; ++k) {
        const double d = glm::dot(shooter.normal, node.corners[k] - shooter.centroid);
        const double e = glm::dot(node.normal, shooter.corners[k] - node.corners[0]);
        node_ahead &= d > 0.0, node_behind &= d <= 0.0;
        shooter_ahead &= e > 0.0, shooter_behind &= e <= 0.0;
    }
    if (node_behind || shooter_behind) return Facing::Away;
    return node_ahead && shooter_ahead ? Facing::Ahead : Facing::Partly;
}

double CornerFactors::departure() const noexcept {
    return at_centroid > 0.0 ? std::abs(at_centroid - mean()) / at_centroid : (mean() > 0.0 ? 1.0 : 0.0);
}

CornerFactors corner_form_factors(const PatchTreeNode& node, const ShooterTriangle& shooter) {
    CornerFactors f;
    for (int k = 0; k < 3; ++k) f.at_corner[k] = point_polygon_form_factor(node.corners[k], node.normal, shooter.corners, 3);
    const dvec3 centroid = (node.corners[0] + node.corners[1] + node.corners[2]) / 3.0;
    f.at_centroid = point_polygon_form_factor(centroid, node.normal, shooter.corners, 3);
    return f;
}

double form_factor(const FormFactorScene& scene, std::uint32_t receiver, const ShooterTriangle& s) {
    if (s.patches.contains(receiver)) return 0.0;
    const RadiosityPatch& r = scene.mesh.patches[receiver];
    const double f = unoccluded_form_factor(r.centroid, r.normal, s);
    if (f <= 0.0) return 0.0;
    return f * visible_share(scene, receiver, s, visibility_split(r.centroid, s));
}

double patch_form_factor(const FormFactorScene& scene, std::uint32_t receiver, std::uint32_t shooter) {
    const RadiosityPatch& s = scene.mesh.patches[shooter];
    const auto& v = scene.mesh.vertices;
    return form_factor(scene, receiver,
                       {{v[s.vertices[0]], v[s.vertices[1]], v[s.vertices[2]]}, s.normal, s.centroid, s.area,
                        {shooter, shooter + 1}, 1});
}

}  // namespace ibl::detail
