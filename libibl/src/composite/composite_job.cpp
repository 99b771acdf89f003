// The compositing job: where its models go and which lamp parts glow, and its file
// (docs/compositing.md), JSON naming the local image, its camera, the distant probe, the objects,
// the lamps, the floor, the weights and the radiosity options. Every error names the file and the
// field, e.g. "job.json: lamps[0].model: ...", because a job is written by hand and its author
// needs to find the line.
#include "ibl/composite_job.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "core/json_field.hpp"
#include "ibl/error.hpp"
#include "ibl/log.hpp"
#include "ibl/image_io.hpp"
#include "ibl/probe_layout.hpp"
#include "ibl/same_file.hpp"
#include "pixel_camera.hpp"

namespace ibl {

glm::dmat4 Placement::matrix() const {
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), translation);
    m = glm::rotate(m, glm::radians(rotation_y_degrees), glm::dvec3(0.0, 1.0, 0.0));
    return glm::scale(m, glm::dvec3(scale));
}

bool CompositeLamp::is_light_part(const Mesh& mesh) const {
    auto named_in = [](const std::vector<std::string>& names, const std::string& name) {
        return std::find(names.begin(), names.end(), name) != names.end();
    };
    if (mesh.material >= 0 && std::size_t(mesh.material) < model.materials.size() &&
        named_in(light_materials, model.materials[mesh.material].name))
        return true;
    if (named_in(light_objects, mesh.name)) return true;
    for (int n = mesh.node; n >= 0 && std::size_t(n) < model.nodes.size(); n = model.nodes[n].parent)
        if (named_in(light_objects, model.nodes[n].name)) return true;
    return false;
}

namespace {

using detail::Json;
using detail::JsonField;
using detail::naming;

Placement read_placement(const JsonField& f) {
    Placement p;
    if (f.has("translation")) p.translation = f["translation"].vec<3>();
    if (f.has("rotation_y_degrees")) p.rotation_y_degrees = f["rotation_y_degrees"].number();
    if (f.has("scale")) p.scale = f["scale"].positive();
    return p;
}

/// camera.points: [{"pixel": [x, y], "world": [x, y, z]}, ...], pixels row 0 at the top.
std::vector<PointPair> read_points(const JsonField& points) {
    std::vector<PointPair> pairs;
    for (std::size_t i = 0; i < points.size(); ++i) {
        points[i].only({"pixel", "world"});
        pairs.push_back({points[i]["pixel"].vec<2>(), points[i]["world"].vec<3>()});
    }
    return pairs;
}

Scene read_model(const JsonField& f, const std::filesystem::path& folder, std::string& source,
                 std::vector<std::filesystem::path>& files) {
    const std::filesystem::path path = folder / f.string();
    source = path.filename().string();
    files.push_back(path);
    return naming(f, [&] { return load_scene(path); });
}

}  // namespace

