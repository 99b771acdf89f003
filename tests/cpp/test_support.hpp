#pragma once
// Small helpers every GoogleTest file here shares.
#include <functional>
#include <string>
#include <vector>

#include "ibl/error.hpp"
#include "ibl/image.hpp"
#include "ibl/log.hpp"

namespace ibl::test {

/// The message of the ibl::Error that f throws, or "" when it throws none.
inline std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const ibl::Error& e) {
        return e.what();
    }
    return "";
}

/// Collects the library's warnings for the life of the object, then restores the handler.
struct CapturedWarnings {
    std::vector<std::string> messages;
    ibl::WarningHandler previous;
    CapturedWarnings() {
        previous = ibl::set_warning_handler([this](const std::string& m) { messages.push_back(m); });
    }
    ~CapturedWarnings() { ibl::set_warning_handler(previous); }
    /// True when some warning contains `text`.
    bool any_containing(const std::string& text) const {
        for (const std::string& m : messages)
            if (m.find(text) != std::string::npos) return true;
        return false;
    }
    CapturedWarnings(const CapturedWarnings&) = delete;
    CapturedWarnings& operator=(const CapturedWarnings&) = delete;
};

/// A 3-channel image with every pixel (r, g, b).
inline ibl::Image filled_image(int width, int height, float r, float g, float b) {
    ibl::Image image(width, height, 3);
    for (std::size_t i = 0; i < image.pixel_count(); ++i) {
        image.data()[3 * i] = r;
        image.data()[3 * i + 1] = g;
        image.data()[3 * i + 2] = b;
    }
    return image;
}

/// A 3-channel image with every value `value`.
inline ibl::Image uniform_image(int width, int height, float value) {
    return filled_image(width, height, value, value, value);
}

}  // namespace ibl::test
