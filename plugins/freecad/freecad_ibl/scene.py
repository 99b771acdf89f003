"""A FreeCAD document as an ibl.Scene: every visible solid, shell or mesh (Part, PartDesign, Arch
and BIM objects, Mesh features) at its global placement, tessellated face by face, one mesh and
one material per object and colour. Tessellation is cached per object and recomputed only when
its shape, placement or the tolerance change."""

import FreeCAD as App
import Part

import ibl

from . import units

#: Default look of a face whose object has no colour (headless documents): FreeCAD's grey.
DEFAULT_COLOUR = (0.8, 0.8, 0.8)


#: A face's highlight when its material has none of its own (FreeCAD's default specular colour is
#: black): a dielectric's reflectance at normal incidence, 4%, with a broad lobe.
DEFAULT_SPECULAR, DEFAULT_SHININESS = (0.04, 0.04, 0.04), 32.0


class ObjectLook:
    """How an object is seen: one colour per face (or None for all faces `colour`), its
    transparency in per cent, and its highlight (specular colour, sRGB as FreeCAD keeps it, and
    Blinn-Phong exponent), as FreeCAD's view provider keeps them."""

    def __init__(self, colour=DEFAULT_COLOUR, face_colours=None, transparency=0, specular=None, shininess=None):
        self.colour = tuple(colour[:3])
        self.face_colours = [tuple(c[:3]) for c in face_colours] if face_colours else None
        self.transparency = transparency
        self.specular = tuple(specular[:3]) if specular else None  # None: DEFAULT_SPECULAR
        self.shininess = shininess if shininess else DEFAULT_SHININESS


def view_provider_look(obj):
    """The look FreeCAD's GUI gives `obj` (ShapeColor, per-face DiffuseColor, Transparency)."""
    vo = getattr(obj, "ViewObject", None)
    if vo is None:
        return ObjectLook()
    colour = getattr(vo, "ShapeColor", DEFAULT_COLOUR)
    faces = getattr(vo, "DiffuseColor", None)
    shape = getattr(obj, "Shape", None)
    # DiffuseColor holds one colour for all faces unless it names each one.
    per_face = faces if faces and shape is not None and len(faces) == len(shape.Faces) > 1 else None
    # A material the user made shiny (FreeCAD's default has a black specular colour): its
    # specular colour, and Coin's shininess in [0, 1] as OpenGL's exponent, 128 times it.
    material = getattr(vo, "ShapeMaterial", None)
    specular = tuple(material.SpecularColor[:3]) if material is not None else None
    if specular is not None and max(specular) <= 0.0:
        specular = None
    shininess = max(1.0, 128.0 * material.Shininess) if specular is not None else None
    return ObjectLook(colour, per_face, getattr(vo, "Transparency", 0), specular, shininess)


def is_visible(obj):
    """Shown in the 3D view: visible itself, not a container (its children are drawn instead)."""
    if not getattr(obj, "Visibility", False):
        return False
    if obj.isDerivedFrom("App::DocumentObjectGroup") or obj.isDerivedFrom("App::Part"):
        return False
    if obj.isDerivedFrom("Mesh::Feature"):
        return obj.Mesh.CountFacets > 0
    shape = getattr(obj, "Shape", None)
    return shape is not None and not shape.isNull() and len(shape.Faces) > 0


class Tessellation:
    """One object's triangles in libibl's frame: per colour group, positions, normals and
    triangles (lists), and the face count for the report."""

    def __init__(self):
        self.groups = {}  # colour -> [positions, normals, triangles]

    def add(self, colour, points, normals, triangles):
        positions, ns, tris = self.groups.setdefault(colour, [[], [], []])
        base = len(positions)
        positions.extend(units.point(p) for p in points)
        ns.extend(units.direction(n) for n in normals)
        tris.extend((base + a, base + b, base + c) for a, b, c in triangles)


def face_normals(face, points):
    """The face's outward unit normal at each of `points` (on it, global coordinates)."""
    if isinstance(face.Surface, Part.Plane):  # most of a building: one normal, not one a point
        n = face.normalAt(0.0, 0.0)
        return [(n.x, n.y, n.z)] * len(points)
    normals = []
    for p in points:
        try:
            u, v = face.Surface.parameter(p)
            n = face.normalAt(u, v)
        except Exception:  # a degenerate point (a cone's apex): the face's normal at its centre
            u0, u1, v0, v1 = face.ParameterRange
            n = face.normalAt((u0 + u1) / 2, (v0 + v1) / 2)
        normals.append((n.x, n.y, n.z))
    return normals


def tessellate_shape(shape, look, tolerance_mm, to_global=None):
    """A Part shape's faces as a Tessellation, coloured by `look`; `to_global` (an App.Placement)
    moves them from the shape's placement to the object's global one (inside an App::Part)."""
    out = Tessellation()
    # The whole shape at once (shared edges meshed once, no cracks between faces); each face's
    # triangles are then read from the triangulation this leaves on it.
    shape.tessellate(tolerance_mm)
    for i, face in enumerate(shape.Faces):
        points, triangles = face.tessellate(tolerance_mm)
        if not triangles:
            continue
        colour = look.face_colours[i] if look.face_colours else look.colour
        normals = face_normals(face, points)
        if to_global is not None:
            points = [to_global.multVec(p) for p in points]
            normals = [tuple(to_global.Rotation.multVec(App.Vector(*n))) for n in normals]
        out.add(colour, points, normals, triangles)
    return out


