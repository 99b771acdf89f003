// Adaptive subdivision of elements after the solve (Cohen, Greenberg, Immel & Brock 1986, "An
// Efficient Radiosity Approach for Realistic Image Synthesis", IEEE CG&A 6(3): elements are
// subdivided where the radiosity changes fast, and the new ones take their values from the
// converged radiosity of the shooting patches). Both solvers store light at fixed patches; the
// shadow of an object at its contact with the floor changes within a fraction of a patch, so a
// patch there reads the mean of a contact that is far darker at its core. Here such patches are
// quartered where the solved values change across them, and the irradiance at each new corner is
// gathered, E(x) = Σ_j B_j F(x → j) V(x, j), from every shooting patch j with the solved B (a
// final gather; the elements' own reflected light is already in the B of the coarse solve). The
// surfaces facing refined patches at close range (a part's underside over its contact shadow)
// then gather again from the refined elements, and the elements from them: a few Jacobi sweeps
// on the fine level, near where it differs from the coarse one.
#include "element_refinement.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include <glm/geometric.hpp>

#include "core/parallel_for.hpp"
#include "form_factors.hpp"
#include "ibl/color.hpp"
#include "radiosity_solve.hpp"

namespace ibl::detail {

namespace {

using glm::dvec3;

/// Irradiance below this share of the scene's mean counts as this much when changes across a
/// patch are weighed: a change in the dark that no picture shows refines nothing.
constexpr double dark_share = 0.01;

/// Rounds of gathering again at the patches facing refined ones, and at the refined corners after
/// them: each takes the light between the two one bounce further.
constexpr int regather_rounds = 2;

/// How far into its patch, as a share of the way to the centroid, a corner is gathered.
constexpr double inset = 0.01;

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
    if (a > b) std::swap(a, b);
    return (std::uint64_t(a) << 32) | b;
}

/// The refined elements as the gather sees them: a snapshot of their corners' irradiance, so
/// that the values being gathered anew are not read while they are written.
struct ElementLight {
    const RefinedElements* refined = nullptr;  ///< Null: the patches as the solver left them.
    const std::vector<dvec3>* positions = nullptr;         ///< Of the points refine_elements made.
    std::vector<dvec3> vertex_irradiance, irradiance;      ///< Copies of the values at the points.
};

/// Gathers what a point sees of the solved light, E(x) = Σ_j B_j F(x → j) V(x, j) over every
/// shooting patch that is not excluded: a shooting patch large for its distance from x is taken
/// quarter by quarter, each with its own mean B, and, given element light, a refined patch element
/// by element, each with B from its corners' irradiance. Given a `base` radiosity as well, it
/// gathers the difference from what the same gather without elements found with `base`, over the
/// shooting patches holding a `changed` patch only: a point gathered once can be brought up to
/// date by the light that changed, at a fraction of a whole gather.
struct GatherBase {
    const std::vector<dvec3>* radiosity = nullptr;
    const std::vector<char>* changed = nullptr;  ///< Per patch: is its light not the base's?
};

class Gatherer {
public:
    Gatherer(const RadiosityModelData& data, std::uint32_t excluded, const std::vector<dvec3>& radiosity,
             ElementLight elements, GatherBase base = {})
        : mesh_(data.mesh), scene_{data.mesh, data.bvh, visibility_mask(excluded), data.margin},
          elements_(std::move(elements)), delta_(base.radiosity != nullptr) {
        node_radiosity_ = node_means(radiosity);
        if (delta_) node_base_ = node_means(*base.radiosity);
        std::vector<std::uint32_t> changed_before(mesh_.patches.size() + 1, 0);
        if (delta_)
            for (std::size_t i = 0; i < mesh_.patches.size(); ++i) changed_before[i + 1] = changed_before[i] + (*base.changed)[i];
        for (std::uint32_t root : mesh_.shooters) {
            const PatchTreeNode& node = mesh_.nodes[root];
            const RadiosityPatch& first = mesh_.patches[node.first_patch];
            if (excluded & (1u << unsigned(first.group))) continue;
            if (delta_ ? changed_before[node.first_patch + node.patch_count] == changed_before[node.first_patch]
                       : luminance(node_radiosity_[root]) <= 0.0)
                continue;
            roots_.push_back({root, luminance(first.emission) > 0.0});
        }
    }

