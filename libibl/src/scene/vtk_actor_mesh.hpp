#pragma once
// Internal: a VTK actor's surface as a libibl mesh and material. Two users: the VRML importer
// (VTK's vtkVRMLImporter fills actors) and plugins/vtk's render pass, which compiles this file
// into its module (libibl exports no VTK types). Built only where CMake finds VTK.
#include <string>

#include <glm/mat4x4.hpp>

#include "ibl/scene.hpp"

class vtkMatrix4x4;
class vtkPolyData;
class vtkProperty;
class vtkUnsignedCharArray;

namespace ibl::detail {

glm::dmat4 to_glm(vtkMatrix4x4* m);

/// Blinn-Phong from a vtkProperty: colours times their coefficients, the specular power as the
/// exponent, the opacity.
Material material_of(vtkProperty* property, const std::string& name);

/// What mesh_of_polydata dropped, for the caller's warning.
struct DroppedCells {
    long long lines_and_vertices = 0;  ///< Cells with no area (lines, poly-lines, vertices).
};

/// The triangles of `surface` (polygons and strips triangulated; lines and vertices dropped and
/// counted) with its point normals, or smooth ones split at `crease_angle_degrees` where it has
/// none, and its texture coordinates, every point through `to_world` (normals through its inverse
/// transpose). `colours`, one RGB(A) 8-bit display colour a point of `surface` (a mapper's colours
/// mapped from scalars), become the mesh's linear vertex colours. Empty (no indices) when it has
/// no faces. Throws ibl::Error ("face 0 names point 77, but there are 3 points ...") for a face
/// naming a point it does not have.
Mesh mesh_of_polydata(vtkPolyData* surface, const glm::dmat4& to_world, double crease_angle_degrees,
                      DroppedCells* dropped = nullptr, vtkUnsignedCharArray* colours = nullptr);

}  // namespace ibl::detail
