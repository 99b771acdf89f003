// Tone mapping: each operator's formula at known inputs, monotonicity, the white point, colour,
// local against global contrast, bad input, threads, units, and real probes.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <ibl/color.hpp>
#include <ibl/error.hpp>
#include <ibl/image_io.hpp>
#include <ibl/log.hpp>
#include <ibl/parallel.hpp>
#include <ibl/tone_mapping.hpp>

#include "test_data.hpp"
#include "test_support.hpp"

using ibl::test::error_of;
using ibl::test::CapturedWarnings;

namespace {

using ibl::ToneOperator;

/// A grey image whose pixel (x, y) has value f(x, y) in all three channels.
ibl::Image grey_image(int w, int h, const std::function<double(int, int)>& f) {
    ibl::Image image(w, h, 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) image.pixel(x, y)[c] = float(f(x, y));
    return image;
}

ibl::ToneMapOptions with(ToneOperator op) {
    ibl::ToneMapOptions o;
    o.op = op;
    return o;
}

/// Two grey pixels, values a and b: log average sqrt(a b), maximum max(a, b).
ibl::Image two_pixels(double a, double b) { return grey_image(2, 1, [&](int x, int) { return x == 0 ? a : b; }); }

constexpr float kTol = 1e-5f;

}  // namespace

TEST(ToneMapping, NamesRoundTripAndUnknownNamesListTheValidOnes) {
    for (ToneOperator op : ibl::all_tone_operators())
        EXPECT_EQ(ibl::parse_tone_operator(ibl::tone_operator_name(op)), op);
    EXPECT_EQ(ibl::all_tone_operators().size(), 7u);
    EXPECT_EQ(ibl::tone_operator_name(ToneOperator::ReinhardLocal), "reinhard-local");
    const std::string message = error_of([] { ibl::parse_tone_operator("filmic"); });
    EXPECT_NE(message.find("\"filmic\""), std::string::npos) << message;
    for (const char* name : {"gamma", "exposure", "reinhard", "reinhard-local", "drago", "aces", "neutral"})
        EXPECT_NE(message.find(name), std::string::npos) << message;
}

TEST(ToneMapping, ParametersOutOfRangeNameTheParameterAndRange) {
    struct Case {
        const char* name;
        std::function<void(ibl::ToneMapOptions&)> set;
    };
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<Case> cases = {
        {"key", [](auto& o) { o.key = 0.0; }},          {"key", [](auto& o) { o.key = 1.5; }},
        {"exposure", [](auto& o) { o.exposure = 41; }}, {"exposure", [&](auto& o) { o.exposure = nan; }},
        {"white", [](auto& o) { o.white = -1.0; }},     {"white", [&](auto& o) { o.white = nan; }},
        {"phi", [](auto& o) { o.phi = 0.0; }},          {"epsilon", [](auto& o) { o.epsilon = 2.0; }},
        {"scales", [](auto& o) { o.scales = 0; }},      {"scales", [](auto& o) { o.scales = 13; }},
        {"bias", [](auto& o) { o.bias = 0.0; }},        {"bias", [](auto& o) { o.bias = 1.1; }},
        {"gamma", [](auto& o) { o.gamma = 0.0; }},      {"saturation", [](auto& o) { o.saturation = -0.1; }},
    };
    const ibl::Image image = two_pixels(0.5, 2.0);
    for (const auto& c : cases) {
        ibl::ToneMapOptions o;
        c.set(o);
        const std::string message = error_of([&] { ibl::tone_map(image, o); });
        EXPECT_NE(message.find(c.name), std::string::npos) << c.name << ": " << message;
        EXPECT_NE(message.find("must be"), std::string::npos) << message;
    }
    ibl::ToneMapOptions infinite_white;
    infinite_white.white = std::numeric_limits<double>::infinity();
    EXPECT_NO_THROW(ibl::validate(infinite_white));
}

TEST(ToneMapping, GammaIsScaleGammaAndClamp) {
    const ibl::Image image = two_pixels(0.25, 3.0);
    ibl::ToneMapOptions o = with(ToneOperator::Gamma);
    ibl::Image out = ibl::tone_map(image, o);
    EXPECT_NEAR(out.pixel(0, 0)[0], std::pow(0.25, 1.0 / 1.8), kTol);  // the first paper's 1.8
    EXPECT_FLOAT_EQ(out.pixel(1, 0)[1], 1.0f);                         // clamped
    o.exposure = -2.0;  // scale 1/4
    o.gamma = 2.2;
    out = ibl::tone_map(image, o);
    EXPECT_NEAR(out.pixel(0, 0)[2], std::pow(0.0625, 1.0 / 2.2), kTol);
    EXPECT_NEAR(out.pixel(1, 0)[0], std::pow(0.75, 1.0 / 2.2), kTol);
}

