// Tone mapping time per operator on a 3840x2160 HDR image, on one thread and on all cores; median
// of several runs. The image is a synthetic interior: a dim room (0.01-1) with a window (50-500)
// and small lamps (5000), textured so the local operator searches several scales.
// The GPU column runs ibl::GpuToneMapper in a HeadlessGLContext: with the upload and read-back of
// the image (apply(Image)), and on a texture already on the GPU into an RGBA8 framebuffer
// (apply(texture), finished with glFinish). Which GL it ran on is printed: Mesa's llvmpipe is a
// CPU rasteriser, so its figures say nothing of a real GPU.
// Prints figures; passes or fails nothing.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <epoxy/gl.h>

#include <ibl/gl_context.hpp>
#include <ibl/gpu_tone_mapper.hpp>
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

template <typename Run>
double median_ms(int runs, const Run& run) {
    std::vector<double> ms;
    for (int r = 0; r < runs; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        run();
        const auto t1 = std::chrono::steady_clock::now();
        ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
}

double median_ms(const ibl::Image& image, const ibl::ToneMapOptions& options, int runs) {
    return median_ms(runs, [&] {
        if (ibl::tone_map(image, options).empty()) std::printf("  (empty result?)\n");
    });
}

/// The image as a renderer holds it on the GPU (RGBA32F) and an RGBA8 framebuffer to tone map into.
struct GpuImage {
    GLuint texture = 0, target = 0, framebuffer = 0;
    explicit GpuImage(const ibl::Image& image) {
        glGenTextures(1, &texture);
        glBindTexture(GL_TEXTURE_2D, texture);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, image.width(), image.height(), 0, GL_RGB, GL_FLOAT, image.data());
        glGenTextures(1, &target);
        glBindTexture(GL_TEXTURE_2D, target);
        glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, image.width(), image.height());
        glGenFramebuffers(1, &framebuffer);
        glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, target, 0);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }
    ~GpuImage() {
        glDeleteFramebuffers(1, &framebuffer);
        glDeleteTextures(1, &target);
        glDeleteTextures(1, &texture);
    }
};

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

    const auto context = ibl::HeadlessGLContext::create();
    ibl::GpuToneMapper mapper;
    const GpuImage on_gpu(image);
    const int gpu_runs = 3;
    std::printf("\nGPU pass on %s, median of %d runs (after one warm-up run)\n", context->description().c_str(), gpu_runs);
    std::printf("%-16s %22s %22s\n", "operator", "with upload+read ms", "texture->RGBA8 ms");
    for (ibl::ToneOperator op : ibl::all_tone_operators()) {
        ibl::ToneMapOptions options;
        options.op = op;
        options.auto_exposure = true;
        const auto on_texture = [&] {
            mapper.apply(on_gpu.texture, width, height, options, {on_gpu.framebuffer});
            glFinish();
        };
        on_texture();
        const double resident = median_ms(gpu_runs, on_texture);
        const double with_transfer = median_ms(gpu_runs, [&] { mapper.apply(image, options); });
        std::printf("%-16s %22.1f %22.1f\n", std::string(ibl::tone_operator_name(op)).c_str(), with_transfer, resident);
    }
    return 0;
}
