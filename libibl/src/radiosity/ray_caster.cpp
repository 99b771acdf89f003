#include "ray_caster.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace ibl::detail {

namespace {

using glm::vec3;

constexpr int bin_count = 12;        // Wald 2007 finds 8-16 bins within a few % of the full sweep.
constexpr std::uint32_t leaf_max = 4;
constexpr float traversal_cost = 1.0f;  // Relative to one triangle test.

struct Box {
    vec3 lo{std::numeric_limits<float>::max()};
    vec3 hi{-std::numeric_limits<float>::max()};
    void grow(const vec3& p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
    void grow(const Box& b) { lo = glm::min(lo, b.lo), hi = glm::max(hi, b.hi); }
    float area() const {
        const vec3 d = hi - lo;
        return d.x < 0.0f ? 0.0f : 2.0f * (d.x * d.y + d.y * d.z + d.z * d.x);
    }
};

struct BuildItem {
    Box box;
    vec3 centroid;
    std::uint32_t index;
};

}  // namespace

TriangleBvh::TriangleBvh(const std::vector<glm::dvec3>& corners, const std::vector<std::uint8_t>& groups) {
    const std::size_t n = groups.size();
    std::vector<BuildItem> items(n);
    for (std::size_t i = 0; i < n; ++i) {
        Box b;
        for (int k = 0; k < 3; ++k) b.grow(vec3(corners[3 * i + k]));
        items[i] = {b, 0.5f * (b.lo + b.hi), std::uint32_t(i)};
    }
    nodes_.reserve(2 * n + 1);

    // Iterative: (node index, item range).
    struct Task {
        std::uint32_t node, begin, end;
    };
    std::vector<Task> stack;
    nodes_.push_back({});
    stack.push_back({0, 0, std::uint32_t(n)});
    while (!stack.empty()) {
        const Task task = stack.back();
        stack.pop_back();
        Box bounds, centroids;
        for (std::uint32_t i = task.begin; i < task.end; ++i) bounds.grow(items[i].box), centroids.grow(items[i].centroid);
        Node& node = nodes_[task.node];
        node.lo = bounds.lo, node.hi = bounds.hi;
        const std::uint32_t count = task.end - task.begin;

        // SAH: cost(split) = C_trav + (A_left N_left + A_right N_right) / A_node, against N for a leaf.
        int best_axis = -1, best_bin = 0;
        float best_cost = float(count);
        const vec3 extent = centroids.hi - centroids.lo;
        if (count > leaf_max) {
            for (int axis = 0; axis < 3; ++axis) {
                if (!(extent[axis] > 0.0f)) continue;
                std::array<Box, bin_count> bin_box;
                std::array<std::uint32_t, bin_count> bin_n{};
                const float scale = bin_count / extent[axis];
                for (std::uint32_t i = task.begin; i < task.end; ++i) {
                    const int b = std::min(bin_count - 1, int((items[i].centroid[axis] - centroids.lo[axis]) * scale));
                    bin_box[b].grow(items[i].box), ++bin_n[b];
                }
                // Sweep from the right to get the area and count of every right-hand side.
                std::array<float, bin_count> right_area{};
                std::array<std::uint32_t, bin_count> right_n{};
                Box acc;
                std::uint32_t acc_n = 0;
                for (int b = bin_count - 1; b > 0; --b) {
                    acc.grow(bin_box[b]), acc_n += bin_n[b];
                    right_area[b] = acc.area(), right_n[b] = acc_n;
                }
                acc = Box{}, acc_n = 0;
                const float inv_area = 1.0f / std::max(bounds.area(), 1e-30f);
                for (int b = 1; b < bin_count; ++b) {
                    acc.grow(bin_box[b - 1]), acc_n += bin_n[b - 1];
                    if (acc_n == 0 || right_n[b] == 0) continue;
                    const float cost = traversal_cost + (acc.area() * acc_n + right_area[b] * right_n[b]) * inv_area;
                    if (cost < best_cost) best_cost = cost, best_axis = axis, best_bin = b;
                }
            }
        }
        // Too many triangles for a leaf but no useful SAH split (centroids all in one spot): halve.
        const bool force_split = best_axis < 0 && count > 255;
        if (best_axis < 0 && !force_split) {
            node.offset = task.begin, node.count = std::uint16_t(count), node.axis = 0;
            continue;
        }
        std::uint32_t mid;
        if (force_split) {
            best_axis = 0;
            mid = task.begin + count / 2;
        } else {
            const float scale = bin_count / extent[best_axis];
            auto left = [&](const BuildItem& it) {
                return std::min(bin_count - 1, int((it.centroid[best_axis] - centroids.lo[best_axis]) * scale)) < best_bin;
            };
            mid = std::uint32_t(std::partition(items.begin() + task.begin, items.begin() + task.end, left) - items.begin());
        }
        // Children are allocated as a pair, so an interior node stores only the first's index.
        const std::uint32_t first = std::uint32_t(nodes_.size());
        nodes_.push_back({});
        nodes_.push_back({});
        // nodes_ may have moved: write through the index.
        nodes_[task.node].offset = first, nodes_[task.node].count = 0, nodes_[task.node].axis = std::uint16_t(best_axis);
        stack.push_back({first + 1, mid, task.end});
        stack.push_back({first, task.begin, mid});
    }

    triangles_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t t = items[i].index;
        const vec3 a(corners[3 * t]), b(corners[3 * t + 1]), c(corners[3 * t + 2]);
        triangles_[i] = {a, b - a, c - a, t, 1u << (groups[t] & 31u)};
    }
}

