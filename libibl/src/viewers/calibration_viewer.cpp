// The calibration viewer: the local image, the job's geometry drawn over it through the job's
// camera, and keys that nudge that camera and save it back. Everything is drawn with the
// compositor's projection (square pixels, principal point at the centre), so what lines up here
// lines up in the composite.
#include "ibl/calibration_viewer.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>
#include <vector>

#include <epoxy/gl.h>
#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/trigonometric.hpp>
#include <nlohmann/json.hpp>

#include "composite/pixel_camera.hpp"
#include "core/temporary_file.hpp"
#include "gl/gl_name.hpp"
#include "gl/gl_program.hpp"
#include "glfw_window.hpp"
#include "ibl/camera_calibration.hpp"
#include "ibl/composite_job.hpp"
#include "ibl/error.hpp"
#include "ibl/image_io.hpp"
#include "ibl/tone_mapping.hpp"

namespace ibl {
namespace {

using glm::dvec2;
using glm::dvec3;
using glm::vec3;
using glm::vec4;

constexpr int max_window_width = 1600, max_window_height = 900;
constexpr double idle_wait_seconds = 0.2;
constexpr double grid_spacing_m = 0.5;
constexpr double marker_px = 4.0;

// Nudge steps: coarse (lower-case key), fine (upper case) is a tenth.
constexpr double angle_step_degrees = 1.0;
constexpr double pan_step = 0.01;    // of the view height at the target
constexpr double dolly_step = 0.02;  // of the distance to the target
constexpr double fov_step_degrees = 1.0;

// Overlay colours (RGBA, alpha blended over the photograph).
constexpr vec4 floor_fill{0.2f, 0.6f, 1.0f, 0.15f}, floor_line{0.3f, 0.8f, 1.0f, 0.9f};
constexpr vec4 object_fill{0.2f, 1.0f, 0.3f, 0.2f}, object_line{0.3f, 1.0f, 0.4f, 0.8f};
constexpr vec4 lamp_fill{0.9f, 0.9f, 0.9f, 0.15f}, lamp_line{0.9f, 0.9f, 0.9f, 0.7f};
constexpr vec4 light_fill{1.0f, 0.6f, 0.0f, 0.35f}, light_line{1.0f, 0.7f, 0.1f, 0.9f};
constexpr vec4 clicked_mark{1.0f, 0.2f, 1.0f, 1.0f}, projected_mark{1.0f, 1.0f, 0.2f, 1.0f}, error_line{1.0f, 0.3f, 0.3f, 1.0f};

dvec3 turn(const dvec3& v, const dvec3& axis, double degrees) {
    // Rodrigues' formula, axis of unit length.
    const double a = glm::radians(degrees);
    return v * std::cos(a) + glm::cross(axis, v) * std::sin(a) + axis * glm::dot(axis, v) * (1.0 - std::cos(a));
}

/// The camera after one key on an image of `size` pixels; nullopt for a key that nudges nothing.
std::optional<Camera> nudged(Camera c, glm::ivec2 size, unsigned key) {
    const bool fine = key >= 'A' && key <= 'Z';
    const double scale = fine ? 0.1 : 1.0;
    const detail::PixelCamera view(c, size);
    const double distance = glm::length(c.target - c.position);
    // Orbit: the camera and its up vector turn about an axis through the target.
    const auto orbit = [&](const dvec3& axis, double degrees) {
        c.position = c.target + turn(c.position - c.target, axis, degrees);
        c.up = turn(c.up, axis, degrees);
    };
    const auto pan = [&](const dvec3& direction) {
        const double view_height = view.view_height(distance);
        c.position += direction * (pan_step * scale * view_height);
        c.target += direction * (pan_step * scale * view_height);
    };
    switch (key) {
        // Left and right about world +Y (positive: counter-clockwise seen from above, which
        // moves a camera looking at -Z towards +X, its right).
        case 'a': case 'A': orbit(dvec3(0.0, 1.0, 0.0), -angle_step_degrees * scale); break;
        case 'd': case 'D': orbit(dvec3(0.0, 1.0, 0.0), angle_step_degrees * scale); break;
        // Up and down about the camera's right axis (negative turns the camera up over the target).
        case 'w': case 'W': orbit(view.right(), -angle_step_degrees * scale); break;
        case 's': case 'S': orbit(view.right(), angle_step_degrees * scale); break;
        // Roll about the view axis: Q counter-clockwise as the viewer sees the camera turn.
        case 'q': case 'Q': c.up = turn(c.up, view.forward(), -angle_step_degrees * scale); break;
        case 'e': case 'E': c.up = turn(c.up, view.forward(), angle_step_degrees * scale); break;
        case 'j': case 'J': pan(-view.right()); break;
        case 'l': case 'L': pan(view.right()); break;
        case 'i': case 'I': pan(view.up()); break;
        case 'k': case 'K': pan(-view.up()); break;
        case 'z': case 'Z': c.position = c.target - view.forward() * (distance * (1.0 - dolly_step * scale)); break;
        case 'x': case 'X': c.position = c.target - view.forward() * (distance * (1.0 + dolly_step * scale)); break;
        case '[': c.vertical_fov_degrees -= fov_step_degrees; break;
        case ']': c.vertical_fov_degrees += fov_step_degrees; break;
        case '{': c.vertical_fov_degrees -= 0.1 * fov_step_degrees; break;
        case '}': c.vertical_fov_degrees += 0.1 * fov_step_degrees; break;
        default: return std::nullopt;
    }
    c.vertical_fov_degrees = std::clamp(c.vertical_fov_degrees, 1.0, 170.0);
    return c;
}

/// A run of vertices in the overlay buffer drawn one way in one colour.
struct Batch {
    GLenum mode;
    vec4 tint;
    bool world;  // through the camera; else already in normalised device coordinates
    GLint first = 0;
    GLsizei count = 0;
};

class Overlay {
public:
    void begin(GLenum mode, vec4 tint, bool world) {
        batches_.push_back({mode, tint, world, GLint(vertices_.size()), 0});
    }
    void add(const vec3& p) {
        vertices_.push_back(p);
        ++batches_.back().count;
    }
    void line(const vec3& a, const vec3& b) {
        add(a);
        add(b);
    }
    const std::vector<vec3>& vertices() const noexcept { return vertices_; }
    const std::vector<Batch>& batches() const noexcept { return batches_; }

private:
    std::vector<vec3> vertices_;
    std::vector<Batch> batches_;
};

/// The geometry that does not move with the camera, in world coordinates: the floor square with
/// a grid, the objects, the lamps (light parts apart), each as translucent triangles and edges.
Overlay world_overlay(const CompositeJob& job) {
    Overlay o;
    const CompositeFloor& f = job.floor;
    const double x0 = f.center.x - 0.5 * f.size.x, x1 = f.center.x + 0.5 * f.size.x;
    const double z0 = f.center.y - 0.5 * f.size.y, z1 = f.center.y + 0.5 * f.size.y;
    const auto at = [&](double x, double z) { return vec3(float(x), float(f.height), float(z)); };
    o.begin(GL_TRIANGLES, floor_fill, true);
    for (const vec3& p : {at(x0, z0), at(x0, z1), at(x1, z0), at(x1, z0), at(x0, z1), at(x1, z1)}) o.add(p);
    o.begin(GL_LINES, floor_line, true);
    o.line(at(x0, z0), at(x1, z0));
    o.line(at(x1, z0), at(x1, z1));
    o.line(at(x1, z1), at(x0, z1));
    o.line(at(x0, z1), at(x0, z0));
    // Grid lines every half metre through the floor's centre: tile seams to compare with.
    o.begin(GL_LINES, vec4(floor_line.r, floor_line.g, floor_line.b, 0.35f), true);
    for (double x = f.center.x - grid_spacing_m * std::floor(0.5 * f.size.x / grid_spacing_m); x < x1 - 1e-9; x += grid_spacing_m)
        if (x > x0 + 1e-9) o.line(at(x, z0), at(x, z1));
    for (double z = f.center.y - grid_spacing_m * std::floor(0.5 * f.size.y / grid_spacing_m); z < z1 - 1e-9; z += grid_spacing_m)
        if (z > z0 + 1e-9) o.line(at(x0, z), at(x1, z));

    const auto add_meshes = [&](const Scene& model, const Placement& placement, const auto& include, vec4 fill, vec4 edge) {
        const glm::dmat4 to_world = placement.matrix();
        std::vector<vec3> corners;
        for (const Mesh& mesh : model.meshes) {
            if (!include(mesh)) continue;
            for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
                for (int k = 0; k < 3; ++k)
                    corners.push_back(vec3(to_world * glm::dvec4(dvec3(mesh.positions[mesh.indices[t + std::size_t(k)]]), 1.0)));
        }
        o.begin(GL_TRIANGLES, fill, true);
        for (const vec3& p : corners) o.add(p);
        o.begin(GL_LINES, edge, true);
        for (std::size_t t = 0; t + 2 < corners.size(); t += 3) {
            o.line(corners[t], corners[t + 1]);
            o.line(corners[t + 1], corners[t + 2]);
            o.line(corners[t + 2], corners[t]);
        }
    };
    for (const CompositeObject& object : job.objects)
        add_meshes(object.model, object.placement, [](const Mesh&) { return true; }, object_fill, object_line);
    for (const CompositeLamp& lamp : job.lamps) {
        add_meshes(lamp.model, lamp.placement, [&](const Mesh& m) { return !lamp.is_light_part(m); }, lamp_fill, lamp_line);
        add_meshes(lamp.model, lamp.placement, [&](const Mesh& m) { return lamp.is_light_part(m); }, light_fill, light_line);
    }
    return o;
}

/// One calibration session: the camera being nudged, the GL objects, what the window shows.
class CalibrationViewer {
public:
    CalibrationViewer(GLFWwindow* window, const std::filesystem::path& path, const CompositeJob& job,
                      const CalibrationViewerOptions& options);
    CalibrationViewerSummary run();

