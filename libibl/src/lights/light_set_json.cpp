// Light sets as JSON files; the schema is docs/light-set.md. Numbers are written by nlohmann's
// shortest round-trip formatting, so a saved set loads back bit for bit.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>


#include <glm/vec4.hpp>
#include <nlohmann/json.hpp>

#include "core/json_field.hpp"
#include "ibl/error.hpp"
#include "ibl/light_set.hpp"

namespace ibl {

namespace {

using detail::JsonField;
using detail::naming;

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

// Every failure names the source and the JSON path of the field, e.g. "lights.json:
// lights[3].direction: expected 3 numbers" (core/json_field.hpp).
Light read_light(const JsonField& field) {
    Light light;
    const JsonField direction = field["direction"];
    light.direction = direction.vec<3>();
    const double length = std::sqrt(light.direction.x * light.direction.x + light.direction.y * light.direction.y +
                                    light.direction.z * light.direction.z);
    // Not renormalised: that would break the bit-for-bit round trip of saved sets.
    if (std::abs(length - 1.0) > 1e-6) direction.fail("expected a unit vector, its length is " + std::to_string(length));

    const JsonField irradiance = field["irradiance"];
    light.irradiance = irradiance.vec<3>();
    if (light.irradiance.r < 0.0 || light.irradiance.g < 0.0 || light.irradiance.b < 0.0)
        irradiance.fail("must not be negative");
    light.solid_angle = field["solid_angle"].non_negative();

    // A region is optional: hand-written sets may leave it out (the light then stands for its
    // Voronoi cell, as for lights found by Lloyd relaxation).
    if (field.has("region")) {
        const JsonField region = field["region"];
        for (std::size_t r = 0; r < region.size(); ++r) {
            const JsonField rect = region[r];
            if (!rect.json().is_array() || rect.json().size() != 4) rect.fail("expected 4 numbers [u0, v0, u1, v1]");
            const glm::dvec4 c = rect.vec<4>();
            for (int k = 0; k < 4; ++k)
                if (c[k] < 0.0 || c[k] > 1.0) rect.fail("coordinates must lie in [0, 1]");
            if (c[0] > c[2] || c[1] > c[3]) rect.fail("expected u0 <= u1 and v0 <= v1");
            light.region.push_back({c[0], c[1], c[2], c[3]});
        }
    }
    return light;
}

LightSet from_json(const JsonField& root) {
    if (!root.json().is_object()) root.fail("expected a JSON object at the top level");

    const JsonField format = root["format"];
    if (format.string() != format_tag)
        format.fail("expected \"" + std::string(format_tag) + "\", got \"" + format.string() + "\"");
    const JsonField version = root["version"];
    if (!version.json().is_number_integer() || version.json().get<long long>() != format_version)
        version.fail("version " + version.json().dump() + " is not supported (this libibl reads version " +
                     std::to_string(format_version) + ")");

    LightSet set;
    set.method = root["method"].string();

    const JsonField parameters = root["parameters"];
    for (const std::string& name : parameters.keys()) set.parameters[name] = parameters[name.c_str()].number();

    const JsonField probe = root["probe"];
    set.probe_file = probe["file"].string();
    set.probe_sha256 = probe["sha256"].string();
    const JsonField layout = probe["layout"];
    set.probe_layout = naming(layout, [&] { return parse_layout(layout.string()); });
    set.probe_width = probe["width"].count();
    set.probe_height = probe["height"].count();
    set.probe_rotation_degrees = probe["rotation_degrees"].number();

    const JsonField lights = root["lights"];
    set.lights.reserve(lights.size());
    for (std::size_t i = 0; i < lights.size(); ++i) set.lights.push_back(read_light(lights[i]));

    const JsonField residual = root["residual_sh"];
    if (residual.size() != set.residual.coefficients.size())
        residual.fail("expected 9 coefficients, got " + std::to_string(residual.size()));
    for (std::size_t k = 0; k < residual.size(); ++k) set.residual.coefficients[k] = residual[k].vec<3>();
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
    detail::Json doc;
    try {
        doc = detail::Json::parse(text);
    } catch (const detail::Json::exception& e) {  // parse errors, and numbers beyond a double's range
        throw Error(what + ": not valid JSON: " + e.what());
    }
    return from_json(JsonField(what, doc, ""));
}

void save_light_set(const LightSet& set, const std::filesystem::path& path) {
    std::string text;
    try {
        text = light_set_to_json(set);
    } catch (const Error& e) {
        throw Error(path.string() + ": " + e.what());
    }
    detail::write_json_file(path, text);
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
