#include "ibl/render_job.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "core/file_extension.hpp"
#include "ibl/color.hpp"
#include "ibl/demo_scene.hpp"
#include "ibl/error.hpp"
#include "ibl/gl_context.hpp"
#include "ibl/gpu_tone_mapper.hpp"
#include "ibl/image_io.hpp"
#include "ibl/probe_stats.hpp"
#include "ibl/same_file.hpp"

namespace ibl {
namespace {

using Clock = std::chrono::steady_clock;

/// printf into a std::string (GCC 12 has no std::format).
template <typename... Args>
std::string format(const char* pattern, Args... args) {
    const int size = std::snprintf(nullptr, 0, pattern, args...);
    std::string out(std::size_t(std::max(size, 0)), '\0');
    std::snprintf(out.data(), out.size() + 1, pattern, args...);
    return out;
}

std::string vector_text(const glm::dvec3& v, int digits) {
    return format("(%+.*f, %+.*f, %+.*f)", digits, v.x, digits, v.y, digits, v.z);
}

/// An output must be of a kind the job writes, into a folder that exists: found before any work.
template <std::size_t N>
void check_output(const std::filesystem::path& path, const char* const (&extensions)[N], const std::string& what) {
    if (path.empty()) return;
    const std::string ext = detail::lower_extension(path);
    if (std::find(std::begin(extensions), std::end(extensions), std::string_view(ext)) == std::end(extensions)) {
        std::string list;
        for (const char* e : extensions) list += (list.empty() ? "" : ", ") + std::string(e);
        throw Error(path.string() + ": " + what + " must be " + list);
    }
    const std::filesystem::path folder = std::filesystem::absolute(path).parent_path();
    if (!std::filesystem::is_directory(folder))
        throw Error(path.string() + ": the folder " + folder.string() + " does not exist");
}

/// "px,py,pz:tx,ty,tz[:fov[:ux,uy,uz]]", or empty when `text` is not written that way.
std::optional<Camera> parse_view(const std::string& text) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (std::size_t colon; (colon = text.find(':', start)) != std::string::npos; start = colon + 1)
        parts.push_back(text.substr(start, colon - start));
    parts.push_back(text.substr(start));
    if (parts.size() < 2 || parts.size() > 4) return std::nullopt;
    const auto numbers = [](const std::string& part, std::size_t count) -> std::optional<std::vector<double>> {
        std::vector<double> values;
        std::size_t begin = 0;
        while (begin <= part.size()) {
            const std::size_t comma = std::min(part.find(',', begin), part.size());
            const std::string item = part.substr(begin, comma - begin);
            char* end = nullptr;
            const double x = std::strtod(item.c_str(), &end);
            if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(x)) return std::nullopt;
            values.push_back(x);
            begin = comma + 1;
        }
        if (values.size() != count) return std::nullopt;
        return values;
    };
    const auto position = numbers(parts[0], 3), target = numbers(parts[1], 3);
    const auto fov = parts.size() >= 3 ? numbers(parts[2], 1) : std::optional<std::vector<double>>{{45.0}};
    const auto up = parts.size() == 4 ? numbers(parts[3], 3) : std::optional<std::vector<double>>{{0.0, 1.0, 0.0}};
    if (!position || !target || !fov || !up || !((*fov)[0] > 0.0 && (*fov)[0] < 180.0)) return std::nullopt;
    Camera camera;
    camera.name = "command line";
    camera.position = {(*position)[0], (*position)[1], (*position)[2]};
    camera.target = {(*target)[0], (*target)[1], (*target)[2]};
    camera.vertical_fov_degrees = (*fov)[0];
    camera.up = {(*up)[0], (*up)[1], (*up)[2]};
    return camera;
}

/// Reports each stage's start and end to the job's progress callback.
class Stages {
public:
    Stages(const RenderProgress& progress, int count) : progress_(progress), count_(count) {}

    void start(std::string stage) {
        step_ = RenderStep{std::move(stage), false, {}, 0.0, double(index_) / count_};
        started_ = Clock::now();
        if (progress_) progress_(step_);
    }
    /// Ends the current stage; returns its seconds.
    double done(std::string detail = {}) {
        step_.done = true;
        step_.detail = std::move(detail);
        step_.seconds = std::chrono::duration<double>(Clock::now() - started_).count();
        ++index_;
        if (progress_) progress_(step_);
        return step_.seconds;
    }

private:
    const RenderProgress& progress_;
    int count_;
    int index_ = 0;
    RenderStep step_;
    Clock::time_point started_;
};

// model, probe, lights, [indirect light,] context, upload, render, tone map, write
int job_stages(const RenderJob& job) { return 8 + (job.indirect ? 1 : 0); }

}  // namespace