    dvec3 operator()(const dvec3& x, const dvec3& n, std::uint32_t patch) const {
        dvec3 e(0.0);
        for (const Root& root : roots_) visit(root.node, root.emits, x, n, patch, e);
        return e;
    }

private:
    struct Root {
        std::uint32_t node;
        bool emits;
    };

    /// F(x → shooter) unoccluded: exact (the contour integral) where the shooter is near; beyond
    /// `far` times its longest edge the differential form cos θ_x cos θ_y A / (π r²), within a
    /// percent there and without the contour's arc tangents, which most shooters of a gather are.
    static double form_factor(const dvec3& x, const dvec3& n, const ShooterTriangle& s) {
        constexpr double far = 4.0;
        const dvec3 d = s.centroid - x;
        const double r2 = glm::dot(d, d);
        const double longest2 = std::max({glm::dot(s.corners[1] - s.corners[0], s.corners[1] - s.corners[0]),
                                          glm::dot(s.corners[2] - s.corners[1], s.corners[2] - s.corners[1]),
                                          glm::dot(s.corners[0] - s.corners[2], s.corners[0] - s.corners[2])});
        if (r2 < far * far * longest2) return unoccluded_form_factor(x, n, s);
        const double cos_x = glm::dot(n, d), cos_y = -glm::dot(s.normal, d);
        if (cos_x <= 0.0 || cos_y <= 0.0) return 0.0;
        return cos_x * cos_y * s.area / (std::numbers::pi * r2 * r2);
    }

    /// Each node's area-weighted mean of `radiosity` over its patches.
    std::vector<dvec3> node_means(const std::vector<dvec3>& radiosity) const {
        std::vector<dvec3> power_before(mesh_.patches.size() + 1, dvec3(0.0));  // Σ B A of the patches before
        for (std::size_t i = 0; i < mesh_.patches.size(); ++i)
            power_before[i + 1] = power_before[i] + radiosity[i] * mesh_.patches[i].area;
        std::vector<dvec3> means(mesh_.nodes.size());
        for (std::size_t k = 0; k < mesh_.nodes.size(); ++k) {
            const PatchTreeNode& node = mesh_.nodes[k];
            means[k] = (power_before[node.first_patch + node.patch_count] - power_before[node.first_patch]) / node.area;
        }
        return means;
    }

    void visit(std::uint32_t index, bool emits, const dvec3& x, const dvec3& n, std::uint32_t patch, dvec3& e) const {
        const PatchTreeNode& node = mesh_.nodes[index];
        const ShooterTriangle shooter = shooter_of(node, emits);
        if (shooter.patches.contains(patch)) return;  // x's own plane
        const double f = form_factor(x, n, shooter);
        if (f <= 0.0) return;
        const int split = visibility_split(x, shooter);
        if (!node.leaf() && split >= 2) {
            for (std::uint32_t c = 0; c < 4; ++c) visit(node.first_child + c, emits, x, n, patch, e);
            return;
        }
        const RefinedElements* refined = elements_.refined;
        const bool by_elements =
            node.leaf() && split >= 2 && refined && refined->patch_element[node.first_patch] != RefinedElements::none;
        if (by_elements) visit_element(refined->patch_element[node.first_patch], node.first_patch, x, n, patch, e);
        const dvec3 light = (by_elements ? dvec3(0.0) : node_radiosity_[index]) - (delta_ ? node_base_[index] : dvec3(0.0));
        if (light == dvec3(0.0)) return;
        e += light * (f * visible_share(scene_, x, n, {patch, patch + 1}, shooter, split));
    }

