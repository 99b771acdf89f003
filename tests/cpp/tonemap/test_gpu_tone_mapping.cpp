// The GPU tone mapping pass against the CPU one: the same 8-bit picture within one code value on
// real probes and a render, for every operator; the same errors and warnings for bad input; the
// texture entry into an 8-bit framebuffer; the host's GL state left alone.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <ibl/demo_scene.hpp>
#include <ibl/error.hpp>
#include <ibl/gl_context.hpp>
#include <ibl/gpu_tone_mapper.hpp>
#include <ibl/image_io.hpp>
#include <ibl/light_extraction.hpp>
#include <ibl/light_rig.hpp>
#include <ibl/log.hpp>
#include <ibl/probe.hpp>
#include <ibl/renderer.hpp>
#include <ibl/sky.hpp>
#include <ibl/tone_mapping.hpp>

#include "test_data.hpp"
#include "test_support.hpp"

using ibl::test::error_of;
using ibl::test::CapturedWarnings;

namespace {

using ibl::ToneOperator;

class GpuToneMapping : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        context_ = ibl::HeadlessGLContext::create();
        mapper_ = std::make_unique<ibl::GpuToneMapper>();
    }
    static void TearDownTestSuite() {
        mapper_.reset();
        context_.reset();
    }
    void SetUp() override { context_->make_current(); }
    static std::unique_ptr<ibl::HeadlessGLContext> context_;
    static std::unique_ptr<ibl::GpuToneMapper> mapper_;
};
std::unique_ptr<ibl::HeadlessGLContext> GpuToneMapping::context_;
std::unique_ptr<ibl::GpuToneMapper> GpuToneMapping::mapper_;

