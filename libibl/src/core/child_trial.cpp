#include "child_trial.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <thread>

#include "ibl/error.hpp"

namespace ibl::detail {

void try_in_child(const std::function<void()>& work, const std::filesystem::path& file, const std::string& label,
                  const std::string& what, const std::string& who) {
    std::error_code size_error;  // an unknown size: 0, the 30 s alone
    const double seconds = 30.0 + double(std::filesystem::file_size(file, size_error)) / 1e6;
    const pid_t child = ::fork();
    if (child < 0) return;
    if (child == 0) {
        for (int signal : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) std::signal(signal, SIG_DFL);
        try {
            work();
        } catch (...) {
            // An error is the caller's to report when it does the work itself.
        }
        ::_exit(0);
    }
    const auto start = std::chrono::steady_clock::now();
    int status = 0;
    for (;;) {
        const pid_t done = ::waitpid(child, &status, WNOHANG);
        if (done == child) break;
        if (done < 0 && errno != EINTR) return;
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > seconds) {
            ::kill(child, SIGKILL);
            while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
            }
            throw Error(label + ": cannot " + what + ": " + who + " did not finish within " + std::to_string(int(seconds)) +
                        " s; the file is malformed");
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (WIFSIGNALED(status))
        throw Error(label + ": cannot " + what + ": " + who + " crashed on it (signal " + std::to_string(WTERMSIG(status)) +
                    "); the file is malformed");
    // The child's own way out is status 0; another is its runtime giving up (a sanitizer's or
    // fuzzer's report, an allocation of gigabytes refused).
    if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
        throw Error(label + ": cannot " + what + ": " + who + " failed on it (exit status " +
                    std::to_string(WEXITSTATUS(status)) + "); the file is malformed");
}

}  // namespace ibl::detail
