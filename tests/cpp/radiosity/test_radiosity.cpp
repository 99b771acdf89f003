// Radiosity: the known answers. A closed furnace conserves energy (Σ B A = Φ / (1 - ρ)) and a
// uniformly emitting one is uniform (B = M / (1 - ρ)); form factors close to 1 over an enclosure
// and match Howell's catalogue; a box under a near lamp shadows the floor on its far side, and the
// floor round it agrees with an independent path tracer; a uniform distant probe gives the open
// floor irradiance πL; nothing in gives nothing out.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "ibl/color.hpp"
#include "ibl/error.hpp"
#include "ibl/irradiance.hpp"
#include "ibl/probe.hpp"
#include "ibl/radiosity.hpp"
#include "test_shapes.hpp"

namespace {

using glm::dvec3;
using ibl::RadiositySurface;
using ibl::SurfaceGroup;
using std::numbers::pi;

/// A grid of cells × cells squares from `origin` along u and v, each two triangles, front side
/// u × v.
RadiositySurface grid(const std::string& name, SurfaceGroup group, const dvec3& origin, const dvec3& u, const dvec3& v,
                      int cells, dvec3 albedo) {
    RadiositySurface s;
    s.name = name, s.group = group, s.albedo = albedo;
    for (int j = 0; j <= cells; ++j)
        for (int i = 0; i <= cells; ++i) s.positions.push_back(origin + u * (double(i) / cells) + v * (double(j) / cells));
    auto at = [&](int i, int j) { return std::uint32_t(j * (cells + 1) + i); };
    for (int j = 0; j < cells; ++j)
        for (int i = 0; i < cells; ++i) s.indices.insert(s.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1),
                                                                            at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    return s;
}

RadiositySurface quad(const std::string& name, SurfaceGroup group, const dvec3& origin, const dvec3& u, const dvec3& v,
                      dvec3 albedo) {
    return grid(name, group, origin, u, v, 1, albedo);
}

/// The six faces of an axis-aligned box, facing in (an enclosure) or out (an object).
std::vector<RadiositySurface> box(const std::string& name, SurfaceGroup group, const dvec3& lo, const dvec3& hi,
                                  bool inward, dvec3 albedo, int cells = 1) {
    const dvec3 s = hi - lo, x(s.x, 0, 0), y(0, s.y, 0), z(0, 0, s.z);
    // Each face as (origin, u, v) with u × v pointing out of the box.
    const std::vector<std::array<dvec3, 3>> faces = {
        {lo, x, z}, {lo + y, z, x},  // bottom (-y), top (+y)
        {lo, y, x}, {lo + z, x, y},  // back (-z), front (+z)
        {lo, z, y}, {lo + x, y, z},  // left (-x), right (+x)
    };
    std::vector<RadiositySurface> out;
    for (std::size_t f = 0; f < faces.size(); ++f) {
        const auto& [o, u, v] = faces[f];
        out.push_back(inward ? grid(name + std::to_string(f), group, o, v, u, cells, albedo)
                             : grid(name + std::to_string(f), group, o, u, v, cells, albedo));
    }
    return out;
}

double total_power_luminance(const ibl::RadiositySolution& solution) {
    double sum = 0.0;
    const auto& patches = solution.model().patches();
    for (std::size_t i = 0; i < patches.size(); ++i) sum += ibl::luminance(solution.radiosity()[i]) * patches[i].area;
    return sum;
}

// Howell's catalogue of configuration factors, C-14: rectangle 1 (w × l) to rectangle 2 (h × l),
// perpendicular, sharing the edge of length l. H = h / l, W = w / l.
double howell_perpendicular(double l, double w, double h) {
    const double W = w / l, H = h / l, W2 = W * W, H2 = H * H, R = std::sqrt(H2 + W2);
    const double log_term = std::log((1 + W2) * (1 + H2) / (1 + W2 + H2) *
                                     std::pow(W2 * (1 + W2 + H2) / ((1 + W2) * (W2 + H2)), W2) *
                                     std::pow(H2 * (1 + H2 + W2) / ((1 + H2) * (H2 + W2)), H2));
    return (W * std::atan(1 / W) + H * std::atan(1 / H) - R * std::atan(1 / R) + 0.25 * log_term) / (pi * W);
}

// Howell C-41: disc of radius r1 to a parallel coaxial disc of radius r2 at distance d.
double howell_coaxial_discs(double r1, double r2, double d) {
    const double R1 = r1 / d, R2 = r2 / d, X = 1 + (1 + R2 * R2) / (R1 * R1);
    return 0.5 * (X - std::sqrt(X * X - 4 * (R2 / R1) * (R2 / R1)));
}

/// A regular polygon of `sides` (a fan about its centre) with the area of the disc of radius r,
/// facing along `normal` (+y or -y) at height y.
RadiositySurface disc(const std::string& name, double r, double y, bool up, int sides) {
    RadiositySurface s;
    s.name = name, s.group = SurfaceGroup::Object, s.albedo = dvec3(0.5);
    const double a = 2 * pi / sides, R = r * std::sqrt(2 * pi / (sides * std::sin(a)));
    s.positions.push_back(dvec3(0, y, 0));
    for (int k = 0; k < sides; ++k) s.positions.push_back(dvec3(R * std::cos(k * a), y, -R * std::sin(k * a)));
    for (int k = 0; k < sides; ++k) {
        const std::uint32_t p = 1 + k, q = 1 + (k + 1) % sides;
        // (cos, 0, -sin) turning counter-clockwise seen from +y: centre, p, q faces up.
        if (up) s.indices.insert(s.indices.end(), {0u, p, q});
        else s.indices.insert(s.indices.end(), {0u, q, p});
    }
    return s;
}

/// Area-weighted mean over the patches of surface group A of the summed factors to group B.
double area_form_factor(const ibl::RadiosityModel& model, std::uint32_t from_surface, std::uint32_t to_surface) {
    const auto& patches = model.patches();
    double sum = 0.0, area = 0.0;
    for (std::size_t i = 0; i < patches.size(); ++i) {
        if (patches[i].surface != from_surface) continue;
        const std::vector<double> f = model.form_factors_from(i);
        double to = 0.0;
        for (std::size_t j = 0; j < patches.size(); ++j)
            if (patches[j].surface == to_surface) to += f[j];
        sum += to * patches[i].area;
        area += patches[i].area;
    }
    return sum / area;
}

// A 2 m closed room of albedo 0.5 with a 0.25 m square emitter in its ceiling (per-triangle E1).
std::vector<RadiositySurface> furnace(double albedo, double exitance) {
    auto room = box("room", SurfaceGroup::Floor, dvec3(-1, 0, -1), dvec3(1, 2, 1), true, dvec3(albedo), 4);
    // The ceiling is face 1 (top); its grid cell (1, 1) of the 4 x 4 emits.
    RadiositySurface& ceiling = room[1];
    ceiling.triangle_emission.assign(ceiling.indices.size() / 3, dvec3(0.0));
    const int cell = 1 * 4 + 1;
    ceiling.triangle_emission[2 * cell] = ceiling.triangle_emission[2 * cell + 1] = dvec3(exitance);
    return room;
}

}  // namespace

