#pragma once
#include <cstddef>
#include <cstdlib>
#include <new>
#include <utility>
#include <vector>

#include "ibl/export.hpp"

namespace ibl {

namespace detail {

/// An allocator whose new elements are calloc's zeros: the system hands a large block over as
/// untouched zero pages, so an image costs memory only where it is written. A decoder that stops
/// early on a truncated file (40 bytes of PFM header claiming 888x488248 pixels) no longer fills
/// gigabytes with zeros first. For storage sized once: a vector shrunk and grown again within
/// its capacity would keep the old values.
template <class T>
struct ZeroedAllocator {
    using value_type = T;
    ZeroedAllocator() = default;
    template <class U>
    ZeroedAllocator(const ZeroedAllocator<U>&) noexcept {}
    T* allocate(std::size_t n) {
        if (void* p = std::calloc(n, sizeof(T))) return static_cast<T*>(p);
        throw std::bad_alloc();
    }
    void deallocate(T* p, std::size_t) noexcept { std::free(p); }
    template <class U>
    void construct(U*) noexcept {}  // value-initialised: already zero
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
    template <class U>
    bool operator==(const ZeroedAllocator<U>&) const noexcept { return true; }
};

}  // namespace detail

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
    std::vector<float, detail::ZeroedAllocator<float>> pixels_;
};

}  // namespace ibl
