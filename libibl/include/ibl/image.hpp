#pragma once
#include <cstddef>
#include <vector>

#include "ibl/export.hpp"

namespace ibl {

/// A float image: `channels` interleaved values a pixel, rows stored contiguously, row 0 at the top.
/// Colour data is linear Rec.709 RGB (DESIGN.md, Conventions).
class IBL_API Image {
public:
    Image() = default;
    /// A zero-filled image. Throws ibl::Error when a size is not positive or the channel count is
    /// not 1 to 4.
    Image(int width, int height, int channels);

    int width() const noexcept { return width_; }
    int height() const noexcept { return height_; }
    int channels() const noexcept { return channels_; }
    bool empty() const noexcept { return pixels_.empty(); }
    std::size_t pixel_count() const noexcept { return std::size_t(width_) * std::size_t(height_); }

    float* data() noexcept { return pixels_.data(); }
    const float* data() const noexcept { return pixels_.data(); }
    float* pixel(int x, int y) noexcept { return pixels_.data() + offset(x, y); }
    const float* pixel(int x, int y) const noexcept { return pixels_.data() + offset(x, y); }

private:
    std::size_t offset(int x, int y) const noexcept {
        return (std::size_t(y) * std::size_t(width_) + std::size_t(x)) * std::size_t(channels_);
    }

    int width_ = 0;
    int height_ = 0;
    int channels_ = 0;
    std::vector<float> pixels_;
};

}  // namespace ibl
