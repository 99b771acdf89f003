#include "ibl/log.hpp"

#include <cstdio>
#include <mutex>

namespace ibl {

namespace {

std::mutex g_mutex;
WarningHandler g_handler;

void print_to_stderr(const std::string& message) {
    std::fprintf(stderr, "libibl: warning: %s\n", message.c_str());
}

}  // namespace

WarningHandler set_warning_handler(WarningHandler handler) {
    std::lock_guard lock(g_mutex);
    WarningHandler previous = std::move(g_handler);
    g_handler = std::move(handler);
    return previous;
}

void warn(const std::string& message) {
    WarningHandler handler;
    {
        std::lock_guard lock(g_mutex);
        handler = g_handler;
    }
    if (handler)
        handler(message);
    else
        print_to_stderr(message);
}

}  // namespace ibl
