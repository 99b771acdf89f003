#include "ibl/image.hpp"

#include <string>

#include "ibl/error.hpp"
#include "image_input.hpp"

namespace ibl {

Image::Image(int width, int height, int channels) : width_(width), height_(height), channels_(channels) {
    if (width <= 0 || height <= 0)
        throw Error("image size must be positive, got " + std::to_string(width) + "x" + std::to_string(height));
    if (channels < 1 || channels > 4)
        throw Error("image channel count must be 1 to 4, got " + std::to_string(channels));
    detail::check_image_size(width, height, channels);
    pixels_.resize(std::size_t(width) * std::size_t(height) * std::size_t(channels));
}

}  // namespace ibl
