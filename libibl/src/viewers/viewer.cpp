#include "ibl/viewer.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <epoxy/gl.h>

#include "gl/gl_name.hpp"
#include "glfw_window.hpp"
#include "ibl/error.hpp"
#include "ibl/image_io.hpp"
#include "ibl/orbit_camera.hpp"
#include "ibl/renderer.hpp"
#include "ibl/tone_mapping.hpp"

namespace ibl {
namespace {

using detail::read_window;

constexpr int max_light_count = 4096;
constexpr double orbit_degrees_per_pixel = 0.4;
constexpr double zoom_per_wheel_step = 0.9;
constexpr double exposure_step_stops = 0.5;
// While idle the viewer sleeps in GLFW's event wait, waking this often to ask `interrupted`.
constexpr double idle_wait_seconds = 0.2;

LightMethod next_method(LightMethod m) {
    switch (m) {
        case LightMethod::Brightest: return LightMethod::MedianCut;
        case LightMethod::MedianCut: return LightMethod::Lloyd;
        case LightMethod::Lloyd: return LightMethod::Brightest;
    }
    return LightMethod::MedianCut;
}

/// Median cut splits into 2^k regions: the largest power of two not above the request.
int usable_count(LightMethod method, int count) {
    return method == LightMethod::MedianCut ? int(std::bit_floor(unsigned(count))) : count;
}

std::string probe_label(const Probe& probe) {
    return probe.path().empty() ? probe.name() : probe.path().filename().string();
}

/// One viewer session: the input state, the renderer and what the window shows.
class Viewer {
public:
    Viewer(GLFWwindow* window, const Scene& scene, const std::vector<Probe>& probes, const ViewerOptions& options);
    ViewerSummary run();

    void on_char(unsigned codepoint);
    void on_key(int key, int action);
    void on_button(int button, int action, int mods);
    void on_cursor(double x, double y);
    void on_scroll(double steps);
    void on_resize() { render_needed_ = true; }
    void on_refresh() { present_needed_ = true; }

private:
    enum class Drag { None, Orbit, Pan };
    struct LightChoice {
        std::size_t probe;
        LightMethod method;
        int count;
        bool operator==(const LightChoice&) const = default;
    };

    RenderOptions render_options(int width, int height) const;
    void update_lights();
    void render_frame();
    void display();  // tone maps the kept HDR frame into the window's texture
    void present();  // draws that texture into the back buffer
    void set_title(const std::string& status);

    GLFWwindow* window_;
    const Scene& scene_;
    const std::vector<Probe>& probes_;
    ViewerOptions options_;
    Bounds bounds_;
    Camera home_;
    OrbitCamera orbit_;

    std::size_t probe_ = 0;
    LightMethod method_;
    int count_;
    bool shadows_, background_;
    double exposure_;
    std::optional<LightChoice> extracted_;
    std::optional<std::size_t> uploaded_probe_;
    std::size_t light_total_ = 0;

    Renderer renderer_;
    Image hdr_;
    detail::GLName display_texture_, display_framebuffer_;
    int display_width_ = 0, display_height_ = 0;

    bool render_needed_ = true, tone_needed_ = false, present_needed_ = false, quit_ = false;
    Drag drag_ = Drag::None;
    double cursor_x_ = 0.0, cursor_y_ = 0.0;
    ViewerSummary summary_;
};

Viewer* viewer_of(GLFWwindow* window) { return static_cast<Viewer*>(glfwGetWindowUserPointer(window)); }

Viewer::Viewer(GLFWwindow* window, const Scene& scene, const std::vector<Probe>& probes, const ViewerOptions& options)
    : window_(window), scene_(scene), probes_(probes), options_(options), bounds_(scene.bounds()),
      home_(options.camera ? *options.camera : default_camera(scene)),
      orbit_(home_), method_(options.method),
      count_(std::clamp(options.light_count > 0 ? options.light_count : default_light_count(options.method), 1, max_light_count)),
      shadows_(options.shadows), background_(options.background), exposure_(options.exposure),
      renderer_([&] {
          int width = 0, height = 0;
          glfwGetFramebufferSize(window, &width, &height);
          return render_options(std::max(width, 1), std::max(height, 1));
      }()) {
    renderer_.set_scene(scene);
    glfwSetWindowUserPointer(window, this);
    glfwSetCharCallback(window, [](GLFWwindow* w, unsigned c) { viewer_of(w)->on_char(c); });
    glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int) { viewer_of(w)->on_key(key, action); });
    glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int b, int a, int m) { viewer_of(w)->on_button(b, a, m); });
    glfwSetCursorPosCallback(window, [](GLFWwindow* w, double x, double y) { viewer_of(w)->on_cursor(x, y); });
    glfwSetScrollCallback(window, [](GLFWwindow* w, double, double dy) { viewer_of(w)->on_scroll(dy); });
    glfwSetFramebufferSizeCallback(window, [](GLFWwindow* w, int, int) { viewer_of(w)->on_resize(); });
    glfwSetWindowRefreshCallback(window, [](GLFWwindow* w) { viewer_of(w)->on_refresh(); });
}