    void on_char(unsigned codepoint);
    void on_key(int key, int action);
    void on_change() { draw_needed_ = true; }

private:
    glm::ivec2 image_size() const { return {job_.local.width(), job_.local.height()}; }
    void draw();
    void draw_batches(const Overlay& overlay, const glm::mat4& to_clip);
    Overlay point_marks() const;
    void save();
    void set_title();

    GLFWwindow* window_;
    std::filesystem::path path_;
    const CompositeJob& job_;
    CalibrationViewerOptions options_;
    Camera camera_;
    bool saved_ = false;

    detail::GLProgram image_program_{"viewers/calibration_image.vert", "viewers/calibration_image.frag"};
    detail::GLProgram overlay_program_{"viewers/calibration_overlay.vert", "viewers/calibration_overlay.frag"};
    detail::GLName image_texture_ = detail::make_texture();
    detail::GLName empty_vertex_array_ = detail::make_vertex_array();
    detail::GLName overlay_vertex_array_ = detail::make_vertex_array();
    detail::GLName overlay_buffer_ = detail::make_buffer();
    Overlay world_;

    bool draw_needed_ = true, quit_ = false;
    CalibrationViewerSummary summary_;
};

CalibrationViewer* viewer_of(GLFWwindow* window) { return static_cast<CalibrationViewer*>(glfwGetWindowUserPointer(window)); }

CalibrationViewer::CalibrationViewer(GLFWwindow* window, const std::filesystem::path& path, const CompositeJob& job,
                                     const CalibrationViewerOptions& options)
    : window_(window), path_(path), job_(job), options_(options), camera_(job.camera), world_(world_overlay(job)) {
    // The photograph as the composite's PNG shows it (tone_map's default, Reinhard 2002).
    const Image shown = tone_map(job.local);
    glBindTexture(GL_TEXTURE_2D, image_texture_.id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, shown.width(), shown.height(), 0, shown.channels() == 4 ? GL_RGBA : GL_RGB,
                 GL_FLOAT, shown.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindTexture(GL_TEXTURE_2D, 0);

    glBindVertexArray(overlay_vertex_array_.id());
    glBindBuffer(GL_ARRAY_BUFFER, overlay_buffer_.id());
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(vec3), nullptr);
    glBindVertexArray(0);

    glfwSetWindowUserPointer(window, this);
    glfwSetCharCallback(window, [](GLFWwindow* w, unsigned c) { viewer_of(w)->on_char(c); });
    glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int) { viewer_of(w)->on_key(key, action); });
    glfwSetFramebufferSizeCallback(window, [](GLFWwindow* w, int, int) { viewer_of(w)->on_change(); });
    glfwSetWindowRefreshCallback(window, [](GLFWwindow* w) { viewer_of(w)->on_change(); });
    set_title();
}

