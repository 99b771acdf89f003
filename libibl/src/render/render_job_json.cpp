// The render job file (docs/render-job.md): JSON whose fields are RenderJob's, by the same names.
// A field left out keeps RenderJob's default; an unknown field is an error, since it is most
// often a misspelt one whose value would silently not apply. The writer gives every field, so a
// job handed to another process (a front end's viewer) is the job, whatever the defaults become.
#include <initializer_list>
#include <string>
#include <string_view>

#include <glm/vec3.hpp>

#include "core/json_field.hpp"
#include "ibl/error.hpp"
#include "ibl/probe_layout.hpp"
#include "ibl/render_job.hpp"

namespace ibl {
namespace {

using detail::Json;
using detail::JsonField;
using detail::naming;

void read_model_options(const JsonField& f, SceneLoadOptions& o) {
    f.only({"up_axis", "scale", "crease_angle_degrees"});
    if (f.has("up_axis")) {
        const std::string axis = f["up_axis"].string();
        if (axis.size() != 1) f["up_axis"].fail("expected \"x\", \"y\" or \"z\", got \"" + axis + "\"");
        o.up_axis = axis[0];
    }
    if (f.has("scale")) o.scale = f["scale"].positive();
    if (f.has("crease_angle_degrees")) o.crease_angle_degrees = f["crease_angle_degrees"].number();
}

void read_probe_options(const JsonField& f, ProbeLoadOptions& o) {
    f.only({"layout", "rotation_degrees", "flip_vertical", "intensity"});
    if (f.has("layout")) o.layout = naming(f["layout"], [&] { return parse_layout(f["layout"].string()); });
    if (f.has("rotation_degrees")) o.rotation_degrees = f["rotation_degrees"].number();
    if (f.has("flip_vertical")) o.flip_vertical = f["flip_vertical"].boolean();
    if (f.has("intensity")) o.intensity = f["intensity"].positive();
}

void read_sky(const JsonField& f, SkyOptions& o) {
    f.only({"latitude_degrees", "longitude_degrees", "year", "month", "day", "hour_utc", "turbidity", "ground_albedo",
             "width"});
    if (f.has("latitude_degrees")) o.latitude_degrees = f["latitude_degrees"].number();
    if (f.has("longitude_degrees")) o.longitude_degrees = f["longitude_degrees"].number();
    if (f.has("year")) o.year = f["year"].integer(1, 9999);
    if (f.has("month")) o.month = f["month"].integer(1, 12);
    if (f.has("day")) o.day = f["day"].integer(1, 31);
    if (f.has("hour_utc")) o.hour_utc = f["hour_utc"].number();
    if (f.has("turbidity")) o.turbidity = f["turbidity"].number();
    if (f.has("ground_albedo")) o.ground_albedo = f["ground_albedo"].number();
    if (f.has("width")) o.width = f["width"].integer(1, max_render_size);
}

void read_lights(const JsonField& f, ExtractionOptions& o) {
    f.only({"method", "count", "separation_degrees", "iterations", "working_width"});
    if (f.has("method")) o.method = naming(f["method"], [&] { return parse_method(f["method"].string()); });
    if (f.has("count")) o.count = f["count"].integer(0, 1 << 20);
    if (f.has("separation_degrees")) o.separation_degrees = f["separation_degrees"].number();
    if (f.has("iterations")) o.iterations = f["iterations"].integer(0, 10000);
    if (f.has("working_width")) o.working_width = f["working_width"].integer(0, max_render_size);
}

void read_rig(const JsonField& f, RigOptions& o) {
    f.only({"placement", "radius_factor", "ambient"});
    if (f.has("placement")) o.placement = naming(f["placement"], [&] { return parse_placement(f["placement"].string()); });
    if (f.has("radius_factor")) o.radius_factor = f["radius_factor"].positive();
    if (f.has("ambient")) o.ambient = f["ambient"].boolean();
}

void read_render(const JsonField& f, RenderOptions& o) {
    f.only({"width", "height", "light_groups", "shadowed_lights", "shadow_map_size", "msaa_samples", "reflections"});
    if (f.has("width")) o.width = f["width"].integer(1, max_render_size);
    if (f.has("height")) o.height = f["height"].integer(1, max_render_size);
    if (f.has("light_groups")) o.light_groups = f["light_groups"].integer(0, 256);
    if (f.has("shadowed_lights")) o.shadowed_lights = f["shadowed_lights"].integer(-1, 1 << 20);
    if (f.has("shadow_map_size")) o.shadow_map_size = f["shadow_map_size"].integer(16, max_render_size);
    if (f.has("msaa_samples")) o.msaa_samples = f["msaa_samples"].integer(1, 64);
    if (f.has("reflections")) o.reflections = f["reflections"].boolean();
}

void read_indirect(const JsonField& f, RenderJob& job) {
    f.only({"bake", "spacing", "rays"});
    if (f.has("bake")) job.indirect = f["bake"].boolean();
    if (f.has("spacing")) {
        job.indirect_light.spacing = f["spacing"].number();
        if (!(job.indirect_light.spacing >= 0.0)) f["spacing"].fail("must be 0 (automatic) or a length in metres");
    }
    if (f.has("rays")) job.indirect_light.rays = f["rays"].integer(16, 4096);
}

Camera read_view(const JsonField& f) {
    f.only({"name", "position", "target", "up", "vertical_fov_degrees", "orthographic_height", "near_plane",
             "far_plane"});
    Camera camera;
    camera.name = f.has("name") ? f["name"].string() : "job";
    camera.position = f["position"].vec<3>();
    camera.target = f["target"].vec<3>();
    if (f.has("up")) camera.up = f["up"].vec<3>();
    if (f.has("vertical_fov_degrees")) {
        camera.vertical_fov_degrees = f["vertical_fov_degrees"].number();
        if (!(camera.vertical_fov_degrees > 0.0 && camera.vertical_fov_degrees < 180.0))
            f["vertical_fov_degrees"].fail("must be between 0 and 180 degrees");
    }
    if (f.has("orthographic_height")) camera.orthographic_height = f["orthographic_height"].positive();
    // Both or neither: one plane alone would be fitted to the scene against the other's intent.
    if (f.has("near_plane") != f.has("far_plane")) f.fail("give near_plane and far_plane together, or neither");
    if (f.has("near_plane")) {
        camera.near_plane = f["near_plane"].positive();
        camera.far_plane = f["far_plane"].positive();
        if (camera.far_plane <= camera.near_plane) f["far_plane"].fail("must be beyond near_plane");
    }
    if (camera.position == camera.target) f.fail("the position and the target coincide");
    return camera;
}

void read_tone(const JsonField& f, ToneMapOptions& o) {
    f.only({"op", "exposure", "auto_exposure", "key", "white", "phi", "epsilon", "scales", "bias", "gamma",
             "saturation"});
    if (f.has("op")) o.op = naming(f["op"], [&] { return parse_tone_operator(f["op"].string()); });
    if (f.has("exposure")) o.exposure = f["exposure"].number();
    if (f.has("auto_exposure")) o.auto_exposure = f["auto_exposure"].boolean();
    if (f.has("key")) {
        if (f["key"].is_string()) {
            if (f["key"].string() != "auto") f["key"].fail("expected a number or \"auto\"");
            o.auto_key = true;
        } else {
            o.key = f["key"].positive();
        }
    }
    if (f.has("white")) o.white = f["white"].number();
    if (f.has("phi")) o.phi = f["phi"].positive();
    if (f.has("epsilon")) o.epsilon = f["epsilon"].positive();
    if (f.has("scales")) o.scales = f["scales"].integer(1, 12);
    if (f.has("bias")) o.bias = f["bias"].positive();
    if (f.has("gamma")) o.gamma = f["gamma"].positive();
    if (f.has("saturation")) o.saturation = f["saturation"].number();
    naming(f, [&] { validate(o); });
}

Json vector_json(const glm::dvec3& v) { return Json::array({v.x, v.y, v.z}); }

/// Paths as absolute ones: the reader takes relative paths from the job file's folder.
std::string path_json(const std::filesystem::path& path) { return std::filesystem::absolute(path).string(); }

}  // namespace

std::string render_job_to_json(const RenderJob& job) {
    Json j;
    if (!job.model.empty()) j["model"] = path_json(job.model);
    const SceneLoadOptions& m = job.model_options;
    j["model_options"] = {{"scale", m.scale}, {"crease_angle_degrees", m.crease_angle_degrees}};
    if (m.scale == 0.0) j["model_options"].erase("scale");  // 0: the file's own units, which the reader refuses to be given
    if (m.up_axis) j["model_options"]["up_axis"] = std::string(1, *m.up_axis);
    if (!job.probe.empty()) j["probe"] = path_json(job.probe);
    const ProbeLoadOptions& p = job.probe_options;
    j["probe_options"] = {{"rotation_degrees", p.rotation_degrees}, {"flip_vertical", p.flip_vertical},
                          {"intensity", p.intensity}};
    if (p.layout) j["probe_options"]["layout"] = std::string(layout_name(*p.layout));
    const SkyOptions& k = job.sky;
    j["sky"] = {{"latitude_degrees", k.latitude_degrees}, {"longitude_degrees", k.longitude_degrees},
                {"year", k.year}, {"month", k.month}, {"day", k.day}, {"hour_utc", k.hour_utc},
                {"turbidity", k.turbidity}, {"ground_albedo", k.ground_albedo}, {"width", k.width}};
    const ExtractionOptions& l = job.lights;
    j["lights"] = {{"method", std::string(method_name(l.method))}, {"count", l.count},
                   {"separation_degrees", l.separation_degrees}, {"iterations", l.iterations},
                   {"working_width", l.working_width}};
    j["rig"] = {{"placement", std::string(placement_name(job.rig.placement))}, {"radius_factor", job.rig.radius_factor},
                {"ambient", job.rig.ambient}};
    const RenderOptions& r = job.render;
    j["render"] = {{"width", r.width}, {"height", r.height}, {"light_groups", r.light_groups},
                   {"shadowed_lights", r.shadowed_lights}, {"shadow_map_size", r.shadow_map_size},
                   {"msaa_samples", r.msaa_samples}, {"reflections", r.reflections}};
    if (job.background) j["background"] = *job.background;
    j["indirect"] = {{"bake", job.indirect}, {"spacing", job.indirect_light.spacing}, {"rays", job.indirect_light.rays}};
    if (job.view) {
        const Camera& c = *job.view;
        j["camera"] = {{"name", c.name}, {"position", vector_json(c.position)}, {"target", vector_json(c.target)},
                       {"up", vector_json(c.up)}, {"vertical_fov_degrees", c.vertical_fov_degrees}};
        if (c.orthographic_height > 0.0) j["camera"]["orthographic_height"] = c.orthographic_height;
        if (c.near_plane > 0.0 && c.far_plane > 0.0) {
            j["camera"]["near_plane"] = c.near_plane;
            j["camera"]["far_plane"] = c.far_plane;
        }
    } else if (!job.camera.empty()) {
        j["camera"] = job.camera;
    }
    const ToneMapOptions& t = job.tone;
    j["tone"] = {{"op", std::string(tone_operator_name(t.op))}, {"exposure", t.exposure},
                 {"auto_exposure", t.auto_exposure}, {"white", t.white}, {"phi", t.phi}, {"epsilon", t.epsilon},
                 {"scales", t.scales}, {"bias", t.bias}, {"gamma", t.gamma}, {"saturation", t.saturation}};
    if (t.auto_key) j["tone"]["key"] = "auto";
    else j["tone"]["key"] = t.key;
    if (!job.image.empty()) j["image"] = path_json(job.image);
    if (!job.hdr.empty()) j["hdr"] = path_json(job.hdr);
    return j.dump(2) + "\n";
}

void save_render_job(const RenderJob& job, const std::filesystem::path& path) {
    detail::write_json_file(path, render_job_to_json(job));
}

RenderJob load_render_job(const std::filesystem::path& path) {
    const std::string file = path.filename().string();
    const Json doc = detail::read_json_file(path, "job file");
    const JsonField root(file, doc, "");
    root.only({"model", "model_options", "probe", "probe_options", "sky", "lights", "rig", "render", "background",
                "indirect", "camera", "tone", "image", "hdr"});
    const std::filesystem::path folder = path.parent_path();
    const auto file_field = [&](const char* key) {
        const std::filesystem::path named = root[key].string();
        if (named.empty()) root[key].fail("empty file name");
        return named.is_absolute() ? named : folder / named;
    };

    RenderJob job;
    if (root.has("model")) job.model = file_field("model");
    if (root.has("model_options")) read_model_options(root["model_options"], job.model_options);
    if (root.has("probe")) job.probe = file_field("probe");
    if (root.has("probe_options")) read_probe_options(root["probe_options"], job.probe_options);
    if (root.has("sky")) read_sky(root["sky"], job.sky);
    if (root.has("lights")) read_lights(root["lights"], job.lights);
    if (root.has("rig")) read_rig(root["rig"], job.rig);
    if (root.has("render")) read_render(root["render"], job.render);
    if (root.has("background")) job.background = root["background"].boolean();
    if (root.has("indirect")) read_indirect(root["indirect"], job);
    if (root.has("camera")) {
        if (root["camera"].is_string()) job.camera = root["camera"].string();
        else job.view = read_view(root["camera"]);
    }
    if (root.has("tone")) read_tone(root["tone"], job.tone);
    if (root.has("image")) job.image = file_field("image");
    if (root.has("hdr")) job.hdr = file_field("hdr");
    if (root.has("lights")) naming(root["lights"], [&] { validate(job.lights); });
    return job;
}

}  // namespace ibl