namespace ibl {
// gtest prints a parameter through this (found by argument-dependent lookup).
void PrintTo(RadiosityMethod method, std::ostream* out) {
    *out << (method == RadiosityMethod::Hierarchical ? "hierarchical" : "progressive refinement");
}
}  // namespace ibl

namespace {

/// The known answers hold for both solvers (docs/radiosity.md): each TEST_P runs with each.
class RadiositySolvers : public ::testing::TestWithParam<ibl::RadiosityMethod> {
protected:
    ibl::RadiositySolveOptions method_options() const {
        ibl::RadiositySolveOptions options;
        options.method = GetParam();
        return options;
    }
};

INSTANTIATE_TEST_SUITE_P(Methods, RadiositySolvers,
                         ::testing::Values(ibl::RadiosityMethod::ProgressiveRefinement, ibl::RadiosityMethod::Hierarchical),
                         [](const ::testing::TestParamInfo<ibl::RadiosityMethod>& info) {
                             return info.param == ibl::RadiosityMethod::Hierarchical ? std::string("Hierarchical")
                                                                                    : std::string("Progressive");
                         });

TEST_P(RadiositySolvers, FurnaceOneEmitterReachesTheGeometricSeries) {
    const double rho = 0.5, m = 10.0;
    const ibl::RadiosityModel model(furnace(rho, m), 0.5);
    ibl::RadiositySolveOptions options = method_options();
    std::vector<double> progress;
    options.progress = [&](double f) { progress.push_back(f); };
    const ibl::RadiositySolution s = model.solve(options);
    const double phi = m * 0.5 * 0.5;  // The emitting cell is 0.5 m square.
    ASSERT_TRUE(s.report().converged);
    EXPECT_NEAR(ibl::luminance(s.report().emitted_power), phi, 1e-9 * phi);
    // Each receiver's factors are exact and sum to 1, but what a shooter delivers, Σ_i A_i F_ij,
    // equals A_j only as far as the receivers' centroids integrate F_ij over their areas (the
    // midpoint rule; reciprocity holds for the exact factors only): 0.35% at 4 patches per
    // 0.5 m cell. The unshot power left adds at most ρ·1e-3. Hence 1% of Φ / (1 - ρ).
    const double analytic = phi / (1 - rho);
    EXPECT_NEAR(total_power_luminance(s), analytic, 0.01 * analytic);
    // Irradiance and radiosity agree: B = E1 + ρ E on every patch.
    for (std::size_t i = 0; i < s.radiosity().size(); ++i)
        EXPECT_NEAR(s.radiosity()[i].g, model.patches()[i].emission.g + rho * s.irradiance()[i].g, 1e-9);
    ASSERT_FALSE(progress.empty());
    EXPECT_EQ(progress.back(), 1.0);
    for (std::size_t k = 1; k < progress.size(); ++k) EXPECT_GE(progress[k], progress[k - 1]);
}

TEST_P(RadiositySolvers, FurnaceUniformEmissionGivesUniformRadiosity) {
    // Every patch emits M: the uniform B = M / (1 - ρ) satisfies B = M + ρ Σ F B exactly when the
    // factors sum to 1. The solve stops with at most a 1e-3 share of Φ unshot, and a patch's
    // deficit is at most of the order of the mean unshot exitance / (1 - ρ), 1e-3 · 2 of B: 0.5%
    // leaves room for its uneven spread.
    const double rho = 0.5, m = 1.0;
    auto room = box("room", SurfaceGroup::Floor, dvec3(-1, 0, -1), dvec3(1, 2, 1), true, dvec3(rho), 2);
    for (auto& s : room) s.emission = dvec3(m);
    const ibl::RadiosityModel model(room, 0.75);
    const ibl::RadiositySolution s = model.solve(method_options());
    const double expected = m / (1 - rho);
    for (std::size_t i = 0; i < s.radiosity().size(); ++i) EXPECT_NEAR(s.radiosity()[i].r, expected, 5e-3 * expected);
    // Read between patch centres, on the floor, through the vertex interpolation.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> in(-0.95, 0.95);
    for (int k = 0; k < 50; ++k) {
        const auto b = s.radiosity_at(dvec3(in(rng), 0.0, in(rng)), dvec3(0, 1, 0));
        ASSERT_TRUE(b.has_value());
        EXPECT_NEAR(b->g, expected, 5e-3 * expected);
    }
}

TEST(RadiosityFormFactor, EnclosureSumsToOne) {
    // Empty room: exact factors, the sum is 1 to rounding. With a block inside, visibility is
    // sampled; the occluded share is a partial-visibility estimate, so the sum is 1 within its
    // sampling error (2%).
    auto room = box("room", SurfaceGroup::Floor, dvec3(-1, 0, -1), dvec3(1, 2, 1), true, dvec3(0.5), 2);
    {
        const ibl::RadiosityModel model(room, 0.5);
        for (std::size_t i : {std::size_t(0), model.patches().size() / 2, model.patches().size() - 1}) {
            double sum = 0.0;
            for (double f : model.form_factors_from(i)) sum += f;
            EXPECT_NEAR(sum, 1.0, 1e-9) << "patch " << i;
        }
    }
    for (auto& s : box("block", SurfaceGroup::Object, dvec3(-0.3, 0.4, -0.3), dvec3(0.3, 1.0, 0.3), false, dvec3(0.5)))
        room.push_back(s);
    const ibl::RadiosityModel model(room, 0.25);
    double worst = 0.0;
    for (std::size_t i = 0; i < model.patches().size(); i += 37) {
        double sum = 0.0;
        for (double f : model.form_factors_from(i)) sum += f;
        worst = std::max(worst, std::abs(sum - 1.0));
    }
    EXPECT_LT(worst, 0.02);
    // Without the block (excluded), the sums are exact again.
    double sum = 0.0;
    for (double f : model.form_factors_from(0, {SurfaceGroup::Object})) sum += f;
    EXPECT_NEAR(sum, 1.0, 1e-9);
}

TEST(RadiosityFormFactor, PerpendicularRectanglesMatchHowell) {
    // Floor 1 m (along x, the shared edge) by 0.8 m, wall 1 m by 0.6 m, meeting at z = 0.
    const double l = 1.0, w = 0.8, h = 0.6;
    std::vector<RadiositySurface> s = {
        quad("floor", SurfaceGroup::Floor, dvec3(0, 0, 0), dvec3(0, 0, w), dvec3(l, 0, 0), dvec3(0.5)),
        quad("wall", SurfaceGroup::Object, dvec3(0, 0, 0), dvec3(l, 0, 0), dvec3(0, h, 0), dvec3(0.5)),
    };
    const ibl::RadiosityModel model(s, 0.08);
    const double analytic = howell_perpendicular(l, w, h);
    EXPECT_NEAR(area_form_factor(model, 0, 1), analytic, 0.02 * analytic);
    // Reciprocity: A1 F12 = A2 F21.
    EXPECT_NEAR(area_form_factor(model, 1, 0) * l * h, analytic * l * w, 0.02 * analytic * l * w);
}

TEST(RadiosityFormFactor, CoaxialDiscsMatchHowell) {
    const double r1 = 0.5, r2 = 0.3, d = 0.7;
    const ibl::RadiosityModel model({disc("lower", r1, 0.0, true, 24), disc("upper", r2, d, false, 24)}, 0.12);
    const double analytic = howell_coaxial_discs(r1, r2, d);
    EXPECT_NEAR(area_form_factor(model, 0, 1), analytic, 0.02 * analytic);
}

TEST(RadiosityBvh, TraceMatchesBruteForce) {
    // Random triangles kept whole; every ray's first hit from the BVH equals a linear search.
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> pos(-2.0, 2.0), small(-0.3, 0.3);
    RadiositySurface soup;
    soup.name = "soup", soup.subdivide = false;
    for (int t = 0; t < 600; ++t) {
        const dvec3 c(pos(rng), pos(rng), pos(rng));
        for (int k = 0; k < 3; ++k) {
            soup.indices.push_back(std::uint32_t(soup.positions.size()));
            soup.positions.push_back(c + dvec3(small(rng), small(rng), small(rng)));
        }
    }
    const ibl::RadiosityModel model({soup}, 1.0);
    const auto& patches = model.patches();
    const auto& v = model.vertices();
    int hits = 0;
    for (int r = 0; r < 2000; ++r) {
        const dvec3 o(pos(rng) * 2, pos(rng) * 2, pos(rng) * 2);
        const dvec3 d = glm::normalize(dvec3(pos(rng), pos(rng), pos(rng)));
        double best = std::numeric_limits<double>::infinity();
        std::size_t best_patch = 0;
        for (std::size_t i = 0; i < patches.size(); ++i) {
            const dvec3 a = v[patches[i].vertices[0]], e1 = v[patches[i].vertices[1]] - a, e2 = v[patches[i].vertices[2]] - a;
            const dvec3 p = glm::cross(d, e2);
            const double det = glm::dot(e1, p);
            if (std::abs(det) < 1e-14) continue;
            const dvec3 s = o - a, q = glm::cross(s, e1);
            const double u = glm::dot(s, p) / det, w = glm::dot(d, q) / det, t = glm::dot(e2, q) / det;
            if (u >= 0 && w >= 0 && u + w <= 1 && t > 0 && t < best) best = t, best_patch = i;
        }
        const auto hit = model.trace(o, d);
        ASSERT_EQ(hit.has_value(), std::isfinite(best)) << "ray " << r;
        if (!hit) continue;
        ++hits;
        EXPECT_NEAR(hit->distance, best, 1e-4) << "ray " << r;
        // A different patch at the same distance (a shared edge) is as good a first hit.
        if (hit->patch != best_patch) EXPECT_NEAR(hit->distance, best, 1e-5);
        const dvec3 at = o + d * hit->distance;
        const auto& p = patches[hit->patch];
        const dvec3 from_weights = hit->barycentric.x * v[p.vertices[0]] + hit->barycentric.y * v[p.vertices[1]] +
                                   hit->barycentric.z * v[p.vertices[2]];
        EXPECT_LT(glm::distance(at, from_weights), 1e-4);
    }
    EXPECT_GT(hits, 100);
}

TEST(RadiosityBvh, OccludedAndSourceTriangles) {
    std::vector<RadiositySurface> s =
        box("box", SurfaceGroup::Object, dvec3(-0.25, 0, -0.25), dvec3(0.25, 0.5, 0.25), false, dvec3(0.5), 3);
    s.push_back(quad("floor", SurfaceGroup::Floor, dvec3(-1.5, 0, -1.5), dvec3(0, 0, 3), dvec3(3, 0, 0), dvec3(0.5)));
    const ibl::RadiosityModel model(s, 0.07);
    // Through the box, beside it, and from the floor's surface to above it.
    EXPECT_TRUE(model.occluded(dvec3(-1, 0.25, 0), dvec3(1, 0.25, 0)));
    EXPECT_FALSE(model.occluded(dvec3(-1, 0.25, 0), dvec3(1, 0.25, 0), {SurfaceGroup::Object}));
    EXPECT_FALSE(model.occluded(dvec3(-1, 0.25, 0.5), dvec3(1, 0.25, 0.5)));
    EXPECT_FALSE(model.occluded(dvec3(1, 0, 1), dvec3(1, 2, 1)));
    // Every patch lies in the surface triangle it names.
    for (const ibl::RadiosityPatch& p : model.patches()) {
        const RadiositySurface& surface = s[p.surface];
        const dvec3 a = surface.positions[surface.indices[3 * p.triangle]];
        const dvec3 e1 = surface.positions[surface.indices[3 * p.triangle + 1]] - a;
        const dvec3 e2 = surface.positions[surface.indices[3 * p.triangle + 2]] - a;
        const dvec3 d = p.centroid - a, n = glm::cross(e1, e2);
        const double v = glm::dot(glm::cross(d, e2), n) / glm::dot(n, n), w = glm::dot(glm::cross(e1, d), n) / glm::dot(n, n);
        EXPECT_NEAR(glm::dot(d, n), 0.0, 1e-9);
        EXPECT_TRUE(v > 0 && w > 0 && v + w < 1) << "patch of " << surface.name << " triangle " << p.triangle;
    }
}

// Floor 3 m square (albedo 0.5), a 0.5 m box (object) at the centre, a 0.2 m lamp facing down at
// height 1.5 above x = -1.2.
std::vector<RadiositySurface> lamp_scene() {
    std::vector<RadiositySurface> s = {
        quad("floor", SurfaceGroup::Floor, dvec3(-1.5, 0, -1.5), dvec3(0, 0, 3), dvec3(3, 0, 0), dvec3(0.5)),
        quad("lamp", SurfaceGroup::LampLight, dvec3(-1.3, 1.5, -0.1), dvec3(0.2, 0, 0), dvec3(0, 0, 0.2), dvec3(0.0)),
    };
    s[1].emission = dvec3(100.0);
    for (auto& f : box("box", SurfaceGroup::Object, dvec3(-0.25, 0, -0.25), dvec3(0.25, 0.5, 0.25), false, dvec3(0.5)))
        s.push_back(f);
    return s;
}

TEST_P(RadiositySolvers, BoxShadowsTheFloorOnItsFarSide) {
    const ibl::RadiosityModel model(lamp_scene(), 0.1);
    const ibl::RadiositySolution with = model.solve(method_options());
    ibl::RadiositySolveOptions without_objects = method_options();
    without_objects.exclude = {SurfaceGroup::Object};
    const ibl::RadiositySolution without = model.solve(without_objects);
    EXPECT_TRUE(with.report().converged);
    EXPECT_LT(without.report().patches, with.report().patches);
    const dvec3 up(0, 1, 0);
    auto ratio = [&](double x, double z) {
        const auto a = with.radiosity_at(dvec3(x, 0, z), up), b = without.radiosity_at(dvec3(x, 0, z), up);
        EXPECT_TRUE(a && b) << x << ", " << z;
        return a && b ? a->g / b->g : -1.0;
    };
    // The lamp (-1.2, 1.5) over the box's far top edge (0.25, 0.5) reaches the floor at x ≈ 0.98:
    // the umbra runs from the box to there along the line through the lamp and the box.
    for (double x : {0.35, 0.5, 0.65}) EXPECT_LT(ratio(x, 0.0), 0.25) << "x = " << x;
    // Well beyond the shadow's end, and off the line to the side, the floor sees the lamp as
    // without the box: only the box's reflected light differs (a few %).
    for (auto [x, z] : {std::pair{1.2, 0.0}, std::pair{0.5, 1.0}, std::pair{0.5, -1.0}, std::pair{-0.8, 1.2}})
        EXPECT_NEAR(ratio(x, z), 1.0, 0.05) << x << ", " << z;
    // On the lamp's side the box sends light back: brighter, not darker.
    EXPECT_GT(ratio(-0.4, 0.0), 1.0);
    // The box's own patches are dark where they face away from the lamp (its +x face).
    EXPECT_FALSE(without.radiosity_at(dvec3(0.25, 0.25, 0.0), dvec3(1, 0, 0)).has_value());
    const auto far_face = with.radiosity_at(dvec3(0.25, 0.25, 0.0), dvec3(1, 0, 0));
    const auto near_face = with.radiosity_at(dvec3(-0.25, 0.25, 0.0), dvec3(-1, 0, 0));
    ASSERT_TRUE(far_face && near_face);
    EXPECT_LT(far_face->g, 0.1 * near_face->g);
}

// The solver shoots from shooting patches (groups of patches) and, where the shaft to the shooter
// is empty, skips visibility rays and interpolates factors over groups of receivers. Direct light
// alone (albedo 0) then equals the per-patch estimate Σ_j F_ij E1_j of form_factors_from, box
// shadow included: a shaft wrongly taken as empty would lose the shadow.
TEST_P(RadiositySolvers, DirectLightMatchesPerPatchFactors) {
    std::vector<RadiositySurface> s = {
        quad("floor", SurfaceGroup::Floor, dvec3(-1.5, 0, -1.5), dvec3(0, 0, 3), dvec3(3, 0, 0), dvec3(0.0)),
        // 0.6 m square facing down: shooting patches of 2 x 2 patches at a patch size of 0.1 m.
        quad("lamp", SurfaceGroup::LampLight, dvec3(-1.5, 1.5, -0.3), dvec3(0.6, 0, 0), dvec3(0, 0, 0.6), dvec3(0.0)),
    };
    s[1].emission = dvec3(100.0);
    for (auto& f : box("box", SurfaceGroup::Object, dvec3(-0.25, 0, -0.25), dvec3(0.25, 0.5, 0.25), false, dvec3(0.0)))
        s.push_back(f);
    const ibl::RadiosityModel model(s, 0.1);
    const ibl::RadiositySolution solution = model.solve(method_options());
    const auto& patches = model.patches();
    ASSERT_LT(solution.report().shooters, solution.report().patches / 8);

    struct Pair {
        double reference, solved;
        dvec3 at;
    };
    std::vector<Pair> pairs;
    for (std::size_t i = 0; i < patches.size(); i += 7) {
        if (patches[i].group != SurfaceGroup::Floor) continue;
        const std::vector<double> f = model.form_factors_from(i);
        double reference = 0.0;
        for (std::size_t j = 0; j < patches.size(); ++j) reference += f[j] * patches[j].emission.g;
        pairs.push_back({reference, solution.irradiance()[i].g, patches[i].centroid});
    }
    double brightest = 0.0;
    for (const Pair& p : pairs) brightest = std::max(brightest, p.reference);
    ASSERT_GT(brightest, 0.0);
    int lit = 0, shadowed = 0;
    for (const Pair& p : pairs) {
        EXPECT_NEAR(p.solved, p.reference, 0.01 * p.reference + 0.002 * brightest) << "at " << p.at.x << ", " << p.at.z;
        if (p.reference > 0.2 * brightest) ++lit;
        // The umbra behind the box, away from the lamp.
        if (p.at.x > 0.3 && p.at.x < 0.8 && std::abs(p.at.z) < 0.15) shadowed += p.reference < 0.3 * brightest;
    }
    EXPECT_GT(lit, 100);
    EXPECT_GT(shadowed, 2);
}

/// Irradiance at x (unit normal n) by Monte Carlo path tracing of the same one-sided Lambertian
/// scene, independent of the radiosity solver: next-event estimation on the emitters' triangles
/// (uniform area samples; the distant hemisphere is found by the bounce rays instead) plus
/// cosine-weighted bounces, Russian roulette after the third.
class PathTracedIrradiance {
public:
    PathTracedIrradiance(const ibl::RadiosityModel& model, const std::vector<RadiositySurface>& surfaces)
        : model_(model), surfaces_(surfaces) {
        for (const auto& s : surfaces)
            for (std::size_t t = 0; t + 2 < s.indices.size(); t += 3)
                if (s.group != SurfaceGroup::Hemisphere && s.emission.g > 0.0) {
                    const dvec3 a = s.positions[s.indices[t]], b = s.positions[s.indices[t + 1]], c = s.positions[s.indices[t + 2]];
                    const dvec3 cross = glm::cross(b - a, c - a);
                    emitters_.push_back({a, b - a, c - a, glm::normalize(cross), 0.5 * glm::length(cross), s.emission.g});
                    emitter_area_ += emitters_.back().area;
                }
    }

