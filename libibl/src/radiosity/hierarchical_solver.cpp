// Hierarchical radiosity with clustering.
//
// Hanrahan, Salzman & Aupperle 1991 ("A Rapid Hierarchical Radiosity Algorithm", SIGGRAPH '91):
// the light two parts of a scene exchange travels over a *link* at the coarsest level of their
// hierarchies whose error estimate allows it; a link that carries too much error is refined by
// splitting its receiver or its source. Light is gathered over all links (a Jacobi iteration of
// B_i = E1_i + ρ_i Σ_j F_ij B_j), pushed down each hierarchy and pulled back up ("push-pull").
// Refinement follows the light (their "BF refinement"): after each iteration a link is judged by the
// irradiance it brings times its relative error, against `tolerance` times the scene's mean
// irradiance, so a dim link stays coarse and a bright one is refined where its transport or its
// visibility changes: near contact, along shadow edges.
//
// Clustering (Smits, Arvo & Greenberg 1994, "A Clustering Algorithm for Radiosity in Complex
// Environments", SIGGRAPH '94; Sillion 1995, "A Unified Hierarchical Algorithm for Global
// Illumination with Scattering Volumes and Object Clusters", IEEE TVCG 1(3)): above the surfaces'
// own trees, their shooting patches are grouped into a binary tree of clusters (shooting patches in
// one plane first), so that a tessellated part and the far end of the floor can exchange their
// light over a few links, not one per pair of triangles. A cluster sends and receives through its
// members' cosines:
//     I(ω) = (1/π) Σ_j B_j A_j max(0, n_j·ω)       radiant intensity towards ω,
//     E_j  = Σ_k w_k max(0, n_j·ω_k)               member j's irradiance from links k,
// w_k a link's irradiance at normal incidence from ω_k. Receiving is exact: a cluster keeps its
// links' directions and each member takes its own cosine. Sending is exact where every member
// faces one way (a floor, a wall, a flat face of a CAD part); elsewhere the sum over members keeps
// the first three moments of their weighted normals and the clamped cosine becomes its projection
// on spherical harmonics to order 2 (Ramamoorthi & Hanrahan 2001, "An Efficient Representation for
// Irradiance Environment Maps", SIGGRAPH '01): max(0, t) ≈ 1/4 + t/2 + (5/16) P2(t), within 0.1 of
// it, an error the oracle charges. The distant hemisphere has a cluster tree of its own; its
// radiosity never changes, so a link from one of its clusters sums the members' exact factors
// once, when it is made.
//
// Visibility: between two elements whose shaft (Haines & Wallace 1991) is empty, none is needed;
// otherwise rays between points of the two ends estimate it, and the oracle charges what they may
// have missed. Errors that repeat from link to link (geometry, a shadow smeared over a receiver)
// are summed over a receiver's links, the random ones (rays that found nothing) in quadrature, and
// the worst links refined until the sum is within the receiver's allowance.
//
// Elements are the nodes of the patch trees (patch_mesh.hpp): shooting patches, their quarters,
// down to the patches, which end the refinement (the model's patch size bounds it). Between two
// elements the factor is exact at the receiver's corners (Lambert's contour formula,
// form_factors.hpp) and deposited linearly over it as in the progressive solver, so neighbouring
// nodes share values at their common corners; such a link is kept where the factor is linear to
// within the tolerance over an empty shaft (Haines & Wallace 1991), or where the receiver is a
// patch, whose visibility rays sample the source as the progressive solver's do.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <tuple>

#include <glm/geometric.hpp>

#include "core/parallel_for.hpp"
#include "core/sampling.hpp"
#include "form_factors.hpp"
#include "ibl/color.hpp"
#include "radiosity_solve.hpp"

namespace ibl::detail {

namespace {

using glm::dvec3;
using std::numbers::pi;

/// A reference to a node of the hierarchy: a cluster (this bit set, then its index in
/// Hierarchy::clusters) or an element (its index in PatchMesh::nodes).
constexpr std::uint32_t cluster_bit = 0x80000000u;
bool is_cluster(std::uint32_t ref) noexcept { return (ref & cluster_bit) != 0; }
std::uint32_t cluster_index(std::uint32_t ref) noexcept { return ref & ~cluster_bit; }

/// Σ_k w_k max(0, n·d_k) over weighted unit directions d_k (a cluster's members' normals, weighted
/// by their power B A), for any n, from the moments Σ w,
/// Σ w d and Σ w d dᵀ (per channel): the clamped cosine projected on spherical harmonics to order 2,
///     Σ_k w_k (1/4 + (n·d_k)/2 + (5/32)(3 (n·d_k)² - 1)).
struct CosineMoments {
    dvec3 sum{0.0};
    dvec3 first[3] = {dvec3(0.0), dvec3(0.0), dvec3(0.0)};
    /// xx, yy, zz, xy, xz, yz.
    dvec3 second[6] = {dvec3(0.0), dvec3(0.0), dvec3(0.0), dvec3(0.0), dvec3(0.0), dvec3(0.0)};