/// What PNG stores (OpenImageIO's float to 8-bit conversion rounds to nearest).
int code(float v) { return int(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

struct Agreement {
    int max_difference = 0;
    double differing_share = 0.0;  ///< Share of the colour values that differ at all.
};

Agreement compare(const ibl::Image& cpu, const ibl::Image& gpu) {
    Agreement a;
    std::size_t differing = 0;
    const std::size_t n = cpu.pixel_count() * 3;
    for (std::size_t i = 0; i < n; ++i) {
        const int d = std::abs(code(cpu.data()[i]) - code(gpu.data()[i]));
        a.max_difference = std::max(a.max_difference, d);
        differing += d != 0;
    }
    a.differing_share = double(differing) / double(n);
    return a;
}

/// Every operator, and the variants that take other paths (auto key's percentiles, auto
/// exposure, a given and an infinite white, the saturation rule).
std::vector<std::pair<std::string, ibl::ToneMapOptions>> cases() {
    std::vector<std::pair<std::string, ibl::ToneMapOptions>> out;
    for (ToneOperator op : ibl::all_tone_operators()) {
        ibl::ToneMapOptions o;
        o.op = op;
        out.emplace_back(std::string(ibl::tone_operator_name(op)), o);
        o.auto_exposure = true;
        out.emplace_back(std::string(ibl::tone_operator_name(op)) + " auto-exposure", o);
    }
    ibl::ToneMapOptions o;
    o.auto_key = true;
    out.emplace_back("reinhard auto-key", o);
    o.op = ToneOperator::ReinhardLocal;
    out.emplace_back("reinhard-local auto-key", o);
    o = {};
    o.white = std::numeric_limits<double>::infinity();
    o.saturation = 0.6;
    out.emplace_back("reinhard white=inf saturation=0.6", o);
    o.white = 2.0;
    o.saturation = 0.0;
    out.emplace_back("reinhard white=2 saturation=0", o);
    o = {};
    o.op = ToneOperator::Drago;
    o.bias = 0.7;
    o.exposure = 1.0;
    o.saturation = 1.4;
    out.emplace_back("drago bias=0.7 exposure=1 saturation=1.4", o);
    o = {};
    o.op = ToneOperator::ReinhardLocal;
    o.phi = 4.0;
    o.epsilon = 0.02;
    o.scales = 10;
    out.emplace_back("reinhard-local phi=4 epsilon=0.02 scales=10", o);
    o = {};
    o.op = ToneOperator::Gamma;
    o.gamma = 2.2;
    o.exposure = -3.0;
    out.emplace_back("gamma 2.2 exposure=-3", o);
    return out;
}

/// Runs every case on `image`, prints the agreement and expects at most one code value.
void expect_agreement(ibl::GpuToneMapper& mapper, const ibl::Image& image, const std::string& what) {
    for (const auto& [name, options] : cases()) {
        const ibl::Image cpu = ibl::tone_map(image, options);
        const ibl::Image gpu = mapper.apply(image, options);
        ASSERT_EQ(gpu.width(), cpu.width());
        ASSERT_EQ(gpu.channels(), 3);
        const Agreement a = compare(cpu, gpu);
        std::cout << "[ agreement ] " << what << " " << name << ": max " << a.max_difference << " code value(s), "
                  << 100.0 * a.differing_share << "% of values differ\n";
        EXPECT_LE(a.max_difference, 1) << what << " " << name;
    }
}

/// The probe resampled to lat-long, as the pfstmo peer test compares crosses and angular maps.
ibl::Image latlong(const std::filesystem::path& path, int width) {
    return ibl::Probe::load(path).resampled(ibl::ProbeLayout::LatLong, width, width / 2, 2).radiance();
}

}  // namespace

TEST_F(GpuToneMapping, MatchesTheCpuOnStPetersCross) {
    IBL_REQUIRE_FILE(path, ibl::test::data_file("probes/stpeters_cross.hdr"));
    expect_agreement(*mapper_, latlong(path, 512), "stpeters_cross.hdr -> lat-long 512x256");
}

TEST_F(GpuToneMapping, MatchesTheCpuOnRnlProbe) {
    IBL_REQUIRE_FILE(path, ibl::test::data_file("probes/rnl_probe.hdr"));
    expect_agreement(*mapper_, latlong(path, 512), "rnl_probe.hdr -> lat-long 512x256");
}

TEST_F(GpuToneMapping, MatchesTheCpuOnGraceLatLong) {
    IBL_REQUIRE_FILE(path, ibl::test::data_file("probes/grace_latlong.exr"));
    expect_agreement(*mapper_, latlong(path, 512), "grace_latlong.exr 512x256");
}

TEST_F(GpuToneMapping, MatchesTheCpuOnBlenderCourtyardWithItsNegativePixels) {
    IBL_REQUIRE_FILE(path, ibl::test::blender_probe("courtyard"));
    CapturedWarnings warnings;  // a few negative pixels, read as zero by both
    expect_agreement(*mapper_, ibl::read_image(path).image, "blender courtyard.exr 1024x512");
}

/// A renderer of the built-in cloister under its sky, at a small size.
std::unique_ptr<ibl::Renderer> demo_renderer(const ibl::Scene& scene, int width, int height, int shadow_map_size) {
    ibl::RenderOptions options;
    options.width = width;
    options.height = height;
    options.shadow_map_size = shadow_map_size;
    auto renderer = std::make_unique<ibl::Renderer>(options);
    renderer->set_scene(scene);
    renderer->set_lights(ibl::place_lights(ibl::extract_lights(ibl::make_sky_probe()), scene.bounds()));
    return renderer;
}

TEST_F(GpuToneMapping, MatchesTheCpuOnARender) {
    // With an empty (black) background the statistics leave out.
    const ibl::Scene scene = ibl::make_demo_scene();
    const ibl::Image render = demo_renderer(scene, 320, 200, 512)->render(ibl::Camera::framing(scene.bounds()));
    expect_agreement(*mapper_, render, "demo render 320x200");
}

TEST_F(GpuToneMapping, TextureEntryWritesTheCpuResultIntoAnEightBitFramebuffer) {
    IBL_REQUIRE_FILE(path, ibl::test::data_file("probes/stpeters_cross.hdr"));
    const ibl::Image probe = latlong(path, 256);
    const int w = probe.width(), h = probe.height();
    // As a renderer holds its HDR colour: RGBA32F, the bottom row first.
    std::vector<float> rgba(std::size_t(w) * std::size_t(h) * 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 4; ++c)
                rgba[(std::size_t(h - 1 - y) * std::size_t(w) + std::size_t(x)) * 4 + std::size_t(c)] =
                    c < 3 ? probe.pixel(x, y)[c] : 1.0f;
    GLuint texture = 0, target = 0, framebuffer = 0;
    glGenTextures(1, &texture);
    glBindTexture(GL_TEXTURE_2D, texture);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT, rgba.data());
    glGenTextures(1, &target);
    glBindTexture(GL_TEXTURE_2D, target);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, w, h);
    glGenFramebuffers(1, &framebuffer);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, target, 0);
    ASSERT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), GLenum(GL_FRAMEBUFFER_COMPLETE));
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(1, 2, 3, 4);

    for (ToneOperator op : {ToneOperator::Reinhard, ToneOperator::ReinhardLocal, ToneOperator::Aces}) {
        ibl::ToneMapOptions o;
        o.op = op;
        mapper_->apply(texture, w, h, o, {framebuffer});
        std::vector<std::uint8_t> bytes(std::size_t(w) * std::size_t(h) * 4);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
        glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
        const ibl::Image cpu = ibl::tone_map(probe, o);
        int worst = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < 3; ++c) {
                    const int gpu = bytes[(std::size_t(h - 1 - y) * std::size_t(w) + std::size_t(x)) * 4 + std::size_t(c)];
                    worst = std::max(worst, std::abs(gpu - code(cpu.pixel(x, y)[c])));
                }
        std::cout << "[ agreement ] texture entry into RGBA8, " << ibl::tone_operator_name(op) << ": max " << worst << "\n";
        EXPECT_LE(worst, 1) << ibl::tone_operator_name(op);
    }
    // The host's state is as it was.
    GLint viewport[4] = {}, bound = -1;
    glGetIntegerv(GL_VIEWPORT, viewport);
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &bound);
    EXPECT_EQ(viewport[0], 1);
    EXPECT_EQ(viewport[3], 4);
    EXPECT_EQ(bound, 0);
    EXPECT_THROW(mapper_->apply(texture + 1000, w, h, {}, {framebuffer}), ibl::Error);
    glDeleteFramebuffers(1, &framebuffer);
    glDeleteTextures(1, &target);
    glDeleteTextures(1, &texture);
}

