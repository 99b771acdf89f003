#pragma once
// Internal: a mesh refined until no edge is longer than a given length, without T-junctions, so
// that values carried at its vertices (the baked indirect light) can vary across large faces and
// the refined mesh draws without cracks.
#include <cstddef>

#include "ibl/scene.hpp"

namespace ibl::detail {

/// Longest-edge bisection (Rivara 1984, "Algorithms for refining triangular grids suitable for
/// adaptive and multigrid techniques", Int. J. Numer. Meth. Eng. 20): each round marks the longest
/// edge of every triangle whose longest edge exceeds `max_edge`, closes the marks so that a
/// triangle with any marked edge has its longest marked too, and splits every marked edge at its
/// midpoint in all the triangles that share it (edges are matched by their corners' positions,
/// so vertices split for texture seams still meet). Triangles keep their winding; new vertices
/// take the mean of their edge's attributes (normals and tangents renormalised). Stops early,
/// and says so in the return value, when the next round would pass `max_triangles`.
struct RefinedMesh {
    Mesh mesh;
    bool complete = true;  ///< false: stopped at max_triangles with longer edges left.
};
RefinedMesh refine_mesh(const Mesh& mesh, double max_edge, std::size_t max_triangles);

}  // namespace ibl::detail