    void add(const dvec3& w, const dvec3& d) {
        sum += w;
        for (int i = 0; i < 3; ++i) first[i] += w * d[i];
        second[0] += w * (d.x * d.x), second[1] += w * (d.y * d.y), second[2] += w * (d.z * d.z);
        second[3] += w * (d.x * d.y), second[4] += w * (d.x * d.z), second[5] += w * (d.y * d.z);
    }
    void add(const CosineMoments& o) {
        sum += o.sum;
        for (int i = 0; i < 3; ++i) first[i] += o.first[i];
        for (int i = 0; i < 6; ++i) second[i] += o.second[i];
    }
    dvec3 clamped_cosine(const dvec3& n) const {
        const dvec3 along = n.x * first[0] + n.y * first[1] + n.z * first[2];
        const dvec3 square = n.x * n.x * second[0] + n.y * n.y * second[1] + n.z * n.z * second[2] +
                             2.0 * (n.x * n.y * second[3] + n.x * n.z * second[4] + n.y * n.z * second[5]);
        return glm::max(0.25 * sum + 0.5 * along + (5.0 / 32.0) * (3.0 * square - sum), dvec3(0.0));
    }
};

/// Irradiance at normal incidence arriving at a cluster from a direction (unit, towards the source).
struct Incoming {
    dvec3 direction;
    dvec3 irradiance;
};

/// A node of the cluster tree: two children, each a cluster or a shooting patch.
struct Cluster {
    dvec3 lo, hi;     ///< Bounds of the members' corners.
    dvec3 center;
    double radius;    ///< Half the bounds' diagonal.
    double area;      ///< The members' area.
    /// Every member faces `normal`; the rearmost of their planes is n·x = offset_min.
    bool flat;
    dvec3 normal;
    double offset_min;
    dvec3 normal_lo, normal_hi;  ///< Bounds of the members' normals, component by component.
    std::uint32_t children[2];
};

/// The error charged to a link for each end that is a cluster of members facing many ways: the
/// order-2 clamped cosine is within 0.1 of the true one, about a fifth of a typical cosine.
constexpr double orientation_error = 0.2;
/// The error charged to a link whose visibility rays are partly blocked.
constexpr double partial_visibility_error = 0.5;
/// The error charged to two elements with something between them, or each partly behind the
/// other: where the shadow or the horizon crosses the receiver is not known.
constexpr double occupied_shaft_error = 1.0;
/// Pairs of points whose rays estimate the visibility of a link with a cluster end, or between
/// two elements whose shaft is occupied.
constexpr int visibility_pairs = 16;
/// The random error charged to a link whose visibility rays were all free (or all blocked): an
/// occluder of a share p they all missed takes p (1 - p)^n of its light, at most about 1/n.
constexpr double unseen_occluder_error = 1.0 / visibility_pairs;
/// Below this share of the scene's mean irradiance, light is judged by this share instead of its
/// own (allowance()).
constexpr double dim_share = 0.1;

/// splitmix64 (Steele, Lea & Flood 2014): a small reproducible generator, seeded per link so that
/// a solve gives the same answer on any number of threads.
class Random {
public:
    explicit Random(std::uint64_t seed) : state_(seed) {}
    double uniform() { return double(splitmix64_mix(state_ += 0x9e3779b97f4a7c15ull) >> 11) * 0x1.0p-53; }

private:
    std::uint64_t state_;
};

/// How a link's light is found at each gather.
enum class Transfer : std::uint8_t {
    /// Two elements: weight[k] is the factor at the receiver's corner k (times visibility), and
    /// times the source's radiosity B the irradiance there.
    Factors,
    /// From a cluster, or an element too far to need its factor, to an element: weight[k] is
    /// visibility × cos θ_k / r_k² at corner k, times the source's intensity I towards it.
    IntensityAtCorners,
    /// To a cluster: weight[0] is visibility / r², times I the irradiance at normal incidence
    /// from `direction` (a flat cluster takes it times its cosine at once).
    IntensityToCluster,
    /// From a cluster of the distant hemisphere: `fixed`, summed exactly over its members when the
    /// link is made (their radiosity never changes).
    Fixed,
};

/// Light over a link: a receiver gathers it from a source every iteration. Single precision
/// where it is enough: a solve keeps millions.
struct Link {
    std::uint32_t receiver;
    std::uint32_t source;  ///< With hemisphere_bit set when it is in the hemisphere's hierarchy.
    Transfer transfer;
    bool split_receiver;   ///< Which end refinement splits.
    /// Unit, from the receiver's centre towards the source's.
    glm::vec3 direction;
    float weight[3];
    /// Fixed: the irradiance at an element receiver's corners; for a cluster [0], as
    /// IntensityToCluster delivers it.
    glm::vec3 fixed[3];
    /// Relative error of its estimate that repeats from link to link (geometry's approximations,
    /// a shadow smeared over the receiver): the errors of a receiver's links add up.
    float error;
    /// Relative error that is random (visibility rays that found nothing in the way): a
    /// receiver's add in quadrature.
    float noise = 0.0f;
    /// Luminance of the (mean) irradiance it brought at the last gather.
    float brought;
};

static_assert(sizeof(Link) <= 84, "a link's size decides a large solve's memory");

constexpr std::uint32_t hemisphere_bit = 0x40000000u;
bool in_hemisphere(std::uint32_t source) noexcept { return (source & hemisphere_bit) != 0; }
std::uint32_t without_mark(std::uint32_t source) noexcept { return source & ~hemisphere_bit; }

/// The nodes of one solve's hierarchy: the clusters above the shooting patches of its groups.
class Hierarchy {
public:
    Hierarchy(const PatchMesh& mesh, const std::vector<std::uint32_t>& roots) : mesh_(mesh) {
        // Shooting patches in one plane facing one way first form clusters of their own (exact
        // ones); those, and the rest, are then clustered by position.
        std::map<std::tuple<long long, long long, long long, long long>, std::vector<std::uint32_t>> planes;
        for (std::uint32_t r : roots) {
            const PatchTreeNode& node = mesh.nodes[r];
            const double offset = glm::dot(node.normal, node.corners[0]);
            planes[{std::llround(node.normal.x * 1e5), std::llround(node.normal.y * 1e5), std::llround(node.normal.z * 1e5),
                    std::llround(offset * 1e4)}]
                .push_back(r);
        }
        std::vector<Item> tops;
        for (auto& [key, members] : planes) {
            std::vector<Item> items;
            for (std::uint32_t r : members) items.push_back({r, element_centroid(r)});
            const std::uint32_t top = build(items, 0, items.size());
            tops.push_back({top, center(top)});
        }
        empty_ = tops.empty();
        if (!empty_) top_ = build(tops, 0, tops.size());
    }

    std::uint32_t top() const noexcept { return top_; }
    bool empty() const noexcept { return empty_; }
    const std::vector<Cluster>& clusters() const noexcept { return clusters_; }
    const Cluster& cluster(std::uint32_t ref) const { return clusters_[cluster_index(ref)]; }

    dvec3 center(std::uint32_t ref) const { return is_cluster(ref) ? cluster(ref).center : element_centroid(ref); }
    double radius(std::uint32_t ref) const {
        if (is_cluster(ref)) return cluster(ref).radius;
        const PatchTreeNode& node = mesh_.nodes[ref];
        const dvec3 c = element_centroid(ref);
        return std::max({glm::distance(c, node.corners[0]), glm::distance(c, node.corners[1]), glm::distance(c, node.corners[2])});
    }
    double area(std::uint32_t ref) const { return is_cluster(ref) ? cluster(ref).area : mesh_.nodes[ref].area; }
    bool splittable(std::uint32_t ref) const { return is_cluster(ref) || !mesh_.nodes[ref].leaf(); }