TEST_F(GpuToneMapping, DrawsARenderersFrameWithItsDepthIntoAHostsViewport) {
    // A host (a VTK window) with its own colour and depth: the renderer's frame goes into a
    // viewport at (16, 8) of it, the depths with the colours, and nothing outside is touched.
    const ibl::Scene scene = ibl::make_demo_scene();
    const std::unique_ptr<ibl::Renderer> owner = demo_renderer(scene, 96, 64, 256);
    ibl::Renderer& renderer = *owner;
    ibl::Camera camera = ibl::Camera::framing(scene.bounds());
    camera.near_plane = 1.0;
    camera.far_plane = 200.0;
    const ibl::Image cpu = ibl::tone_map(renderer.render(camera), {});
    const ibl::GpuFrame frame = renderer.render_on_gpu(camera);
    ASSERT_EQ(frame.width, 96);
    std::vector<float> depth(std::size_t(frame.width) * std::size_t(frame.height));
    glBindTexture(GL_TEXTURE_2D, frame.depth_texture);
    glGetTexImage(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());

    const int W = 128, H = 80, X = 16, Y = 8;
    GLuint colour = 0, depth_buffer = 0, framebuffer = 0;
    glGenRenderbuffers(1, &colour);
    glBindRenderbuffer(GL_RENDERBUFFER, colour);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, W, H);
    glGenRenderbuffers(1, &depth_buffer);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_buffer);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, W, H);
    glGenFramebuffers(1, &framebuffer);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth_buffer);
    ASSERT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), GLenum(GL_FRAMEBUFFER_COMPLETE));
    glClearColor(0.0f, 0.0f, 1.0f, 1.0f);
    glClearDepth(0.25);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);

    mapper_->apply(frame.colour_texture, frame.width, frame.height, {},
                   {.framebuffer = framebuffer, .x = X, .y = Y, .depth_texture = frame.depth_texture});

    std::vector<std::uint8_t> bytes(std::size_t(W) * std::size_t(H) * 4);
    std::vector<float> host_depth(std::size_t(W) * std::size_t(H));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
    glReadPixels(0, 0, W, H, GL_DEPTH_COMPONENT, GL_FLOAT, host_depth.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    int worst_colour = 0, outside_touched = 0, surfaces = 0;
    double worst_depth = 0.0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const std::uint8_t* b = &bytes[(std::size_t(y) * std::size_t(W) + std::size_t(x)) * 4];
            const float d = host_depth[std::size_t(y) * std::size_t(W) + std::size_t(x)];
            const int fx = x - X, fy = y - Y;  // in the frame, GL rows
            if (fx < 0 || fy < 0 || fx >= frame.width || fy >= frame.height) {
                outside_touched += (b[0] != 0 || b[1] != 0 || b[2] != 255 || std::abs(d - 0.25f) > 1e-6f) ? 1 : 0;
                continue;
            }
            for (int c = 0; c < 3; ++c)
                worst_colour = std::max(worst_colour, std::abs(int(b[c]) - code(cpu.pixel(fx, frame.height - 1 - fy)[c])));
            const float expected = depth[std::size_t(fy) * std::size_t(frame.width) + std::size_t(fx)];
            surfaces += expected < 1.0f ? 1 : 0;
            worst_depth = std::max(worst_depth, double(std::abs(d - expected)));
        }
    EXPECT_EQ(outside_touched, 0);
    EXPECT_LE(worst_colour, 1);
    EXPECT_GT(surfaces, frame.width * frame.height / 8);  // the framed cloister covers a sixth
    EXPECT_LT(worst_depth, 1e-6);  // 24-bit depth

    // Over the host's picture: its blue stays where the frame covers nothing, the frame's
    // colours where it covers all; an edge pixel lies between.
    std::vector<float> rgba(std::size_t(frame.width) * std::size_t(frame.height) * 4);
    glBindTexture(GL_TEXTURE_2D, frame.colour_texture);
    glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_FLOAT, rgba.data());
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glClear(GL_COLOR_BUFFER_BIT);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    mapper_->apply(frame.colour_texture, frame.width, frame.height, {},
                   {.framebuffer = framebuffer, .x = X, .y = Y, .depth_texture = frame.depth_texture, .over = true});
    std::vector<std::uint8_t> over(bytes.size());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    glReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, over.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    int empty = 0, full = 0, edges = 0, wrong = 0;
    for (int fy = 0; fy < frame.height; ++fy)
        for (int fx = 0; fx < frame.width; ++fx) {
            const float a = rgba[(std::size_t(fy) * std::size_t(frame.width) + std::size_t(fx)) * 4 + 3];
            const std::size_t at = (std::size_t(fy + Y) * std::size_t(W) + std::size_t(fx + X)) * 4;
            if (a == 0.0f) {
                ++empty;
                wrong += (over[at] != 0 || over[at + 1] != 0 || over[at + 2] != 255) ? 1 : 0;
            } else if (a == 1.0f) {
                ++full;
                for (int c = 0; c < 3; ++c) wrong += std::abs(int(over[at + c]) - int(bytes[at + c])) > 1 ? 1 : 0;
            } else {
                ++edges;
            }
        }
    EXPECT_EQ(wrong, 0);
    EXPECT_GT(empty, 0);
    EXPECT_GT(full, 0);
    EXPECT_GT(edges, 0);  // 4x MSAA

    // Stretched: a frame half the size fills the same rectangle, each texel over 2x2 pixels.
    const int half_w = frame.width / 2, half_h = frame.height / 2;
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glClear(GL_COLOR_BUFFER_BIT);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    mapper_->apply(frame.colour_texture, half_w, half_h, {},
                   {.framebuffer = framebuffer, .x = X, .y = Y, .width = 2 * half_w, .height = 2 * half_h});
    std::vector<std::uint8_t> stretched(bytes.size());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    glReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, stretched.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    // The corner (0, 0)-(w/2, h/2) of the frame, tone mapped on its own (its statistics are its own).
    mapper_->apply(frame.colour_texture, half_w, half_h, {}, {.framebuffer = framebuffer, .x = X, .y = Y});
    std::vector<std::uint8_t> corner(bytes.size());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    glReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, corner.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    int stretch_wrong = 0;
    for (int fy = 0; fy < 2 * half_h; ++fy)
        for (int fx = 0; fx < 2 * half_w; ++fx) {
            const std::size_t at = (std::size_t(fy + Y) * std::size_t(W) + std::size_t(fx + X)) * 4;
            const std::size_t from = (std::size_t(fy / 2 + Y) * std::size_t(W) + std::size_t(fx / 2 + X)) * 4;
            for (int c = 0; c < 3; ++c) stretch_wrong += stretched[at + c] != corner[from + c] ? 1 : 0;
        }
    EXPECT_EQ(stretch_wrong, 0);
    glDeleteFramebuffers(1, &framebuffer);
    glDeleteRenderbuffers(1, &colour);
    glDeleteRenderbuffers(1, &depth_buffer);
}

