// Light sets as JSON files; the schema is docs/light-set.md. Numbers are written by nlohmann's
// shortest round-trip formatting, so a saved set loads back bit for bit.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "ibl/error.hpp"
#include "ibl/light_set.hpp"

namespace ibl {

namespace {

// Keeps the keys in the order the schema lists them, so files read well.
using Json = nlohmann::ordered_json;

constexpr const char* format_tag = "libibl.lightset";
constexpr int format_version = 1;

// --- writing ---------------------------------------------------------------------------------

// JSON has no NaN or infinity (nlohmann would write null); refuse them where they arise.
class JsonWriter {
public:
    double number(double value, const std::string& field) const {
        if (!std::isfinite(value)) throw Error("light set: " + field + " is not finite");
        return value;
    }
    Json vec3(const glm::dvec3& v, const std::string& field) const {
        return Json::array({number(v.x, field), number(v.y, field), number(v.z, field)});
    }
};

Json to_json(const LightSet& set) {
    const JsonWriter writer;
    Json parameters = Json::object();
    for (const auto& [name, value] : set.parameters)
        parameters[name] = writer.number(value, "parameters." + name);

    Json lights = Json::array();
    for (std::size_t i = 0; i < set.lights.size(); ++i) {
        const Light& light = set.lights[i];
        const std::string field = "lights[" + std::to_string(i) + "]";
        Json region = Json::array();
        for (std::size_t r = 0; r < light.region.size(); ++r) {
            const LatLongRect& rect = light.region[r];
            const std::string rect_field = field + ".region[" + std::to_string(r) + "]";
            region.push_back(Json::array({writer.number(rect.u0, rect_field), writer.number(rect.v0, rect_field),
                                          writer.number(rect.u1, rect_field), writer.number(rect.v1, rect_field)}));
        }
        lights.push_back(Json{{"direction", writer.vec3(light.direction, field + ".direction")},
                              {"irradiance", writer.vec3(light.irradiance, field + ".irradiance")},
                              {"solid_angle", writer.number(light.solid_angle, field + ".solid_angle")},
                              {"region", std::move(region)}});
    }

    Json residual = Json::array();
    for (std::size_t k = 0; k < set.residual.coefficients.size(); ++k)
        residual.push_back(writer.vec3(set.residual.coefficients[k], "residual_sh[" + std::to_string(k) + "]"));

    return Json{{"format", format_tag},
                {"version", format_version},
                {"method", set.method},
                {"parameters", std::move(parameters)},
                {"probe",
                 {{"file", set.probe_file},
                  {"sha256", set.probe_sha256},
                  {"layout", std::string(layout_name(set.probe_layout))},
                  {"width", set.probe_width},
                  {"height", set.probe_height},
                  {"rotation_degrees", writer.number(set.probe_rotation_degrees, "probe.rotation_degrees")}}},
                {"lights", std::move(lights)},
                {"residual_sh", std::move(residual)}};
}

// --- reading ---------------------------------------------------------------------------------

// Reads typed values out of a parsed document; every failure names the source and the JSON path
// of the field, e.g. "lights.json: lights[3].direction: expected 3 numbers".
class JsonReader {
public:
    explicit JsonReader(const std::string& what) : what_(what) {}

    [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
        throw Error(what_ + ": " + (field.empty() ? "" : field + ": ") + problem);
    }

    const Json& member(const Json& object, const std::string& object_field, const char* key) const {
        const std::string field = join(object_field, key);
        if (!object.is_object()) fail(object_field, "expected an object");
        const auto it = object.find(key);
        if (it == object.end()) fail(field, "missing");
        return *it;
    }

    double number(const Json& value, const std::string& field) const {
        // nlohmann reads NaN and infinity only as null or strings; both fail here.
        if (!value.is_number()) fail(field, "expected a number, got " + kind(value));
        const double x = value.get<double>();
        if (!std::isfinite(x)) fail(field, "number is not finite");
        return x;
    }

    double non_negative(const Json& value, const std::string& field) const {
        const double x = number(value, field);
        if (x < 0.0) fail(field, "must not be negative, got " + value.dump());
        return x;
    }

