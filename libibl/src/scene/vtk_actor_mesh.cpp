#include "vtk_actor_mesh.hpp"

#include <algorithm>
#include <string>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkTriangleFilter.h>
#include <vtkUnsignedCharArray.h>

#include "ibl/color.hpp"
#include "ibl/error.hpp"

namespace ibl::detail {

glm::dmat4 to_glm(vtkMatrix4x4* m) {
    glm::dmat4 r(1.0);
    for (int row = 0; row < 4; ++row)
        for (int column = 0; column < 4; ++column) r[column][row] = m->GetElement(row, column);
    return r;
}

Material material_of(vtkProperty* p, const std::string& name) {
    Material m;
    m.name = name;
    double c[3];
    p->GetDiffuseColor(c);
    m.diffuse = glm::vec3(float(c[0]), float(c[1]), float(c[2])) * float(p->GetDiffuse());
    p->GetSpecularColor(c);
    m.specular = glm::vec3(float(c[0]), float(c[1]), float(c[2])) * float(p->GetSpecular());
    // VTK turns VRML's shininess (0..1) into a Phong exponent of 128 * shininess.
    m.shininess = std::max(1.0f, float(p->GetSpecularPower()));
    m.opacity = float(p->GetOpacity());
    return m;
}

// The name the colours travel under through the filters, which carry point data along.
constexpr const char* colours_name = "libibl vertex colours";

Mesh mesh_of_polydata(vtkPolyData* surface, const glm::dmat4& to_world, double crease_angle_degrees,
                      DroppedCells* dropped, vtkUnsignedCharArray* colours) {
    Mesh mesh;
    if (dropped) dropped->lines_and_vertices = surface->GetNumberOfLines() + surface->GetNumberOfVerts();
    if (surface->GetNumberOfPolys() + surface->GetNumberOfStrips() == 0) return mesh;
    // A face naming a point the data does not have (a VRML coordIndex past its points) crashes
    // VTK's filters below: refuse it first.
    const vtkIdType named = surface->GetNumberOfPoints();
    vtkIdType face = 0;
    for (vtkCellArray* cells : {surface->GetPolys(), surface->GetStrips()}) {
        vtkIdType count = 0;
        const vtkIdType* ids = nullptr;
        for (cells->InitTraversal(); cells->GetNextCell(count, ids); ++face)
            for (vtkIdType k = 0; k < count; ++k)
                if (ids[k] < 0 || ids[k] >= named)
                    throw Error("face " + std::to_string(face) + " names point " + std::to_string(ids[k]) + ", but there are " +
                                std::to_string(named) + " points (0 to " + std::to_string(named - 1) + ")");
    }
    // The caller's data stays as it is: the colours join a shallow copy.
    vtkNew<vtkPolyData> input;
    input->ShallowCopy(surface);
    if (colours) {
        vtkNew<vtkUnsignedCharArray> named;
        named->DeepCopy(colours);
        named->SetName(colours_name);
        input->GetPointData()->AddArray(named);
    }
    vtkNew<vtkTriangleFilter> triangles;
    triangles->SetInputData(input);
    triangles->PassVertsOff();
    triangles->PassLinesOff();
    vtkNew<vtkPolyDataNormals> normals;
    normals->SetInputConnection(triangles->GetOutputPort());
    normals->SetFeatureAngle(crease_angle_degrees);
    normals->SplittingOn();
    normals->ConsistencyOn();
    normals->ComputePointNormalsOn();
    normals->ComputeCellNormalsOff();
    // The data's own normals win: recompute only where it has none.
    vtkPolyData* triangulated = nullptr;
    if (surface->GetPointData()->GetNormals()) {
        triangles->Update();
        triangulated = triangles->GetOutput();
    } else {
        normals->Update();
        triangulated = normals->GetOutput();
    }

    const glm::dmat3 normal_to_world = glm::transpose(glm::inverse(glm::dmat3(to_world)));
    vtkDataArray* point_normals = triangulated->GetPointData()->GetNormals();
    vtkDataArray* tcoords = triangulated->GetPointData()->GetTCoords();
    vtkDataArray* point_colours = colours ? triangulated->GetPointData()->GetArray(colours_name) : nullptr;
    const vtkIdType points = triangulated->GetNumberOfPoints();
    mesh.positions.reserve(std::size_t(points));
    mesh.normals.reserve(std::size_t(points));
    for (vtkIdType i = 0; i < points; ++i) {
        double p[3];
        triangulated->GetPoint(i, p);
        mesh.positions.push_back(glm::vec3(to_world * glm::dvec4(p[0], p[1], p[2], 1.0)));
        glm::dvec3 n(0.0, 1.0, 0.0);
        if (point_normals) {
            double v[3];
            point_normals->GetTuple(i, v);
            n = glm::dvec3(v[0], v[1], v[2]);
        }
        const glm::dvec3 world = normal_to_world * n;
        mesh.normals.push_back(glm::length(world) > 0.0 ? glm::vec3(glm::normalize(world)) : glm::vec3(0.0f, 1.0f, 0.0f));
        if (tcoords) {
            double t[3] = {0, 0, 0};
            tcoords->GetTuple(i, t);
            mesh.uvs.emplace_back(float(t[0]), float(t[1]));
        }
        if (point_colours) {
            glm::vec3 c;
            for (int k = 0; k < 3; ++k) c[k] = float(srgb_to_linear(point_colours->GetComponent(i, k) / 255.0));
            mesh.colors.push_back(c);
        }
    }
    vtkCellArray* polys = triangulated->GetPolys();
    polys->InitTraversal();
    vtkNew<vtkIdList> cell;
    while (polys->GetNextCell(cell))
        if (cell->GetNumberOfIds() == 3)
            for (int k = 0; k < 3; ++k) mesh.indices.push_back(std::uint32_t(cell->GetId(k)));
    return mesh;
}

}  // namespace ibl::detail