    double operator()(const dvec3& x, const dvec3& n, int paths, std::mt19937& rng, int depth = 0) const {
        double sum = 0.0;
        for (int k = 0; k < paths; ++k) sum += direct(x, n, rng) + indirect(x, n, rng, depth);
        return sum / paths;
    }

private:
    struct Emitter {
        dvec3 a, e1, e2, normal;
        double area, exitance;
    };

    double direct(const dvec3& x, const dvec3& n, std::mt19937& rng) const {
        if (emitters_.empty()) return 0.0;  // Only the distant hemisphere: the bounce rays find it.
        std::uniform_real_distribution<double> u(0.0, 1.0);
        // One sample on an emitter chosen by area.
        double pick = u(rng) * emitter_area_;
        const Emitter* e = &emitters_.back();
        for (const Emitter& c : emitters_)
            if ((pick -= c.area) <= 0.0) { e = &c; break; }
        double s = u(rng), t = u(rng);
        if (s + t > 1.0) s = 1.0 - s, t = 1.0 - t;
        const dvec3 y = e->a + s * e->e1 + t * e->e2, d = y - x;
        const double r2 = glm::dot(d, d), r = std::sqrt(r2);
        const double cos_x = glm::dot(n, d) / r, cos_y = -glm::dot(e->normal, d) / r;
        if (cos_x <= 0.0 || cos_y <= 0.0 || model_.occluded(x, y)) return 0.0;
        return e->exitance / pi * cos_x * cos_y / r2 * emitter_area_;
    }

