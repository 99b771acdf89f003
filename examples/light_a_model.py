"""Light a model with the lights of an HDR probe and render it headless.

    PYTHONPATH=build/python /usr/bin/python3 examples/light_a_model.py MODEL PROBE OUT.png

MODEL: any file ibl.load_scene reads (3DS, OBJ, glTF, PLY, STL, VRML); PROBE: any probe file.
"""

import sys

import ibl


def main(model_path: str, probe_path: str, out_path: str) -> None:
    scene = ibl.load_scene(model_path)
    probe = ibl.Probe.load(probe_path)
    lights = ibl.extract_lights(probe)  # median cut, 256 lights
    rig = ibl.place_lights(lights, scene.bounds(), placement="directional")
    camera = scene.cameras[0] if scene.cameras else ibl.Camera.framing(scene.bounds())

    with ibl.HeadlessGLContext.create() as context:
        # The defaults shade the lights in 32 groups, every one shadowed.
        renderer = ibl.Renderer(ibl.RenderOptions(width=640, height=360), context=context)
        renderer.set_scene(scene)
        renderer.set_lights(rig)
        hdr = renderer.render(camera)

    display = ibl.tonemap(hdr, "aces", auto_exposure=True)
    ibl.write_image(display, out_path, ibl.ImageEncoding.Encoded)
    print(f"wrote {out_path}: {scene.triangle_count()} triangles, {len(lights.lights)} lights")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
