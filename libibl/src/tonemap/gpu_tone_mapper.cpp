// Tone mapping on the GPU (shaders/tonemap*): the statistics and the local operator's scales as
// compute passes, the curves as one full-screen fragment pass. The host reads back only the
// statistics (32 bytes), the percentile histograms and the local search's count of pixels still
// searching, and derives every constant with the CPU's own code (tone_parameters.hpp).
#include "ibl/gpu_tone_mapper.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <epoxy/gl.h>

#include "gl/gl_name.hpp"
#include "gl/gl_program.hpp"
#include "gl/gl_state_guard.hpp"
#include "ibl/error.hpp"
#include "ibl/log.hpp"
#include "tone_parameters.hpp"
#include "tonemap_local.hpp"

namespace ibl {

namespace {

/// tonemap_statistics.glsl's Statistics (std430).
struct Statistics {
    double log_sum;
    float lo, hi;
    std::uint32_t positive, nonfinite, negative, first_bad;
};
static_assert(sizeof(Statistics) == 32);

/// Invocations per work group of the 1-D passes (tonemap_statistics.glsl's group_size) and the
/// side of the 2-D ones (tonemap_blur.comp, tonemap_activity.comp).
constexpr GLuint kGroup = 256;
constexpr int kTile = 16;
/// GL_MAX_COMPUTE_WORK_GROUP_COUNT is at least this in every dimension.
constexpr GLuint kMaxGroups = 65535;

GLuint groups(std::size_t items, std::size_t per_group) { return GLuint((items + per_group - 1) / per_group); }

/// A shader storage buffer that grows to the size asked for.
struct Buffer {
    detail::GLName name;
    std::size_t bytes = 0;

    void reserve(std::size_t size) {
        if (name && bytes >= size) return;
        if (!name) name = detail::make_buffer();
        glBindBuffer(GL_SHADER_STORAGE_BUFFER, name.id());
        glBufferData(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(size), nullptr, GL_DYNAMIC_COPY);
        glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
        if (glGetError() == GL_OUT_OF_MEMORY)
            throw Error("GPU tone mapping: out of GPU memory for a " + std::to_string(size >> 20) + " MiB buffer");
        bytes = size;
    }
    void bind(GLuint binding) const { glBindBufferBase(GL_SHADER_STORAGE_BUFFER, binding, name.id()); }
    template <typename T>
    void write(const T* data, std::size_t count) const {
        glBindBuffer(GL_SHADER_STORAGE_BUFFER, name.id());
        glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, GLsizeiptr(count * sizeof(T)), data);
        glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    }
    /// Waits for the passes that wrote it.
    template <typename T>
    void read(T* data, std::size_t count) const {
        glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
        glBindBuffer(GL_SHADER_STORAGE_BUFFER, name.id());
        glGetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, GLsizeiptr(count * sizeof(T)), data);
        glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    }
};

/// What GLStateGuard leaves to others and these passes change: the 2D textures and samplers of
/// units 0 (the picture) and 1 (its depth), and sRGB encoding on write.
class TonemapStateGuard {
public:
    TonemapStateGuard() {
        for (GLuint unit : {0u, 1u}) {
            glActiveTexture(GL_TEXTURE0 + unit);
            glGetIntegerv(GL_TEXTURE_BINDING_2D, &texture_[unit]);
            glGetIntegerv(GL_SAMPLER_BINDING, &sampler_[unit]);
        }
        srgb_ = glIsEnabled(GL_FRAMEBUFFER_SRGB);
    }
    ~TonemapStateGuard() {
        for (GLuint unit : {1u, 0u}) {
            glActiveTexture(GL_TEXTURE0 + unit);
            glBindTexture(GL_TEXTURE_2D, GLuint(texture_[unit]));
            glBindSampler(unit, GLuint(sampler_[unit]));
        }
        srgb_ ? glEnable(GL_FRAMEBUFFER_SRGB) : glDisable(GL_FRAMEBUFFER_SRGB);
    }
    TonemapStateGuard(const TonemapStateGuard&) = delete;
    TonemapStateGuard& operator=(const TonemapStateGuard&) = delete;

private:
    GLint texture_[2] = {}, sampler_[2] = {};
    GLboolean srgb_ = GL_FALSE;
};