template <bool AnyHit>
std::optional<TriangleBvh::Hit> TriangleBvh::traverse(const vec3& origin, const vec3& direction, float t_min,
                                                      float t_max, IndexRange skip_a, IndexRange skip_b,
                                                      std::uint32_t excluded_groups, bool front_only) const {
    if (nodes_.empty() || triangles_.empty()) return std::nullopt;
    // A zero component would give 0 * inf = NaN in the slab test for a ray in a box's face plane.
    auto safe = [](float d) { return std::abs(d) < 1e-20f ? std::copysign(1e-20f, d) : d; };
    const vec3 inv(1.0f / safe(direction.x), 1.0f / safe(direction.y), 1.0f / safe(direction.z));
    const bool negative[3] = {direction.x < 0.0f, direction.y < 0.0f, direction.z < 0.0f};
    std::optional<Hit> best;
    float t_far = t_max;
    std::uint32_t stack[128];  // Deeper than any SAH tree of a few million triangles.
    int top = 0;
    std::uint32_t current = 0;
    for (;;) {
        const Node& node = nodes_[current];
        // Slab test (Kay & Kajiya 1986, "Ray Tracing Complex Scenes").
        const vec3 t0 = (node.lo - origin) * inv, t1 = (node.hi - origin) * inv;
        const vec3 near = glm::min(t0, t1), far = glm::max(t0, t1);
        const float enter = std::max(std::max(near.x, near.y), std::max(near.z, t_min));
        const float leave = std::min(std::min(far.x, far.y), std::min(far.z, t_far));
        if (enter <= leave) {
            if (node.count == 0) {
                // Visit the child on the near side of the split first.
                const std::uint32_t first = node.offset, second = node.offset + 1;
                if (negative[node.axis]) {
                    stack[top++] = first, current = second;
                } else {
                    stack[top++] = second, current = first;
                }
                continue;
            }
            for (std::uint32_t i = node.offset; i < node.offset + node.count; ++i) {
                const Triangle& tri = triangles_[i];
                if ((tri.group_bit & excluded_groups) || skip_a.contains(tri.id) || skip_b.contains(tri.id)) continue;
                // Möller & Trumbore 1997, "Fast, Minimum Storage Ray/Triangle Intersection".
                const vec3 p = glm::cross(direction, tri.e2);
                const float det = glm::dot(tri.e1, p);
                // det = -direction · (e1 × e2): positive where the front faces the origin.
                if (det == 0.0f || (front_only && det < 0.0f)) continue;
                const float inv_det = 1.0f / det;
                const vec3 s = origin - tri.a;
                const float u = glm::dot(s, p) * inv_det;
                if (u < 0.0f || u > 1.0f) continue;
                const vec3 q = glm::cross(s, tri.e1);
                const float v = glm::dot(direction, q) * inv_det;
                if (v < 0.0f || u + v > 1.0f) continue;
                const float t = glm::dot(tri.e2, q) * inv_det;
                if (!(t > t_min && t < t_far)) continue;
                best = Hit{tri.id, t, u, v};
                if constexpr (AnyHit) return best;
                t_far = t;
            }
        }
        if (top == 0) break;
        current = stack[--top];
    }
    return best;
}

bool TriangleBvh::occluded(const glm::dvec3& from, const glm::dvec3& to, IndexRange skip_a, IndexRange skip_b,
                           std::uint32_t excluded_groups, double margin) const {
    const glm::dvec3 d = to - from;
    const double length = glm::length(d);
    if (!(length > 2.0 * margin)) return false;
    return traverse<true>(vec3(from), vec3(d / length), float(margin), float(length - margin), skip_a, skip_b,
                          excluded_groups, false)
        .has_value();
}

std::optional<TriangleBvh::Hit> TriangleBvh::intersect(const glm::dvec3& origin, const glm::dvec3& direction,
                                                       double t_min, double t_max, std::uint32_t excluded_groups,
                                                       bool front_only) const {
    return traverse<false>(vec3(origin), vec3(direction), float(t_min), float(std::min(t_max, 3.0e38)), {}, {},
                           excluded_groups, front_only);
}