    /// A point on a shooting patch below `ref` whose front faces `toward`, chosen by area among
    /// those that might, with the patches to skip for rays from it; false when none faces it.
    bool sample(std::uint32_t ref, const dvec3& toward, Random& random, dvec3& point, IndexRange& skip) const {
        while (is_cluster(ref)) {
            const Cluster& c = cluster(ref);
            double w[2];
            for (int k = 0; k < 2; ++k) w[k] = can_face(c.children[k], toward) ? area(c.children[k]) : 0.0;
            if (w[0] + w[1] <= 0.0) return false;
            ref = c.children[random.uniform() * (w[0] + w[1]) < w[0] ? 0 : 1];
        }
        const PatchTreeNode& node = mesh_.nodes[ref];
        if (glm::dot(node.normal, toward) <= 0.0) return false;
        // Uniform in the triangle (Turk 1990's square-root mapping).
        const double s = std::sqrt(random.uniform()), t = random.uniform();
        point = node.corners[0] * (1.0 - s) + node.corners[1] * (s * (1.0 - t)) + node.corners[2] * (s * t);
        skip = {node.first_patch, node.first_patch + node.patch_count};
        return true;
    }

private:
    struct Item {
        std::uint32_t ref;
        dvec3 center;
    };

    dvec3 element_centroid(std::uint32_t ref) const {
        const PatchTreeNode& node = mesh_.nodes[ref];
        return (node.corners[0] + node.corners[1] + node.corners[2]) / 3.0;
    }

    bool can_face(std::uint32_t ref, const dvec3& toward) const {
        if (!is_cluster(ref)) return glm::dot(mesh_.nodes[ref].normal, toward) > 0.0;
        // The largest n·toward over the box of the members' normals.
        const Cluster& c = cluster(ref);
        double most = 0.0;
        for (int i = 0; i < 3; ++i) most += std::max(c.normal_lo[i] * toward[i], c.normal_hi[i] * toward[i]);
        return most > 0.0;
    }

    /// Median split along the longest axis of the items' centres (a balanced tree, depth log₂ n).
    std::uint32_t build(std::vector<Item>& items, std::size_t begin, std::size_t end) {
        if (end - begin == 1) return items[begin].ref;
        dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
        for (std::size_t i = begin; i < end; ++i) lo = glm::min(lo, items[i].center), hi = glm::max(hi, items[i].center);
        const dvec3 extent = hi - lo;
        const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
        const std::size_t middle = begin + (end - begin) / 2;
        std::nth_element(items.begin() + std::ptrdiff_t(begin), items.begin() + std::ptrdiff_t(middle),
                         items.begin() + std::ptrdiff_t(end),
                         [axis](const Item& a, const Item& b) { return a.center[axis] < b.center[axis]; });
        const std::uint32_t a = build(items, begin, middle), b = build(items, middle, end);
        return join(a, b);
    }

    std::uint32_t join(std::uint32_t a, std::uint32_t b) {
        Cluster c;
        c.children[0] = a, c.children[1] = b;
        c.lo = dvec3(std::numeric_limits<double>::max()), c.hi = -c.lo;
        c.area = 0.0;
        c.flat = true;
        c.offset_min = std::numeric_limits<double>::max();
        c.normal_lo = dvec3(1.0), c.normal_hi = dvec3(-1.0);
        for (std::uint32_t ref : {a, b}) {
            dvec3 n;
            if (is_cluster(ref)) {
                const Cluster& k = cluster(ref);
                c.lo = glm::min(c.lo, k.lo), c.hi = glm::max(c.hi, k.hi);
                c.area += k.area;
                c.flat = c.flat && k.flat;
                n = k.normal;
                c.offset_min = std::min(c.offset_min, k.offset_min);
                c.normal_lo = glm::min(c.normal_lo, k.normal_lo), c.normal_hi = glm::max(c.normal_hi, k.normal_hi);
            } else {
                const PatchTreeNode& node = mesh_.nodes[ref];
                for (const dvec3& p : node.corners) c.lo = glm::min(c.lo, p), c.hi = glm::max(c.hi, p);
                c.area += node.area;
                n = node.normal;
                c.offset_min = std::min(c.offset_min, glm::dot(n, node.corners[0]));
                c.normal_lo = glm::min(c.normal_lo, n), c.normal_hi = glm::max(c.normal_hi, n);
            }
            if (ref == a) c.normal = n;
            else c.flat = c.flat && glm::dot(c.normal, n) > 1.0 - 1e-9;
        }
        c.center = 0.5 * (c.lo + c.hi);
        c.radius = 0.5 * glm::length(c.hi - c.lo);
        clusters_.push_back(c);
        return std::uint32_t(clusters_.size() - 1) | cluster_bit;
    }

    const PatchMesh& mesh_;
    std::vector<Cluster> clusters_;
    std::uint32_t top_ = 0;
    bool empty_ = true;
};

class HierarchicalSolve {
public:
    HierarchicalSolve(const RadiosityModelData& data, const RadiositySolveOptions& options)
        : mesh_(data.mesh),
          options_(options),
          mask_(group_mask(options.exclude)),
          scene_{data.mesh, data.bvh, visibility_mask(mask_), data.margin},
          scene_roots_(roots(false)),
          hemisphere_roots_(roots(true)),
          receivers_(mesh_, scene_roots_),
          sources_(mesh_, hemisphere_roots_) {}

