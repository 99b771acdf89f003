#include "ibl/viewer.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <epoxy/gl.h>

#include "gl/gl_name.hpp"
#include "glfw_window.hpp"
#include "ibl/error.hpp"
#include "ibl/gpu_tone_mapper.hpp"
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
constexpr double arrow_key_degrees = 5.0;
// While idle the viewer sleeps in GLFW's event wait, waking this often to ask `interrupted`.
constexpr double idle_wait_seconds = 0.2;
// Frames drawn while the view moves (ViewerOptions::moving_frame_rate) are at most this many
// halvings of the window's size; the view at rest this long after the last move renders in full.
constexpr int max_moving_level = 2;
constexpr double settle_seconds = 0.25;

/// The key script's characters (UTF-8, so that the arrows ← → ↑ ↓ can be written in it).
std::u32string script_keys(const std::string& script) {
    std::u32string keys;
    for (std::size_t i = 0; i < script.size();) {
        const auto lead = static_cast<unsigned char>(script[i]);
        const std::size_t length = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xE ? 3 : (lead >> 3) == 0x1E ? 4 : 0;
        if (length == 0 || i + length > script.size())
            throw Error("run_viewer: the key script is not UTF-8 (byte " + std::to_string(i) + ")");
        char32_t key = length == 1 ? lead : lead & (0x7Fu >> length);
        for (std::size_t k = 1; k < length; ++k) {
            const auto next = static_cast<unsigned char>(script[i + k]);
            if ((next >> 6) != 0x2) throw Error("run_viewer: the key script is not UTF-8 (byte " + std::to_string(i + k) + ")");
            key = (key << 6) | (next & 0x3Fu);
        }
        keys.push_back(key);
        i += length;
    }
    return keys;
}

enum class Arrow { Left, Right, Up, Down };

std::optional<Arrow> arrow_of_key(int key) {
    switch (key) {
        case GLFW_KEY_LEFT: return Arrow::Left;
        case GLFW_KEY_RIGHT: return Arrow::Right;
        case GLFW_KEY_UP: return Arrow::Up;
        case GLFW_KEY_DOWN: return Arrow::Down;
        default: return std::nullopt;
    }
}

std::optional<Arrow> arrow_of_character(char32_t c) {
    switch (c) {
        case U'←': return Arrow::Left;
        case U'→': return Arrow::Right;
        case U'↑': return Arrow::Up;
        case U'↓': return Arrow::Down;
        default: return std::nullopt;
    }
}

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
    void on_arrow(Arrow arrow);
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

    RenderOptions render_options(int width, int height, int level) const;
    void moved();  // the camera moved: a frame is needed, drawn smaller if full ones are slow
    int level_for(double full_frame_ms) const;
    void update_lights();
    void render_frame();
    void display();  // tone maps the last frame into the window's texture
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
    // With ViewerOptions::indirect: each light set's baked meshes, and the scene the renderer
    // shows (the model's textures and materials with one set's meshes).
    std::vector<std::pair<LightChoice, std::vector<Mesh>>> baked_;
    Scene shown_;
    std::size_t light_total_ = 0;

    Renderer renderer_;
    GpuToneMapper tone_mapper_;
    std::optional<GpuFrame> frame_;  // the last frame, on the GPU until the next render
    detail::GLName display_texture_, display_framebuffer_;
    int display_width_ = 0, display_height_ = 0;

    std::u32string script_;
    bool render_needed_ = true, tone_needed_ = false, present_needed_ = false, quit_ = false;
    // Moving frames: the camera moved since the last frame; the halvings of the window's size
    // frames are drawn at while it moves; whether the last frame was smaller than the window
    // (so the view at rest is owed one in full); the last full frame's time; the last move.
    bool moved_ = false, still_owed_ = false;
    int moving_level_ = 0;
    double full_frame_ms_ = 0.0;
    std::chrono::steady_clock::time_point last_move_;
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
          return render_options(std::max(width, 1), std::max(height, 1), 0);
      }()),
      script_(script_keys(options.key_script)) {
    if (options.indirect) {
        shown_ = scene;
    } else {
        renderer_.set_scene(scene);
    }
    glfwSetWindowUserPointer(window, this);
    glfwSetCharCallback(window, [](GLFWwindow* w, unsigned c) { viewer_of(w)->on_char(c); });
    glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int) { viewer_of(w)->on_key(key, action); });
    glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int b, int a, int m) { viewer_of(w)->on_button(b, a, m); });
    glfwSetCursorPosCallback(window, [](GLFWwindow* w, double x, double y) { viewer_of(w)->on_cursor(x, y); });
    glfwSetScrollCallback(window, [](GLFWwindow* w, double, double dy) { viewer_of(w)->on_scroll(dy); });
    glfwSetFramebufferSizeCallback(window, [](GLFWwindow* w, int, int) { viewer_of(w)->on_resize(); });
    glfwSetWindowRefreshCallback(window, [](GLFWwindow* w) { viewer_of(w)->on_refresh(); });
}