CompositeJob load_composite_job(const std::filesystem::path& path) {
    const std::string file = path.filename().string();
    const Json doc = detail::read_json_file(path, "job file");
    const JsonField root(file, doc, "");
    const std::filesystem::path folder = path.parent_path();

    root.only({"local_image", "camera", "distant", "objects", "lamps", "floor", "weights", "radiosity", "supersampling",
               "specular"});
    CompositeJob job;
    job.name = file;
    job.files.push_back(path);
    const JsonField local = root["local_image"];
    job.files.push_back(folder / local.string());
    job.local = naming(local, [&] { return read_image(job.files.back()).image; });
    const float* value = job.local.data();
    const std::size_t values = job.local.pixel_count() * std::size_t(job.local.channels());
    if (const std::size_t bad = std::size_t(std::count_if(value, value + values, [](float v) { return !std::isfinite(v); })))
        local.fail(job.files.back().filename().string() + ": " + std::to_string(bad) + " pixel value" +
                   (bad == 1 ? " is" : "s are") + " NaN or infinite; a photograph's radiance must be finite everywhere");

    const JsonField camera = root["camera"];
    camera.only({"position", "target", "up", "image_size", "vertical_fov_degrees", "focal_length_px", "points", "solve"});
    // With point pairs the pose and field of view may be left out: given, they start the solve
    // (or, with "solve": false, are the camera the points only check).
    const bool points = camera.has("points");
    const bool posed = !points || camera.has("position") || camera.has("target");
    if (posed) {
        job.camera.position = camera["position"].vec<3>();
        job.camera.target = camera["target"].vec<3>();
        if (job.camera.target == job.camera.position) camera["target"].fail("is the camera's position: it looks nowhere");
    }
    if (camera.has("up")) job.camera.up = camera["up"].vec<3>();
    if (posed) {
        const glm::dvec3 forward = job.camera.target - job.camera.position;
        if (glm::length(glm::cross(forward, job.camera.up)) <= 1e-9 * glm::length(forward) * glm::length(job.camera.up))
            (camera.has("up") ? camera["up"] : camera).fail("the up vector is zero or along the view direction" +
                                                            std::string(camera.has("up") ? "" : " (give camera.up)"));
    }
    if (camera.has("image_size")) {
        const JsonField size = camera["image_size"];
        if (size.size() != 2) size.fail("expected [width, height]");
        job.image_size = glm::ivec2(size[std::size_t(0)].integer(1, 1 << 16), size[std::size_t(1)].integer(1, 1 << 16));
    }
    const bool fov_given = camera.has("vertical_fov_degrees"), focal_given = camera.has("focal_length_px");
    if ((fov_given && focal_given) || (!fov_given && !focal_given && !points))
        camera.fail("give one of vertical_fov_degrees and focal_length_px");
    if (fov_given) {
        const JsonField fov = camera["vertical_fov_degrees"];
        job.camera.vertical_fov_degrees = fov.positive();
        if (job.camera.vertical_fov_degrees >= 180.0) fov.fail("must be below 180");
    } else if (focal_given) {
        const double f = camera["focal_length_px"].positive();
        const double h = job.image_size ? job.image_size->y : job.local.height();
        job.camera.vertical_fov_degrees = detail::vertical_fov_for_focal_length(f, h);
    }
    if (points) {
        const std::vector<PointPair> pairs = read_points(camera["points"]);
        const glm::ivec2 size = job.image_size ? *job.image_size : glm::ivec2(job.local.width(), job.local.height());
        bool solve = true;
        if (camera.has("solve")) {
            const JsonField flag = camera["solve"];
            solve = flag.boolean();
            if (!solve && !posed) flag.fail("false needs the camera's position, target and field of view to check the points against");
        }
        // The solver's errors name the list ("points[3].pixel: ..."): put the file and object in front.
        try {
            job.camera_fit = solve ? solve_camera(pairs, size, posed ? std::optional<Camera>(job.camera) : std::nullopt)
                                   : evaluate_camera(job.camera, pairs, size);
        } catch (const Error& e) {
            throw Error(file + ": camera." + e.what());
        }
        job.camera = job.camera_fit->camera;
    }

    if (root.has("distant")) {
        const JsonField distant = root["distant"];
        distant.only({"image", "layout", "rotation_degrees", "position"});
        ProbeLoadOptions options;
        if (distant.has("rotation_degrees")) options.rotation_degrees = distant["rotation_degrees"].number();
        if (distant.has("layout")) {
            const JsonField layout = distant["layout"];
            options.layout = naming(layout, [&] { return parse_layout(layout.string()); });
            // A layout the image cannot hold is the layout field's fault, not the image's.
            const JsonField image = distant["image"];
            const ImageFile probe_file = naming(image, [&] { return read_image(folder / image.string()); });
            naming(layout, [&] {
                check_layout_size(*options.layout, probe_file.image.width(), probe_file.image.height(), image.string());
                return 0;
            });
        }
        const JsonField image = distant["image"];
        job.files.push_back(folder / image.string());
        job.distant = naming(image, [&] { return Probe::load(job.files.back(), options); });
        if (distant.has("position")) job.probe_position = distant["position"].vec<3>();
    }

    if (root.has("objects")) {
        const JsonField objects = root["objects"];
        for (std::size_t i = 0; i < objects.size(); ++i) {
            CompositeObject object;
            objects[i].only({"model", "translation", "rotation_y_degrees", "scale"});
            object.model = read_model(objects[i]["model"], folder, object.source, job.files);
            // Assimp's stand-in where a file gives no material (an OBJ without its MTL, a glTF without materials).
            if (std::all_of(object.model.materials.begin(), object.model.materials.end(),
                            [](const Material& m) { return m.name.empty() || m.name == "DefaultMaterial"; }))
                warn(job.name + ": objects[" + std::to_string(i) + "].model: " + object.source +
                     " gives no material (an OBJ without its MTL?): it is shaded grey 0.6 diffuse; give it its "
                     "materials if it has other colours");
            object.placement = read_placement(objects[i]);
            job.objects.push_back(std::move(object));
        }
    }
    if (root.has("lamps")) {
        const JsonField lamps = root["lamps"];
        for (std::size_t i = 0; i < lamps.size(); ++i) {
            CompositeLamp lamp;
            lamps[i].only({"model", "translation", "rotation_y_degrees", "scale", "light_materials", "light_objects",
                           "radiance", "power"});
            lamp.model = read_model(lamps[i]["model"], folder, lamp.source, job.files);
            lamp.placement = read_placement(lamps[i]);
            if (lamps[i].has("light_materials")) lamp.light_materials = lamps[i]["light_materials"].strings();
            if (lamps[i].has("light_objects")) lamp.light_objects = lamps[i]["light_objects"].strings();
            if (lamps[i].has("radiance") && lamps[i].has("power"))
                lamps[i]["power"].fail("give the lamp's radiance or its power, not both");
            // Past 10⁹ (a photograph's units) the composite's floats overflow before long.
            for (const char* emission : {"radiance", "power"}) {
                if (!lamps[i].has(emission)) continue;
                const glm::dvec3 e = lamps[i][emission].rgb();
                if (std::max({e.x, e.y, e.z}) > 1e9) lamps[i][emission].fail("must be at most 1e9");
                (std::string(emission) == "radiance" ? lamp.radiance : lamp.power) = e;
            }
            job.lamps.push_back(std::move(lamp));
        }
    }
    if (root.has("floor")) {
        const JsonField floor = root["floor"];
        floor.only({"height", "center", "size", "albedo"});
        if (floor.has("height")) job.floor.height = floor["height"].number();
        if (floor.has("center")) job.floor.center = floor["center"].vec<2>();
        if (floor.has("size")) {
            job.floor.size = floor["size"].vec<2>();
            if (!(job.floor.size.x > 0.0 && job.floor.size.y > 0.0)) floor["size"].fail("must be positive");
        }
        if (floor.has("albedo")) {
            const JsonField albedo = floor["albedo"];
            job.floor.albedo = albedo.vec<3>();
            for (int c = 0; c < 3; ++c)
                if ((*job.floor.albedo)[c] < 0.0 || (*job.floor.albedo)[c] >= 1.0) albedo.fail("each channel must lie in [0, 1)");
        }
    }
    if (root.has("weights")) {
        const JsonField weights = root["weights"];
        weights.only({"near", "distant"});
        if (weights.has("near")) job.near_weight = weights["near"].weight();
        if (weights.has("distant")) job.distant_weight = weights["distant"].weight();
        // "auto" weighs a light against the photograph: without it there is nothing to weigh.
        if (!job.near_weight && job.lamps.empty()) weights["near"].fail("\"auto\" needs lamps to weigh: the job has none");
        for (std::size_t i = 0; i < job.lamps.size() && !job.near_weight; ++i)
            if (job.lamps[i].radiance || job.lamps[i].power)
                weights["near"].fail("\"auto\" would rescale the emission lamps[" + std::to_string(i) +
                                     "] gives; give a number (1 keeps it as given)");
        if (!job.distant_weight && !job.distant)
            weights["distant"].fail("\"auto\" needs the distant image to weigh: the job has none");
    }
    if (root.has("radiosity")) {
        const JsonField radiosity = root["radiosity"];
        radiosity.only({"patch_size", "threshold", "hemisphere_subdivision", "refine_levels", "refine_tolerance"});
        if (radiosity.has("patch_size")) job.patch_size = radiosity["patch_size"].positive();
        if (radiosity.has("threshold")) {
            job.threshold = radiosity["threshold"].positive();
            if (job.threshold >= 1.0) radiosity["threshold"].fail("must lie in (0, 1)");
        }
        if (radiosity.has("hemisphere_subdivision")) job.hemisphere_subdivision = radiosity["hemisphere_subdivision"].integer(0, 7);
        if (radiosity.has("refine_levels")) job.refine_levels = radiosity["refine_levels"].integer(0, 6);
        if (radiosity.has("refine_tolerance")) {
            job.refine_tolerance = radiosity["refine_tolerance"].positive();
            if (job.refine_tolerance >= 1.0) radiosity["refine_tolerance"].fail("must lie in (0, 1)");
        }
    }
    if (root.has("supersampling")) job.supersampling = root["supersampling"].integer(1, 16);
    if (root.has("specular")) {
        const JsonField specular = root["specular"];
        specular.only({"probe_lights", "lamp_samples"});
        if (specular.has("probe_lights")) {
            const JsonField lights = specular["probe_lights"];
            job.specular_probe_lights = lights.integer(0, 4096);
            if ((job.specular_probe_lights & (job.specular_probe_lights - 1)) != 0)
                lights.fail("median cut needs 0 or a power of two, got " + lights.json().dump());
        }
        if (specular.has("lamp_samples")) job.specular_lamp_samples = specular["lamp_samples"].integer(0, 4096);
    }
    return job;
}

void check_composite_outputs(const CompositeJob& job,
                             const std::vector<std::pair<std::filesystem::path, std::string>>& outputs) {
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        const auto& [output, what] = outputs[i];
        for (const std::filesystem::path& input : job.files)
            if (same_file(output, input))
                throw Error(output.string() + ": " + what + " is a file of " + job.name + " (" + input.string() +
                            "): an output may not overwrite an input");
        for (std::size_t k = 0; k < i; ++k)
            if (same_file(output, outputs[k].first))
                throw Error(output.string() + ": " + what + " and " + outputs[k].second + " are one file: give them different names");
    }
}

}  // namespace ibl