RenderOptions Viewer::render_options(int width, int height) const {
    RenderOptions o;
    o.width = width;
    o.height = height;
    o.msaa_samples = options_.msaa_samples;
    o.shadowed_lights = shadows_ ? options_.shadowed_lights : 0;
    o.background = background_;
    return o;
}

void Viewer::on_char(unsigned codepoint) {
    switch (codepoint) {
        case 'p': case 'P':
            probe_ = (probe_ + 1) % probes_.size();
            break;
        case 'm': case 'M': method_ = next_method(method_); break;
        case '+': case '=': count_ = std::min(count_ * 2, max_light_count); break;
        case '-': case '_': count_ = std::max(count_ / 2, 1); break;
        case 's': case 'S': shadows_ = !shadows_; break;
        case 'b': case 'B': background_ = !background_; break;
        case 'r': case 'R': orbit_ = OrbitCamera(home_); break;
        case '[': exposure_ -= exposure_step_stops; tone_needed_ = true; return;
        case ']': exposure_ += exposure_step_stops; tone_needed_ = true; return;
        case 'q': case 'Q': quit_ = true; return;
        default: return;
    }
    render_needed_ = true;
}

void Viewer::on_key(int key, int action) {
    if (key == GLFW_KEY_ESCAPE && action == GLFW_PRESS) quit_ = true;
}

void Viewer::on_button(int button, int action, int mods) {
    if (action == GLFW_RELEASE) {
        drag_ = Drag::None;
        return;
    }
    if (button == GLFW_MOUSE_BUTTON_LEFT) drag_ = (mods & GLFW_MOD_SHIFT) ? Drag::Pan : Drag::Orbit;
    else if (button == GLFW_MOUSE_BUTTON_MIDDLE) drag_ = Drag::Pan;
    glfwGetCursorPos(window_, &cursor_x_, &cursor_y_);
}

void Viewer::on_cursor(double x, double y) {
    const double dx = x - cursor_x_, dy = y - cursor_y_;
    cursor_x_ = x;
    cursor_y_ = y;
    if (drag_ == Drag::None) return;
    int width = 0, height = 0;
    glfwGetWindowSize(window_, &width, &height);
    // Both as if the pointer held the model: right turns it (the camera goes the other way round),
    // down tips its top towards the viewer (the camera rises).
    if (drag_ == Drag::Orbit) orbit_.orbit(-dx * orbit_degrees_per_pixel, dy * orbit_degrees_per_pixel);
    else orbit_.pan(-dx / std::max(height, 1), dy / std::max(height, 1));
    render_needed_ = true;
}

void Viewer::on_scroll(double steps) {
    orbit_.zoom(std::pow(zoom_per_wheel_step, steps));
    render_needed_ = true;
}

void Viewer::set_title(const std::string& status) {
    summary_.title = "libibl — " + (probes_.size() > 1 ? probe_label(probes_[probe_]) + " — " : std::string()) + status;
    glfwSetWindowTitle(window_, summary_.title.c_str());
}

void Viewer::update_lights() {
    const LightChoice choice{probe_, method_, usable_count(method_, count_)};
    if (uploaded_probe_ != probe_) {
        renderer_.set_probe(probes_[probe_]);
        uploaded_probe_ = probe_;
    }
    if (extracted_ == choice) return;
    set_title("extracting " + std::to_string(choice.count) + " " + std::string(method_name(choice.method)) + " lights…");
    ExtractionOptions e;
    e.method = choice.method;
    e.count = choice.count;
    const LightSet set = extract_lights(probes_[probe_], e);
    RigOptions rig;
    rig.placement = options_.placement;
    renderer_.set_lights(place_lights(set, bounds_, rig));
    light_total_ = set.lights.size();
    extracted_ = choice;
}

