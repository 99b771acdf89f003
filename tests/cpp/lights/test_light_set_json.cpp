#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "ibl/error.hpp"
#include "ibl/light_set.hpp"
#include "test_data.hpp"

namespace {

// Doubles whose shortest decimal forms are long or special: a round trip must keep every bit.
ibl::LightSet awkward_light_set() {
    ibl::LightSet set;
    set.method = "median-cut";
    set.parameters = {{"count", 2.0}, {"working_width", 1024.0}, {"third", 1.0 / 3.0}};
    set.probe_file = "/data/probes/grace_latlong.exr";
    set.probe_sha256 = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";
    set.probe_layout = ibl::ProbeLayout::VerticalCross;
    set.probe_width = 768;
    set.probe_height = 1024;
    set.probe_rotation_degrees = 0.1 + 0.2;

    ibl::Light a;
    const double s = 1.0 / std::sqrt(3.0);
    a.direction = {s, s, -s};
    a.irradiance = {std::numbers::pi, 1e-300, std::numeric_limits<double>::denorm_min()};
    a.solid_angle = 4.0 * std::numbers::pi / 3.0;
    a.region = {{0.0, 0.0, 0.5, 0.25}, {0.5, 0.0, 1.0, 1.0 / 7.0}};
    ibl::Light b;
    b.direction = {0.0, -1.0, -0.0};
    b.irradiance = {123456.789, 0.0, 2.5e-7};
    b.solid_angle = std::numeric_limits<double>::min();
    set.lights = {a, b};
    for (int k = 0; k < 9; ++k)
        set.residual.coefficients[k] = {std::sin(k + 1.0), -std::exp(-k * 3.0), k == 4 ? -0.0 : 1e-17 * k};
    return set;
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
bool same_bits(const glm::dvec3& a, const glm::dvec3& b) {
    return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}

void expect_bit_identical(const ibl::LightSet& a, const ibl::LightSet& b) {
    EXPECT_EQ(a.method, b.method);
    ASSERT_EQ(a.parameters.size(), b.parameters.size());
    for (const auto& [name, value] : a.parameters) {
        ASSERT_TRUE(b.parameters.count(name)) << name;
        EXPECT_TRUE(same_bits(value, b.parameters.at(name))) << name;
    }
    EXPECT_EQ(a.probe_file, b.probe_file);
    EXPECT_EQ(a.probe_sha256, b.probe_sha256);
    EXPECT_EQ(a.probe_layout, b.probe_layout);
    EXPECT_EQ(a.probe_width, b.probe_width);
    EXPECT_EQ(a.probe_height, b.probe_height);
    EXPECT_TRUE(same_bits(a.probe_rotation_degrees, b.probe_rotation_degrees));
    ASSERT_EQ(a.lights.size(), b.lights.size());
    for (std::size_t i = 0; i < a.lights.size(); ++i) {
        EXPECT_TRUE(same_bits(a.lights[i].direction, b.lights[i].direction)) << "light " << i;
        EXPECT_TRUE(same_bits(a.lights[i].irradiance, b.lights[i].irradiance)) << "light " << i;
        EXPECT_TRUE(same_bits(a.lights[i].solid_angle, b.lights[i].solid_angle)) << "light " << i;
        ASSERT_EQ(a.lights[i].region.size(), b.lights[i].region.size());
        for (std::size_t r = 0; r < a.lights[i].region.size(); ++r) {
            const auto &p = a.lights[i].region[r], &q = b.lights[i].region[r];
            EXPECT_TRUE(same_bits(p.u0, q.u0) && same_bits(p.v0, q.v0) && same_bits(p.u1, q.u1) &&
                        same_bits(p.v1, q.v1))
                << "light " << i << " region " << r;
        }
    }
    for (int k = 0; k < 9; ++k)
        EXPECT_TRUE(same_bits(a.residual.coefficients[k], b.residual.coefficients[k])) << "coefficient " << k;
}

TEST(LightSetJson, StringRoundTripIsBitExact) {
    const ibl::LightSet set = awkward_light_set();
    const std::string text = ibl::light_set_to_json(set);
    EXPECT_NE(text.find("\"format\": \"libibl.lightset\""), std::string::npos) << text;
    EXPECT_NE(text.find("\"layout\": \"vertical-cross\""), std::string::npos) << text;
    expect_bit_identical(set, ibl::light_set_from_json(text));
}

TEST(LightSetJson, FileRoundTripIsBitExactAndLeavesNoTemporary) {
    const auto dir = ibl::test::scratch_dir("light_set_json_file");
    const auto path = dir / "lights.json";
    const ibl::LightSet set = awkward_light_set();
    ibl::save_light_set(set, path);
    ibl::save_light_set(set, path);  // overwriting an existing file works too
    expect_bit_identical(set, ibl::load_light_set(path));
    int files = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
    EXPECT_EQ(files, 1);
}

TEST(LightSetJson, RegionIsOptionalWhenReading) {
    ibl::LightSet set = awkward_light_set();
    set.lights[0].region.clear();
    std::string text = ibl::light_set_to_json(set);
    const std::string empty_region = "\"region\": []";
    const auto at = text.find(empty_region);
    ASSERT_NE(at, std::string::npos);
    // Drop the field (and the comma before it) altogether.
    const auto comma = text.rfind(',', at);
    text.erase(comma, at + empty_region.size() - comma);
    const ibl::LightSet loaded = ibl::light_set_from_json(text);
    EXPECT_TRUE(loaded.lights[0].region.empty());
    EXPECT_EQ(loaded.lights[1].region.size(), 0u);
}

// A small valid document; each malformed case below changes one thing in it.
const std::string valid_document = R"({
  "format": "libibl.lightset",
  "version": 1,
  "method": "brightest",
  "parameters": {"count": 2},
  "probe": {"file": "p.hdr", "sha256": "", "layout": "latlong", "width": 64, "height": 32,
            "rotation_degrees": 0},
  "lights": [
    {"direction": [0, 1, 0], "irradiance": [1, 1, 1], "solid_angle": 0.01, "region": []},
    {"direction": [1, 0, 0], "irradiance": [2, 2, 2], "solid_angle": 0.02,
     "region": [[0.5, 0.25, 0.75, 0.5]]}
  ],
  "residual_sh": [[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0]]
})";