TEST(ToneMapping, ExposureIsStopsThenSrgb) {
    const ibl::Image image = two_pixels(0.1, 0.6);
    ibl::ToneMapOptions o = with(ToneOperator::Exposure);
    o.exposure = 1.0;
    const ibl::Image out = ibl::tone_map(image, o);
    EXPECT_NEAR(out.pixel(0, 0)[0], ibl::linear_to_srgb(0.2), kTol);
    EXPECT_FLOAT_EQ(out.pixel(1, 0)[0], 1.0f);
    // Auto exposure brings the log average, sqrt(0.1 * 0.6), to the key.
    o.exposure = 0.0;
    o.auto_exposure = true;
    const double scale = 0.18 / std::sqrt(0.06);
    EXPECT_NEAR(ibl::tone_map(image, o).pixel(0, 0)[1], ibl::linear_to_srgb(0.1 * scale), kTol);
}

TEST(ToneMapping, ReinhardGlobalFollowsEquationFourAndWhiteMapsToOne) {
    const double a = 0.5, b = 8.0, avg = std::sqrt(a * b);
    const ibl::Image image = two_pixels(a, b);
    ibl::ToneMapOptions o = with(ToneOperator::Reinhard);
    o.key = 0.18;
    // Default white: the largest key-scaled luminance, which must display as exactly 1.
    ibl::Image out = ibl::tone_map(image, o);
    EXPECT_NEAR(out.pixel(1, 0)[0], 1.0f, kTol);
    const double L = 0.18 * a / avg, Lw = 0.18 * b / avg;
    EXPECT_NEAR(out.pixel(0, 0)[0], ibl::linear_to_srgb(L * (1 + L / (Lw * Lw)) / (1 + L)), kTol);
    // A given white maps to 1 too: a pixel whose key-scaled luminance is L_white.
    o.white = L;
    out = ibl::tone_map(image, o);
    EXPECT_NEAR(out.pixel(0, 0)[0], 1.0f, kTol);
    // Infinite white: L / (1 + L).
    o.white = std::numeric_limits<double>::infinity();
    out = ibl::tone_map(image, o);
    EXPECT_NEAR(out.pixel(0, 0)[2], ibl::linear_to_srgb(L / (1 + L)), kTol);
    EXPECT_NEAR(out.pixel(1, 0)[2], ibl::linear_to_srgb(Lw / (1 + Lw)), kTol);
}

TEST(ToneMapping, AutoKeyFollowsReinhardsEstimate) {
    ibl::LuminanceStatistics s;
    s.log_average = 1.0, s.low = 0.25, s.high = 4.0;  // the average in the middle of the range
    EXPECT_NEAR(ibl::estimate_key(s), 0.18, 1e-12);
    s.log_average = 4.0;  // at the top: 0.18 * 4^1
    EXPECT_NEAR(ibl::estimate_key(s), 0.72, 1e-12);
    s.log_average = 0.25;
    EXPECT_NEAR(ibl::estimate_key(s), 0.045, 1e-12);

    // Statistics of a ramp 1..100: the log average, the extremes and the percentiles.
    const ibl::Image ramp = grey_image(100, 1, [](int x, int) { return x + 1.0; });
    const ibl::LuminanceStatistics r = ibl::luminance_statistics(ramp);
    double log_sum = 0;
    for (int i = 1; i <= 100; ++i) log_sum += std::log(double(i));
    EXPECT_NEAR(r.log_average, std::exp(log_sum / 100), 1e-4);
    EXPECT_NEAR(r.minimum, 1.0, 1e-6);
    EXPECT_NEAR(r.maximum, 100.0, 1e-4);
    EXPECT_NEAR(r.low, 1.0, 1e-6);
    EXPECT_NEAR(r.high, 99.0, 1e-4);

    ibl::ToneMapOptions o = with(ToneOperator::Reinhard);
    o.auto_key = true;
    o.white = std::numeric_limits<double>::infinity();
    const double key = ibl::estimate_key(r);
    const double L = key * 50.0 / r.log_average;
    EXPECT_NEAR(ibl::tone_map(ramp, o).pixel(49, 0)[0], ibl::linear_to_srgb(L / (1 + L)), kTol);
}