void check_context() {
    // With no context current, glGetString returns null (GLVND's no-op dispatch).
    if (glGetString(GL_VERSION) == nullptr)
        throw Error("GpuToneMapper: no OpenGL context is current (create one with HeadlessGLContext::create())");
    GLint major = 0, minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    if (major < 4 || (major == 4 && minor < 3))
        throw Error("GpuToneMapper: needs OpenGL 4.3 (compute shaders); the current context is " +
                    std::string(reinterpret_cast<const char*>(glGetString(GL_VERSION))));
}

detail::GLName make_level_zero_sampler() {
    detail::GLName sampler = detail::make_sampler();
    glSamplerParameteri(sampler.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glSamplerParameteri(sampler.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    return sampler;
}

}  // namespace

struct GpuToneMapper::Impl {
    detail::GLProgram statistics{"tonemap/tonemap_statistics.comp"};
    detail::GLProgram statistics_reduce{"tonemap/tonemap_statistics_reduce.comp"};
    detail::GLProgram percentile{"tonemap/tonemap_percentile.comp"};
    detail::GLProgram blur{"tonemap/tonemap_blur.comp"};
    detail::GLProgram activity{"tonemap/tonemap_activity.comp"};
    detail::GLProgram curves{"tonemap/tonemap.vert", "tonemap/tonemap.frag"};
    detail::GLName empty_vertex_array = detail::make_vertex_array();
    // Level 0, unfiltered: a caller's texture counts as complete through it whatever its own
    // filter and mipmaps (texelFetch of an incomplete texture reads black).
    detail::GLName level_zero = make_level_zero_sampler();

    // Planes of one float (or uint) per pixel, row-major as the texture stores its rows.
    Buffer luminance, horizontal, centre, surround, adaptation, settled;
    Buffer records, total, histogram, searching, taps;

    // apply(Image): the uploaded image and the RGBA32F image it is tone mapped into.
    detail::GLName input, output, output_framebuffer;
    int output_width = 0, output_height = 0;

    void run(GLuint texture, int width, int height, const ToneMapOptions& options, const ToneMapTarget& target);
    Statistics measure(GLuint texture, int width, int height);
    std::array<double, 2> percentiles(std::size_t positive, std::size_t pixels);
    void centre_blur(const Buffer& destination, int width, int height, float to_L, double s);
    void local_adaptation(int width, int height, const ToneMapOptions& options, const detail::ToneConstants& k);
    void draw(GLuint texture, int width, int height, ToneOperator op, const ToneMapOptions& options,
              const detail::ToneConstants& k, const ToneMapTarget& target);
    void upload(const Image& hdr);
    void prepare_output(int width, int height);
};

Statistics GpuToneMapper::Impl::measure(GLuint texture, int width, int height) {
    const std::size_t pixels = std::size_t(width) * std::size_t(height);
    // Enough pixels per invocation to stay within the work group count limit.
    const auto per_invocation = GLuint(std::max<std::size_t>(16, groups(pixels, std::size_t(kGroup) * kMaxGroups)));
    const GLuint record_count = groups(pixels, std::size_t(kGroup) * per_invocation);
    luminance.reserve(pixels * sizeof(float));
    records.reserve(record_count * sizeof(Statistics));
    total.reserve(sizeof(Statistics));

    glUseProgram(statistics.id());
    glBindTexture(GL_TEXTURE_2D, texture);
    glUniform1i(statistics.uniform("hdr"), 0);
    glUniform2i(statistics.uniform("size"), width, height);
    glUniform1ui(statistics.uniform("per_invocation"), per_invocation);
    luminance.bind(0);
    records.bind(1);
    glDispatchCompute(record_count, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);

    glUseProgram(statistics_reduce.id());
    glUniform1ui(statistics_reduce.uniform("record_count"), record_count);
    total.bind(2);
    glDispatchCompute(1, 1, 1);
    Statistics s{};
    total.read(&s, 1);
    return s;
}

std::array<double, 2> GpuToneMapper::Impl::percentiles(std::size_t positive, std::size_t pixels) {
    // The CPU's order statistics: the k-th smallest Y > 0, k = floor(q (n - 1)).
    std::array<std::size_t, 2> rank{std::size_t(0.01 * double(positive - 1)), std::size_t(0.99 * double(positive - 1))};
    std::array<GLuint, 2> prefix{0, 0};
    histogram.reserve(512 * sizeof(GLuint));
    glUseProgram(percentile.id());
    glUniform1ui(percentile.uniform("pixel_count"), GLuint(pixels));
    luminance.bind(0);
    histogram.bind(3);
    const std::vector<GLuint> zeros(512, 0);
    std::vector<GLuint> counts(512);
    for (GLuint shift = 24;; shift -= 8) {
        histogram.write(zeros.data(), zeros.size());
        glUniform1ui(percentile.uniform("shift"), shift);
        glUniform2ui(percentile.uniform("prefix"), prefix[0], prefix[1]);
        glDispatchCompute(std::min<GLuint>(groups(pixels, std::size_t(kGroup) * 16), 1024), 1, 1);
        histogram.read(counts.data(), counts.size());
        for (std::size_t q = 0; q < 2; ++q) {
            GLuint digit = 0;
            for (std::size_t below = 0;; ++digit) {
                const std::size_t here = counts[256 * q + digit];
                if (rank[q] < below + here || digit == 255) {
                    rank[q] -= below;
                    break;
                }
                below += here;
            }
            prefix[q] = (prefix[q] << 8) | digit;
        }
        if (shift == 0) break;
    }
    std::array<double, 2> values{};
    for (std::size_t q = 0; q < 2; ++q) values[q] = double(std::bit_cast<float>(prefix[q]));
    return values;
}

void GpuToneMapper::Impl::centre_blur(const Buffer& destination, int width, int height, float to_L, double s) {
    const std::vector<float> weights = detail::reinhard_centre_taps(s);
    taps.reserve(weights.size() * sizeof(float));
    taps.write(weights.data(), weights.size());
    glUseProgram(blur.id());
    glUniform2i(blur.uniform("size"), width, height);
    glUniform1i(blur.uniform("radius"), int(weights.size()) - 1);
    taps.bind(2);
    const GLuint gx = groups(std::size_t(width), kTile), gy = groups(std::size_t(height), kTile);
    // Rows of L = (a / Y_avg) Y, then the columns of the result.
    glUniform2i(blur.uniform("direction"), 1, 0);
    glUniform1f(blur.uniform("source_scale"), to_L);
    luminance.bind(0);
    horizontal.bind(1);
    glDispatchCompute(gx, gy, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    glUniform2i(blur.uniform("direction"), 0, 1);
    glUniform1f(blur.uniform("source_scale"), 1.0f);
    horizontal.bind(0);
    destination.bind(1);
    glDispatchCompute(gx, gy, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
}

void GpuToneMapper::Impl::local_adaptation(int width, int height, const ToneMapOptions& options,
                                           const detail::ToneConstants& k) {
    const std::size_t bytes = std::size_t(width) * std::size_t(height) * sizeof(float);
    for (Buffer* plane : {&horizontal, &centre, &surround, &adaptation, &settled}) plane->reserve(bytes);
    searching.reserve(sizeof(GLuint));

    // reinhard_local_adaptation's loop (tonemap_local.cpp), pass for pass.
    centre_blur(centre, width, height, k.to_L, 1.0);
    const float sharpening = std::pow(2.0f, float(options.phi)) * k.key;
    double s = 1.0;
    for (int i = 0; i < options.scales; ++i, s *= detail::kReinhardScaleRatio) {
        centre_blur(surround, width, height, k.to_L, s * detail::kReinhardScaleRatio);
        const GLuint zero = 0;
        searching.write(&zero, 1);
        glUseProgram(activity.id());
        glUniform2i(activity.uniform("size"), width, height);
        glUniform1f(activity.uniform("sharpening_over_s2"), sharpening / float(s * s));
        glUniform1f(activity.uniform("epsilon"), float(options.epsilon));
        glUniform1i(activity.uniform("first_scale"), i == 0);
        centre.bind(0);
        surround.bind(1);
        adaptation.bind(2);
        settled.bind(3);
        searching.bind(4);
        glDispatchCompute(groups(std::size_t(width), kTile), groups(std::size_t(height), kTile), 1);
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
        GLuint open = 0;
        searching.read(&open, 1);
        if (open == 0) break;
        std::swap(centre, surround);
    }
}

void GpuToneMapper::Impl::draw(GLuint texture, int width, int height, ToneOperator op, const ToneMapOptions& options,
                               const detail::ToneConstants& k, const ToneMapTarget& target) {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target.framebuffer);
    const int to_width = target.width > 0 ? target.width : width, to_height = target.height > 0 ? target.height : height;
    glViewport(target.x, target.y, to_width, to_height);
    for (GLenum cap : {GL_CULL_FACE, GL_BLEND, GL_SCISSOR_TEST, GL_FRAMEBUFFER_SRGB}) glDisable(cap);
    if (target.over) {
        glEnable(GL_BLEND);
        glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    }
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    const bool with_depth = target.depth_texture != 0;
    // Depth is written only with the depth test on; ALWAYS lets every pixel through.
    if (with_depth) {
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_ALWAYS);
        glDepthMask(GL_TRUE);
    } else {
        glDisable(GL_DEPTH_TEST);
    }
    const detail::GLProgram& p = curves;
    glUseProgram(p.id());
    glActiveTexture(GL_TEXTURE1);
    glBindSampler(1, level_zero.id());
    glBindTexture(GL_TEXTURE_2D, target.depth_texture);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, texture);
    glUniform1i(p.uniform("hdr"), 0);
    glUniform1i(p.uniform("depth"), 1);
    glUniform1i(p.uniform("write_depth"), with_depth ? 1 : 0);
    glUniform2i(p.uniform("origin"), target.x, target.y);
    glUniform2f(p.uniform("stretch"), float(width) / float(to_width), float(height) / float(to_height));
    glUniform1i(p.uniform("over"), target.over ? 1 : 0);
    glUniform1i(p.uniform("op"), int(op));
    glUniform1i(p.uniform("width"), width);
    glUniform1f(p.uniform("scale"), k.scale);
    glUniform1f(p.uniform("gamma"), float(options.gamma));
    glUniform1f(p.uniform("to_L"), k.to_L);
    glUniform1f(p.uniform("inverse_white_squared"), 1.0f / (k.white * k.white));
    glUniform1f(p.uniform("to_Lw"), k.to_Lw);
    glUniform1f(p.uniform("Lw_max"), k.Lw_max);
    glUniform1f(p.uniform("bias_exponent"), k.bias_exponent);
    glUniform1f(p.uniform("saturation"), float(options.saturation));
    if (options.op == ToneOperator::ReinhardLocal) adaptation.bind(0);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    glBindVertexArray(empty_vertex_array.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
}

void GpuToneMapper::Impl::run(GLuint texture, int width, int height, const ToneMapOptions& options,
                              const ToneMapTarget& target) {
    glActiveTexture(GL_TEXTURE0);
    glBindSampler(0, level_zero.id());
    const Statistics s = measure(texture, width, height);
    if (s.nonfinite > 0) throw Error(detail::nonfinite_pixels_message(s.nonfinite, s.first_bad, width));
    if (s.negative > 0) warn(detail::negative_pixels_message(s.negative));

    const std::size_t pixels = std::size_t(width) * std::size_t(height);
    LuminanceStatistics stats;
    if (detail::uses_statistics(options)) {
        if (s.positive == 0) {
            warn(detail::kBlackImageMessage);
            // Black through the gamma curve at scale 0, so the depth goes out as with any picture.
            detail::ToneConstants black;
            black.scale = 0.0f;
            draw(texture, width, height, ToneOperator::Gamma, options, black, target);
            return;
        }
        // As statistics_of: the log average of Y > 0, in double from the double sum.
        stats.black_pixels = pixels - s.positive;
        stats.log_average = std::exp(s.log_sum / double(s.positive));
        stats.minimum = stats.low = s.lo;
        stats.maximum = stats.high = s.hi;
        if (detail::uses_percentiles(options)) {
            const std::array<double, 2> range = percentiles(s.positive, pixels);
            stats.low = range[0];
            stats.high = range[1];
        }
    }
    const detail::ToneConstants k = detail::tone_constants(options, stats);
    if (options.op == ToneOperator::ReinhardLocal) local_adaptation(width, height, options, k);
    draw(texture, width, height, options.op, options, k, target);
}

void GpuToneMapper::Impl::upload(const Image& hdr) {
    GLint limit = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &limit);
    if (hdr.width() > limit || hdr.height() > limit)
        throw Error("GPU tone mapping: " + std::to_string(hdr.width()) + "x" + std::to_string(hdr.height()) +
                    " is larger than this GPU's GL_MAX_TEXTURE_SIZE of " + std::to_string(limit));
    constexpr GLenum formats[] = {GL_RED, GL_RG, GL_RGB, GL_RGBA};
    constexpr GLenum internal_formats[] = {GL_R32F, GL_RG32F, GL_RGB32F, GL_RGBA32F};
    const int c = hdr.channels();
    if (!input) input = detail::make_texture();
    glBindTexture(GL_TEXTURE_2D, input.id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    // Row 0 of the image is row 0 of the texture: every pass works in the texture's rows, and
    // the read-back returns them in the same order.
    glTexImage2D(GL_TEXTURE_2D, 0, GLint(internal_formats[c - 1]), hdr.width(), hdr.height(), 0, formats[c - 1],
                 GL_FLOAT, hdr.data());
    // Grey (with or without alpha) reads as (r, r, r), as the CPU repeats its one channel.
    const GLint grey[] = {GL_RED, GL_RED, GL_RED, GL_ONE};
    const GLint colour[] = {GL_RED, GL_GREEN, GL_BLUE, GL_ALPHA};
    glTexParameteriv(GL_TEXTURE_2D, GL_TEXTURE_SWIZZLE_RGBA, c < 3 ? grey : colour);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    if (glGetError() == GL_OUT_OF_MEMORY) throw Error("GPU tone mapping: out of GPU memory for the image");
}

void GpuToneMapper::Impl::prepare_output(int width, int height) {
    if (output && output_width == width && output_height == height) return;
    output = detail::make_texture();
    glBindTexture(GL_TEXTURE_2D, output.id());
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, width, height);
    output_framebuffer = detail::make_framebuffer();
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, output_framebuffer.id());
    glFramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, output.id(), 0);
    const GLenum status = glCheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
        throw Error("GPU tone mapping: the RGBA32F output framebuffer is incomplete (status " + std::to_string(status) + ")");
    output_width = width;
    output_height = height;
}