    double indirect(const dvec3& x, const dvec3& n, std::mt19937& rng, int depth) const {
        std::uniform_real_distribution<double> u(0.0, 1.0);
        double weight = 1.0;
        if (depth >= 3) {
            if (u(rng) > 0.5) return 0.0;
            weight = 2.0;
        }
        // Cosine-weighted direction about n: E = π × the mean radiance seen.
        const double phi = 2.0 * pi * u(rng), r = std::sqrt(u(rng));
        const dvec3 t = glm::normalize(std::abs(n.x) > 0.5 ? glm::cross(n, dvec3(0, 1, 0)) : glm::cross(n, dvec3(1, 0, 0)));
        const dvec3 b = glm::cross(n, t);
        const dvec3 dir = r * std::cos(phi) * t + r * std::sin(phi) * b + std::sqrt(std::max(0.0, 1.0 - r * r)) * n;
        const auto hit = model_.trace(x + 1e-6 * n, dir);
        if (!hit) return 0.0;
        const ibl::RadiosityPatch& p = model_.patches()[hit->patch];
        if (glm::dot(p.normal, dir) >= 0.0) return 0.0;  // Its back: one-sided surfaces send nothing.
        // The distant hemisphere is met by these rays only (π L = its exitance E1); the other
        // emitters' light is counted by next-event estimation.
        if (p.group == SurfaceGroup::Hemisphere) return weight * p.emission.g;
        const double albedo = surfaces_[p.surface].albedo.g;
        if (albedo <= 0.0) return 0.0;
        const dvec3 y = x + 1e-6 * n + dir * hit->distance + 1e-6 * p.normal;
        // Radiance leaving y towards x: ρ E(y) / π; times π for the estimator.
        return weight * albedo * (*this)(y, p.normal, 1, rng, depth + 1);
    }