TEST(ToneMapping, ReinhardLocalOnUniformImageIsLOverOnePlusL) {
    // Every centre average of a uniform image is the image itself: L_d = a / (1 + a).
    const ibl::Image image = grey_image(40, 30, [](int, int) { return 7.0; });
    ibl::ToneMapOptions o = with(ToneOperator::ReinhardLocal);
    o.key = 0.3;
    const ibl::Image out = ibl::tone_map(image, o);
    for (int y = 0; y < 30; y += 7)
        for (int x = 0; x < 40; x += 9) EXPECT_NEAR(out.pixel(x, y)[1], ibl::linear_to_srgb(0.3 / 1.3), kTol);
}

TEST(ToneMapping, DragoFollowsEquationFourAndMaximumMapsToOne) {
    const double a = 0.5, b = 32.0, avg = std::sqrt(a * b);
    const ibl::Image image = two_pixels(a, b);
    ibl::ToneMapOptions o = with(ToneOperator::Drago);
    o.bias = 0.7;
    const ibl::Image out = ibl::tone_map(image, o);
    EXPECT_NEAR(out.pixel(1, 0)[0], 1.0f, kTol);
    const double Lw = a / avg, Lmax = b / avg, p = std::log(0.7) / std::log(0.5);
    const double Ld = std::log(Lw + 1) / (std::log10(Lmax + 1) * std::log(2 + 8 * std::pow(Lw / Lmax, p)));
    EXPECT_NEAR(out.pixel(0, 0)[0], ibl::linear_to_srgb(Ld), kTol);
}

TEST(ToneMapping, AcesFollowsNarkowiczsFit) {
    const ibl::Image image = two_pixels(1.0, 1000.0);
    const ibl::Image out = ibl::tone_map(image, with(ToneOperator::Aces));
    EXPECT_NEAR(out.pixel(0, 0)[0], ibl::linear_to_srgb(2.54 / 3.16), kTol);
    EXPECT_FLOAT_EQ(out.pixel(1, 0)[0], 1.0f);  // the fit tends to 1.03: clamped
}

TEST(ToneMapping, NeutralFollowsKhronosPbrNeutral) {
    const ibl::Image image = grey_image(4, 1, [](int x, int) { return std::array{0.05, 0.5, 4.0, 0.0}[x]; });
    const ibl::Image out = ibl::tone_map(image, with(ToneOperator::Neutral));
    // Toe: x - (x - 6.25 x^2) = 6.25 x^2 below 0.08.
    EXPECT_NEAR(out.pixel(0, 0)[0], ibl::linear_to_srgb(6.25 * 0.05 * 0.05), kTol);
    // Linear segment: minus the 0.04 offset.
    EXPECT_NEAR(out.pixel(1, 0)[0], ibl::linear_to_srgb(0.46), kTol);
    // Shoulder: 1 - d^2 / (peak + d - 0.76), d = 0.24 (grey, so desaturation changes nothing).
    EXPECT_NEAR(out.pixel(2, 0)[0], ibl::linear_to_srgb(1 - 0.0576 / (3.96 + 0.24 - 0.76)), kTol);
    EXPECT_FLOAT_EQ(out.pixel(3, 0)[0], 0.0f);
    // A saturated bright colour moves towards white.
    ibl::Image red(1, 1, 3);
    red.pixel(0, 0)[0] = 8.0f;
    const ibl::Image r = ibl::tone_map(red, with(ToneOperator::Neutral));
    EXPECT_GT(r.pixel(0, 0)[1], 0.2f);
    EXPECT_GT(r.pixel(0, 0)[0], r.pixel(0, 0)[1]);
}

TEST(ToneMapping, EveryOperatorIsMonotonicInLuminance) {
    // A smooth ramp over six decades, 1e-3 to 1e3.
    const ibl::Image ramp = grey_image(600, 8, [](int x, int) { return std::pow(10.0, -3.0 + x / 100.0); });
    for (ToneOperator op : ibl::all_tone_operators()) {
        ibl::ToneMapOptions o = with(op);
        o.auto_exposure = true;
        const ibl::Image out = ibl::tone_map(ramp, o);
        for (int x = 1; x < 600; ++x)
            ASSERT_GE(out.pixel(x, 4)[1], out.pixel(x - 1, 4)[1]) << ibl::tone_operator_name(op) << " at x=" << x;
        EXPECT_LT(out.pixel(0, 4)[1], out.pixel(599, 4)[1]) << ibl::tone_operator_name(op);
    }
}