void CalibrationViewer::on_char(unsigned codepoint) {
    if (codepoint == 'r' || codepoint == 'R') camera_ = job_.camera;
    else if (codepoint == '\n') save();
    else if (const auto c = nudged(camera_, image_size(), codepoint)) camera_ = *c;
    else return;
    set_title();
    draw_needed_ = true;
}

void CalibrationViewer::on_key(int key, int action) {
    if (action != GLFW_PRESS) return;
    if (key == GLFW_KEY_ESCAPE) quit_ = true;
    else if (key == GLFW_KEY_ENTER || key == GLFW_KEY_KP_ENTER) on_char('\n');
}

void CalibrationViewer::save() {
    save_job_camera(path_, camera_, image_size());
    saved_ = true;
}

void CalibrationViewer::set_title() {
    std::ostringstream t;
    t << std::fixed << std::setprecision(2) << "libibl calibrate — " << path_.filename().string() << " — fov "
      << camera_.vertical_fov_degrees << "°";
    if (job_.camera_fit) {
        // The points' error under the camera as nudged, so a nudge shows at once whether it helps.
        std::optional<CameraFit> fit;
        try {
            fit = evaluate_camera(camera_, job_.camera_fit->pairs, image_size());
        } catch (const Error&) {
        }
        if (fit)
            t << " — " << fit->pairs.size() << " points: RMS " << fit->rms_px << " px, worst " << fit->worst_px
              << " px (points[" << fit->worst << "])";
        else
            t << " — a point is behind the camera";
    }
    if (saved_) t << " — saved";
    summary_.title = t.str();
    glfwSetWindowTitle(window_, summary_.title.c_str());
}

