#pragma once
// What the GLFW windows (viewer.cpp, calibration_viewer.cpp) share: the library's session, a
// window with an OpenGL 4.3 core context, and reading back what it shows.
#include <memory>
#include <string>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <glm/vec2.hpp>

#include "ibl/image.hpp"

namespace ibl::detail {

/// glfwInit .. glfwTerminate, with an error callback in place for as long, so that a failed call
/// can say why. Throws ibl::Error "cannot open a window: no display (set DISPLAY or run under
/// Xvfb)" when GLFW cannot start.
class GlfwSession {
public:
    GlfwSession();
    ~GlfwSession();
    GlfwSession(const GlfwSession&) = delete;
    GlfwSession& operator=(const GlfwSession&) = delete;

private:
    GLFWerrorfun previous_;
};

struct WindowDeleter {
    void operator()(GLFWwindow* window) const noexcept { glfwDestroyWindow(window); }
};
using Window = std::unique_ptr<GLFWwindow, WindowDeleter>;

/// A window with a current OpenGL 4.3 core context and no depth or stencil buffer (the pictures
/// are drawn elsewhere or need none). Throws ibl::Error for a size below 1 and when the display
/// gives no such context.
Window open_window(int width, int height, const char* title);

/// Draws to the window's own framebuffer, the viewport all of it, cleared black; returns its size
/// in pixels (0 while the window is minimised).
glm::ivec2 clear_window(GLFWwindow* window);

/// The window's back buffer as a display-encoded RGB image, row 0 at the top.
Image read_window(int width, int height);

}  // namespace ibl::detail