    void visit_element(std::uint32_t index, std::uint32_t source, const dvec3& x, const dvec3& n, std::uint32_t patch,
                       dvec3& e) const {
        const RefinedElements& refined = *elements_.refined;
        const RefinedElements::Element& element = refined.elements[index];
        const RadiosityPatch& p = mesh_.patches[source];
        ShooterTriangle shooter{{}, p.normal, dvec3(0.0), 0.0, {source, source + 1}, 1};
        dvec3 irradiance(0.0);
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t c = element.corner[k];
            const bool vertex = c < refined.vertex_count;
            shooter.corners[k] = vertex ? mesh_.vertices[c] : (*elements_.positions)[c - refined.vertex_count];
            irradiance += vertex ? elements_.vertex_irradiance[c] : elements_.irradiance[c - refined.vertex_count];
        }
        shooter.centroid = (shooter.corners[0] + shooter.corners[1] + shooter.corners[2]) / 3.0;
        shooter.area = 0.5 * glm::length(glm::cross(shooter.corners[1] - shooter.corners[0], shooter.corners[2] - shooter.corners[0]));
        const double f = form_factor(x, n, shooter);
        if (f <= 0.0) return;
        const int split = visibility_split(x, shooter);
        if (element.first_child != RefinedElements::none && split >= 2) {
            for (std::uint32_t c = 0; c < 4; ++c) visit_element(element.first_child + c, source, x, n, patch, e);
            return;
        }
        e += (p.emission + p.albedo * irradiance / 3.0) * (f * visible_share(scene_, x, n, {patch, patch + 1}, shooter, split));
    }

    const PatchMesh& mesh_;
    FormFactorScene scene_;
    ElementLight elements_;
    bool delta_;
    std::vector<dvec3> node_radiosity_, node_base_;
    std::vector<Root> roots_;
};

/// Does `value` depart from `linear`, the linear interpolation of its neighbours' values there,
/// by more than `tolerance` of it (values in the dark counting as `dark`)? Where light changes
/// linearly (a curved surface turning from the light, a wide soft gradient) the elements'
/// interpolation is already right; where it does not (a contact, a shadow's edge) it is not.
bool departs(const dvec3& value, const dvec3& linear, double tolerance, double dark) {
    const double l = luminance(linear);
    return std::abs(luminance(value) - l) > tolerance * std::max(l, dark);
}

}  // namespace

dvec3 RefinedElements::irradiance_at(std::uint32_t patch, dvec3 w, const std::vector<dvec3>& vertex_irradiance) const {
    const Element* e = &elements[patch_element[patch]];
    while (e->first_child != none) {
        // The quarter holding w, and w in its corners (element_refinement.hpp's order).
        int quarter = 3;
        for (int k = 0; k < 3; ++k)
            if (w[k] >= 0.5) quarter = k;
        if (quarter == 3) {
            w = dvec3(1.0) - 2.0 * w;
        } else {
            w *= 2.0;
            w[quarter] -= 1.0;
        }
        e = &elements[e->first_child + std::uint32_t(quarter)];
    }
    dvec3 sum(0.0);
    for (int k = 0; k < 3; ++k) {
        const std::uint32_t p = e->corner[k];
        sum += w[k] * (p < vertex_count ? vertex_irradiance[p] : irradiance[p - vertex_count]);
    }
    return sum;
}

