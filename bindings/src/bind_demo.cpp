// The built-in demo scene.
#include "bind.hpp"
#include "ibl/demo_scene.hpp"

void bind_demo(py::module_& m) {
    m.def("make_demo_scene", &ibl::make_demo_scene, py::call_guard<py::gil_scoped_release>(), R"doc(
The built-in architectural demo: a cloister (a courtyard ringed by arcades of columns and arches
under pitched roofs), about 30 000 triangles, with procedural textures and bump maps, in metres,
+Y up, centred on the origin. Its cameras are "overview" and "courtyard".)doc");
}