    const ibl::RadiosityModel& model_;
    const std::vector<RadiositySurface>& surfaces_;
    std::vector<Emitter> emitters_;
    double emitter_area_ = 0.0;
};

/// Solves the scene (patch 0.05 m, threshold 1e-5) and compares the floor radiosity at the
/// points with PathTracedIrradiance's, 20 000 paths a point: within 3% (meshing, substructuring
/// and the tracer's noise) plus a thousandth of the lit floor's.
void expect_floor_matches_path_tracing(ibl::RadiositySolveOptions options, const std::vector<RadiositySurface>& surfaces,
                                       const std::vector<dvec3>& points, unsigned seed) {
    const ibl::RadiosityModel model(surfaces, 0.05);
    options.threshold = 1e-5;
    const ibl::RadiositySolution solution = model.solve(options);
    const PathTracedIrradiance traced(model, surfaces);
    std::mt19937 rng(seed);
    const dvec3 up(0, 1, 0);
    for (const dvec3& x : points) {
        const auto b = solution.radiosity_at(x, up);
        ASSERT_TRUE(b.has_value());
        const double reference = 0.5 * traced(x + 1e-6 * up, up, 20000, rng);  // floor albedo 0.5
        std::cout << "floor (" << x.x << ", " << x.z << "): radiosity " << b->g << ", path traced " << reference << "\n";
        EXPECT_NEAR(b->g, reference, 0.03 * reference + 2e-4);
    }
}

// The solver against an independent path tracer on the box-under-a-lamp scene: floor radiosity
// at points lit, in the box's umbra (bounced light only), beside it and lit by the box's
// reflection. Measured: lit points within 0.4%, the umbra's 2e-4 W/m² within 8%.
TEST_P(RadiositySolvers, FloorAroundABoxMatchesMonteCarlo) {
    expect_floor_matches_path_tracing(method_options(), lamp_scene(),
                                      {dvec3(-1.2, 0, 0.5), dvec3(-0.5, 0, 0), dvec3(0.5, 0, 0), dvec3(0.7, 0, 0.1),
                                       dvec3(1.3, 0, 0), dvec3(0.4, 0, 0.9), dvec3(-0.4, 0, -1.1)},
                                      7);
}

ibl::Probe uniform_probe(float radiance) {
    ibl::Image image(64, 32, 3);
    for (std::size_t i = 0; i < image.pixel_count() * 3; ++i) image.data()[i] = radiance;
    return ibl::Probe(std::move(image), ibl::ProbeLayout::LatLong);
}

// The same with a uniform sky (the distant hemisphere) besides the lamp: the box also hides sky
// from the floor beside it. Measured: within 0.4%, and 2.5% low 7 cm from the box's side.
TEST_P(RadiositySolvers, FloorUnderSkyAndLampMatchesMonteCarlo) {
    std::vector<RadiositySurface> surfaces = lamp_scene();
    surfaces.push_back(ibl::distant_hemisphere(uniform_probe(0.1f)));
    expect_floor_matches_path_tracing(method_options(), surfaces,
                                      {dvec3(-1.2, 0, 0.5), dvec3(-0.35, 0, 0), dvec3(0.35, 0, 0), dvec3(0.7, 0, 0.1),
                                       dvec3(1.3, 0, 0), dvec3(0.0, 0, 0.32), dvec3(-0.4, 0, -1.1)},
                                      11);
}

TEST(RadiosityDistantHemisphere, HiddenDirectionsAreLeftOutAndFilledFromAround) {
    // A uniform sky of 0.7 with a lamp of radiance 500 in it, 15° round a direction up and to the
    // side. Hidden where the lamp is (and 2° more, past the bilinear look-ups' reach), every
    // triangle carries the sky alone: those the lamp covers in part by their other look-ups,
    // those it covers whole by the triangles round them.
    const dvec3 lamp = glm::normalize(dvec3(0.6, 0.7, -0.3));
    const auto within = [&](const dvec3& d, double degrees) { return glm::dot(d, lamp) >= std::cos(degrees * pi / 180.0); };
    ibl::Image radiance(512, 256, 3);
    for (std::size_t i = 0; i < radiance.pixel_count() * 3; ++i) radiance.data()[i] = 0.7f;
    const ibl::Probe frame(radiance, ibl::ProbeLayout::LatLong);
    for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 512; ++x)
            for (int c = 0; c < 3; ++c) radiance.pixel(x, y)[c] = within(*frame.pixel_direction(x, y), 15.0) ? 500.0f : 0.7f;
    const ibl::Probe probe(std::move(radiance), ibl::ProbeLayout::LatLong);
    ibl::DistantHemisphereOptions h;
    const RadiositySurface counted = ibl::distant_hemisphere(probe, h);
    h.hidden = [&](const dvec3& d) { return within(d, 17.0); };
    const RadiositySurface sky = ibl::distant_hemisphere(probe, h);
    ASSERT_EQ(sky.triangle_emission.size(), counted.triangle_emission.size());
    int lit = 0, whole = 0;
    for (std::size_t k = 0; k < sky.triangle_emission.size(); ++k) {
        EXPECT_NEAR(sky.triangle_emission[k].g, pi * double(0.7f), 1e-9) << k;
        lit += counted.triangle_emission[k].g > pi;
        bool all = true;
        for (int c = 0; c < 3; ++c) all = all && within(glm::normalize(sky.positions[3 * k + c]), 17.0);
        whole += all;
    }
    EXPECT_GE(lit, 4);    // counted, the lamp brightens the triangles it covers
    EXPECT_GE(whole, 1);  // and at least one is hidden whole (256 triangles, edges of about 14°)
}