RenderOptions Viewer::render_options(int width, int height, int level) const {
    RenderOptions o;
    o.width = std::max(width >> level, 1);
    o.height = std::max(height >> level, 1);
    o.msaa_samples = level > 0 ? 1 : options_.msaa_samples;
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
    if (const std::optional<Arrow> arrow = arrow_of_key(key); arrow && action != GLFW_RELEASE) on_arrow(*arrow);
}

// As a drag that way would: right turns the model to the right, down tips its top towards the viewer.
void Viewer::on_arrow(Arrow arrow) {
    const double d = arrow_key_degrees;
    switch (arrow) {
        case Arrow::Left: orbit_.orbit(d, 0.0); break;
        case Arrow::Right: orbit_.orbit(-d, 0.0); break;
        case Arrow::Up: orbit_.orbit(0.0, -d); break;
        case Arrow::Down: orbit_.orbit(0.0, d); break;
    }
    moved();
}

void Viewer::moved() {
    moved_ = true;
    render_needed_ = true;
    last_move_ = std::chrono::steady_clock::now();
}

// A quarter of the pixels costs about a quarter of the time (and more than that less without
// MSAA): the fewest halvings that bring a full frame's time within the moving frame rate's.
int Viewer::level_for(double full_frame_ms) const {
    const double budget_ms = 1000.0 / options_.moving_frame_rate;
    int level = 0;
    for (double ms = full_frame_ms; ms > budget_ms && level < max_moving_level; ms /= 4.0) ++level;
    return level;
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
    moved();
}

void Viewer::on_scroll(double steps) {
    orbit_.zoom(std::pow(zoom_per_wheel_step, steps));
    moved();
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
    const LightRig placed = place_lights(set, bounds_, rig);
    renderer_.set_lights(placed);
    light_total_ = set.lights.size();
    extracted_ = choice;
    if (!options_.indirect) return;
    auto kept = std::find_if(baked_.begin(), baked_.end(), [&](const auto& b) { return b.first == choice; });
    if (kept == baked_.end()) {
        IndirectLightOptions bake = options_.indirect_light;
        int shown_percent = -1;
        bake.progress = [&](double f) {
            const int percent = int(f * 100.0);
            if (percent / 10 == shown_percent / 10) return;
            shown_percent = percent;
            set_title("baking the indirect light… " + std::to_string(percent) + "%");
        };
        set_title("baking the indirect light…");
        Scene baked = bake_indirect_light(scene_, placed, bake);
        baked_.emplace_back(choice, std::move(baked.meshes));
        kept = baked_.end() - 1;
        ++summary_.indirect_bakes;
    }
    shown_.meshes = kept->second;
    renderer_.set_scene(shown_);
}

void Viewer::render_frame() {
    int width = 0, height = 0;
    glfwGetFramebufferSize(window_, &width, &height);
    if (width < 1 || height < 1) return;  // minimised: nothing to draw into
    update_lights();
    const bool moving = moved_ && options_.moving_frame_rate > 0.0;
    moved_ = false;
    if (moving && !still_owed_) moving_level_ = level_for(full_frame_ms_);  // a move begins
    const int level = moving ? moving_level_ : 0;
    const RenderOptions options = render_options(width, height, level);
    // A new size starts without the last frame's shadows to reuse: its first frame is no guide.
    const bool resized = options.width != renderer_.options().width || options.height != renderer_.options().height;
    const int map_updates = renderer_.report().shadow_map_updates;
    const auto start = std::chrono::steady_clock::now();
    renderer_.set_options(options);
    frame_ = renderer_.render_on_gpu(orbit_.camera());
    display();
    glfwSwapBuffers(window_);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    summary_.last_frame_ms = ms;
    ++summary_.frames;
    if (level > 0) ++summary_.moving_frames;
    // New lights' frames draw their shadow maps too, which moves do not.
    if (level == 0 && renderer_.report().shadow_map_updates == map_updates) full_frame_ms_ = ms;
    else if (!resized && ms > 1000.0 / options_.moving_frame_rate) moving_level_ = std::min(level + 1, max_moving_level);
    still_owed_ = level > 0;
    render_needed_ = false;
    const char* size = level == 0 ? "" : level == 1 ? " at half size" : " at a quarter size";
    set_title(std::to_string(light_total_) + " " + std::string(method_name(method_)) + " lights, shadows " +
              (shadows_ ? "on" : "off") + " — " + std::to_string(std::lround(ms)) + " ms/frame" + size);
}

