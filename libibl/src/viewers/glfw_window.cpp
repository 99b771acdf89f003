#include "glfw_window.hpp"

#include <vector>

#include <epoxy/gl.h>

#include "ibl/error.hpp"

namespace ibl::detail {
namespace {

// GLFW reports failures through a callback; the last message explains why a call returned null.
std::string glfw_error;
void record_glfw_error(int, const char* description) { glfw_error = description ? description : ""; }
std::string glfw_words() { return glfw_error.empty() ? std::string() : " (GLFW: " + glfw_error + ")"; }

}  // namespace

GlfwSession::GlfwSession() : previous_(glfwSetErrorCallback(record_glfw_error)) {
    glfw_error.clear();
    if (glfwInit() != GLFW_TRUE) {
        glfwSetErrorCallback(previous_);
        // On X11 the one way glfwInit fails in practice is a display it cannot open.
        throw Error("cannot open a window: no display (set DISPLAY or run under Xvfb)" + glfw_words());
    }
}

GlfwSession::~GlfwSession() {
    glfwTerminate();
    glfwSetErrorCallback(previous_);
}

Window open_window(int width, int height, const char* title) {
    if (width < 1 || height < 1)
        throw Error("viewer window size " + std::to_string(width) + "x" + std::to_string(height) + " must be positive");
    glfwDefaultWindowHints();
    // The GPU tone mapper needs 4.3 (compute shaders); Mesa gives core profiles only.
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    // The renderer draws into its own framebuffer; the window only receives the finished frame.
    glfwWindowHint(GLFW_DEPTH_BITS, 0);
    glfwWindowHint(GLFW_STENCIL_BITS, 0);
    Window window(glfwCreateWindow(width, height, title, nullptr, nullptr));
    if (!window) throw Error("cannot open a window with an OpenGL 4.3 core context" + glfw_words());
    glfwMakeContextCurrent(window.get());
    return window;
}

glm::ivec2 clear_window(GLFWwindow* window) {
    glm::ivec2 size(0);
    glfwGetFramebufferSize(window, &size.x, &size.y);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glViewport(0, 0, size.x, size.y);
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    return size;
}

Image read_window(int width, int height) {
    std::vector<unsigned char> rows(std::size_t(width) * std::size_t(height) * 3);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
    Image image(width, height, 3);
    for (int y = 0; y < height; ++y) {
        const unsigned char* row = rows.data() + std::size_t(height - 1 - y) * std::size_t(width) * 3;
        float* out = image.pixel(0, y);
        for (std::size_t i = 0; i < std::size_t(width) * 3; ++i) out[i] = float(row[i]) / 255.0f;
    }
    return image;
}

}  // namespace ibl::detail
