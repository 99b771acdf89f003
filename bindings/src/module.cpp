// The Python module ibl._ibl: libibl's public API (include/ibl/*.hpp), bound as thinly as the
// API allows. Python sees glm vectors as tuples of floats (and accepts any sequence of numbers,
// numpy arrays included), images and per-pixel data as numpy arrays that share the library's
// memory, ibl::Error as ibl.Error and library warnings as Python warnings (ibl.IblWarning).
#include "bind.hpp"

PYBIND11_MODULE(_ibl, m) {
    m.doc() = "libibl's C++ API: light probes, light extraction, light rigs, scenes, the renderer, tone mapping (use it through the package ibl).";
    m.attr("__version__") = IBL_VERSION;
    // A stage comes after those whose classes its signatures name: pybind11 spells a class by its
    // Python name only once the class is bound (before, a signature shows the C++ type).
    bind_core(m);
    bind_probe(m);
    bind_lights(m);
    bind_scene(m);
    bind_indirect(m);
    bind_gl(m);
    bind_tonemap(m);
    bind_render(m);
    bind_radiosity(m);
    bind_composite(m);
    bind_viewers(m);
    bind_demo(m);
}
