"""Live view: libibl's GLFW viewer (`python3 -m ibl view`) on the active view's scene, camera and
light setup, for orbiting. It runs as a process of its own: GLFW must own its process's main
thread, which is FreeCAD's GUI's. The document is handed over as files in the output folder's
`live/`: the scene as OBJ (ibl.save_scene) and a render job (ibl.save_render_job) naming it, the
light setup and the camera, both replaced at each launch."""

import os
import subprocess
import sys

import ibl

from . import render


def python_for_ibl():
    """The interpreter FreeCAD embeds (its own sys.executable is FreeCAD): the one the ibl module
    was built for."""
    version = f"python{sys.version_info.major}.{sys.version_info.minor}"
    return os.path.join(sys.base_exec_prefix, "bin", version)


def hand_over(doc, camera, size, builder=None, prefs=None):
    """Writes `doc`'s visible objects and its light setup for the viewer; returns the job file."""
    job, scene = render.prepare(doc, camera, size, builder, prefs)
    folder = os.path.join(os.path.dirname(str(job.image)), "live")
    os.makedirs(folder, exist_ok=True)
    model = os.path.join(folder, f"{doc.Name}.obj")
    ibl.save_scene(scene, model)
    job.model = model
    job.image = None
    job.hdr = None
    path = os.path.join(folder, f"{doc.Name}.json")
    ibl.save_render_job(job, path)
    return path


def launch(job_path, extra_args=()):
    """Starts the viewer on a job file; returns the process. Its messages go to the job's .log
    beside it, for the caller's report when it ends badly."""
    package_root = os.path.dirname(os.path.dirname(os.path.abspath(ibl.__file__)))
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (package_root, env.get("PYTHONPATH")) if p)
    with open(log_of(job_path), "w") as log:
        return subprocess.Popen([python_for_ibl(), "-m", "ibl", "view", "--job", job_path, *extra_args],
                                stdout=log, stderr=subprocess.STDOUT, text=True, env=env)


def log_of(job_path):
    return os.path.splitext(job_path)[0] + ".log"


#: The viewers started from this session, kept so that their ends can be reported.
RUNNING = []


class LiveViewCommand:
    def GetResources(self):
        from IBLPaths import ICONS

        return {
            "Pixmap": f"{ICONS}/ibl_live_view.svg",
            "MenuText": "Live view",
            "ToolTip": "Open libibl's interactive viewer on the active 3D view's objects, camera and light setup",
        }

    def IsActive(self):
        from .render_view import has_3d_view

        return has_3d_view()

    def Activated(self):
        import FreeCAD as App
        import FreeCADGui as Gui

        from . import camera
        from .preferences import Preferences
        from .render_view import BUILDER, Progress, picture_size, report_error

        prefs = Preferences()
        doc, view = App.ActiveDocument, Gui.ActiveDocument.ActiveView
        progress = Progress("libibl: preparing the live view")
        try:
            job_path = hand_over(doc, camera.active_view_camera(view), picture_size(prefs, view), BUILDER, prefs)
            process = launch(job_path)
        except Exception as e:  # ibl.Error names the file or the object; anything else is ours
            progress.stop()
            report_error("Live view", str(e))
            return
        progress.stop("libibl: live view opened (drag to orbit, Esc to close)")
        App.Console.PrintMessage(f"libibl: live view of {doc.Label} from {job_path}\n")
        RUNNING.append((process, job_path))
        watch()


def watch():
    """Reports viewers that ended badly (no display, a probe gone), checking twice a second while
    any runs."""
    from PySide import QtCore

    from .render_view import report_error

    for process, job_path in list(RUNNING):
        code = process.poll()
        if code is None:
            continue
        RUNNING.remove((process, job_path))
        if code != 0:
            with open(log_of(job_path)) as log:
                lines = [line for line in log.read().splitlines() if line.strip()]
            report_error("Live view", "\n".join(lines[-5:]) or f"the viewer exited with status {code}")
    if RUNNING:
        QtCore.QTimer.singleShot(500, watch)