TEST_F(GpuToneMapping, GreyAndAlphaImagesMatchTheCpu) {
    ibl::Image grey(40, 30, 1), grey_alpha(40, 30, 2), rgba(40, 30, 4);
    for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 40; ++x) {
            const float v = 0.01f * float((x + 1) * (y + 1));
            grey.pixel(x, y)[0] = v;
            grey_alpha.pixel(x, y)[0] = v;
            grey_alpha.pixel(x, y)[1] = 0.5f;
            for (int c = 0; c < 3; ++c) rgba.pixel(x, y)[c] = v * float(c + 1);
            rgba.pixel(x, y)[3] = 0.25f;
        }
    for (const ibl::Image* image : {&grey, &grey_alpha, &rgba})
        for (ToneOperator op : ibl::all_tone_operators()) {
            ibl::ToneMapOptions o;
            o.op = op;
            EXPECT_LE(compare(ibl::tone_map(*image, o), mapper_->apply(*image, o)).max_difference, 1)
                << image->channels() << " channels, " << ibl::tone_operator_name(op);
        }
}

TEST_F(GpuToneMapping, BadInputGivesTheCpuErrorsAndWarnings) {
    ibl::Image image(5, 3, 3);
    for (std::size_t i = 0; i < 15 * 3; ++i) image.data()[i] = 1.0f;
    image.pixel(3, 1)[1] = std::numeric_limits<float>::quiet_NaN();
    image.pixel(4, 2)[0] = std::numeric_limits<float>::infinity();
    const std::string cpu_nan = error_of([&] { ibl::tone_map(image, {}); });
    EXPECT_EQ(error_of([&] { mapper_->apply(image, {}); }), cpu_nan);
    EXPECT_NE(cpu_nan.find("2 pixels are NaN or infinite (first at x=3, y=1)"), std::string::npos) << cpu_nan;

    EXPECT_EQ(error_of([&] { mapper_->apply(ibl::Image(), {}); }), error_of([] { ibl::tone_map(ibl::Image(), {}); }));
    EXPECT_NE(error_of([&] { mapper_->apply(0u, 0, 5, {}); }).find("empty"), std::string::npos);

    ibl::ToneMapOptions bad;
    bad.key = 1.5;
    const std::string cpu_key = error_of([&] { ibl::tone_map(image, bad); });
    EXPECT_FALSE(cpu_key.empty());
    EXPECT_EQ(error_of([&] { mapper_->apply(image, bad); }), cpu_key);

    ibl::Image negative(4, 4, 3);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            for (int c = 0; c < 3; ++c) negative.pixel(x, y)[c] = x == 0 ? -2.0f : 1.0f;
    ibl::ToneMapOptions drago;
    drago.op = ToneOperator::Drago;
    CapturedWarnings warnings;
    const ibl::Image cpu = ibl::tone_map(negative, drago);
    const ibl::Image gpu = mapper_->apply(negative, drago);
    ASSERT_EQ(warnings.messages.size(), 2u);
    EXPECT_EQ(warnings.messages[0], warnings.messages[1]);
    EXPECT_EQ(compare(cpu, gpu).max_difference, 0);

    warnings.messages.clear();
    const ibl::Image black(8, 4, 3);
    for (ToneOperator op : ibl::all_tone_operators()) {
        ibl::ToneMapOptions o;
        o.op = op;
        o.auto_exposure = true;
        const ibl::Image b = mapper_->apply(black, o);
        for (std::size_t i = 0; i < b.pixel_count() * 3; ++i) ASSERT_EQ(b.data()[i], 0.0f);
    }
    ASSERT_EQ(warnings.messages.size(), 7u);
    EXPECT_NE(warnings.messages[0].find("black everywhere"), std::string::npos);
}