/// Each pair: a cross at the clicked pixel, a square at the world point's projection through
/// the current camera, and the line between them (the error), in normalised device coordinates.
Overlay CalibrationViewer::point_marks() const {
    Overlay o;
    if (!job_.camera_fit) return o;
    const glm::ivec2 size = image_size();
    const auto ndc = [&](const dvec2& pixel) {
        return vec3(float(2.0 * pixel.x / size.x - 1.0), float(1.0 - 2.0 * pixel.y / size.y), 0.0f);
    };
    const auto offset = [&](const dvec2& pixel, double dx, double dy) { return ndc(pixel + dvec2(dx, dy)); };
    o.begin(GL_LINES, error_line, false);
    std::vector<dvec2> projected;
    for (const PointPair& pair : job_.camera_fit->pairs)
        if (const auto p = project_to_pixel(camera_, size, pair.world)) {
            o.line(ndc(pair.pixel), ndc(*p));
            projected.push_back(*p);
        }
    o.begin(GL_LINES, clicked_mark, false);
    for (const PointPair& pair : job_.camera_fit->pairs) {
        o.line(offset(pair.pixel, -marker_px, 0.0), offset(pair.pixel, marker_px, 0.0));
        o.line(offset(pair.pixel, 0.0, -marker_px), offset(pair.pixel, 0.0, marker_px));
    }
    o.begin(GL_LINES, projected_mark, false);
    const double r = 0.75 * marker_px;
    for (const dvec2& p : projected) {
        o.line(offset(p, -r, -r), offset(p, r, -r));
        o.line(offset(p, r, -r), offset(p, r, r));
        o.line(offset(p, r, r), offset(p, -r, r));
        o.line(offset(p, -r, r), offset(p, -r, -r));
    }
    return o;
}