def tessellate_mesh(mesh, look):
    """A placed Mesh feature's facets as a Tessellation, with vertex normals: the area-weighted
    sum of the facets around each vertex."""
    out = Tessellation()
    points, facets = mesh.Topology
    sums = [App.Vector() for _ in points]
    for a, b, c in facets:
        n = (points[b] - points[a]).cross(points[c] - points[a])
        for k in (a, b, c):
            sums[k] += n
    normals = [tuple(s.normalize()) if s.Length > 0 else (0.0, 0.0, 1.0) for s in sums]
    out.add(look.colour, [(p.x, p.y, p.z) for p in points], normals, facets)
    return out


class SceneBuilder:
    """Turns documents into scenes, keeping each object's tessellation until its shape, its
    placement or the tolerance changes (re-rendering an unchanged model re-tessellates nothing)."""

    def __init__(self):
        self._cache = {}  # (document, object name) -> (key, Tessellation)
        self.tessellated = 0  # objects tessellated by the last build (the rest came from the cache)

    def _key(self, obj, look, tolerance_mm):
        """What the tessellation depends on: the shape, its placement, the tolerance and the
        colours it is grouped by (not the rest of the look, which only makes materials)."""
        placement = tuple(obj.getGlobalPlacement().toMatrix().A)
        colours = (look.colour, look.face_colours)
        if obj.isDerivedFrom("Mesh::Feature"):
            return ("mesh", obj.Mesh.CountFacets, obj.Mesh.BoundBox.DiagonalLength, placement, colours)
        return ("shape", obj.Shape.hashCode(), placement, tolerance_mm, colours)

    def tessellation(self, obj, look, tolerance_mm):
        key = self._key(obj, look, tolerance_mm)
        cached = self._cache.get((obj.Document.Name, obj.Name))
        if cached and cached[0] == key:
            return cached[1]
        if obj.isDerivedFrom("Mesh::Feature"):
            mesh = obj.Mesh.copy()
            mesh.Placement = obj.getGlobalPlacement()
            result = tessellate_mesh(mesh, look)
        else:
            # The object's own shape, not a copy (a copy would be meshed again): its points are
            # at the shape's placement, which is the global one unless the object sits in a part.
            shape = obj.Shape
            to_global = obj.getGlobalPlacement().multiply(shape.Placement.inverse())
            result = tessellate_shape(shape, look, tolerance_mm, None if to_global.isIdentity() else to_global)
        self._cache[(obj.Document.Name, obj.Name)] = (key, result)
        self.tessellated += 1
        return result

    def build(self, doc, tolerance_mm=0.5, look=view_provider_look, objects=None, progress=None):
        """The visible objects of `doc` (or `objects`) as an ibl.Scene. `look(obj)` gives each
        object's ObjectLook; `progress(done, total, name)` is called before each object. Raises
        ibl.Error naming the document when nothing visible has faces, and naming the object when
        its shape cannot be tessellated. A visible object whose shape gives no triangles (an
        infinite or degenerate face) is left out and named in `left_out`, with a warning in the
        report view."""
        self.tessellated = 0
        self.left_out = []
        chosen = [o for o in (objects if objects is not None else doc.Objects) if is_visible(o)]
        if not chosen:
            raise ibl.Error(f"{doc.Label}: nothing visible to render (no visible solid, shell or mesh with faces)")
        scene = ibl.Scene()
        scene.name = doc.Label
        materials = {}
        for done, obj in enumerate(chosen):
            if progress:
                progress(done, len(chosen), obj.Label)
            the_look = look(obj)
            try:
                t = self.tessellation(obj, the_look, tolerance_mm)
            except Exception as e:
                raise ibl.Error(f"{doc.Label}: {obj.Label} ({obj.TypeId}) cannot be tessellated: {e}") from e
            if not any(triangles for _, _, triangles in t.groups.values()):
                self.left_out.append(obj.Label)
                App.Console.PrintWarning(f"libibl: {doc.Label}: {obj.Label} ({obj.TypeId}) gives no triangles "
                                         "(an infinite or degenerate face?); left out of the picture\n")
                continue
            opacity = 1.0 - min(max(the_look.transparency, 0), 100) / 100.0
            for colour, (positions, normals, triangles) in t.groups.items():
                if not triangles:
                    continue
                key = (colour, opacity, the_look.specular, the_look.shininess)
                if key not in materials:
                    m = ibl.Material()
                    m.name = f"{obj.Label} {colour}"
                    m.diffuse = tuple(units.linear(c) for c in colour)
                    m.specular = tuple(units.linear(c) for c in the_look.specular) if the_look.specular else DEFAULT_SPECULAR
                    m.shininess = the_look.shininess
                    m.opacity = opacity
                    materials[key] = len(scene.materials)
                    scene.materials.append(m)
                mesh = ibl.Mesh()
                mesh.name = obj.Label
                mesh.positions = positions
                mesh.normals = normals
                mesh.indices = triangles
                mesh.material = materials[key]
                scene.meshes.append(mesh)
        if scene.triangle_count() == 0:
            raise ibl.Error(f"{doc.Label}: the visible objects tessellate to no triangles")
        return scene