TEST_P(RadiositySolvers, UniformProbeGivesPiLOnTheOpenFloor) {
    const float l = 0.7f;
    ibl::DistantHemisphereOptions h;
    h.subdivision = 3;
    const RadiositySurface sky = ibl::distant_hemisphere(uniform_probe(l), h);
    ASSERT_EQ(sky.triangle_emission.size(), 256u);
    for (const dvec3& e : sky.triangle_emission) EXPECT_NEAR(e.g, pi * l, 1e-5);
    // With the lamp's E1 at 0, only the distant light reaches the floor.
    std::vector<RadiositySurface> s = {
        quad("floor", SurfaceGroup::Floor, dvec3(-1, 0, -1), dvec3(0, 0, 2), dvec3(2, 0, 0), dvec3(0.5)),
        quad("lamp", SurfaceGroup::LampLight, dvec3(-0.1, 1.5, -0.1), dvec3(0.2, 0, 0), dvec3(0, 0, 0.2), dvec3(0.0)),
        sky};
    const ibl::RadiosityModel model(s, 0.25);
    ibl::RadiositySolveOptions options = method_options();
    options.exclude = {SurfaceGroup::LampLight};  // Unoccluded floor: no lamp in the way.
    const ibl::RadiositySolution solution = model.solve(options);
    // The hemisphere is 1000 m away; a floor point 1.4 m off its centre sees it within 1e-3 of the
    // centre's view, and the triangles tile it exactly, so 1% covers the distance effect.
    for (std::size_t i = 0; i < model.patches().size(); ++i) {
        if (model.patches()[i].group != SurfaceGroup::Floor) continue;
        EXPECT_NEAR(solution.irradiance()[i].g, pi * l, 0.01 * pi * l) << "patch " << i;
    }
    const auto e = solution.irradiance_at(dvec3(0.3, 0, -0.2), dvec3(0, 1, 0));
    ASSERT_TRUE(e);
    EXPECT_NEAR(e->r, pi * l, 0.01 * pi * l);
}

TEST_P(RadiositySolvers, FloorIrradianceMatchesTheProbe) {
    // A sky brightening towards the zenith and to +x: the floor's irradiance equals the probe's
    // own irradiance integral for +Y (irradiance.hpp) within the hemisphere's resolution (2%).
    ibl::Image image(128, 64, 3);
    std::fill(image.data(), image.data() + image.pixel_count() * 3, 1.0f);
    const ibl::Probe shape(ibl::Image(image), ibl::ProbeLayout::LatLong);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 128; ++x) {
            const dvec3 d = *shape.pixel_direction(x, y);
            float* p = image.pixel(x, y);
            p[0] = p[1] = p[2] = float(0.2 + std::max(0.0, d.y) * (1.0 + 0.8 * d.x));
        }
    const ibl::Probe probe(std::move(image), ibl::ProbeLayout::LatLong);
    ibl::DistantHemisphereOptions h;
    h.subdivision = 4;
    std::vector<RadiositySurface> s = {
        quad("floor", SurfaceGroup::Floor, dvec3(-0.5, 0, -0.5), dvec3(0, 0, 1), dvec3(1, 0, 0), dvec3(0.3)),
        ibl::distant_hemisphere(probe, h)};
    const ibl::RadiositySolution solution = ibl::RadiosityModel(s, 0.5).solve(method_options());
    const dvec3 expected = ibl::probe_irradiance(probe, dvec3(0, 1, 0));
    const auto e = solution.irradiance_at(dvec3(0, 0, 0), dvec3(0, 1, 0));
    ASSERT_TRUE(e);
    EXPECT_NEAR(e->g, expected.g, 0.02 * expected.g);
}

TEST_P(RadiositySolvers, NoEmissionGivesZeroEverywhere) {
    auto s = lamp_scene();
    s[1].emission = dvec3(0.0);
    const ibl::RadiositySolution solution = ibl::RadiosityModel(s, 0.5).solve(method_options());
    EXPECT_EQ(solution.report().steps, 0);
    EXPECT_TRUE(solution.report().converged);
    for (const dvec3& b : solution.radiosity()) EXPECT_EQ(b, dvec3(0.0));
    for (const dvec3& b : solution.vertex_irradiance()) EXPECT_EQ(b, dvec3(0.0));
}

/// The model solved by progressive refinement and by the hierarchical solver, threshold 1e-4.
std::pair<ibl::RadiositySolution, ibl::RadiositySolution> solve_both(const ibl::RadiosityModel& model) {
    ibl::RadiositySolveOptions options;
    options.threshold = 1e-4;
    options.method = ibl::RadiosityMethod::ProgressiveRefinement;
    ibl::RadiositySolution progressive = model.solve(options);
    options.method = ibl::RadiosityMethod::Hierarchical;
    return {std::move(progressive), model.solve(options)};
}

