#pragma once
// An Xvfb server of the tests' own for the GLFW windows (test_viewer.cpp,
// test_calibration_viewer.cpp), and the fixture that starts one for a test suite.
#include "address_sanitizer.hpp"
#if defined(IBL_TEST_ASAN)
#include <sanitizer/lsan_interface.h>
#endif
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <optional>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "test_data.hpp"

namespace ibl::test {

/// Reads one line from `fd` within `seconds`; empty on timeout or end of file.
inline std::string read_line(int fd, int seconds) {
    std::string line;
    pollfd p{fd, POLLIN, 0};
    while (poll(&p, 1, seconds * 1000) > 0) {
        char c = 0;
        if (read(fd, &c, 1) != 1 || c == '\n') break;
        line += c;
    }
    return line;
}

/// An Xvfb server of the tests' own, so windows neither appear on a person's screen nor get
/// covered by other windows (which would spoil the read-back). `-displayfd` makes Xvfb pick a free
/// display number itself and tell it, so parallel test runs do not race for one; `-noreset` keeps
/// it from resetting (and refusing connections a moment) each time the last window closes.
class VirtualDisplay {
public:
    static std::optional<VirtualDisplay> start() {
        if (std::system("command -v Xvfb >/dev/null 2>&1") != 0) return std::nullopt;
        int fds[2];
        if (pipe(fds) != 0) return std::nullopt;
        const pid_t pid = fork();
        if (pid == 0) {
            close(fds[0]);
            const int null = open("/dev/null", O_RDWR);
            dup2(null, STDOUT_FILENO);
            dup2(null, STDERR_FILENO);
            const std::string fd = std::to_string(fds[1]);
            execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "1280x1024x24", "-nolisten", "tcp", "-noreset",
                   static_cast<char*>(nullptr));
            _exit(127);
        }
        close(fds[1]);
        const std::string number = pid > 0 ? read_line(fds[0], 30) : std::string();
        close(fds[0]);
        VirtualDisplay display;
        display.pid_ = pid;
        display.name_ = number.empty() ? std::string() : ":" + number;
        return display;
    }
    VirtualDisplay() = default;
    VirtualDisplay(VirtualDisplay&& o) noexcept : pid_(std::exchange(o.pid_, -1)), name_(std::move(o.name_)) {}
    ~VirtualDisplay() {
        if (pid_ > 0) {
            kill(pid_, SIGTERM);
            waitpid(pid_, nullptr, 0);
        }
    }
    const std::string& name() const noexcept { return name_; }  ///< ":N", empty when it failed

private:
    pid_t pid_ = -1;
    std::string name_;
};

/// A test suite whose windows open on its own Xvfb display: skipped where Xvfb is missing, failed
/// when it is missing in CI or does not start.
class VirtualDisplayTest : public ::testing::Test {
protected:
#if defined(IBL_TEST_ASAN)
    // Xlib's client libraries (under GLFW) keep a few blocks until exit, and without frame
    // pointers their stacks cannot be matched by a suppression: LeakSanitizer ignores what these
    // tests allocate. The renderer's own GL resources are RAII and checked by its tests.
    __lsan::ScopedDisabler ignore_x11_allocations_;
#endif
    static void SetUpTestSuite() {
        server_ = new std::optional<VirtualDisplay>(VirtualDisplay::start());
        if (*server_ && !(*server_)->name().empty()) setenv("DISPLAY", (*server_)->name().c_str(), 1);
    }
    static void TearDownTestSuite() {
        delete server_;
        server_ = nullptr;
    }
    void SetUp() override {
        if (*server_) {
            ASSERT_FALSE((*server_)->name().empty()) << "Xvfb is installed but did not start";
            return;
        }
        if (in_ci()) FAIL() << "Xvfb missing in CI";
        GTEST_SKIP() << "Xvfb missing";
    }

private:
    static inline std::optional<VirtualDisplay>* server_ = nullptr;
};

}  // namespace ibl::test