void CalibrationViewer::draw_batches(const Overlay& overlay, const glm::mat4& to_clip) {
    if (overlay.vertices().empty()) return;
    glBindVertexArray(overlay_vertex_array_.id());
    glBindBuffer(GL_ARRAY_BUFFER, overlay_buffer_.id());
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(overlay.vertices().size() * sizeof(vec3)), overlay.vertices().data(), GL_STREAM_DRAW);
    const glm::mat4 identity(1.0f);
    for (const Batch& b : overlay.batches()) {
        if (b.count == 0) continue;
        glUniformMatrix4fv(overlay_program_.uniform("to_clip"), 1, GL_FALSE, glm::value_ptr(b.world ? to_clip : identity));
        glUniform4fv(overlay_program_.uniform("tint"), 1, glm::value_ptr(b.tint));
        glDrawArrays(b.mode, b.first, b.count);
    }
    glBindVertexArray(0);
}

void CalibrationViewer::draw() {
    const glm::ivec2 window_size = detail::clear_window(window_);
    const int width = window_size.x, height = window_size.y;
    if (width < 1 || height < 1) return;  // minimised
    // The image as large as fits, its aspect kept; the overlay uses the same viewport, so its
    // normalised device coordinates are the image's.
    const glm::ivec2 size = image_size();
    const double scale = std::min(double(width) / size.x, double(height) / size.y);
    const int w = std::max(1, int(std::lround(size.x * scale))), h = std::max(1, int(std::lround(size.y * scale)));
    glViewport((width - w) / 2, (height - h) / 2, w, h);

    glUseProgram(image_program_.id());
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, image_texture_.id());
    glUniform1i(image_program_.uniform("image"), 0);
    glBindVertexArray(empty_vertex_array_.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);

    glUseProgram(overlay_program_.id());
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    // No depth test: hidden edges show too, which is what lining up a wireframe needs. The
    // clip planes only keep what is behind the camera away.
    const double distance = glm::length(camera_.target - camera_.position);
    const glm::dmat4 to_clip =
        camera_.projection_matrix(double(size.x) / size.y, 1e-3 * distance, 1e4 * distance) * camera_.view_matrix();
    draw_batches(world_, glm::mat4(to_clip));
    draw_batches(point_marks(), glm::mat4(1.0f));
    glDisable(GL_BLEND);
    glUseProgram(0);
    glBindTexture(GL_TEXTURE_2D, 0);
}

CalibrationViewerSummary CalibrationViewer::run() {
    const bool driven = options_.max_frames > 0;
    while (!quit_ && glfwWindowShouldClose(window_) == GLFW_FALSE) {
        if (draw_needed_ || driven) {
            draw();
            glfwSwapBuffers(window_);
            draw_needed_ = false;
            const int before = summary_.frames++;
            // Scripted keys are typed one after each frame.
            if (std::size_t(before) < options_.key_script.size())
                on_char(static_cast<unsigned char>(options_.key_script[std::size_t(before)]));
            if (driven && summary_.frames >= options_.max_frames) break;
        }
        if (options_.interrupted && options_.interrupted()) break;
        if (draw_needed_ || driven) glfwPollEvents();
        else glfwWaitEventsTimeout(idle_wait_seconds);
    }
    if (!options_.screenshot.empty()) {
        draw();
        int width = 0, height = 0;
        glfwGetFramebufferSize(window_, &width, &height);
        write_image(detail::read_window(width, height), options_.screenshot, ImageEncoding::Encoded);
    }
    summary_.camera = camera_;
    summary_.saved = saved_;
    return summary_;
}

}  // namespace