/// A tessellated sphere of the given albedo resting on a grey 3 m floor (albedo 0.5), centred on
/// the origin, under a uniform sky of radiance 0.5.
std::vector<RadiositySurface> sphere_on_the_floor(float radius, int segments, int rings, double albedo) {
    RadiositySurface floor = quad("floor", SurfaceGroup::Floor, dvec3(-1.5, 0, -1.5), dvec3(0, 0, 3), dvec3(3, 0, 0), dvec3(0.5));
    RadiositySurface part;
    part.name = "sphere", part.group = SurfaceGroup::Object, part.albedo = dvec3(albedo);
    const ibl::Mesh sphere = ibl::test::sphere(glm::vec3(0.0f, radius, 0.0f), radius, segments, rings);
    for (const glm::vec3& p : sphere.positions) part.positions.push_back(dvec3(p));
    part.indices = sphere.indices;
    return {floor, part, ibl::distant_hemisphere(uniform_probe(0.5f))};
}

/// A black sphere of radius 0.15 m (2 256 triangles) on the floor: the floor round the contact
/// sees only the sky, the sphere hiding part of it, which the path tracer counts with little noise.
std::vector<RadiositySurface> black_sphere_on_the_floor() { return sphere_on_the_floor(0.15f, 48, 24, 0.0); }

// A tessellated part resting on the floor under a uniform sky: the underside near the contact sees
// the floor in the part's own shadow. Against the path tracer above (on the same patches): the
// solvers alone (refine_levels 0), progressive refinement does not follow the darkening, since a
// floor shooting patch sends its mean radiosity, the lit floor's with the shadowed; the
// refinement after the solve splits the floor there and the underside's patches gather again from
// it (docs/radiosity.md, Refinement after the solve). Measured on a 3 m floor, 1 936 triangles,
// patch 0.15 m, 8 000 paths (irradiance: path traced / hierarchical / progressive / progressive
// unrefined): 30° below the equator 0.844 / 0.830 / 0.828 / 0.828, 60° 0.441 / 0.466 / 0.477 /
// 0.640, 70° 0.258 / 0.264 / 0.270 / 0.631. On a 6 m floor Mitsuba 3 gives the analytic sphere
// 0.873, 0.467, 0.258 there (20 000 samples).
TEST(RadiosityContact, TheUndersideOfAPartOnTheFloorDarkensTowardsTheContact) {
    // 1 936 triangles, the poles' degenerate ones dropped.
    const std::vector<RadiositySurface> surfaces = sphere_on_the_floor(0.4f, 44, 22, 0.5);
    const ibl::RadiosityModel model(surfaces, 0.15);
    const auto [progressive, hierarchical] = solve_both(model);
    ibl::RadiositySolveOptions options;
    options.threshold = 1e-4;
    options.refine_levels = 0;
    const ibl::RadiositySolution unrefined = model.solve(options);
    const PathTracedIrradiance traced(model, surfaces);
    std::mt19937 rng(5);
    for (const double below : {30.0, 60.0, 70.0}) {
        const double t = (90.0 + below) * pi / 180.0;
        const dvec3 n(std::sin(t), std::cos(t), 0.0), x = dvec3(0, 0.4, 0) + 0.4 * n;
        const auto hit = model.locate(x, n);
        ASSERT_TRUE(hit.has_value()) << below;
        const ibl::RadiosityPatch& p = model.patches()[hit->patch];
        const double reference = traced(p.centroid + 1e-6 * p.normal, p.normal, 8000, rng);
        const double h = hierarchical.irradiance()[hit->patch].g, r = progressive.irradiance()[hit->patch].g;
        const double plain = unrefined.irradiance()[hit->patch].g;
        std::cout << below << "° below the equator: path traced " << reference << ", hierarchical " << h
                  << ", progressive " << r << ", progressive unrefined " << plain << "\n";
        const double tolerance = below < 45.0 ? 0.05 : 0.12;
        EXPECT_NEAR(h, reference, tolerance * reference);
        EXPECT_NEAR(r, reference, tolerance * reference);
        if (below > 45.0) EXPECT_LT(std::abs(r - reference), 0.25 * std::abs(plain - reference));
    }
}

// The two solvers on the box under a lamp and a sky: the floor's patches agree (their meshing is
// the same; the hierarchical solver's links reach each patch at its own level, with its own
// visibility estimates). Measured at patch 0.1 m: mean |difference| 0.74% of the floor's mean,
// 99% of the lit patches within 3.9% (the largest near the box, where each samples visibility
// its own way; the path-traced tests above check both against a third answer).
TEST(RadiositySolverComparison, HierarchicalAgreesWithProgressiveRefinement) {
    std::vector<RadiositySurface> surfaces = lamp_scene();
    surfaces.push_back(ibl::distant_hemisphere(uniform_probe(0.1f)));
    const ibl::RadiosityModel model(surfaces, 0.1);
    const auto [progressive, hierarchical] = solve_both(model);
    EXPECT_GT(hierarchical.report().links, 0u);
    double sum = 0.0, difference = 0.0, area = 0.0;
    std::vector<double> relative;
    for (std::size_t i = 0; i < model.patches().size(); ++i) {
        const ibl::RadiosityPatch& p = model.patches()[i];
        if (p.group != SurfaceGroup::Floor) continue;
        const double a = progressive.radiosity()[i].g, b = hierarchical.radiosity()[i].g;
        sum += a * p.area, difference += std::abs(b - a) * p.area, area += p.area;
        if (a > 0.05) relative.push_back(std::abs(b - a) / a);  // outside the box's footprint
    }
    std::cout << "mean |difference| " << difference / sum << " of the mean\n";
    EXPECT_LT(difference / sum, 0.015);
    std::sort(relative.begin(), relative.end());
    ASSERT_FALSE(relative.empty());
    const double p99 = relative[relative.size() * 99 / 100];
    std::cout << "99% of the lit patches within " << p99 << "\n";
    EXPECT_LT(p99, 0.06);
}

// The contact shadow changes within a patch: patches of 0.1 m read its mean, the refined elements
// (an eighth of a patch at the default three levels) follow it. Floor irradiance over the open
// floor's π/2, at 2, 4, 6, 9 and 13 cm from the contact of a sphere of radius 0.15 m, against the
// path tracer, progressive refinement (measured):
//   black sphere: refined 0.031, 0.101, 0.219, 0.377, 0.574; unrefined 0.171, 0.228, 0.285,
//   0.398, 0.578; path traced 0.024, 0.097, 0.195, 0.373, 0.569.
//   grey sphere (0.5), whose underside's light the refinement gathers again from the refined
//   floor: refined 0.060, 0.164, 0.317, 0.481, 0.680; unrefined 0.347, 0.398, 0.448, 0.540,
//   0.690; path traced 0.040, 0.149, 0.286, 0.480, 0.678.
// (The hierarchical solver's unrefined patches there are far too bright, 0.56 at 2 cm and 0.79 at
// 13 cm for the black sphere, and the refinement leaves those it does not split: docs/radiosity.md.)
class RadiosityRefinement : public ::testing::TestWithParam<double> {};