TEST(ToneMapping, SaturationKeepsOrRemovesChromaticity) {
    ibl::Image image(2, 1, 3);
    const float colour[3] = {0.4f, 0.2f, 0.1f};
    for (int c = 0; c < 3; ++c) image.pixel(0, 0)[c] = colour[c], image.pixel(1, 0)[c] = 10.0f * colour[c];
    for (ToneOperator op : {ToneOperator::Reinhard, ToneOperator::ReinhardLocal, ToneOperator::Drago}) {
        ibl::ToneMapOptions o = with(op);
        ibl::Image out = ibl::tone_map(image, o);
        const double r = ibl::srgb_to_linear(out.pixel(0, 0)[0]), g = ibl::srgb_to_linear(out.pixel(0, 0)[1]);
        EXPECT_NEAR(r / g, 2.0, 1e-3) << ibl::tone_operator_name(op);
        o.saturation = 0.0;
        out = ibl::tone_map(image, o);
        EXPECT_NEAR(out.pixel(0, 0)[0], out.pixel(0, 0)[2], kTol) << ibl::tone_operator_name(op);
        o.saturation = 0.5;  // ratio (C / L)^0.5: the red-green ratio becomes sqrt(2)
        out = ibl::tone_map(image, o);
        EXPECT_NEAR(ibl::srgb_to_linear(out.pixel(0, 0)[0]) / ibl::srgb_to_linear(out.pixel(0, 0)[1]),
                    std::sqrt(2.0), 1e-3);
    }
}

TEST(ToneMapping, LocalOperatorKeepsDetailWhereTheGlobalOneBurnsOut) {
    // Three quarters of the image dark (0.05), a quarter bright (50), both with the same +-30%
    // texture of period 8 px. The global operator exposes the dark part and compresses the bright
    // part to near white; dodging and burning keeps the bright part's texture.
    const int w = 256, h = 128;
    const ibl::Image image = grey_image(w, h, [&](int x, int y) {
        const double base = x < 3 * w / 4 ? 0.05 : 50.0;
        return base * (1 + 0.3 * std::sin(2 * std::numbers::pi * x / 8) * std::sin(2 * std::numbers::pi * y / 8));
    });
    // Local contrast: the standard deviation of the displayed values (8-bit code values).
    auto contrast = [&](const ibl::Image& out, int x0, int x1) {
        double sum = 0, sum2 = 0;
        int n = 0;
        for (int y = 32; y < 96; ++y)
            for (int x = x0; x < x1; ++x) {
                const double v = 255.0 * out.pixel(x, y)[1];
                sum += v, sum2 += v * v, ++n;
            }
        return std::sqrt(sum2 / n - (sum / n) * (sum / n));
    };
    const ibl::Image global = ibl::tone_map(image, with(ToneOperator::Reinhard));
    const ibl::Image local = ibl::tone_map(image, with(ToneOperator::ReinhardLocal));
    const double global_dark = contrast(global, 32, 160), global_bright = contrast(global, 208, 240);
    const double local_dark = contrast(local, 32, 160), local_bright = contrast(local, 208, 240);
    EXPECT_GT(global_dark, 3.0);
    EXPECT_LT(global_bright, 1.5);  // lost: under 1.5 code values
    EXPECT_GT(local_dark, 3.0);
    EXPECT_GT(local_bright, 4.0 * global_bright);
    EXPECT_GT(local_bright, 5.0);
    EXPECT_GE(local_dark, 0.95 * global_dark);
}

