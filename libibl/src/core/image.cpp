#include "ibl/image.hpp"

#include <limits>
#include <string>

#include "ibl/error.hpp"

namespace ibl {

Image::Image(int width, int height, int channels) : width_(width), height_(height), channels_(channels) {
    if (width <= 0 || height <= 0)
        throw Error("image size must be positive, got " + std::to_string(width) + "x" + std::to_string(height));
    if (channels < 1 || channels > 4)
        throw Error("image channel count must be 1 to 4, got " + std::to_string(channels));
    // 2^31 floats (8 GiB) is far beyond any probe or frame this library makes; refuse rather
    // than let an absurd size exhaust memory.
    const double floats = double(width) * double(height) * double(channels);
    if (floats > double(std::numeric_limits<int>::max()))
        throw Error("image of " + std::to_string(width) + "x" + std::to_string(height) + "x" +
                    std::to_string(channels) + " floats is too large");
    pixels_.assign(std::size_t(floats), 0.0f);
}

}  // namespace ibl