    SolvedPatches run() {
        SolvedPatches out;
        const std::vector<RadiosityPatch>& patches = mesh_.patches;
        out.radiosity.assign(patches.size(), dvec3(0.0));
        out.irradiance.assign(patches.size(), dvec3(0.0));
        RadiosityReport& report = out.report;
        node_b_.assign(mesh_.nodes.size(), dvec3(0.0));
        deposits_.assign(mesh_.nodes.size(), CornerIrradiance{dvec3(0.0), dvec3(0.0), dvec3(0.0)});
        for (const std::vector<std::uint32_t>* list : {&scene_roots_, &hemisphere_roots_})
            for (std::uint32_t r : *list) {
                const PatchTreeNode& node = mesh_.nodes[r];
                report.patches += node.patch_count;
                report.emitted_power += patches[node.first_patch].emission * node.area;
                for (std::uint32_t i = node.first_patch; i < node.first_patch + node.patch_count; ++i)
                    out.radiosity[i] = patches[i].emission;
            }
        report.shooters = scene_roots_.size() + hemisphere_roots_.size();
        if (receivers_.empty() || !(luminance(report.emitted_power) > 0.0)) {
            report.converged = true;
            return out;
        }
        pull(out.radiosity);

        // The first links take no account of the light (nothing is known of it yet): only where
        // geometry demands, the hierarchy is opened. The first gather then measures the light and
        // every later round refines what carries too much error.
        SolveProgress progress(options_);
        std::vector<Link> links;
        std::vector<std::pair<std::uint32_t, std::uint32_t>> first = {{receivers_.top(), receivers_.top()}};
        if (!sources_.empty()) first.push_back({receivers_.top(), sources_.top() | hemisphere_bit});
        refine_pairs(first, links);
        std::vector<dvec3> previous = out.radiosity;
        double reference = 0.0, change = 0.0;
        while (report.steps < options_.max_steps) {
            gather(links);
            push(out.irradiance);
            change = 0.0;
            reference = 0.0;
            double irradiance_sum = 0.0, area = 0.0;
            for (std::uint32_t r : scene_roots_) {
                const PatchTreeNode& node = mesh_.nodes[r];
                for (std::uint32_t i = node.first_patch; i < node.first_patch + node.patch_count; ++i) {
                    const RadiosityPatch& p = patches[i];
                    out.radiosity[i] = p.emission + p.albedo * out.irradiance[i];
                    change += std::abs(luminance(out.radiosity[i]) - luminance(previous[i])) * p.area;
                    reference += (luminance(p.emission) + luminance(out.irradiance[i])) * p.area;
                    irradiance_sum += luminance(out.irradiance[i]) * p.area;
                    area += p.area;
                }
            }
            pull(out.radiosity);
            ++report.steps;
            mean_irradiance_ = irradiance_sum / area;
            // Refinement that stakes less than the threshold's share of the power cannot change
            // the answer by more than the iterations already may: the solve is done.
            const double at_stake = recheck(links);
            const double share = reference > 0.0 ? change / reference : 0.0;
            progress.update(report.steps, progress.log_advance(share));
            report.unshot_share = share;
            if (share <= options_.threshold && at_stake <= options_.threshold * reference) break;
            std::swap(previous, out.radiosity);
            out.radiosity = previous;
        }
        report.converged = report.unshot_share <= options_.threshold;
        report.reference_power = reference;
        report.links = links.size();

        // Cohen et al. 1988's ambient term from what the last iteration still changed: that
        // change spread evenly and interreflected, R = 1 / (1 - ρ̄).
        dvec3 changed(0.0), albedo(0.0);
        double area = 0.0;
        for (std::uint32_t r : scene_roots_) {
            const PatchTreeNode& node = mesh_.nodes[r];
            for (std::uint32_t i = node.first_patch; i < node.first_patch + node.patch_count; ++i) {
                changed += glm::abs(out.radiosity[i] - previous[i]) * patches[i].area;
                albedo += patches[i].albedo * patches[i].area;
                area += patches[i].area;
            }
        }
        out.ambient = changed / area / (dvec3(1.0) - albedo / area);
        return out;
    }

private:
    /// The shooting patches that take part: the distant hemisphere's (sources only) or the rest.
    std::vector<std::uint32_t> roots(bool hemisphere) const {
        std::vector<std::uint32_t> out;
        for (std::uint32_t r : mesh_.shooters) {
            const RadiosityPatch& p = mesh_.patches[mesh_.nodes[r].first_patch];
            if (mask_ & (1u << unsigned(p.group))) continue;
            if ((p.group == SurfaceGroup::Hemisphere) != hemisphere) continue;
            // A hemisphere triangle that sends nothing can be left out altogether.
            if (hemisphere && !(luminance(p.emission) > 0.0)) continue;
            out.push_back(r);
        }
        return out;
    }

    // --- Sending and receiving -------------------------------------------------------------

    /// Radiant intensity of a source towards `toward` (W/sr per channel).
    dvec3 intensity(std::uint32_t ref, const dvec3& toward) const {
        if (!is_cluster(ref)) {
            const PatchTreeNode& node = mesh_.nodes[ref];
            return node_b_[ref] * (node.area * std::max(0.0, glm::dot(node.normal, toward)) / pi);
        }
        const std::uint32_t k = cluster_index(ref);
        const Cluster& c = receivers_.clusters()[k];
        const CosineMoments& m = cluster_sends_[k];
        if (c.flat) return m.sum * (std::max(0.0, glm::dot(c.normal, toward)) / pi);
        return m.clamped_cosine(toward) / pi;
    }

    using Delivery = std::array<dvec3, 3>;

    /// What the link brings with the radiosity as it stands: irradiance at an element receiver's
    /// corners, or in [0] what a cluster receiver takes (Transfer).
    Delivery delivery(const Link& link) const {
        const std::uint32_t source = without_mark(link.source);
        switch (link.transfer) {
            case Transfer::Factors: {
                const dvec3& b = node_b_[source];
                return {double(link.weight[0]) * b, double(link.weight[1]) * b, double(link.weight[2]) * b};
            }
            case Transfer::IntensityAtCorners: {
                const dvec3 i = intensity(source, -dvec3(link.direction));
                return {double(link.weight[0]) * i, double(link.weight[1]) * i, double(link.weight[2]) * i};
            }
            case Transfer::IntensityToCluster: {
                double w = double(link.weight[0]);
                const Cluster& c = receivers_.cluster(link.receiver);
                if (c.flat) w *= std::max(0.0, glm::dot(c.normal, dvec3(link.direction)));
                return {w * intensity(source, -dvec3(link.direction)), dvec3(0.0), dvec3(0.0)};
            }
            case Transfer::Fixed:
                return {dvec3(link.fixed[0]), dvec3(link.fixed[1]), dvec3(link.fixed[2])};
        }
        return {};
    }

    double brought(const Link& link, const Delivery& d) const {
        if (is_cluster(link.receiver)) return luminance(d[0]);
        return luminance((d[0] + d[1] + d[2]) / 3.0);
    }

    static bool by_receiver(const Link& a, const Link& b) { return a.receiver < b.receiver; }