void validate(const RenderJob& job) {
    const RenderOptions& r = job.render;
    if (r.width < 1 || r.height < 1 || r.width > max_render_size || r.height > max_render_size)
        throw Error("render size " + std::to_string(r.width) + "x" + std::to_string(r.height) +
                    ": width and height must be 1 to " + std::to_string(max_render_size) + " pixels");
    if (job.indirect) validate(job.indirect_light);
    try {
        validate(job.lights);
    } catch (const Error& e) {
        throw Error(std::string("lights: ") + e.what());
    }
    try {
        validate(job.tone);
    } catch (const Error& e) {
        throw Error(std::string("tone: ") + e.what());
    }
    if (!(job.probe_options.intensity > 0.0) || !std::isfinite(job.probe_options.intensity))
        throw Error("probe_options.intensity must be a positive number, not " + std::to_string(job.probe_options.intensity));
    if (!job.probe.empty() && !std::filesystem::exists(job.probe)) throw Error(job.probe.string() + ": no such file");
    if (!job.model.empty() && !std::filesystem::exists(job.model)) throw Error(job.model.string() + ": no such file");
    check_output(job.image, render_display_extensions, "the display image");
    check_output(job.hdr, render_hdr_extensions, "the linear HDR image");
    // An output is never written over an input, nor over the other output.
    for (const auto& [output, name] : {std::pair{&job.image, "image"}, std::pair{&job.hdr, "hdr"}}) {
        for (const auto& [input, input_name] : {std::pair{&job.probe, "probe"}, std::pair{&job.model, "model"}})
            if (same_file(*output, *input))
                throw Error(output->string() + ": the job's " + name + " is its " + input_name +
                            ": an output may not overwrite an input");
    }
    if (same_file(job.image, job.hdr))
        throw Error(job.image.string() + ": the job's image and hdr are one file: give them different names");
}

Scene job_scene(const RenderJob& job) {
    if (job.model.empty()) return make_demo_scene();
    return load_scene(job.model, job.model_options);
}

Probe job_probe(const RenderJob& job) {
    if (!job.probe.empty()) return Probe::load(job.probe, job.probe_options);
    Probe sky = make_sky_probe(job.sky);
    if (job.probe_options.intensity != 1.0) sky = sky.scaled(job.probe_options.intensity);
    sky.set_rotation_degrees(job.probe_options.rotation_degrees);
    return sky;
}

Camera job_camera(const RenderJob& job, const Scene& scene) {
    if (job.view) return *job.view;
    if (job.camera.empty()) return default_camera(scene);
    for (const Camera& camera : scene.cameras)
        if (camera.name == job.camera) return camera;
    if (std::optional<Camera> view = parse_view(job.camera)) {
        if (view->position == view->target) throw Error("camera " + job.camera + ": the position and the target coincide");
        const glm::dvec3 forward = view->target - view->position;
        if (glm::length(glm::cross(forward, view->up)) <= 1e-9 * glm::length(forward) * glm::length(view->up))
            throw Error("camera " + job.camera + ": the up vector is zero or along the view direction");
        return *view;
    }
    std::string names;
    for (const Camera& camera : scene.cameras) names += (names.empty() ? "" : ", ") + camera.name;
    throw Error("camera " + job.camera +
                ": expected a camera name or \"px,py,pz:tx,ty,tz[:fov[:ux,uy,uz]]\" (position, target, vertical "
                "field of view in degrees, 0 to 180, default 45; up, default 0,1,0); " +
                (names.empty() ? "the model has no cameras" : "the model has cameras: " + names));
}

