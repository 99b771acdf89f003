// RadiosityModel: the meshed patches, the BVH over them, and the queries that need no solve.
#include "radiosity_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "form_factors.hpp"
#include "ibl/error.hpp"
#include "core/parallel_for.hpp"

namespace ibl {

using glm::dvec3;

namespace detail {

namespace {

TriangleBvh build_bvh(const PatchMesh& mesh) {
    std::vector<dvec3> corners;
    std::vector<std::uint8_t> groups;
    corners.reserve(3 * mesh.patches.size());
    groups.reserve(mesh.patches.size());
    for (const RadiosityPatch& p : mesh.patches) {
        for (std::uint32_t v : p.vertices) corners.push_back(mesh.vertices[v]);
        groups.push_back(std::uint8_t(p.group));
    }
    return TriangleBvh(corners, groups);
}

/// A thousandth of a patch, but never below what single precision resolves at the scene's size
/// (the distant hemisphere, far out and rarely the near end of a ray, is left out of that size).
double ray_margin(const PatchMesh& mesh, double patch_size) {
    double extent = 0.0;
    for (const RadiosityPatch& p : mesh.patches) {
        if (p.group == SurfaceGroup::Hemisphere) continue;
        for (std::uint32_t v : p.vertices) {
            const dvec3& q = mesh.vertices[v];
            extent = std::max({extent, std::abs(q.x), std::abs(q.y), std::abs(q.z)});
        }
    }
    return std::max(1e-3 * patch_size, 16.0 * double(std::numeric_limits<float>::epsilon()) * extent);
}

}  // namespace

RadiosityModelData::RadiosityModelData(std::vector<RadiositySurface> surfaces_, double patch_size_)
    : surfaces(std::move(surfaces_)),
      patch_size(patch_size_),
      mesh(mesh_patches(surfaces, patch_size)),
      bvh(build_bvh(mesh)),
      margin(ray_margin(mesh, patch_size)) {}

std::uint32_t group_mask(const std::vector<SurfaceGroup>& groups) noexcept {
    std::uint32_t mask = 0;
    for (SurfaceGroup g : groups) mask |= 1u << unsigned(g);
    return mask;
}

}  // namespace detail

RadiosityModel::RadiosityModel(std::vector<RadiositySurface> surfaces, double patch_size)
    : data_(std::make_shared<const detail::RadiosityModelData>(std::move(surfaces), patch_size)) {}

const std::vector<RadiositySurface>& RadiosityModel::surfaces() const noexcept { return data_->surfaces; }
double RadiosityModel::patch_size() const noexcept { return data_->patch_size; }
const std::vector<RadiosityPatch>& RadiosityModel::patches() const noexcept { return data_->mesh.patches; }
const std::vector<dvec3>& RadiosityModel::vertices() const noexcept { return data_->mesh.vertices; }

std::vector<double> RadiosityModel::form_factors_from(std::size_t receiver,
                                                      const std::vector<SurfaceGroup>& exclude) const {
    const auto& patches = data_->mesh.patches;
    if (receiver >= patches.size())
        throw Error("form_factors_from: receiver " + std::to_string(receiver) + " is out of range (" +
                    std::to_string(patches.size()) + " patches)");
    const std::uint32_t mask = detail::group_mask(exclude);
    const detail::FormFactorScene scene{data_->mesh, data_->bvh, detail::visibility_mask(mask), data_->margin};
    std::vector<double> f(patches.size(), 0.0);
    if (mask & (1u << unsigned(patches[receiver].group))) return f;
    detail::parallel_for(
        std::int64_t(patches.size()),
        [&](std::int64_t begin, std::int64_t end) {
            for (std::int64_t j = begin; j < end; ++j)
                if (!(mask & (1u << unsigned(patches[j].group))))
                    f[j] = detail::patch_form_factor(scene, std::uint32_t(receiver), std::uint32_t(j));
        },
        256);
    return f;
}

namespace {

std::optional<PatchHit> to_patch_hit(const std::optional<detail::TriangleBvh::Hit>& hit) {
    if (!hit) return std::nullopt;
    return PatchHit{hit->triangle, hit->t, dvec3(1.0 - hit->u - hit->v, hit->u, hit->v)};
}

}  // namespace

std::optional<PatchHit> RadiosityModel::trace(const dvec3& origin, const dvec3& direction,
                                              const std::vector<SurfaceGroup>& exclude) const {
    const double length = glm::length(direction);
    if (!(length > 0.0)) throw Error("trace: direction must not be zero");
    return to_patch_hit(data_->bvh.intersect(origin, direction / length, 0.0, std::numeric_limits<double>::max(),
                                             detail::group_mask(exclude), false));
}

bool RadiosityModel::occluded(const dvec3& from, const dvec3& to, const std::vector<SurfaceGroup>& exclude) const {
    return data_->bvh.occluded(from, to, {}, {}, detail::group_mask(exclude), data_->margin);
}

std::optional<PatchHit> RadiosityModel::locate(const dvec3& point, const dvec3& normal,
                                               const std::vector<SurfaceGroup>& exclude) const {
    const double length = glm::length(normal);
    if (!(length > 0.0)) throw Error("locate: normal must not be zero");
    const dvec3 n = normal / length;
    // Search a hundredth of a patch either side of the point, for patches whose front faces n: a
    // box standing on the floor has its bottom face there too, facing down.
    const double reach = std::max(1e-2 * data_->patch_size, 4.0 * data_->margin);
    auto hit = to_patch_hit(data_->bvh.intersect(point + n * reach, -n, 0.0, 2.0 * reach,
                                                 detail::group_mask(exclude), true));
    if (hit) hit->distance -= reach;
    return hit;
}

}  // namespace ibl
