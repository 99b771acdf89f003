#include "ibl/image_io.hpp"

#include <algorithm>
#include <cmath>
#include <system_error>

#include <OpenImageIO/imageio.h>

#include "ibl/color.hpp"
#include "ibl/error.hpp"
#include "ibl/log.hpp"
#include "file_extension.hpp"
#include "image_file_output.hpp"
#include "image_input.hpp"
#include "temporary_file.hpp"

namespace ibl {

namespace {

std::string quoted(const std::filesystem::path& path) { return path.string(); }

bool is_integer_format(OIIO::TypeDesc type) {
    return type.basetype != OIIO::TypeDesc::FLOAT && type.basetype != OIIO::TypeDesc::HALF &&
           type.basetype != OIIO::TypeDesc::DOUBLE;
}

// Formats that hold 8-bit values only, and formats that hold floats only.
bool is_8bit_only_format(const std::string& ext) {
    return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tga" || ext == ".bmp" ||
           ext == ".gif" || ext == ".webp";
}
bool is_float_only_format(const std::string& ext) { return ext == ".exr" || ext == ".hdr" || ext == ".pfm"; }

}  // namespace

ImageFile read_image(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw Error(quoted(path) + ": no such file");
    if (std::filesystem::is_directory(path, ec)) throw Error(quoted(path) + ": is a directory, not an image");

    const auto input = detail::open_image_input(path.string(), quoted(path), "image", 3);
    const OIIO::ImageSpec spec = input->spec();
    if (spec.depth > 1) throw Error(quoted(path) + ": volume images are not supported");

    // Colour is RGB; grey stays one channel; alpha is dropped (a probe's alpha carries no light).
    const int channels = spec.nchannels >= 3 ? 3 : 1;
    ImageFile file;
    file.image = Image(spec.width, spec.height, channels);
    detail::decode_pixels(*input, channels, file.image.data(), quoted(path), "image");
    file.texture_format = spec.get_string_attribute("textureformat");

    const std::string colorspace = spec.get_string_attribute("oiio:ColorSpace");
    if (is_integer_format(spec.format) && colorspace != "Linear" && colorspace != "linear") {
        float* p = file.image.data();
        const std::size_t n = file.image.pixel_count() * std::size_t(channels);
        for (std::size_t i = 0; i < n; ++i) p[i] = float(srgb_to_linear(std::clamp(double(p[i]), 0.0, 1.0)));
        file.linearised_from_srgb = true;
        warn(quoted(path) + ": " + std::to_string(spec.format.size() * 8) +
             "-bit image read as sRGB and linearised; an HDR file (.hdr, .exr) carries the real light levels");
    }
    return file;
}

void detail::write_image_file(const std::filesystem::path& path, const OIIO::ImageSpec& spec, const float* pixels,
                              const std::string& what) {
    auto output = OIIO::ImageOutput::create(path.string());
    if (!output)
        throw Error(quoted(path) + ": no image writer for this file type: " + detail::oiio_message(OIIO::geterror()));
    // Write beside the target and rename over it: readers never see a partial file. The writer was
    // chosen by the target's extension, so the temporary's name does not matter to it.
    const std::filesystem::path temp = temporary_beside(path);
    const bool ok = output->open(temp.string(), spec) && output->write_image(OIIO::TypeDesc::FLOAT, pixels) &&
                    output->close();
    if (!ok) {
        const std::string why = detail::oiio_message(output->geterror());
        output.reset();  // Closes the file before it is removed.
        std::error_code ec;
        std::filesystem::remove(temp, ec);
        throw Error(quoted(path) + ": " + what + ": " + why);
    }
    std::error_code ec;
    std::filesystem::rename(temp, path, ec);
    if (ec) {
        const std::string why = ec.message();
        std::filesystem::remove(temp, ec);
        throw Error(quoted(path) + ": " + what + ": " + why);
    }
}

void detail::write_layered_exr(const std::filesystem::path& path, const std::vector<ImageLayer>& layers,
                               const std::string& what) {
    const int width = layers.front().image.width(), height = layers.front().image.height();
    std::vector<std::string> names;
    for (const ImageLayer& layer : layers) {
        const std::string prefix = quoted(path) + ": " + what + ": layer '" + layer.name + "'";
        if (layer.image.width() != width || layer.image.height() != height)
            throw Error(prefix + " has another size than '" + layers.front().name + "'");
        if (layer.image.channels() == 1)
            names.push_back(std::string(layer.name) + ".Y");
        else if (layer.image.channels() == 3)
            for (const char* c : {".R", ".G", ".B"}) names.push_back(layer.name + std::string(c));
        else
            throw Error(prefix + " has " + std::to_string(layer.image.channels()) + " channels, not 1 or 3");
    }
    OIIO::ImageSpec spec(width, height, int(names.size()), OIIO::TypeDesc::FLOAT);
    spec.channelnames = names;
    spec.alpha_channel = -1;  // The spec took its fourth channel for alpha; no layer is one.
    std::vector<float> pixels(std::size_t(width) * std::size_t(height) * names.size());
    for (std::size_t i = 0, k = 0; i < std::size_t(width) * std::size_t(height); ++i)
        for (const ImageLayer& layer : layers)
            for (int c = 0; c < layer.image.channels(); ++c)
                pixels[k++] = layer.image.data()[i * std::size_t(layer.image.channels()) + std::size_t(c)];
    write_image_file(path, spec, pixels.data(), what);
}

void write_image(const Image& image, const std::filesystem::path& path, ImageEncoding encoding) {
    if (image.empty()) throw Error(quoted(path) + ": cannot write an empty image");

    const std::string ext = detail::lower_extension(path);
    const bool display_values = encoding != ImageEncoding::Linear;
    const bool eight_bit = is_8bit_only_format(ext) || (display_values && !is_float_only_format(ext));
    OIIO::ImageSpec spec(image.width(), image.height(), image.channels(),
                         eight_bit ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
    spec.attribute("oiio:ColorSpace", display_values ? "sRGB" : "Linear");

    const float* pixels = image.data();
    std::vector<float> encoded;
    if (encoding == ImageEncoding::Srgb) {
        const std::size_t n = image.pixel_count() * std::size_t(image.channels());
        encoded.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const double v = std::isfinite(pixels[i]) ? std::clamp(double(pixels[i]), 0.0, 1.0) : 0.0;
            encoded[i] = float(linear_to_srgb(v));
        }
        pixels = encoded.data();
    }

    detail::write_image_file(path, spec, pixels, "cannot write image");
}

}  // namespace ibl