TEST(ToneMapping, BadPixelsAreErrorsOrWarnedAbout) {
    ibl::Image image = grey_image(5, 3, [](int, int) { return 1.0; });
    image.pixel(3, 1)[1] = std::numeric_limits<float>::quiet_NaN();
    image.pixel(4, 2)[0] = std::numeric_limits<float>::infinity();
    std::string message = error_of([&] { ibl::tone_map(image, {}); });
    EXPECT_NE(message.find("2 pixels are NaN or infinite (first at x=3, y=1)"), std::string::npos) << message;

    EXPECT_NE(error_of([] { ibl::tone_map(ibl::Image(), {}); }).find("empty"), std::string::npos);

    ibl::Image negative = grey_image(4, 4, [](int x, int) { return x == 0 ? -2.0 : 1.0; });
    CapturedWarnings warnings;
    const ibl::Image out = ibl::tone_map(negative, with(ToneOperator::Drago));
    ASSERT_EQ(warnings.messages.size(), 1u);
    EXPECT_NE(warnings.messages[0].find("4 pixels have negative values"), std::string::npos) << warnings.messages[0];
    EXPECT_FLOAT_EQ(out.pixel(0, 2)[0], 0.0f);
    EXPECT_NEAR(out.pixel(1, 2)[0], 1.0f, kTol);

    warnings.messages.clear();
    const ibl::Image black(8, 4, 3);
    for (ToneOperator op : ibl::all_tone_operators()) {
        ibl::ToneMapOptions o = with(op);
        o.auto_exposure = true;
        const ibl::Image b = ibl::tone_map(black, o);
        for (std::size_t i = 0; i < b.pixel_count() * 3; ++i) ASSERT_EQ(b.data()[i], 0.0f);
    }
    EXPECT_EQ(warnings.messages.size(), 7u);
    EXPECT_NE(warnings.messages[0].find("black everywhere"), std::string::npos);
}

TEST(ToneMapping, GreyAndAlphaImagesGiveThreeChannels) {
    ibl::Image grey(3, 2, 1), rgba(3, 2, 4);
    for (int i = 0; i < 6; ++i) {
        grey.data()[i] = float(i + 1);
        for (int c = 0; c < 3; ++c) rgba.data()[4 * i + c] = float(i + 1);
        rgba.data()[4 * i + 3] = 0.25f;
    }
    const ibl::Image a = ibl::tone_map(grey, {}), b = ibl::tone_map(rgba, {});
    ASSERT_EQ(a.channels(), 3);
    ASSERT_EQ(b.channels(), 3);
    for (int i = 0; i < 18; ++i) EXPECT_NEAR(a.data()[i], b.data()[i], kTol);
}

TEST(ToneMapping, ResultDoesNotDependOnUnitsOrThreads) {
    const ibl::Image image = grey_image(300, 200, [](int x, int y) {
        return 0.01 + std::pow(std::sin(x * 0.05) * std::cos(y * 0.07), 2) * 500.0 + (x > 150 && y < 40 ? 2000.0 : 0.0);
    });
    ibl::Image scaled = image;
    for (std::size_t i = 0; i < scaled.pixel_count() * 3; ++i) scaled.data()[i] *= 1000.0f;
    for (ToneOperator op : {ToneOperator::Reinhard, ToneOperator::ReinhardLocal, ToneOperator::Drago}) {
        ibl::set_thread_count(1);
        const ibl::Image one = ibl::tone_map(image, with(op));
        ibl::set_thread_count(0);
        const ibl::Image all = ibl::tone_map(image, with(op));
        const ibl::Image thousand = ibl::tone_map(scaled, with(op));
        for (std::size_t i = 0; i < one.pixel_count() * 3; ++i) {
            ASSERT_EQ(one.data()[i], all.data()[i]) << ibl::tone_operator_name(op);
            ASSERT_NEAR(one.data()[i], thousand.data()[i], 2e-4) << ibl::tone_operator_name(op);
        }
    }
}

TEST(ToneMapping, RealProbeGivesDisplayValuesWithEveryOperator) {
    IBL_REQUIRE_FILE(path, ibl::test::blender_probe("courtyard"));
    const ibl::Image probe = ibl::read_image(path).image;
    CapturedWarnings warnings;  // the probe has a few negative pixels
    for (ToneOperator op : ibl::all_tone_operators()) {
        ibl::ToneMapOptions o = with(op);
        o.auto_exposure = true;
        const ibl::Image out = ibl::tone_map(probe, o);
        ASSERT_EQ(out.width(), probe.width());
        double mean = 0;
        for (std::size_t i = 0; i < out.pixel_count() * 3; ++i) {
            ASSERT_GE(out.data()[i], 0.0f);
            ASSERT_LE(out.data()[i], 1.0f);
            mean += out.data()[i];
        }
        mean /= double(out.pixel_count() * 3);
        // Neither black nor white: a picture.
        EXPECT_GT(mean, 0.15) << ibl::tone_operator_name(op);
        EXPECT_LT(mean, 0.85) << ibl::tone_operator_name(op);
    }
}