namespace {

/// The job's stages after `stages.start` named where `scene` comes from.
RenderJobResult run_on(const RenderJob& job, const Scene& scene, std::string model, Stages& stages, Clock::time_point started) {
    const Bounds bounds = scene.bounds();
    stages.done(format("%zu meshes, %zu triangles, %zu materials, %zu textures, %zu cameras; bounds %s to %s m",
                       scene.meshes.size(), scene.triangle_count(), scene.materials.size(), scene.textures.size(),
                       scene.cameras.size(), vector_text(bounds.min, 2).c_str(), vector_text(bounds.max, 2).c_str()));
    const Camera camera = job_camera(job, scene);

    const SkyOptions& s = job.sky;
    stages.start(job.probe.empty()
                     ? format("making the sky for %04d-%02d-%02d %05.2f h UTC at %g N, %g E, turbidity %g", s.year,
                              s.month, s.day, s.hour_utc, s.latitude_degrees, s.longitude_degrees, s.turbidity)
                     : "loading probe " + job.probe.string());
    Probe probe = job_probe(job);
    const glm::dvec3 brightest = compute_statistics(probe).brightest_direction;
    stages.done(format("%d x %d %s, brightest at azimuth %.0f deg, elevation %.0f deg", probe.width(), probe.height(),
                       std::string(layout_name(probe.layout())).c_str(),
                       glm::degrees(std::atan2(brightest.x, -brightest.z)),
                       glm::degrees(std::asin(std::clamp(brightest.y, -1.0, 1.0)))));

    stages.start(format("extracting %d lights (%s)", requested_light_count(job.lights),
                        std::string(method_name(job.lights.method)).c_str()));
    LightSet lights = extract_lights(probe, job.lights);
    LightRig rig = place_lights(lights, bounds, job.rig);
    stages.done(format("%zu lights placed %s", lights.lights.size(), std::string(placement_name(job.rig.placement)).c_str()));

    Scene baked;
    if (job.indirect) {
        stages.start("baking the indirect light");
        IndirectLightReport bake;
        IndirectLightOptions bake_options = job.indirect_light;
        bake_options.progress = {};
        baked = bake_indirect_light(scene, rig, bake_options, &bake);
        stages.done(format("%zu vertices, %d rays each, %d bounces; indirect %.1f%% of the direct light", bake.vertices,
                           bake.rays, bake.bounces, bake.mean_direct > 0.0 ? 100.0 * bake.mean_indirect / bake.mean_direct : 0.0));
    }
    const Scene& shown = job.indirect ? baked : scene;

    RenderOptions options = job.render;
    options.background = job.background.value_or(job.probe.empty());
    stages.start("creating the OpenGL context");
    const std::unique_ptr<HeadlessGLContext> context = HeadlessGLContext::create();
    std::string gl = context->description();
    stages.done(gl);

    Renderer renderer(options);
    stages.start("uploading the scene");
    renderer.set_scene(shown);
    renderer.set_lights(rig);
    if (options.background || options.reflections) renderer.set_probe(probe);
    stages.done(format("%zu vertices, %zu textures", shown.vertex_count(), shown.textures.size()));

    stages.start(format("rendering %d x %d (%zu lights%s)", options.width, options.height, rig.lights.size(),
                        options.background ? ", background" : ""));
    Image hdr = renderer.render(camera);
    // What the renderer used, after fitting the request to the GPU and its memory.
    const RenderReport& used = renderer.report();
    const double render_seconds =
        stages.done(format("%d light groups, %d lights shadowed (%d shadow maps of %d^2), %dx MSAA", used.light_groups,
                           used.shadowed_lights, used.shadow_maps, used.shadow_map_size, used.msaa_samples));

    // The renderer's own GLSL pass, in the context the frame was drawn in.
    stages.start("tone mapping (" + std::string(tone_operator_name(job.tone.op)) + ", on the GPU)");
    Image display = GpuToneMapper().apply(hdr, job.tone);
    const LuminanceStatistics luminance = luminance_statistics(hdr);
    stages.done(format("log-average luminance %.3g, 99th percentile %.3g", luminance.log_average, luminance.high));

    stages.start("writing");
    if (!job.image.empty()) write_image(display, job.image, ImageEncoding::Encoded);
    if (!job.hdr.empty()) write_image(hdr, job.hdr, ImageEncoding::Linear);
    stages.done();

    return RenderJobResult{std::move(model), std::move(probe), std::move(lights), std::move(rig), camera, used,
                           std::move(hdr), std::move(display), std::move(gl), render_seconds,
                           std::chrono::duration<double>(Clock::now() - started).count()};
}

}  // namespace

RenderJobResult run_render_job(const RenderJob& job, const RenderProgress& progress) {
    validate(job);
    const auto started = Clock::now();
    Stages stages(progress, job_stages(job));
    stages.start(job.model.empty() ? "building the demo cloister" : "loading model " + job.model.string());
    const Scene scene = job_scene(job);
    return run_on(job, scene, job.model.empty() ? "the demo scene" : job.model.string(), stages, started);
}

RenderJobResult run_render_job(const RenderJob& job, const Scene& scene, const RenderProgress& progress) {
    if (!job.model.empty())
        throw Error("render job: model " + job.model.string() + " given with a scene to render; leave model empty");
    validate(job);
    if (scene.triangle_count() == 0)
        throw Error("render job: the scene " + (scene.name.empty() ? std::string() : "'" + scene.name + "' ") +
                    "has no triangles to render");
    const auto started = Clock::now();
    Stages stages(progress, job_stages(job));
    stages.start("taking the scene " + (scene.name.empty() ? std::string("given") : "'" + scene.name + "'"));
    return run_on(job, scene, scene.name.empty() ? "the given scene" : scene.name, stages, started);
}

}  // namespace ibl