RefinedElements refine_elements(const RadiosityModelData& data, const RadiositySolveOptions& options,
                                std::vector<dvec3>& radiosity, std::vector<dvec3>& irradiance,
                                std::vector<dvec3>& vertex_irradiance, std::vector<dvec3>& vertex_radiosity,
                                const std::function<void(double)>& progress) {
    const PatchMesh& mesh = data.mesh;
    const std::vector<RadiosityPatch>& patches = mesh.patches;
    const std::uint32_t excluded = group_mask(options.exclude);
    RefinedElements refined;
    refined.vertex_count = std::uint32_t(mesh.vertices.size());
    if (options.refine_levels < 1) return refined;

    auto receives = [&](const RadiosityPatch& p) {
        return !(excluded & (1u << unsigned(p.group))) && p.group != SurfaceGroup::Hemisphere &&
               data.surfaces[p.surface].subdivide;
    };
    double lit = 0.0, area = 0.0;
    for (std::size_t i = 0; i < patches.size(); ++i)
        if (receives(patches[i])) lit += luminance(irradiance[i]) * patches[i].area, area += patches[i].area;
    if (!(lit > 0.0)) return refined;
    const double dark = dark_share * lit / area;
    const double tolerance = options.refine_tolerance;

    std::vector<std::uint32_t> element_patch, to_split;
    refined.patch_element.assign(patches.size(), RefinedElements::none);
    for (std::uint32_t i = 0; i < patches.size(); ++i) {
        const RadiosityPatch& p = patches[i];
        // The solver's value is the patch's mean, at its centroid.
        if (!receives(p) ||
            !departs(irradiance[i],
                     (vertex_irradiance[p.vertices[0]] + vertex_irradiance[p.vertices[1]] + vertex_irradiance[p.vertices[2]]) /
                         3.0,
                     tolerance, dark))
            continue;
        refined.patch_element[i] = std::uint32_t(refined.elements.size());
        to_split.push_back(std::uint32_t(refined.elements.size()));
        refined.elements.push_back({{p.vertices[0], p.vertices[1], p.vertices[2]}});
        element_patch.push_back(i);
    }
    refined.refined_patches = to_split.size();
    if (to_split.empty()) {
        refined.patch_element.clear();
        return refined;
    }

    // A point to gather: which, where, on which patch.
    struct Point {
        std::uint32_t point;
        dvec3 x;
        std::uint32_t patch;
    };
    std::vector<dvec3> positions;  // of the points made here
    auto position = [&](std::uint32_t p) {
        return p < refined.vertex_count ? mesh.vertices[p] : positions[p - refined.vertex_count];
    };
    auto value = [&](std::uint32_t p) -> dvec3& {
        return p < refined.vertex_count ? vertex_irradiance[p] : refined.irradiance[p - refined.vertex_count];
    };
    // Progress by batches of gathers: one for the patches' corners, one a level, two a round (the
    // caller sends the end itself).
    const int batches = 1 + options.refine_levels + 2 * regather_rounds;
    int batches_done = 0;
    auto batch_done = [&] {
        if (progress) progress(double(++batches_done) / (batches + 1));
    };
    // Corners are gathered a hundredth of the way into their patch: a corner on the line where a
    // box meets the floor lies in the floor's plane, which then subtends nothing from it, though
    // it fills a quarter of the view of every point just above. `added`, when given, holds a value
    // for each point that the gather adds to.
    auto gather_points = [&](const Gatherer& gather, const std::vector<Point>& points,
                             const std::vector<dvec3>* added = nullptr) {
        parallel_for(
            std::int64_t(points.size()),
            [&](std::int64_t begin, std::int64_t end) {
                for (std::int64_t k = begin; k < end; ++k) {
                    const RadiosityPatch& p = patches[points[k].patch];
                    value(points[k].point) = (added ? (*added)[k] : dvec3(0.0)) +
                                             gather(points[k].x + inset * (p.centroid - points[k].x), p.normal, points[k].patch);
                }
            },
            8);
        batch_done();
    };
    std::vector<Point> points, level_points;  // all of them; those of one level

    // 1. The refined patches' own corners (exact values there, which their neighbours share), then
    // level by level the quarters' corners, from the solver's radiosity.
    const Gatherer from_solve(data, excluded, radiosity, {});
    std::unordered_set<std::uint32_t> seen;
    for (std::uint32_t e : to_split)
        for (std::uint32_t v : refined.elements[e].corner)
            if (seen.insert(v).second) level_points.push_back({v, mesh.vertices[v], element_patch[e]});
    const std::size_t corner_points = level_points.size();
    gather_points(from_solve, level_points);
    points = level_points;
    std::unordered_map<std::uint64_t, std::uint32_t> midpoint;  // of an edge, by its ends
    for (int level = 1; level <= options.refine_levels && !to_split.empty(); ++level) {
        level_points.clear();
        for (std::uint32_t e : to_split)
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t a = refined.elements[e].corner[k], b = refined.elements[e].corner[(k + 1) % 3];
                const auto [it, made] =
                    midpoint.try_emplace(edge_key(a, b), refined.vertex_count + std::uint32_t(positions.size()));
                if (!made) continue;
                positions.push_back(0.5 * (position(a) + position(b)));
                refined.irradiance.emplace_back(0.0);
                level_points.push_back({it->second, positions.back(), element_patch[e]});
            }
        gather_points(from_solve, level_points);
        points.insert(points.end(), level_points.begin(), level_points.end());
        std::vector<std::uint32_t> next;
        for (std::uint32_t e : to_split) {
            const auto [c0, c1, c2] = refined.elements[e].corner;
            const std::uint32_t m01 = midpoint.at(edge_key(c0, c1)), m12 = midpoint.at(edge_key(c1, c2)),
                                m20 = midpoint.at(edge_key(c2, c0));
            // A quarter is split again where a midpoint on its edges departs from the line between
            // the ends of the parent's edge it halves.
            const bool bent[3] = {departs(value(m01), 0.5 * (value(c0) + value(c1)), tolerance, dark),
                                  departs(value(m12), 0.5 * (value(c1) + value(c2)), tolerance, dark),
                                  departs(value(m20), 0.5 * (value(c2) + value(c0)), tolerance, dark)};
            const bool split_quarter[4] = {bent[0] || bent[2], bent[0] || bent[1], bent[1] || bent[2],
                                           bent[0] || bent[1] || bent[2]};
            const auto first = std::uint32_t(refined.elements.size());
            refined.elements[e].first_child = first;
            int q = 0;
            for (const auto& corners : {std::array{c0, m01, m20}, std::array{m01, c1, m12}, std::array{m20, m12, c2},
                                        std::array{m12, m20, m01}}) {
                if (level < options.refine_levels && split_quarter[q++])
                    next.push_back(std::uint32_t(refined.elements.size()));
                refined.elements.push_back({{corners[0], corners[1], corners[2]}});
                element_patch.push_back(element_patch[e]);
            }
        }
        to_split = std::move(next);
    }

    std::vector<dvec3> first_gather(points.size());  // each point's value before the seams are closed
    for (std::size_t k = 0; k < points.size(); ++k) first_gather[k] = value(points[k].point);

    // No seams: a midpoint on an edge that the element across leaves whole (an unrefined patch, a
    // coarser leaf) takes the mean of the edge's ends, and so do the midpoints of its halves.
    std::unordered_set<std::uint64_t> whole_edges;
    for (std::size_t i = 0; i < patches.size(); ++i)
        if (receives(patches[i]) && refined.patch_element[i] == RefinedElements::none)
            for (int k = 0; k < 3; ++k) whole_edges.insert(edge_key(patches[i].vertices[k], patches[i].vertices[(k + 1) % 3]));
    for (const RefinedElements::Element& e : refined.elements)
        if (e.first_child == RefinedElements::none)
            for (int k = 0; k < 3; ++k) whole_edges.insert(edge_key(e.corner[k], e.corner[(k + 1) % 3]));
    auto close_seams = [&] {
        std::unordered_set<std::uint64_t> whole = whole_edges;
        for (const RefinedElements::Element& e : refined.elements) {  // coarse to fine: parents first
            if (e.first_child == RefinedElements::none) continue;
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t a = e.corner[k], b = e.corner[(k + 1) % 3];
                if (!whole.count(edge_key(a, b))) continue;
                const std::uint32_t m = midpoint.at(edge_key(a, b));
                value(m) = 0.5 * (value(a) + value(b));
                whole.insert(edge_key(a, m)), whole.insert(edge_key(m, b));
            }
        }
    };
    close_seams();
    auto corner_radiosity = [&] {
        for (std::size_t k = 0; k < corner_points; ++k) {
            const RadiosityPatch& p = patches[points[k].patch];
            vertex_radiosity[points[k].point] = p.emission + p.albedo * vertex_irradiance[points[k].point];
        }
    };
    corner_radiosity();

    // 2. What the refined elements change for the surfaces facing them at close range: the
    // underside of a part resting on the floor gets the floor's light from one shooting patch's
    // mean in the solve, the lit floor's with the shadowed. Patches of other surfaces within two
    // patch sizes of a refined patch and facing it gather again at their centroid, from the refined elements
    // where those are near, and then every refined corner gathers again from their new radiosity.
    std::vector<std::uint32_t> near;
    {
        const double reach = 2.0 * data.patch_size;
        std::vector<std::uint32_t> refined_patches;
        for (std::uint32_t i = 0; i < patches.size(); ++i)
            if (refined.patch_element[i] != RefinedElements::none) refined_patches.push_back(i);
        for (std::uint32_t i = 0; i < patches.size(); ++i) {
            if (!receives(patches[i]) || refined.patch_element[i] != RefinedElements::none) continue;
            const RadiosityPatch& p = patches[i];
            for (std::uint32_t r : refined_patches) {
                const dvec3 d = patches[r].centroid - p.centroid;  // facing each other, near
                if (patches[r].surface != p.surface && glm::dot(d, d) < reach * reach && glm::dot(p.normal, d) > 0.0 &&
                    glm::dot(patches[r].normal, d) < 0.0) {
                    near.push_back(i);
                    break;
                }
            }
        }
    }
    if (near.empty()) return refined;
    auto element_light = [&] { return ElementLight{&refined, &positions, vertex_irradiance, refined.irradiance}; };
    // Their vertices' means follow them, except where a refined patch's corner holds its gathered value.
    std::vector<char> remean(vertex_irradiance.size(), 0);
    for (std::uint32_t i : near)
        for (std::uint32_t v : patches[i].vertices) remean[v] = 1;
    for (std::size_t k = 0; k < corner_points; ++k) remean[points[k].point] = 0;
    const std::vector<dvec3> solved_radiosity = radiosity;
    std::vector<char> changed(patches.size(), 0);
    for (std::uint32_t i : near) changed[i] = 1;
    for (std::size_t i = 0; i < patches.size(); ++i)
        if (refined.patch_element[i] != RefinedElements::none) changed[i] = 1;
    std::vector<dvec3> gathered(near.size());
    for (int round = 0; round < regather_rounds; ++round) {
        const Gatherer from_elements(data, excluded, radiosity, element_light());
        parallel_for(
            std::int64_t(near.size()),
            [&](std::int64_t begin, std::int64_t end) {
                for (std::int64_t k = begin; k < end; ++k) {
                    const RadiosityPatch& p = patches[near[k]];
                    gathered[k] = from_elements(p.centroid, p.normal, near[k]);
                }
            },
            8);
        batch_done();
        for (std::size_t k = 0; k < near.size(); ++k) {
            irradiance[near[k]] = gathered[k];
            radiosity[near[k]] = patches[near[k]].emission + patches[near[k]].albedo * gathered[k];
        }
        vertex_means(mesh, excluded, radiosity, irradiance, &remean, vertex_radiosity, vertex_irradiance);
        // The refined corners: their first gather and what changed since, the near patches' light
        // and the refined patches' own, now element by element.
        gather_points(Gatherer(data, excluded, radiosity, element_light(), {&solved_radiosity, &changed}), points,
                      &first_gather);
        close_seams();
    }
    corner_radiosity();
    return refined;
}

}  // namespace ibl::detail