namespace {

/// A face plane of a convex hull: points x with dot(normal, x) > offset are inside.
struct HullPlane {
    glm::dvec3 normal;
    double offset;
};

/// The face planes of the convex hull of six points: every plane through three of them with the
/// other three on one side, each once (a face with four corners lies on several triples). None
/// when the six points lie in one plane.
/// `planes` has room for the 20 triples.
int hull_planes(const glm::dvec3 (&p)[6], HullPlane* planes) {
    double scale = 0.0;
    for (const auto& q : p) scale = std::max(scale, glm::distance(q, p[0]));
    const double flat = 1e-9 * scale;  // Distances below this count as on the plane.
    int count = 0;
    for (int i = 0; i < 6; ++i)
        for (int j = i + 1; j < 6; ++j)
            for (int k = j + 1; k < 6; ++k) {
                const glm::dvec3 c = glm::cross(p[j] - p[i], p[k] - p[i]);
                const double length = glm::length(c);
                if (!(length > 1e-12 * scale * scale)) continue;
                const glm::dvec3 n = c / length;
                bool above = false, below = false;
                for (int m = 0; m < 6; ++m) {
                    const double d = glm::dot(n, p[m] - p[i]);
                    above |= d > flat, below |= d < -flat;
                }
                if (!above && !below) return 0;  // All six in one plane.
                if (above && below) continue;
                const glm::dvec3 inward = below ? -n : n;
                const double offset = glm::dot(inward, p[i]);
                const bool repeated = std::any_of(planes, planes + count, [&](const HullPlane& q) {
                    return glm::dot(q.normal, inward) > 1.0 - 1e-12 && std::abs(q.offset - offset) <= flat;
                });
                if (!repeated) planes[count++] = {inward, offset};
            }
    return count;
}

}  // namespace

bool TriangleBvh::shaft_occupied(const glm::dvec3 (&a)[3], const glm::dvec3& a_front, const glm::dvec3 (&b)[3],
                                 const glm::dvec3& b_front, IndexRange skip_a, IndexRange skip_b,
                                 std::uint32_t excluded_groups, double tolerance) const {
    if (nodes_.empty() || triangles_.empty()) return false;
    const glm::dvec3 points[6] = {a[0], a[1], a[2], b[0], b[1], b[2]};
    // The two triangles' own planes first: on a curved surface the neighbours of a and b lie
    // behind them, where they cut few hull faces.
    HullPlane planes[22] = {{a_front, glm::dot(a_front, a[0])}, {b_front, glm::dot(b_front, b[0])}};
    const int hull = hull_planes(points, planes + 2);
    if (hull < 4) return true;  // Flat: no hull to prove empty.
    const int count = 2 + hull;
    glm::dvec3 lo = points[0], hi = points[0];
    for (const auto& q : points) lo = glm::min(lo, q), hi = glm::max(hi, q);
    lo -= tolerance, hi += tolerance;

    // Outside a face when no point of it is more than `tolerance` inside: a box through its corner
    // furthest inwards, a triangle through each corner.
    auto box_outside = [&](const Node& node) {
        const glm::dvec3 nlo(node.lo), nhi(node.hi);
        if (nlo.x > hi.x || nlo.y > hi.y || nlo.z > hi.z || nhi.x < lo.x || nhi.y < lo.y || nhi.z < lo.z) return true;
        const glm::dvec3 center = 0.5 * (nlo + nhi), half = 0.5 * (nhi - nlo);
        for (int k = 0; k < count; ++k) {
            const glm::dvec3& n = planes[k].normal;
            if (glm::dot(n, center) + glm::dot(glm::abs(n), half) - planes[k].offset <= tolerance) return true;
        }
        return false;
    };
    auto triangle_outside = [&](const Triangle& t) {
        const glm::dvec3 v0(t.a), v1 = v0 + glm::dvec3(t.e1), v2 = v0 + glm::dvec3(t.e2);
        for (int k = 0; k < count; ++k) {
            const glm::dvec3& n = planes[k].normal;
            const double o = planes[k].offset + tolerance;
            if (glm::dot(n, v0) <= o && glm::dot(n, v1) <= o && glm::dot(n, v2) <= o) return true;
        }
        return false;
    };

    std::uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[stack[--top]];
        if (box_outside(node)) continue;
        if (node.count == 0) {
            stack[top++] = node.offset, stack[top++] = node.offset + 1;
            continue;
        }
        for (std::uint32_t i = node.offset; i < node.offset + node.count; ++i) {
            const Triangle& t = triangles_[i];
            if ((t.group_bit & excluded_groups) || skip_a.contains(t.id) || skip_b.contains(t.id)) continue;
            if (!triangle_outside(t)) return true;
        }
    }
    return false;
}

}  // namespace ibl::detail