    void gather(std::vector<Link>& links) {
        for (CornerIrradiance& d : deposits_) d = {dvec3(0.0), dvec3(0.0), dvec3(0.0)};
        for (auto& list : cluster_receives_) list.clear();
        cluster_receives_.resize(receivers_.clusters().size());
        cluster_receives_flat_.assign(receivers_.clusters().size(), dvec3(0.0));
        if (!std::is_sorted(links.begin(), links.end(), by_receiver)) std::sort(links.begin(), links.end(), by_receiver);
        std::vector<std::size_t> starts;
        for (std::size_t i = 0; i < links.size(); ++i)
            if (i == 0 || links[i].receiver != links[i - 1].receiver) starts.push_back(i);
        starts.push_back(links.size());
        parallel_for(
            std::int64_t(starts.size() - 1),
            [&](std::int64_t begin, std::int64_t end) {
                for (std::int64_t g = begin; g < end; ++g)
                    for (std::size_t i = starts[g]; i < starts[g + 1]; ++i) receive(links[i]);
            },
            64);
    }

    void receive(Link& link) {
        const Delivery d = delivery(link);
        link.brought = float(brought(link, d));
        if (!is_cluster(link.receiver)) {
            for (int k = 0; k < 3; ++k) deposits_[link.receiver][k] += d[k];
            return;
        }
        const std::uint32_t k = cluster_index(link.receiver);
        if (receivers_.clusters()[k].flat) cluster_receives_flat_[k] += d[0];
        else cluster_receives_[k].push_back({dvec3(link.direction), d[0]});
    }

    /// Cluster deposits down to the shooting patches, then every patch tree's down to its patches.
    void push(std::vector<dvec3>& irradiance) {
        std::vector<std::pair<std::uint32_t, dvec3>> inherited;  // shooting patch, uniform irradiance
        std::vector<Incoming> incoming;
        push_cluster(receivers_.top(), incoming, dvec3(0.0), inherited);
        if (!is_cluster(receivers_.top())) inherited.push_back({receivers_.top(), dvec3(0.0)});
        parallel_for(
            std::int64_t(inherited.size()),
            [&](std::int64_t begin, std::int64_t end) {
                for (std::int64_t k = begin; k < end; ++k) {
                    const dvec3 u = inherited[k].second;
                    push_down(mesh_, inherited[k].first, {u, u, u}, deposits_, irradiance);
                }
            },
            16);
    }

    /// Light received by the cluster and its ancestors goes to each member by its own cosine
    /// (exactly: the incoming directions are kept, not a summary of them).
    void push_cluster(std::uint32_t ref, std::vector<Incoming>& incoming, dvec3 flat,
                      std::vector<std::pair<std::uint32_t, dvec3>>& inherited) const {
        if (!is_cluster(ref)) return;
        const std::uint32_t k = cluster_index(ref);
        const Cluster& c = receivers_.clusters()[k];
        const std::size_t kept = incoming.size();
        incoming.insert(incoming.end(), cluster_receives_[k].begin(), cluster_receives_[k].end());
        flat += cluster_receives_flat_[k];
        // Below a flat cluster every member has its normal: the directions reduce to one
        // irradiance for all, and nothing is left to pass on as directions.
        std::vector<Incoming> none;
        std::vector<Incoming>& below = c.flat ? none : incoming;
        if (c.flat) flat += irradiance_from(incoming, c.normal);
        for (std::uint32_t child : c.children) {
            if (is_cluster(child)) push_cluster(child, below, flat, inherited);
            else inherited.push_back({child, flat + irradiance_from(below, mesh_.nodes[child].normal)});
        }
        incoming.resize(kept);
    }

    static dvec3 irradiance_from(const std::vector<Incoming>& incoming, const dvec3& normal) {
        dvec3 sum(0.0);
        for (const Incoming& in : incoming) sum += in.irradiance * std::max(0.0, glm::dot(normal, in.direction));
        return sum;
    }

    /// Patch radiosity up the patch trees (area-weighted means) and into the clusters' moments.
    void pull(const std::vector<dvec3>& radiosity) {
        for (const std::vector<std::uint32_t>* list : {&scene_roots_, &hemisphere_roots_})
            parallel_for(
                std::int64_t(list->size()),
                [&](std::int64_t begin, std::int64_t end) {
                    for (std::int64_t k = begin; k < end; ++k) pull_element((*list)[k], radiosity);
                },
                64);
        cluster_sends_.assign(receivers_.clusters().size(), CosineMoments());
        if (is_cluster(receivers_.top())) pull_cluster(receivers_.top());
    }

    void pull_element(std::uint32_t index, const std::vector<dvec3>& radiosity) {
        const PatchTreeNode& node = mesh_.nodes[index];
        if (node.leaf()) {
            node_b_[index] = radiosity[node.first_patch];
            return;
        }
        dvec3 sum(0.0);
        for (std::uint32_t c = 0; c < 4; ++c) {
            pull_element(node.first_child + c, radiosity);
            sum += node_b_[node.first_child + c] * mesh_.nodes[node.first_child + c].area;
        }
        node_b_[index] = sum / node.area;
    }

    void pull_cluster(std::uint32_t ref) {
        CosineMoments& m = cluster_sends_[cluster_index(ref)];
        for (std::uint32_t child : receivers_.cluster(ref).children) {
            if (is_cluster(child)) {
                pull_cluster(child);
                m.add(cluster_sends_[cluster_index(child)]);
            } else {
                const PatchTreeNode& node = mesh_.nodes[child];
                m.add(node_b_[child] * node.area, node.normal);
            }
        }
    }

    // --- Refinement --------------------------------------------------------------------------

    /// Links (or their refinements) for pairs of receiver and source refs; the source carries
    /// hemisphere_bit when it is in the hemisphere's hierarchy. Spread over threads.
    void refine_pairs(const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs, std::vector<Link>& links) {
        std::mutex mutex;
        parallel_for(
            std::int64_t(pairs.size()),
            [&](std::int64_t begin, std::int64_t end) {
                std::vector<Link> found;
                for (std::int64_t k = begin; k < end; ++k) refine(pairs[k].first, pairs[k].second, found);
                const std::lock_guard<std::mutex> lock(mutex);
                links.insert(links.end(), found.begin(), found.end());
            },
            1);
    }

    /// The error allowed in light of irradiance `brought` (luminance): `tolerance` of it, but never
    /// less than of a tenth of the scene's mean, so that deep shadows stay coarse where their
    /// light is too dim to see.
    double allowance(double brought) const {
        return options_.tolerance * std::max(brought, dim_share * mean_irradiance_);
    }