    int count(const Json& value, const std::string& field) const {
        if (!value.is_number_integer() || value.get<long long>() < 0 || value.get<long long>() > 1'000'000'000)
            fail(field, "expected a non-negative integer, got " + value.dump());
        return value.get<int>();
    }

    std::string string(const Json& value, const std::string& field) const {
        if (!value.is_string()) fail(field, "expected a string, got " + kind(value));
        return value.get<std::string>();
    }

    const Json& array(const Json& value, const std::string& field) const {
        if (!value.is_array()) fail(field, "expected an array, got " + kind(value));
        return value;
    }

    glm::dvec3 vec3(const Json& value, const std::string& field) const {
        if (!value.is_array() || value.size() != 3) fail(field, "expected 3 numbers");
        return {number(value[0], field + "[0]"), number(value[1], field + "[1]"), number(value[2], field + "[2]")};
    }

    static std::string join(const std::string& object_field, const char* key) {
        return object_field.empty() ? std::string(key) : object_field + "." + key;
    }

private:
    static std::string kind(const Json& value) { return value.type_name(); }

    const std::string& what_;
};

Light read_light(const JsonReader& in, const Json& value, const std::string& field) {
    Light light;
    light.direction = in.vec3(in.member(value, field, "direction"), field + ".direction");
    const double length = std::sqrt(light.direction.x * light.direction.x + light.direction.y * light.direction.y +
                                    light.direction.z * light.direction.z);
    // Not renormalised: that would break the bit-for-bit round trip of saved sets.
    if (std::abs(length - 1.0) > 1e-6)
        in.fail(field + ".direction", "expected a unit vector, its length is " + std::to_string(length));

    const std::string irradiance_field = field + ".irradiance";
    light.irradiance = in.vec3(in.member(value, field, "irradiance"), irradiance_field);
    if (light.irradiance.r < 0.0 || light.irradiance.g < 0.0 || light.irradiance.b < 0.0)
        in.fail(irradiance_field, "must not be negative");
    light.solid_angle = in.non_negative(in.member(value, field, "solid_angle"), field + ".solid_angle");

    // A region is optional: hand-written sets may leave it out (the light then stands for its
    // Voronoi cell, as for lights found by Lloyd relaxation).
    if (const auto it = value.find("region"); it != value.end()) {
        const std::string region_field = field + ".region";
        const Json& rects = in.array(*it, region_field);
        for (std::size_t r = 0; r < rects.size(); ++r) {
            const std::string rect_field = region_field + "[" + std::to_string(r) + "]";
            const Json& rect = rects[r];
            if (!rect.is_array() || rect.size() != 4) in.fail(rect_field, "expected 4 numbers [u0, v0, u1, v1]");
            double c[4];
            for (int k = 0; k < 4; ++k) {
                c[k] = in.number(rect[k], rect_field + "[" + std::to_string(k) + "]");
                if (c[k] < 0.0 || c[k] > 1.0) in.fail(rect_field, "coordinates must lie in [0, 1]");
            }
            if (c[0] > c[2] || c[1] > c[3]) in.fail(rect_field, "expected u0 <= u1 and v0 <= v1");
            light.region.push_back({c[0], c[1], c[2], c[3]});
        }
    }
    return light;
}

LightSet from_json(const Json& doc, const JsonReader& in) {
    if (!doc.is_object()) in.fail("", "expected a JSON object at the top level");

    const std::string format = in.string(in.member(doc, "", "format"), "format");
    if (format != format_tag) in.fail("format", "expected \"" + std::string(format_tag) + "\", got \"" + format + "\"");
    const Json& version = in.member(doc, "", "version");
    if (!version.is_number_integer() || version.get<long long>() != format_version)
        in.fail("version", "version " + version.dump() + " is not supported (this libibl reads version " +
                               std::to_string(format_version) + ")");

    LightSet set;
    set.method = in.string(in.member(doc, "", "method"), "method");

    const Json& parameters = in.member(doc, "", "parameters");
    if (!parameters.is_object()) in.fail("parameters", "expected an object");
    for (const auto& [name, value] : parameters.items())
        set.parameters[name] = in.number(value, "parameters." + name);

    const Json& probe = in.member(doc, "", "probe");
    set.probe_file = in.string(in.member(probe, "probe", "file"), "probe.file");
    set.probe_sha256 = in.string(in.member(probe, "probe", "sha256"), "probe.sha256");
    const std::string layout = in.string(in.member(probe, "probe", "layout"), "probe.layout");
    try {
        set.probe_layout = parse_layout(layout);
    } catch (const Error& e) {
        in.fail("probe.layout", e.what());
    }
    set.probe_width = in.count(in.member(probe, "probe", "width"), "probe.width");
    set.probe_height = in.count(in.member(probe, "probe", "height"), "probe.height");
    set.probe_rotation_degrees = in.number(in.member(probe, "probe", "rotation_degrees"), "probe.rotation_degrees");

    const Json& lights = in.array(in.member(doc, "", "lights"), "lights");
    set.lights.reserve(lights.size());
    for (std::size_t i = 0; i < lights.size(); ++i)
        set.lights.push_back(read_light(in, lights[i], "lights[" + std::to_string(i) + "]"));

    const Json& residual = in.array(in.member(doc, "", "residual_sh"), "residual_sh");
    if (residual.size() != set.residual.coefficients.size())
        in.fail("residual_sh", "expected 9 coefficients, got " + std::to_string(residual.size()));
    for (std::size_t k = 0; k < residual.size(); ++k)
        set.residual.coefficients[k] = in.vec3(residual[k], "residual_sh[" + std::to_string(k) + "]");
    return set;
}

// Indented like dump(2), except that an array of plain values (a direction, a colour, a region
// rectangle) stays on one line: a file of 64 lights then reads one light in a few lines.
void write_readable(const Json& value, int indent, std::string& out) {
    const auto is_plain = [](const Json& v) { return v.is_primitive(); };
    const std::string inner(std::size_t(indent + 2), ' ');
    if (value.is_array() && std::all_of(value.begin(), value.end(), is_plain)) {
        out += '[';
        for (std::size_t i = 0; i < value.size(); ++i) out += (i ? ", " : "") + value[i].dump();
        out += ']';
    } else if (value.is_array()) {
        out += "[\n";
        for (std::size_t i = 0; i < value.size(); ++i) {
            out += inner;
            write_readable(value[i], indent + 2, out);
            out += i + 1 < value.size() ? ",\n" : "\n";
        }
        out += std::string(std::size_t(indent), ' ') + ']';
    } else if (value.is_object() && !value.empty()) {
        out += "{\n";
        std::size_t i = 0;
        for (const auto& [key, member] : value.items()) {
            out += inner + Json(key).dump() + ": ";
            write_readable(member, indent + 2, out);
            out += ++i < value.size() ? ",\n" : "\n";
        }
        out += std::string(std::size_t(indent), ' ') + '}';
    } else {
        out += value.dump();
    }
}

}  // namespace

std::string light_set_to_json(const LightSet& set) {
    std::string text;
    write_readable(to_json(set), 0, text);
    return text + "\n";
}

LightSet light_set_from_json(const std::string& text, const std::string& what) {
    const JsonReader in(what);
    Json doc;
    try {
        doc = Json::parse(text);
    } catch (const Json::exception& e) {  // parse errors, and numbers beyond a double's range
        in.fail("", std::string("not valid JSON: ") + e.what());
    }
    return from_json(doc, in);
}

void save_light_set(const LightSet& set, const std::filesystem::path& path) {
    std::string text;
    try {
        text = light_set_to_json(set);
    } catch (const Error& e) {
        throw Error(path.string() + ": " + e.what());
    }

    // Written beside the target and renamed over it, so readers see the old file or the new one,
    // never half of one.
    std::filesystem::path temporary = path;
    temporary += ".tmp-" + std::to_string(::getpid());
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (!out) throw Error(path.string() + ": cannot write: " + std::strerror(errno));
        out << text;
        out.close();
        if (!out) {
            std::error_code ignored;
            std::filesystem::remove(temporary, ignored);
            throw Error(path.string() + ": writing failed");
        }
    }
    std::error_code error;
    std::filesystem::rename(temporary, path, error);
    if (error) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        throw Error(path.string() + ": cannot replace: " + error.message());
    }
}

LightSet load_light_set(const std::filesystem::path& path) {
    std::ifstream file(path, std::ios::binary);
    if (!file || std::filesystem::is_directory(path))
        throw Error(path.string() + ": cannot open light set: " +
                    (std::filesystem::is_directory(path) ? "is a directory" : std::strerror(errno)));
    std::ostringstream text;
    text << file.rdbuf();
    if (file.bad()) throw Error(path.string() + ": read error");
    return light_set_from_json(text.str(), path.string());
}

}  // namespace ibl