void Viewer::render_frame() {
    int width = 0, height = 0;
    glfwGetFramebufferSize(window_, &width, &height);
    if (width < 1 || height < 1) return;  // minimised: nothing to draw into
    update_lights();
    const auto start = std::chrono::steady_clock::now();
    renderer_.set_options(render_options(width, height));
    hdr_ = renderer_.render(orbit_.camera());
    display();
    glfwSwapBuffers(window_);
    summary_.last_frame_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ++summary_.frames;
    render_needed_ = false;
    set_title(std::to_string(light_total_) + " " + std::string(method_name(method_)) + " lights, shadows " +
              (shadows_ ? "on" : "off") + " — " + std::to_string(std::lround(summary_.last_frame_ms)) + " ms/frame");
}

void Viewer::display() {
    ToneMapOptions t;
    t.op = ToneOperator::Gamma;
    t.auto_exposure = true;
    t.exposure = exposure_;
    t.gamma = options_.gamma;
    const Image shown = tone_map(hdr_, t);
    if (!display_texture_ || display_width_ != shown.width() || display_height_ != shown.height()) {
        display_texture_ = detail::make_texture();
        glBindTexture(GL_TEXTURE_2D, display_texture_.id());
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, shown.width(), shown.height(), 0, GL_RGB, GL_FLOAT, nullptr);
        display_framebuffer_ = detail::make_framebuffer();
        glBindFramebuffer(GL_READ_FRAMEBUFFER, display_framebuffer_.id());
        glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, display_texture_.id(), 0);
        display_width_ = shown.width();
        display_height_ = shown.height();
    }
    glBindTexture(GL_TEXTURE_2D, display_texture_.id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, shown.width(), shown.height(), GL_RGB, GL_FLOAT, shown.data());
    glBindTexture(GL_TEXTURE_2D, 0);
    tone_needed_ = false;
    present();
}

void Viewer::present() {
    const glm::ivec2 window_size = detail::clear_window(window_);
    const int width = window_size.x, height = window_size.y;
    if (display_framebuffer_) {
        // Image row 0 (the top) went into GL's row 0 (the bottom): the blit turns it upright, and
        // stretches the last frame over a resized window until the next one is rendered.
        glBindFramebuffer(GL_READ_FRAMEBUFFER, display_framebuffer_.id());
        glBlitFramebuffer(0, 0, display_width_, display_height_, 0, height, width, 0, GL_COLOR_BUFFER_BIT, GL_LINEAR);
    }
    present_needed_ = false;
}

ViewerSummary Viewer::run() {
    const bool driven = options_.max_frames > 0;
    present();  // black, not garbage, while the first frame renders
    glfwSwapBuffers(window_);
    while (!quit_ && glfwWindowShouldClose(window_) == GLFW_FALSE) {
        if (render_needed_ || driven) {
            const int before = summary_.frames;
            render_frame();
            // Scripted keys are typed one after each frame.
            if (summary_.frames > before && std::size_t(before) < options_.key_script.size())
                on_char(static_cast<unsigned char>(options_.key_script[std::size_t(before)]));
            if (driven && summary_.frames >= options_.max_frames) break;
        } else if (tone_needed_ && !hdr_.empty()) {
            display();
            glfwSwapBuffers(window_);
        } else if (present_needed_) {
            present();
            glfwSwapBuffers(window_);
        }
        if (options_.interrupted && options_.interrupted()) break;
        if (render_needed_ || driven) glfwPollEvents();
        else glfwWaitEventsTimeout(idle_wait_seconds);
    }
    if (!options_.screenshot.empty() && display_framebuffer_) {
        present();
        int width = 0, height = 0;
        glfwGetFramebufferSize(window_, &width, &height);
        write_image(read_window(width, height), options_.screenshot, ImageEncoding::Encoded);
    }
    return summary_;
}

}  // namespace

ViewerSummary run_viewer(const Scene& scene, const std::vector<Probe>& probes, const ViewerOptions& options) {
    if (probes.empty()) throw Error("run_viewer: no probe to light the scene with");
    if (options.max_frames < 0) throw Error("run_viewer: max_frames must be 0 (until closed) or more, not " + std::to_string(options.max_frames));
    ToneMapOptions display;
    display.op = ToneOperator::Gamma;
    display.exposure = options.exposure;
    display.gamma = options.gamma;
    validate(display);
    detail::GlfwSession session;
    detail::Window window = detail::open_window(options.width, options.height, "libibl");
    Viewer viewer(window.get(), scene, probes, options);
    return viewer.run();
}

}  // namespace ibl