    bool can_split(const Link& link) const {
        return link.split_receiver ? receivers_.splittable(link.receiver)
                                   : hierarchy_of(link.source).splittable(without_mark(link.source));
    }

    /// Re-judges every link with the light of the last iteration; refines those above the
    /// tolerance. Returns the power (luminance, W) at stake in those refined: the light they
    /// brought times their error, over their receivers' areas.
    double recheck(std::vector<Link>& links) {
        // Links come sorted by receiver (gather). A receiver's errors add up, often with one sign
        // (the same occluder missed by each of 256 sky links), so they are judged together: the
        // worst are refined until what is left is within the receiver's allowance.
        std::vector<char> refine(links.size(), 0);
        std::vector<std::size_t> order;
        auto worst = [&](std::size_t i) { return (links[i].error + links[i].noise) * links[i].brought; };
        for (std::size_t a = 0; a < links.size();) {
            std::size_t b = a;
            double total = 0.0, error = 0.0, noise = 0.0;  // noise: the sum of squares
            order.clear();
            for (; b < links.size() && links[b].receiver == links[a].receiver; ++b) {
                total += links[b].brought;
                if (!can_split(links[b])) continue;
                error += links[b].error * links[b].brought;
                noise += links[b].noise * links[b].noise * links[b].brought * links[b].brought;
                order.push_back(b);
            }
            const double allowed = allowance(total);
            if (error + std::sqrt(noise) > allowed) {
                std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return worst(x) > worst(y); });
                for (std::size_t k = 0; k < order.size() && error + std::sqrt(std::max(noise, 0.0)) > allowed; ++k) {
                    const Link& l = links[order[k]];
                    refine[order[k]] = 1;
                    error -= l.error * l.brought;
                    noise -= l.noise * l.noise * l.brought * l.brought;
                }
            }
            a = b;
        }
        std::vector<Link> split;
        std::size_t kept = 0;
        double at_stake = 0.0;
        for (std::size_t i = 0; i < links.size(); ++i) {
            if (refine[i]) {
                at_stake += (links[i].error + links[i].noise) * links[i].brought * receivers_.area(links[i].receiver);
                split.push_back(links[i]);
            } else {
                links[kept++] = links[i];
            }
        }
        links.resize(kept);
        if (split.empty()) return 0.0;
        std::mutex mutex;
        parallel_for(
            std::int64_t(split.size()),
            [&](std::int64_t begin, std::int64_t end) {
                std::vector<Link> found;
                for (std::int64_t k = begin; k < end; ++k)
                    split_pair(split[k].receiver, split[k].source, split[k].split_receiver, found);
                const std::lock_guard<std::mutex> lock(mutex);
                links.insert(links.end(), found.begin(), found.end());
            },
            1);
        // Kept sorted by receiver for the next gather.
        std::sort(links.begin() + std::ptrdiff_t(kept), links.end(), by_receiver);
        std::inplace_merge(links.begin(), links.begin() + std::ptrdiff_t(kept), links.end(), by_receiver);
        return at_stake;
    }

    /// The hierarchy a (marked) source ref belongs to.
    const Hierarchy& hierarchy_of(std::uint32_t source) const { return in_hemisphere(source) ? sources_ : receivers_; }

    /// The children of a ref: a cluster's two, an element's four quarters.
    void children(std::uint32_t ref, const Hierarchy& h, std::vector<std::uint32_t>& out) const {
        out.clear();
        if (is_cluster(ref)) {
            const Cluster& c = h.cluster(ref);
            out.assign(std::begin(c.children), std::end(c.children));
        } else {
            const PatchTreeNode& node = mesh_.nodes[ref];
            for (std::uint32_t c = 0; c < 4; ++c) out.push_back(node.first_child + c);
        }
    }

    /// Refines (receiver, source) by splitting one end. `source` may carry hemisphere_bit.
    void split_pair(std::uint32_t receiver, std::uint32_t source, bool split_receiver, std::vector<Link>& out) {
        std::vector<std::uint32_t> parts;
        if (split_receiver) {
            children(receiver, receivers_, parts);
            for (std::uint32_t r : parts) refine(r, source, out);
        } else {
            const std::uint32_t mark = source & hemisphere_bit;
            children(without_mark(source), hierarchy_of(source), parts);
            for (std::uint32_t s : parts) refine(receiver, s | mark, out);
        }
    }

    /// How much of a candidate link's visibility is still to be found.
    enum class Visibility {
        Known,     ///< In its weights already (a patch receiving from an element), or nothing is in the way.
        Shaft,     ///< Two elements facing each other: free if their shaft is empty, else sampled by rays.
        Rays,      ///< Sampled by rays.
    };