std::string with(const std::string& from, const std::string& to) {
    std::string text = valid_document;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
}

// The message a load of `text` from a file gives; it must name the file.
std::string load_error(const std::string& text) {
    const auto path = ibl::test::scratch_dir("light_set_json_bad") / "broken-lights.json";
    std::ofstream(path) << text;
    try {
        ibl::load_light_set(path);
    } catch (const ibl::Error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("broken-lights.json"), std::string::npos) << message;
        return message;
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return {};
}

#define EXPECT_CONTAINS(haystack, needle) EXPECT_NE((haystack).find(needle), std::string::npos) << (haystack)

TEST(LightSetJson, ValidDocumentLoads) {
    const ibl::LightSet set = ibl::light_set_from_json(valid_document);
    ASSERT_EQ(set.lights.size(), 2u);
    EXPECT_EQ(set.lights[1].direction, glm::dvec3(1, 0, 0));
    ASSERT_EQ(set.lights[1].region.size(), 1u);
    EXPECT_EQ(set.lights[1].region[0].v1, 0.5);
    EXPECT_EQ(set.parameters.at("count"), 2.0);
}

TEST(LightSetJson, MalformedFilesNameTheField) {
    EXPECT_CONTAINS(load_error(with("[1, 0, 0]", "[1, 0]")), "lights[1].direction: expected 3 numbers");
    EXPECT_CONTAINS(load_error(with("\"irradiance\": [1, 1, 1]", "\"irradiance\": [1, \"x\", 1]")),
                    "lights[0].irradiance[1]: expected a number");
    EXPECT_CONTAINS(load_error(with("\"solid_angle\": 0.02", "\"solid_angle\": null")),
                    "lights[1].solid_angle: expected a number, got null");
    EXPECT_CONTAINS(load_error(with("\"solid_angle\": 0.01", "\"solid_angle\": 1e999")),
                    "not valid JSON: [json.exception.out_of_range.406] number overflow");
    EXPECT_CONTAINS(load_error(with("\"solid_angle\": 0.01", "\"solid_angle\": -1")),
                    "lights[0].solid_angle: must not be negative");
    EXPECT_CONTAINS(load_error(with("[0, 1, 0]", "[0, 2, 0]")), "lights[0].direction: expected a unit vector");
    EXPECT_CONTAINS(load_error(with("[[0.5, 0.25, 0.75, 0.5]]", "[[0.5, 0.25, 0.75]]")),
                    "lights[1].region[0]: expected 4 numbers");
    EXPECT_CONTAINS(load_error(with("[[0.5, 0.25, 0.75, 0.5]]", "[[0.5, 0.25, 1.5, 0.5]]")),
                    "lights[1].region[0]: coordinates must lie in [0, 1]");
    EXPECT_CONTAINS(load_error(with("\"format\": \"libibl.lightset\"", "\"format\": \"other\"")), "format: expected");
    EXPECT_CONTAINS(load_error(with("\"version\": 1", "\"version\": 2")), "version: version 2 is not supported");
    EXPECT_CONTAINS(load_error(with("\"layout\": \"latlong\"", "\"layout\": \"fisheye\"")), "probe.layout:");
    EXPECT_CONTAINS(load_error(with("\"width\": 64", "\"width\": 64.5")), "probe.width: expected a non-negative integer");
    EXPECT_CONTAINS(load_error(with("\"method\": \"brightest\",", "")), "method: missing");
    EXPECT_CONTAINS(load_error(with("\"count\": 2", "\"count\": \"2\"")), "parameters.count: expected a number");
    EXPECT_CONTAINS(load_error(with("[0,0,0]]", "[0,0,0],[0,0,0]]")), "residual_sh: expected 9 coefficients, got 10");
    EXPECT_CONTAINS(load_error(with("\"lights\": [", "\"lights\": 5, \"unused\": [")), "lights: expected an array, got number");
    EXPECT_CONTAINS(load_error("[1, 2, 3]"), "expected a JSON object at the top level");
    EXPECT_CONTAINS(load_error(valid_document.substr(0, valid_document.size() / 2)), "not valid JSON");
    EXPECT_CONTAINS(load_error(""), "not valid JSON");
}