GpuToneMapper::GpuToneMapper() {
    check_context();
    impl_ = std::make_unique<Impl>();
}

GpuToneMapper::~GpuToneMapper() = default;

Image GpuToneMapper::apply(const Image& hdr, const ToneMapOptions& options) {
    validate(options);
    if (hdr.empty()) throw Error(detail::empty_image_message(hdr.width(), hdr.height()));
    detail::GLStateGuard guard;
    TonemapStateGuard tonemap_guard;
    impl_->upload(hdr);
    impl_->prepare_output(hdr.width(), hdr.height());
    impl_->run(impl_->input.id(), hdr.width(), hdr.height(), options, {impl_->output_framebuffer.id()});

    Image out(hdr.width(), hdr.height(), 3);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, impl_->output_framebuffer.id());
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glPixelStorei(GL_PACK_ROW_LENGTH, 0);
    glReadPixels(0, 0, hdr.width(), hdr.height(), GL_RGB, GL_FLOAT, out.data());
    return out;
}

void GpuToneMapper::apply(unsigned texture, int width, int height, const ToneMapOptions& options,
                          const ToneMapTarget& target) {
    validate(options);
    if (width <= 0 || height <= 0) throw Error(detail::empty_image_message(width, height));
    if (glIsTexture(texture) != GL_TRUE) throw Error("GPU tone mapping: " + std::to_string(texture) + " is not a texture name");
    if (target.depth_texture != 0 && glIsTexture(target.depth_texture) != GL_TRUE)
        throw Error("GPU tone mapping: depth " + std::to_string(target.depth_texture) + " is not a texture name");
    detail::GLStateGuard guard;
    TonemapStateGuard tonemap_guard;
    impl_->run(texture, width, height, options, target);
}

}  // namespace ibl
