"""A FreeCAD 3D view's camera (a Coin SoCamera: position, orientation, focal distance, height
angle or orthographic height) as an ibl.Camera in libibl's frame."""

import math

import FreeCAD as App

import ibl

from . import units

#: An orthographic camera is put this many view heights back along its view, so that the clip
#: planes libibl fits to the scene hold all of it (Coin's orthographic camera may sit inside the
#: model); the picture does not depend on the distance.
ORTHOGRAPHIC_DISTANCE = 100.0


def camera_from_view(position, rotation, focal_distance, height_angle=None, orthographic_height=None):
    """The libibl camera of a Coin camera: `position` (mm, FreeCAD's frame), `rotation` an
    App.Rotation turning the camera's -Z (its view direction) and +Y (up) into the world,
    `focal_distance` (mm) to the point it orbits, and either `height_angle` (radians, a
    perspective camera's full vertical angle) or `orthographic_height` (mm)."""
    forward = rotation.multVec(App.Vector(0, 0, -1))
    up = rotation.multVec(App.Vector(0, 1, 0))
    eye = App.Vector(*position)
    target = eye + forward * focal_distance
    if height_angle is None and orthographic_height is None:
        raise ValueError("camera_from_view: give a perspective height_angle or an orthographic_height")
    camera = ibl.Camera(position=units.point(eye), target=units.point(target), up=units.direction(up))
    if height_angle is not None:
        camera.vertical_fov_degrees = math.degrees(height_angle)
    else:
        camera.position = units.point(target - forward * ORTHOGRAPHIC_DISTANCE * orthographic_height)
        camera.orthographic_height = orthographic_height * units.METRES_PER_MM
    camera.name = "FreeCAD view"
    return camera


def active_view_camera(view):
    """The camera of a FreeCAD 3D view (Gui.ActiveDocument.ActiveView)."""
    from pivy import coin

    node = view.getCameraNode()
    q = node.orientation.getValue().getValue()  # x, y, z, w
    position = node.position.getValue().getValue()
    if isinstance(node, coin.SoPerspectiveCamera):
        return camera_from_view(position, App.Rotation(*q), node.focalDistance.getValue(),
                                height_angle=node.heightAngle.getValue())
    return camera_from_view(position, App.Rotation(*q), node.focalDistance.getValue(),
                            orthographic_height=node.height.getValue())
