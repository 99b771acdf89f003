"""The light setup stored in the document, so it is saved with the model: an `IBLLightSetup`
object (App::FeaturePython) holding the probe (a file, with rotation, intensity and flip) or the
built-in sky (date, time and place, taken from an Arch Site when the document has one), the light
method and count, the shadowed lights, and the tone operator and exposure. Render view uses the
document's setup where there is one, else the preferences."""

import types

import ibl

NAME = "IBLLightSetup"
#: The choices offered (the setup panel, the preferences page), the defaults first.
METHODS = [ibl.method_name(m) for m in (ibl.LightMethod.MedianCut, ibl.LightMethod.Lloyd, ibl.LightMethod.Brightest)]
TONE_OPERATORS = [ibl.tone_operator_name(op) for op in ibl.all_tone_operators()]
DEFAULT_TONE = ibl.tone_operator_name(ibl.RenderJob().tone.op)  # the render job's


def defaults(doc):
    """A light setup's values before anyone chose them: the built-in sky at the document's Arch
    Site (else the sky's own default place) and the render job's defaults."""
    sky = ibl.SkyOptions()
    latitude, longitude = site_place(doc) or (sky.latitude_degrees, sky.longitude_degrees)
    return types.SimpleNamespace(
        Probe="", Rotation=0.0, Intensity=1.0, FlipVertical=False, Latitude=latitude, Longitude=longitude,
        Year=sky.year, Month=sky.month, Day=sky.day, HourUTC=sky.hour_utc, LightMethod=METHODS[0], Lights=0,
        ShadowedLights=-1, ToneOperator=DEFAULT_TONE, Exposure=0.0)


class LightSetup:
    """The object's proxy: it declares the properties, valued as `defaults` says (nothing to
    recompute)."""

    def __init__(self, obj):
        add = obj.addProperty
        add("App::PropertyFile", "Probe", "Probe", "A light probe file in any layout libibl reads; empty: the built-in sky")
        add("App::PropertyAngle", "Rotation", "Probe", "Turns the probe (or the sky) about the vertical")
        add("App::PropertyFloat", "Intensity", "Probe", "Scales the probe's radiance")
        add("App::PropertyBool", "FlipVertical", "Probe", "The probe file is stored upside down")
        add("App::PropertyFloat", "Latitude", "Sky", "Degrees north")
        add("App::PropertyFloat", "Longitude", "Sky", "Degrees east")
        add("App::PropertyInteger", "Year", "Sky", "Date of the sky")
        add("App::PropertyInteger", "Month", "Sky", "Date of the sky")
        add("App::PropertyInteger", "Day", "Sky", "Date of the sky")
        add("App::PropertyFloat", "HourUTC", "Sky", "Time of the sky, hours UTC")
        add("App::PropertyEnumeration", "LightMethod", "Lights", "How lights are found in the probe")
        obj.LightMethod = METHODS
        add("App::PropertyInteger", "Lights", "Lights", "How many; 0: the method's default")
        add("App::PropertyInteger", "ShadowedLights", "Lights", "Shadowed light groups; -1: all")
        add("App::PropertyEnumeration", "ToneOperator", "Tone", "The picture's tone operator")
        obj.ToneOperator = TONE_OPERATORS
        add("App::PropertyFloat", "Exposure", "Tone", "Stops added to the automatic exposure")
        for name, value in vars(defaults(obj.Document)).items():
            setattr(obj, name, value)
        obj.Proxy = self

    def execute(self, obj):
        pass

    # Nothing to save beyond the properties: FreeCAD 0.20 asks __getstate__/__setstate__,
    # 0.21 and later dumps/loads.
    def __getstate__(self):
        return None

    def __setstate__(self, state):
        return None

    dumps, loads = __getstate__, __setstate__


def find(doc):
    """The document's light setup, or None."""
    return next((o for o in doc.Objects if o.Name.startswith(NAME) and hasattr(o, "LightMethod")), None)


def site_place(doc):
    """(latitude, longitude) of the document's Arch Site, or None."""
    for o in doc.Objects:
        if hasattr(o, "Proxy") and type(getattr(o, "Proxy", None)).__name__ == "_Site" and hasattr(o, "Latitude"):
            return o.Latitude, o.Longitude
    return None


def create(doc):
    """A new light setup in `doc` with the defaults (its sky at the Arch Site's place)."""
    obj = doc.addObject("App::FeaturePython", NAME)
    LightSetup(obj)
    obj.Label = "Light setup"
    return obj


def apply(setup, job):
    """Fills `job` (an ibl.RenderJob) from the setup object."""
    job.probe = setup.Probe or None
    job.probe_options.rotation_degrees = float(setup.Rotation)
    job.probe_options.intensity = setup.Intensity
    job.probe_options.flip_vertical = setup.FlipVertical
    job.sky.latitude_degrees, job.sky.longitude_degrees = setup.Latitude, setup.Longitude
    job.sky.year, job.sky.month, job.sky.day, job.sky.hour_utc = setup.Year, setup.Month, setup.Day, setup.HourUTC
    job.lights.method = ibl.parse_method(setup.LightMethod)
    job.lights.count = setup.Lights
    job.render.shadowed_lights = setup.ShadowedLights
    job.tone.op = ibl.parse_tone_operator(setup.ToneOperator)
    job.tone.exposure = setup.Exposure
    return job


def preview(job, width=256):
    """The job's probe (or sky) with its lights marked (libibl's light preview) as an RGB array."""
    probe = ibl.job_probe(job)
    lights = ibl.extract_lights(probe, job.lights)
    return ibl.draw_light_preview(probe, lights, width).array
