// Uses the installed headers and library: a probe with one bright pixel gives one light.
#include <cstdio>

#include <ibl/ibl.hpp>

int main() {
    ibl::Image image(64, 32, 3);
    image.pixel(40, 10)[1] = 100.0f;
    const ibl::Probe probe(image, ibl::ProbeLayout::LatLong);
    const ibl::LightSet set = ibl::extract_lights(probe, {.method = ibl::LightMethod::Brightest, .count = 1});
    const bool ok = set.lights.size() == 1 && set.lights[0].irradiance.g > 0.0;
    std::printf("consumer: %zu light(s), %s\n", set.lights.size(), ok ? "ok" : "WRONG");
    return ok ? 0 : 1;
}