INSTANTIATE_TEST_SUITE_P(SphereAlbedo, RadiosityRefinement, ::testing::Values(0.0, 0.5),
                         [](const ::testing::TestParamInfo<double>& info) {
                             return info.param == 0.0 ? std::string("Black") : std::string("Grey");
                         });

TEST_P(RadiosityRefinement, RefinedElementsFollowTheContactShadowOfAPartOnTheFloor) {
    const std::vector<RadiositySurface> surfaces = sphere_on_the_floor(0.15f, 48, 24, GetParam());
    const ibl::RadiosityModel model(surfaces, 0.1);
    ibl::RadiositySolveOptions options;
    options.threshold = 1e-4;
    const ibl::RadiositySolution refined = model.solve(options);
    options.refine_levels = 0;
    const ibl::RadiositySolution coarse = model.solve(options);
    EXPECT_GT(refined.report().refined_patches, 0u);
    EXPECT_GT(refined.report().elements, refined.report().refined_patches);
    EXPECT_EQ(coarse.report().refined_patches, 0u);
    const PathTracedIrradiance traced(model, surfaces);
    std::mt19937 rng(3);
    const dvec3 up(0, 1, 0);
    const double open = pi * 0.5;
    double refined_error = 0.0, coarse_error = 0.0;
    for (const double r : {0.02, 0.04, 0.06, 0.09, 0.13}) {
        const dvec3 x(r * std::cos(0.3), 0.0, r * std::sin(0.3));
        const double reference = traced(x + 1e-6 * up, up, 8000, rng) / open;
        const double fine = refined.irradiance_at(x, up)->g / open, plain = coarse.irradiance_at(x, up)->g / open;
        std::cout << r << " m from the contact: refined " << fine << ", unrefined " << plain << ", path traced " << reference
                  << "\n";
        EXPECT_NEAR(fine, reference, GetParam() > 0.0 ? 0.045 : 0.035);
        refined_error += std::abs(fine - reference), coarse_error += std::abs(plain - reference);
    }
    EXPECT_LT(refined_error, 0.3 * coarse_error);
    // Without the part nothing changes across the floor: no patch is refined.
    options.refine_levels = 3;
    options.exclude = {SurfaceGroup::Object};
    EXPECT_EQ(model.solve(options).report().refined_patches, 0u);
}

// Refined patches meet their unrefined neighbours (and refined ones of other depths) without a
// jump: either side of every floor patch edge near the contact, the irradiance is the same to
// what its slope gives over the 20 µm between the two points.
TEST(RadiosityRefinementSeams, RefinedValuesMeetTheirNeighboursWithoutSeams) {
    const ibl::RadiosityModel model(black_sphere_on_the_floor(), 0.1);
    const ibl::RadiositySolution solution = model.solve();
    ASSERT_GT(solution.report().refined_patches, 0u);
    const dvec3 up(0, 1, 0);
    const double open = pi * 0.5;
    double largest = 0.0;
    int edges = 0;
    for (const ibl::RadiosityPatch& p : model.patches()) {
        if (p.group != SurfaceGroup::Floor || glm::length(p.centroid) > 0.4) continue;
        for (int k = 0; k < 3; ++k) {
            const dvec3 a = model.vertices()[p.vertices[k]], b = model.vertices()[p.vertices[(k + 1) % 3]];
            const dvec3 across = glm::normalize(glm::cross(up, b - a));
            for (int i = 1; i < 32; ++i) {
                const dvec3 x = a + (b - a) * (i / 32.0 + 1e-3);  // beside the elements' corners
                const auto left = solution.irradiance_at(x + 1e-5 * across, up), right = solution.irradiance_at(x - 1e-5 * across, up);
                if (!left || !right) continue;
                largest = std::max(largest, std::abs(left->g - right->g) / open);
            }
            ++edges;
        }
    }
    std::cout << "largest jump across " << edges << " patch edges: " << largest << " of the open floor's\n";
    EXPECT_GT(edges, 100);
    EXPECT_LT(largest, 2e-3);
}

void expect_error_naming(const std::function<void()>& f, const std::string& word) {
    try {
        f();
        ADD_FAILURE() << "no ibl::Error for " << word;
    } catch (const ibl::Error& e) {
        EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
}

TEST(RadiosityBadInput, ErrorsNameTheParameter) {
    auto scene = lamp_scene();
    expect_error_naming([&] { ibl::RadiosityModel({}, 0.1); }, "surfaces");
    expect_error_naming([&] { ibl::RadiosityModel(scene, 0.0); }, "patch_size");
    expect_error_naming([&] { ibl::RadiosityModel(scene, -1.0); }, "patch_size");
    expect_error_naming([&] { ibl::RadiosityModel(scene, std::nan("")); }, "patch_size");
    auto bad = scene;
    bad[0].albedo = dvec3(0.5, -0.1, 0.5);
    expect_error_naming([&] { ibl::RadiosityModel(bad, 0.5); }, "'floor': albedo");
    bad = scene;
    bad[0].albedo = dvec3(1.0);
    expect_error_naming([&] { ibl::RadiosityModel(bad, 0.5); }, "albedo");
    bad = scene;
    bad[1].emission = dvec3(-1.0);
    expect_error_naming([&] { ibl::RadiosityModel(bad, 0.5); }, "'lamp': emission");
    bad = scene;
    bad[0].indices.push_back(99);
    expect_error_naming([&] { ibl::RadiosityModel(bad, 0.5); }, "indices");
    const ibl::RadiosityModel model(scene, 0.5);
    ibl::RadiositySolveOptions options;
    options.threshold = 0.0;
    expect_error_naming([&] { model.solve(options); }, "threshold");
    options = {};
    options.max_steps = 0;
    expect_error_naming([&] { model.solve(options); }, "max_steps");
    options.max_steps = 10;
    options.tolerance = 0.0;
    expect_error_naming([&] { model.solve(options); }, "tolerance");
    options.tolerance = 0.01;
    for (const int levels : {-1, 7}) {
        options.refine_levels = levels;
        expect_error_naming([&] { model.solve(options); }, "refine_levels");
    }
    options.refine_levels = 3;
    for (const double tolerance : {0.0, 1.0, std::nan("")}) {
        options.refine_tolerance = tolerance;
        expect_error_naming([&] { model.solve(options); }, "refine_tolerance");
    }
    ibl::DistantHemisphereOptions h;
    h.radius = 0.0;
    expect_error_naming([&] { ibl::distant_hemisphere(uniform_probe(1.0f), h); }, "radius");
    h = {};
    h.subdivision = 9;
    expect_error_naming([&] { ibl::distant_hemisphere(uniform_probe(1.0f), h); }, "subdivision");
}

}  // namespace