    /// Adds the link between receiver and source, or its refinement; nothing where no light passes.
    /// Visibility costs rays, so it is found last, only for links that may be kept.
    void refine(std::uint32_t receiver, std::uint32_t source, std::vector<Link>& out) {
        const bool hemisphere = in_hemisphere(source);
        const std::uint32_t plain_source = without_mark(source);
        const Hierarchy& from = hierarchy_of(source);
        if (!hemisphere && receiver == plain_source && !is_cluster(receiver)) return;  // A flat element sees nothing of itself.
        // Nothing passes where either end lies behind the other's planes.
        if (behind(receiver, receivers_, plain_source, from) || behind(plain_source, from, receiver, receivers_)) return;
        Link link;
        link.receiver = receiver, link.source = source;
        const double r_radius = receivers_.radius(receiver), s_radius = from.radius(plain_source);
        const bool r_splittable = receivers_.splittable(receiver), s_splittable = from.splittable(plain_source);
        // Split the larger end, if it can be.
        link.split_receiver = r_splittable && (!s_splittable || r_radius >= s_radius);
        Visibility visibility;
        if (!is_cluster(receiver) && !is_cluster(plain_source)) {
            if (!element_link(receiver, plain_source, link, visibility)) return;
        } else {
            const dvec3 rc = receivers_.center(receiver), sc = from.center(plain_source);
            const double d = glm::distance(rc, sc);
            if (!(d > r_radius + s_radius)) {
                // Too close for one centre to stand for either end: always refined.
                split_pair(receiver, source, link.split_receiver, out);
                return;
            }
            cluster_link(receiver, plain_source, hemisphere, d, link);
            visibility = Visibility::Rays;
        }
        // Judged by the light it would bring unoccluded: a link that rays find wholly blocked may
        // still pass light through gaps they missed, and is refined when that light matters.
        const double free = brought(link, delivery(link));
        const double allowed = allowance(free);
        auto too_coarse = [&](double error) {
            return (link.split_receiver ? r_splittable : s_splittable) && error * free > allowed;
        };
        if (too_coarse(link.error)) {
            split_pair(receiver, source, link.split_receiver, out);
            return;
        }
        if (visibility == Visibility::Shaft) {
            const ShooterTriangle shooter = shooter_of(mesh_.nodes[plain_source], emits(plain_source));
            if (shaft_occupied(scene_, mesh_.nodes[receiver], shooter)) {
                link.error = occupied_shaft_error;
                visibility = Visibility::Rays;
            } else {
                visibility = Visibility::Known;
            }
        }
        double v = 1.0;  // what rays find of the unoccluded light
        if (visibility == Visibility::Rays) {
            if (too_coarse(link.error + unseen_occluder_error)) {
                split_pair(receiver, source, link.split_receiver, out);
                return;
            }
            v = sampled_visibility(receiver, source);
            const bool partial = 0.0 < v && v < 1.0;
            if (partial) link.error += partial_visibility_error;
            else link.noise = unseen_occluder_error;
            // A shadow's edge is a feature of the receiver: where visibility is partial, splitting
            // the receiver finds it; splitting the source only narrows the penumbra.
            if (partial && r_splittable) link.split_receiver = true;
            if (too_coarse(link.error + link.noise)) {
                split_pair(receiver, source, link.split_receiver, out);
                return;
            }
            if (!(v > 0.0)) return;
            for (float& w : link.weight) w = float(w * v);
            for (glm::vec3& f : link.fixed) f *= float(v);
        }
        link.brought = float(free * v);
        out.push_back(link);
    }

    bool emits(std::uint32_t element) const {
        return luminance(mesh_.patches[mesh_.nodes[element].first_patch].emission) > 0.0;
    }

    /// Is every point of `ref` (of hierarchy h) on or behind every plane of `flat` (of flat_h), so
    /// that no light passes between them? False when `flat` is a cluster facing many ways. A
    /// thousandth of a millimetre of slack keeps coplanar nodes apart in rounding.
    bool behind(std::uint32_t ref, const Hierarchy& h, std::uint32_t flat, const Hierarchy& flat_h) const {
        dvec3 n;
        double offset;
        if (is_cluster(flat)) {
            const Cluster& c = flat_h.cluster(flat);
            if (!c.flat) return false;
            n = c.normal, offset = c.offset_min;
        } else {
            n = mesh_.nodes[flat].normal, offset = glm::dot(n, mesh_.nodes[flat].corners[0]);
        }
        if (!is_cluster(ref)) {
            for (const dvec3& p : mesh_.nodes[ref].corners)
                if (glm::dot(n, p) > offset + 1e-6) return false;
            return true;
        }
        const Cluster& c = h.cluster(ref);
        const dvec3 far(n.x > 0 ? c.hi.x : c.lo.x, n.y > 0 ? c.hi.y : c.lo.y, n.z > 0 ? c.hi.z : c.lo.z);
        return glm::dot(n, far) <= offset + 1e-6;
    }

    /// Between two elements: exact factors at the receiver's corners, unoccluded (`visibility`
    /// says what is left to find). False when no light passes.
    bool element_link(std::uint32_t receiver, std::uint32_t source, Link& link, Visibility& visibility) const {
        const PatchTreeNode& r = mesh_.nodes[receiver];
        const ShooterTriangle shooter = shooter_of(mesh_.nodes[source], emits(source));
        const dvec3 rc = (r.corners[0] + r.corners[1] + r.corners[2]) / 3.0;
        link.transfer = Transfer::Factors;
        link.direction = glm::vec3(glm::normalize(shooter.centroid - rc));
        for (glm::vec3& f : link.fixed) f = glm::vec3(0.0f);
        if (r.leaf()) {
            // A patch: uniform over it, visibility sampled from its centroid over the source as
            // the progressive solver samples it; nothing left to refine on this side.
            double f = unoccluded_form_factor(rc, r.normal, shooter);
            if (!(f > 0.0)) return false;
            const int split = visibility_split(rc, shooter);
            if (split < 2 || shaft_occupied(scene_, r, shooter)) f *= visible_share(scene_, r.first_patch, shooter, split);
            for (float& w : link.weight) w = float(f);
            link.error = 0.0f;
            visibility = Visibility::Known;
            return f > 0.0;
        }
        const Facing facing = detail::facing(r, shooter);
        if (facing == Facing::Away) return false;
        if (facing == Facing::Ahead) {
            const CornerFactors f = corner_form_factors(r, shooter);
            for (int k = 0; k < 3; ++k) link.weight[k] = float(f.at_corner[k]);
            link.error = float(f.departure());
            link.split_receiver = true;  // The factor's change over the receiver is the error.
            visibility = Visibility::Shaft;
            return true;
        }
        // Part of each behind the other: each corner's factor to what it sees of the source,
        // refined where it carries light, since the horizon may cross the receiver anywhere.
        for (int k = 0; k < 3; ++k) link.weight[k] = float(unoccluded_form_factor(r.corners[k], r.normal, shooter));
        if (link.weight[0] + link.weight[1] + link.weight[2] <= 0.0f) {
            const double f = unoccluded_form_factor(rc, r.normal, shooter);
            if (!(f > 0.0)) return false;
            for (float& w : link.weight) w = float(f);
        }
        link.error = occupied_shaft_error;
        visibility = Visibility::Rays;
        return true;
    }