TEST(LightSetJson, StringErrorsNameTheSource) {
    try {
        ibl::light_set_from_json(with("\"version\": 1", "\"version\": \"1\""), "lights from the clipboard");
        FAIL() << "expected ibl::Error";
    } catch (const ibl::Error& e) {
        EXPECT_CONTAINS(std::string(e.what()), "lights from the clipboard: version:");
    }
}

TEST(LightSetJson, MissingFileIsNamed) {
    const auto path = ibl::test::scratch_dir("light_set_json_missing") / "nowhere.json";
    try {
        ibl::load_light_set(path);
        FAIL() << "expected ibl::Error";
    } catch (const ibl::Error& e) {
        EXPECT_CONTAINS(std::string(e.what()), "nowhere.json");
    }
}

TEST(LightSetJson, NonFiniteValuesAreNotSaved) {
    const auto dir = ibl::test::scratch_dir("light_set_json_nan");
    ibl::LightSet set = awkward_light_set();
    set.lights[1].irradiance.g = std::numeric_limits<double>::quiet_NaN();
    const auto path = dir / "lights.json";
    try {
        ibl::save_light_set(set, path);
        FAIL() << "expected ibl::Error";
    } catch (const ibl::Error& e) {
        const std::string message = e.what();
        EXPECT_CONTAINS(message, "lights.json");
        EXPECT_CONTAINS(message, "lights[1].irradiance is not finite");
    }
    EXPECT_TRUE(std::filesystem::is_empty(dir)) << "no file, no temporary";
}

TEST(LightSetJson, UnwritablePathIsAnError) {
    const auto path = ibl::test::scratch_dir("light_set_json_unwritable") / "missing-dir" / "lights.json";
    EXPECT_THROW(ibl::save_light_set(awkward_light_set(), path), ibl::Error);
}

}  // namespace
