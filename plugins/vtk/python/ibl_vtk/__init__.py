"""libibl's VTK render pass for VTK's Python: image-based lighting from an HDR light probe, with the
probe's light shadowed by the scene.

    from ibl_vtk import vtkIBLPass
    ibl = vtkIBLPass()
    ibl.SetProbeFileName("courtyard.exr")
    renderer.SetPass(ibl)
"""

# The wrapped module names VTK's OpenGL classes; their Python types must exist first.
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401

from .IBLRendering import vtkIBLPass

__all__ = ["vtkIBLPass"]