void Viewer::display() {
    ToneMapOptions t;
    t.op = ToneOperator::Gamma;
    t.auto_exposure = true;
    t.exposure = exposure_;
    t.gamma = options_.gamma;
    const GpuFrame& frame = *frame_;
    if (!display_texture_ || display_width_ != frame.width || display_height_ != frame.height) {
        display_texture_ = detail::make_texture();
        glBindTexture(GL_TEXTURE_2D, display_texture_.id());
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, frame.width, frame.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
        glBindTexture(GL_TEXTURE_2D, 0);
        display_framebuffer_ = detail::make_framebuffer();
        glBindFramebuffer(GL_READ_FRAMEBUFFER, display_framebuffer_.id());
        glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, display_texture_.id(), 0);
        display_width_ = frame.width;
        display_height_ = frame.height;
    }
    // On the GPU, from the renderer's own texture: no read-back, the same picture as tone_map's
    // within a code value.
    ToneMapTarget target;
    target.framebuffer = display_framebuffer_.id();
    tone_mapper_.apply(frame.colour_texture, frame.width, frame.height, t, target);
    tone_needed_ = false;
    present();
}

void Viewer::present() {
    const glm::ivec2 window_size = detail::clear_window(window_);
    const int width = window_size.x, height = window_size.y;
    if (display_framebuffer_) {
        // Stretched over the window: a moving frame, and the last frame over a resized window
        // until the next one is rendered.
        glBindFramebuffer(GL_READ_FRAMEBUFFER, display_framebuffer_.id());
        glBlitFramebuffer(0, 0, display_width_, display_height_, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_LINEAR);
    }
    present_needed_ = false;
}

ViewerSummary Viewer::run() {
    const bool driven = options_.max_frames > 0;
    present();  // black, not garbage, while the first frame renders
    glfwSwapBuffers(window_);
    while (!quit_ && glfwWindowShouldClose(window_) == GLFW_FALSE) {
        const double since_move = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_move_).count();
        // A driven viewer's view rests as soon as the script stops moving it.
        if (still_owed_ && !moved_ && (driven || since_move >= settle_seconds)) render_needed_ = true;
        if (render_needed_ || driven) {
            const int before = summary_.frames;
            render_frame();
            // Scripted keys are typed one after each frame.
            if (summary_.frames > before && std::size_t(before) < script_.size()) {
                const char32_t key = script_[std::size_t(before)];
                if (const std::optional<Arrow> arrow = arrow_of_character(key)) on_arrow(*arrow);
                else on_char(unsigned(key));
            }
            if (driven && summary_.frames >= options_.max_frames) break;
        } else if (tone_needed_ && frame_) {
            display();
            glfwSwapBuffers(window_);
        } else if (present_needed_) {
            present();
            glfwSwapBuffers(window_);
        }
        if (options_.interrupted && options_.interrupted()) break;
        if (render_needed_ || driven) glfwPollEvents();
        else glfwWaitEventsTimeout(still_owed_ ? std::max(settle_seconds - since_move, 0.01) : idle_wait_seconds);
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
    if (options.indirect) validate(options.indirect_light);
    if (options.max_frames < 0) throw Error("run_viewer: max_frames must be 0 (until closed) or more, not " + std::to_string(options.max_frames));
    if (!(options.moving_frame_rate >= 0.0) || !std::isfinite(options.moving_frame_rate))
        throw Error("run_viewer: moving_frame_rate must be 0 (every frame in full) or a rate in frames a second, not " +
                    std::to_string(options.moving_frame_rate));
    script_keys(options.key_script);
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