    /// With a cluster at one end: its centre stands for it, except for the distant hemisphere's,
    /// whose members are summed exactly. Unoccluded; the oracle charges the distance and the
    /// orientations of a sending cluster's members (visibility is added by refine).
    void cluster_link(std::uint32_t receiver, std::uint32_t source, bool hemisphere, double d, Link& link) const {
        const Hierarchy& from = hierarchy_of(link.source);
        const dvec3 rc = receivers_.center(receiver), sc = from.center(source);
        link.direction = glm::vec3((sc - rc) / d);
        const double size = (receivers_.radius(receiver) + from.radius(source)) / d;
        link.error = float(size * size);
        for (float& w : link.weight) w = 0.0f;
        for (glm::vec3& f : link.fixed) f = glm::vec3(0.0f);
        if (hemisphere && is_cluster(source)) {
            link.transfer = Transfer::Fixed;
            link.error = float(fix_hemisphere(receiver, source, link));
            return;
        }
        // A receiving cluster's members each take their own cosine (push_cluster); a sending one
        // facing many ways sends by its moments.
        if (is_cluster(source) && !from.cluster(source).flat) link.error += orientation_error;
        if (is_cluster(receiver)) {
            link.transfer = Transfer::IntensityToCluster;
            link.weight[0] = float(1.0 / (d * d));
            return;
        }
        link.transfer = Transfer::IntensityAtCorners;
        const PatchTreeNode& r = mesh_.nodes[receiver];
        for (int k = 0; k < 3; ++k) {
            const dvec3 to = sc - r.corners[k];
            const double r2 = glm::dot(to, to);
            link.weight[k] = float(std::max(0.0, glm::dot(r.normal, to)) / (r2 * std::sqrt(r2)));
        }
    }

    /// Fills link.fixed with the unoccluded light of a hemisphere cluster's triangles, each on its
    /// own: exact factors at an element's corners or a flat cluster's centre, else each triangle's
    /// intensity over its own distance. Returns the relative error left: how far that departs from
    /// linear over an element, or the receiver's size for its distance.
    double fix_hemisphere(std::uint32_t receiver, std::uint32_t source, Link& link) const {
        std::vector<std::uint32_t> triangles;
        hemisphere_members(source, triangles);
        dvec3 fixed[3] = {dvec3(0.0), dvec3(0.0), dvec3(0.0)};
        auto store = [&] {
            for (int k = 0; k < 3; ++k) link.fixed[k] = glm::vec3(fixed[k]);
        };
        if (!is_cluster(receiver)) {
            const PatchTreeNode& r = mesh_.nodes[receiver];
            const dvec3 rc = (r.corners[0] + r.corners[1] + r.corners[2]) / 3.0;
            dvec3 at_centroid(0.0);
            for (std::uint32_t t : triangles) {
                const ShooterTriangle shooter = shooter_of(mesh_.nodes[t], true);
                const dvec3& b = node_b_[t];
                for (int k = 0; k < 3; ++k) fixed[k] += b * unoccluded_form_factor(r.corners[k], r.normal, shooter);
                at_centroid += b * unoccluded_form_factor(rc, r.normal, shooter);
            }
            store();
            const double c = luminance(at_centroid), mean = luminance((fixed[0] + fixed[1] + fixed[2]) / 3.0);
            return c > 0.0 ? std::abs(c - mean) / c : 0.0;
        }
        const Cluster& c = receivers_.cluster(receiver);
        dvec3 direction(0.0);
        for (std::uint32_t t : triangles) {
            const ShooterTriangle shooter = shooter_of(mesh_.nodes[t], true);
            if (c.flat) {
                fixed[0] += node_b_[t] * unoccluded_form_factor(c.center, c.normal, shooter);
            } else {
                const dvec3 to = shooter.centroid - c.center;
                const double r2 = glm::dot(to, to);
                const dvec3 w = intensity(t, -to / std::sqrt(r2)) / r2;
                fixed[0] += w;
                direction += luminance(w) * to / std::sqrt(r2);
            }
        }
        store();
        if (!c.flat && glm::length(direction) > 0.0) link.direction = glm::vec3(glm::normalize(direction));
        const double size = c.radius / glm::distance(c.center, sources_.center(source));
        return size * size;
    }

    void hemisphere_members(std::uint32_t ref, std::vector<std::uint32_t>& out) const {
        if (!is_cluster(ref)) {
            out.push_back(ref);
            return;
        }
        for (std::uint32_t child : sources_.cluster(ref).children) hemisphere_members(child, out);
    }

    /// The share of rays between points of the two ends (each on a member that faces the other's
    /// centre) that nothing blocks.
    double sampled_visibility(std::uint32_t receiver, std::uint32_t source) const {
        const std::uint32_t plain = without_mark(source);
        const Hierarchy& from = hierarchy_of(source);
        const dvec3 rc = receivers_.center(receiver), sc = from.center(plain);
        const dvec3 toward = glm::normalize(sc - rc);
        Random random(std::uint64_t(receiver) * 0x9e3779b97f4a7c15ull ^ std::uint64_t(source) * 0xc2b2ae3d27d4eb4full);
        // Random descents may end on members facing away; a few more tries make up for them.
        int tried = 0, visible = 0;
        for (int attempt = 0; attempt < 4 * visibility_pairs && tried < visibility_pairs; ++attempt) {
            dvec3 x, y;
            IndexRange skip_x, skip_y;
            if (!receivers_.sample(receiver, toward, random, x, skip_x) || !from.sample(plain, -toward, random, y, skip_y))
                continue;
            ++tried;
            if (!scene_.bvh.occluded(x, y, skip_x, skip_y, scene_.excluded_groups, scene_.margin)) ++visible;
        }
        // No pair of members faces the other end's centre: no evidence of anything in the way.
        return tried > 0 ? double(visible) / tried : 1.0;
    }

    const PatchMesh& mesh_;
    const RadiositySolveOptions& options_;
    const std::uint32_t mask_;
    const FormFactorScene scene_;
    const std::vector<std::uint32_t> scene_roots_, hemisphere_roots_;
    const Hierarchy receivers_;  ///< Everything but the hemisphere: it receives, reflects and sends.
    const Hierarchy sources_;    ///< The distant hemisphere: it only sends.
    /// Mean irradiance (luminance) over the receivers after the last gather; infinite before the
    /// first, so that the first links are as coarse as geometry allows.
    double mean_irradiance_ = std::numeric_limits<double>::infinity();

    std::vector<dvec3> node_b_;  ///< Mean radiosity of every patch tree node.
    std::vector<CornerIrradiance> deposits_;
    std::vector<CosineMoments> cluster_sends_;            ///< Σ B A over the members' normals.
    std::vector<std::vector<Incoming>> cluster_receives_;  ///< Clusters facing many ways.
    std::vector<dvec3> cluster_receives_flat_;             ///< Flat clusters: Σ w max(0, n·ω).
};

}  // namespace

SolvedPatches solve_hierarchical(const RadiosityModelData& data, const RadiositySolveOptions& options) {
    return HierarchicalSolve(data, options).run();
}

}  // namespace ibl::detail
