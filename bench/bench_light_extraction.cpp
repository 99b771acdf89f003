// Light extraction time per method: the eight 1024x512 probes of Debian's blender-data and a
// synthesised 8192x4096 sky with a sun, on one thread and on all cores. Median of several runs.
// Prints figures; passes or fails nothing. Arguments, if any, pick the rows to run: each is
// matched as a substring of "probe method" (e.g. `sky median-cut`, `1024x512 lloyd`).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <ibl/light_extraction.hpp>
#include <ibl/log.hpp>
#include <ibl/parallel.hpp>
#include <ibl/probe.hpp>

namespace {

using std::numbers::pi;

/// A clear sky over dark ground with a 0.5°-wide sun 30° above the horizon: the case where a
/// light extractor must find a few pixels among 33 million.
ibl::Probe synthetic_sky(int width) {
    const int height = width / 2;
    ibl::Image image(width, height, 3);
    const double sun_theta = pi / 3.0, sun_phi = 0.7, sun_radius = 0.25 * pi / 180.0;
    for (int y = 0; y < height; ++y) {
        const double theta = pi * (y + 0.5) / height;
        const double sky = theta < pi / 2 ? 0.5 + 1.5 * std::cos(theta) : 0.05;
        for (int x = 0; x < width; ++x) {
            float* p = image.pixel(x, y);
            p[0] = float(0.6 * sky), p[1] = float(0.8 * sky), p[2] = float(1.0 * sky);
        }
    }
    const int sy0 = int((sun_theta - 2 * sun_radius) / pi * height), sy1 = int((sun_theta + 2 * sun_radius) / pi * height) + 1;
    const double sun_u = 0.5 + sun_phi / (2 * pi);
    const int span = int(4 * sun_radius / std::sin(sun_theta) / (2 * pi) * width) + 2;
    for (int y = sy0; y <= sy1; ++y)
        for (int x = int(sun_u * width) - span; x <= int(sun_u * width) + span; ++x) {
            const double theta = pi * (y + 0.5) / height, phi = 2 * pi * ((x + 0.5) / width - 0.5);
            const double cos_angle = std::sin(theta) * std::sin(sun_theta) * std::cos(phi - sun_phi) +
                                     std::cos(theta) * std::cos(sun_theta);
            if (cos_angle > std::cos(sun_radius))
                for (int c = 0; c < 3; ++c) image.pixel(x, y)[c] = 50000.0f;
        }
    return ibl::Probe(std::move(image), ibl::ProbeLayout::LatLong, 0.0, "synthetic 8192x4096 sky");
}

double median_ms(const ibl::Probe& probe, const ibl::ExtractionOptions& options, int runs) {
    std::vector<double> ms;
    for (int r = 0; r < runs; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const ibl::LightSet set = ibl::extract_lights(probe, options);
        const auto t1 = std::chrono::steady_clock::now();
        if (set.lights.empty()) std::printf("  (no lights?)\n");
        ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
}

/// Whether the row "label method" is one the command line asked for (all rows when it names none).
bool wanted(const std::vector<std::string>& filters, const std::string& row) {
    if (filters.empty()) return true;
    return std::any_of(filters.begin(), filters.end(), [&](const std::string& f) {
        return row.find(f) != std::string::npos;
    });
}

bool any_wanted(const std::vector<std::string>& filters, const std::string& label) {
    for (ibl::LightMethod method : {ibl::LightMethod::Brightest, ibl::LightMethod::MedianCut, ibl::LightMethod::Lloyd})
        if (wanted(filters, label + " " + std::string(ibl::method_name(method)))) return true;
    return false;
}

void bench_probe(const ibl::Probe& probe, const std::string& label, int runs, const std::vector<std::string>& filters) {
    const double mpixels = double(probe.width()) * probe.height() * 1e-6;
    for (ibl::LightMethod method : {ibl::LightMethod::Brightest, ibl::LightMethod::MedianCut, ibl::LightMethod::Lloyd}) {
        if (!wanted(filters, label + " " + std::string(ibl::method_name(method)))) continue;
        ibl::ExtractionOptions options;
        options.method = method;
        std::printf("%-22s %-11s", label.c_str(), std::string(ibl::method_name(method)).c_str());
        for (int threads : {1, 0}) {
            ibl::set_thread_count(threads);
            const double ms = median_ms(probe, options, runs);
            std::printf("  %2d thr: %9.1f ms %8.1f Mpx/s", ibl::thread_count(), ms, mpixels / (ms * 1e-3));
        }
        std::printf("\n");
    }
    ibl::set_thread_count(0);
}

}  // namespace

int main(int argc, char** argv) {
    const std::vector<std::string> filters(argv + 1, argv + argc);
    ibl::set_warning_handler([](const std::string&) {});  // negative-pixel notes of real probes
    std::printf("light extraction, default counts (brightest 49, median-cut 64, lloyd 64), median of runs\n");
    const std::filesystem::path dir = "/usr/share/blender/datafiles/studiolights/world";
    for (const char* name : {"city", "courtyard", "forest", "interior", "night", "studio", "sunrise", "sunset"}) {
        const std::string label = std::string(name) + " 1024x512";
        if (!any_wanted(filters, label)) continue;
        const std::filesystem::path path = dir / (std::string(name) + ".exr");
        if (!std::filesystem::exists(path)) {
            std::printf("%-22s missing (install blender-data)\n", name);
            continue;
        }
        bench_probe(ibl::Probe::load(path), label, 7, filters);
    }
    if (any_wanted(filters, "sky 8192x4096")) bench_probe(synthetic_sky(8192), "sky 8192x4096", 5, filters);
    return 0;
}