std::string calibration_viewer_help() {
    return "calibrating: A/D orbit, W/S tilt, Q/E roll, J/L I/K pan, Z/X dolly, [ ] field of view (Shift: fine "
           "steps, { } for the field of view), R reset, Enter save to the job file, Esc quit";
}

void save_job_camera(const std::filesystem::path& job, const Camera& camera, glm::ivec2 image_size) {
    using Json = nlohmann::ordered_json;  // keeps the file's field order
    const std::string name = job.filename().string();
    Json doc;
    {
        std::ifstream in(job);
        if (!in) throw Error(job.string() + ": cannot open the job file");
        try {
            doc = Json::parse(in);
        } catch (const Json::exception& e) {
            throw Error(name + ": not valid JSON: " + e.what());
        }
    }
    if (!doc.is_object() || !doc.contains("camera") || !doc["camera"].is_object())
        throw Error(name + ": camera: missing (expected an object)");
    Json& c = doc["camera"];
    c["position"] = {camera.position.x, camera.position.y, camera.position.z};
    c["target"] = {camera.target.x, camera.target.y, camera.target.z};
    c["up"] = {camera.up.x, camera.up.y, camera.up.z};
    if (c.contains("focal_length_px")) {
        // The field of the job's own choice, over the rows the camera is calibrated for.
        const int rows = c.contains("image_size") && c["image_size"].is_array() && c["image_size"].size() == 2 &&
                                 c["image_size"][1].is_number_integer()
                             ? c["image_size"][1].get<int>()
                             : image_size.y;
        c["focal_length_px"] = detail::focal_length_px(camera.vertical_fov_degrees, rows);
    } else {
        c["vertical_fov_degrees"] = camera.vertical_fov_degrees;
    }
    if (c.contains("points")) c["solve"] = false;

    // Beside the job, so the rename stays on one file system and replaces it in one step.
    const std::filesystem::path temporary = detail::temporary_beside(job);
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (!out) throw Error(temporary.string() + ": cannot write the job file's new version");
        out << doc.dump(2) << '\n';
        if (!out.flush()) throw Error(temporary.string() + ": cannot write the job file's new version");
    }
    std::error_code error;
    std::filesystem::permissions(temporary, std::filesystem::status(job).permissions(), error);
    std::filesystem::rename(temporary, job, error);
    if (error) {
        std::filesystem::remove(temporary);
        throw Error(job.string() + ": cannot replace the job file: " + error.message());
    }
}

CalibrationViewerSummary run_calibration_viewer(const std::filesystem::path& path, const CalibrationViewerOptions& options) {
    if (options.max_frames < 0)
        throw Error("run_calibration_viewer: max_frames must be 0 (until closed) or more, not " + std::to_string(options.max_frames));
    if (options.width < 0 || options.height < 0)
        throw Error("run_calibration_viewer: the window size must be positive (or 0 for the image's)");
    const CompositeJob job = load_composite_job(path);
    const glm::ivec2 size(job.local.width(), job.local.height());
    if (job.image_size && *job.image_size != size)
        throw Error(job.name + ": camera.image_size: the camera is calibrated for " + std::to_string(job.image_size->x) + "x" +
                    std::to_string(job.image_size->y) + " but the local image is " + std::to_string(size.x) + "x" +
                    std::to_string(size.y));
    const double fit = std::min({1.0, double(max_window_width) / size.x, double(max_window_height) / size.y});
    const int width = options.width > 0 ? options.width : std::max(1, int(std::lround(size.x * fit)));
    const int height = options.height > 0 ? options.height : std::max(1, int(std::lround(size.y * fit)));
    detail::GlfwSession session;
    detail::Window window = detail::open_window(width, height, "libibl calibrate");
    CalibrationViewer viewer(window.get(), path, job, options);
    return viewer.run();
}

}  // namespace ibl
