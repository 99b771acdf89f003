#include "ibl/light_extraction.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <string>

#include "ibl/error.hpp"
#include "ibl/file_hash.hpp"
#include "ibl/irradiance.hpp"
#include "ibl/log.hpp"
#include "light_methods.hpp"

namespace ibl {

std::string_view method_name(LightMethod method) noexcept {
    switch (method) {
        case LightMethod::Brightest: return "brightest";
        case LightMethod::MedianCut: return "median-cut";
        case LightMethod::Lloyd: return "lloyd";
    }
    return "unknown";
}

LightMethod parse_method(std::string_view name) {
    for (LightMethod m : {LightMethod::Brightest, LightMethod::MedianCut, LightMethod::Lloyd})
        if (name == method_name(m)) return m;
    throw Error("unknown light extraction method '" + std::string(name) +
                "' (valid methods: brightest, median-cut, lloyd)");
}

int default_light_count(LightMethod method) noexcept {
    // 49 is the first paper's figure. Median cut makes 2^k lights, and the renderer shades lights
    // in groups, so 256 sample the probe four times finer than 64 at no cost a frame (and are
    // closer to a path tracer's shadows: docs/renderer.md). Lloyd's relaxation costs more with
    // every light: 64.
    switch (method) {
        case LightMethod::Brightest: return 49;
        case LightMethod::MedianCut: return 256;
        case LightMethod::Lloyd: return 64;
    }
    return 64;
}

namespace detail {

int working_latlong_width(const Probe& probe, int requested, int minimum) {
    if (requested > 0) return requested;
    // A lat-long image of width w has w²/2 pixels: match the probe's count of valid pixels.
    const long long valid = std::count_if(probe.solid_angles().begin(), probe.solid_angles().end(),
                                          [](double s) { return s > 0.0; });
    const int w = probe.layout() == ProbeLayout::LatLong ? probe.width() : int(std::lround(std::sqrt(2.0 * valid)));
    return std::max(minimum, w + (w & 1));
}

int clamp_light_count(int count, long long capacity, const char* method, const Probe& probe) {
    if (count <= capacity) return count;
    warn(std::string(method) + ": count " + std::to_string(count) + " exceeds the " + std::to_string(capacity) +
         " lights probe '" + probe.name() + "' can hold; using " + std::to_string(capacity));
    return int(capacity);
}

}  // namespace detail

int requested_light_count(const ExtractionOptions& o) noexcept {
    return o.count == 0 ? default_light_count(o.method) : o.count;
}

void validate(const ExtractionOptions& o) {
    const int count = requested_light_count(o);
    if (o.count < 0) throw Error("light count must be at least 1 (or 0 for the method's default), got " + std::to_string(o.count));
    if (o.method == LightMethod::MedianCut && !std::has_single_bit(unsigned(count))) {
        const unsigned below = std::bit_floor(unsigned(count));
        throw Error("median-cut makes 2^k lights; " + std::to_string(count) +
                    " is not a power of two (try " + std::to_string(below) + " or " + std::to_string(2 * below) + ")");
    }
    if (!(o.separation_degrees >= 0.0 && o.separation_degrees < 180.0))
        throw Error("separation_degrees must be in [0, 180), got " + std::to_string(o.separation_degrees));
    if (o.iterations < 0) throw Error("Lloyd iterations must not be negative, got " + std::to_string(o.iterations));
    if (o.working_width != 0 && (o.working_width < 8 || o.working_width % 2 != 0))
        throw Error("working_width must be 0 (automatic) or an even width of at least 8, got " +
                    std::to_string(o.working_width));
}

LightSet extract_lights(const Probe& probe, const ExtractionOptions& options) {
    validate(options);
    const int count = requested_light_count(options);

    LightSet set;
    set.method = method_name(options.method);
    set.parameters["count"] = count;
    detail::MethodLights found;
    switch (options.method) {
        case LightMethod::Brightest:
            set.parameters["separation_degrees"] = options.separation_degrees;
            found = detail::brightest_pixel_lights(probe, count, options.separation_degrees);
            break;
        case LightMethod::MedianCut:
            set.parameters["working_width"] = options.working_width;
            found = detail::median_cut_lights(probe, count, options.working_width);
            break;
        case LightMethod::Lloyd:
            set.parameters["iterations"] = options.iterations;
            set.parameters["working_width"] = options.working_width;
            found = detail::lloyd_lights(probe, count, options.iterations, options.working_width);
            break;
    }
    set.lights = std::move(found.lights);

    // What the lights do not carry, as SH: the probe's projection minus each light's projection
    // as a delta function of its irradiance in its direction.
    set.residual = found.probe_projection ? *found.probe_projection : project_probe(probe);
    SphericalHarmonics9 lights;
    for (const Light& l : set.lights) lights.add(l.direction, l.irradiance);
    set.residual -= lights;

    set.probe_file = probe.path().string();
    if (!probe.path().empty()) set.probe_sha256 = sha256_file(probe.path());
    set.probe_layout = probe.layout();
    set.probe_width = probe.width();
    set.probe_height = probe.height();
    set.probe_rotation_degrees = probe.rotation_degrees();
    return set;
}

}  // namespace ibl
