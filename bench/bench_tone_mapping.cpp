// Tone mapping time per operator on a 3840x2160 HDR image, on one thread and on all cores; median
// of several runs. The image is a synthetic interior: a dim room (0.01-1) with a window (50-500)
// and small lamps (5000), textured so the local operator searches several scales.
// Prints figures; passes or fails nothing. (The GPU pass comes with the renderer's GL context.)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <ibl/parallel.hpp>
#include <ibl/tone_mapping.hpp>

namespace {

ibl::Image synthetic_interior(int width, int height) {
    ibl::Image image(width, height, 3);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const double u = double(x) / width, v = double(y) / height;
            double level = 0.01 + 0.99 * v * v * (0.5 + 0.5 * std::sin(40.0 * u) * std::cos(25.0 * v));
            if (u > 0.6 && u < 0.85 && v > 0.15 && v < 0.55) level = 50.0 + 450.0 * u * (0.5 + 0.5 * std::sin(300.0 * v));
            if (std::hypot(u - 0.2, v - 0.1) < 0.01 || std::hypot(u - 0.4, v - 0.1) < 0.01) level = 5000.0;
            float* p = image.pixel(x, y);
            p[0] = float(level * 1.0), p[1] = float(level * 0.9), p[2] = float(level * 0.75);
        }
    return image;
}

double median_ms(const ibl::Image& image, const ibl::ToneMapOptions& options, int runs) {
    std::vector<double> ms;
    for (int r = 0; r < runs; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const ibl::Image out = ibl::tone_map(image, options);
        const auto t1 = std::chrono::steady_clock::now();
        if (out.empty()) std::printf("  (empty result?)\n");
        ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
}

}  // namespace

int main() {
    const int width = 3840, height = 2160, runs = 5;
    const ibl::Image image = synthetic_interior(width, height);
    ibl::set_thread_count(0);
    const int all = ibl::thread_count();
    std::printf("tone mapping %dx%d (%.1f Mpixel), median of %d runs, CPU\n", width, height,
                width * height / 1e6, runs);
    std::printf("%-16s %12s %14s\n", "operator", "1 thread ms", (std::to_string(all) + " threads ms").c_str());
    for (ibl::ToneOperator op : ibl::all_tone_operators()) {
        ibl::ToneMapOptions options;
        options.op = op;
        options.auto_exposure = true;
        ibl::set_thread_count(1);
        const double one = median_ms(image, options, runs);
        ibl::set_thread_count(0);
        const double many = median_ms(image, options, runs);
        std::printf("%-16s %12.1f %14.1f\n", std::string(ibl::tone_operator_name(op)).c_str(), one, many);
    }
    return 0;
}
