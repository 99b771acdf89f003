"""FreeCAD's frame and units against libibl's: FreeCAD is Z up in millimetres, libibl Y up in
metres (DESIGN.md). The turn is -90 degrees about X: (x, y, z) -> (x, z, -y), a rotation, so
normals and handedness are kept."""

METRES_PER_MM = 0.001


def point(v):
    """A FreeCAD position (mm, Z up) in libibl's frame (m, Y up)."""
    return (v[0] * METRES_PER_MM, v[2] * METRES_PER_MM, -v[1] * METRES_PER_MM)


def direction(v):
    """A FreeCAD direction or normal in libibl's frame (unscaled)."""
    return (v[0], v[2], -v[1])


def linear(c):
    """An sRGB-encoded colour component (FreeCAD's colours, as the user picked them on screen)
    as the linear reflectance libibl's materials hold (IEC 61966-2-1)."""
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4
