#include "texture_loading.hpp"

#include <algorithm>
#include <cctype>
#include <memory>
#include <system_error>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "ibl/color.hpp"
#include "core/image_input.hpp"
#include "ibl/error.hpp"

namespace ibl::detail {

namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

bool is_file(const fs::path& path) {
    std::error_code ec;
    return fs::is_regular_file(path, ec);
}

// The entry of `folder` whose name equals `name` ignoring case, if there is one.
std::optional<fs::path> entry_ignoring_case(const fs::path& folder, const std::string& name) {
    const std::string wanted = lower(name);
    std::error_code ec;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
        if (lower(it->path().filename().string()) == wanted) return it->path();
    return std::nullopt;
}

// `relative` below `folder`, each component matched ignoring case.
std::optional<fs::path> path_ignoring_case(const fs::path& folder, const fs::path& relative) {
    fs::path current = folder;
    for (const fs::path& component : relative) {
        const std::string part = component.string();
        if (part.empty() || part == ".") continue;
        if (part == "..") {
            current /= component;
            continue;
        }
        const auto match = entry_ignoring_case(current, part);
        if (!match) return std::nullopt;
        current = *match;
    }
    return is_file(current) ? std::optional<fs::path>(current) : std::nullopt;
}

bool is_integer(OIIO::TypeDesc type) {
    return type.basetype != OIIO::TypeDesc::FLOAT && type.basetype != OIIO::TypeDesc::HALF &&
           type.basetype != OIIO::TypeDesc::DOUBLE;
}

}  // namespace

Image texture_from_pixels(const float* raw, int width, int height, int file_channels,
                       bool srgb_encoded, TextureKind kind) {
    const bool has_colour = file_channels >= 3;
    const bool has_alpha = file_channels == 2 || file_channels >= 4;
    const int out_channels = kind == TextureKind::Height   ? 1
                             : kind == TextureKind::Normal ? 3
                                                           : (has_alpha ? 4 : 3);
    Image image(width, height, out_channels);
    float* out = image.data();
    const std::size_t n = std::size_t(width) * std::size_t(height);
    for (std::size_t i = 0; i < n; ++i, out += out_channels) {
        const float* in = raw + i * std::size_t(file_channels);
        const float r = in[0], g = has_colour ? in[1] : in[0], b = has_colour ? in[2] : in[0];
        switch (kind) {
        case TextureKind::Height:
            out[0] = float(luminance(r, g, b));
            break;
        case TextureKind::Normal:
            out[0] = r, out[1] = g, out[2] = b;
            break;
        case TextureKind::Color: {
            const float rgb[3] = {r, g, b};
            for (int c = 0; c < 3; ++c)
                out[c] = srgb_encoded ? float(srgb_to_linear(std::clamp(double(rgb[c]), 0.0, 1.0))) : rgb[c];
            if (has_alpha) out[3] = in[has_colour ? 3 : 1];
            break;
        }
        }
    }
    return image;
}

namespace {

Image decode(std::unique_ptr<OIIO::ImageInput> input, const std::string& label, TextureKind kind) {
    const OIIO::ImageSpec spec = input->spec();
    const int channels = std::min(spec.nchannels, 4);
    Image raw(spec.width, spec.height, channels);
    decode_pixels(*input, channels, raw.data(), label, "texture");
    const std::string colorspace = lower(spec.get_string_attribute("oiio:ColorSpace"));
    const bool srgb_encoded = is_integer(spec.format) && colorspace != "linear";
    return texture_from_pixels(raw.data(), spec.width, spec.height, channels, srgb_encoded, kind);
}

}  // namespace

std::optional<fs::path> find_texture_file(const fs::path& model_folder, const std::string& name) {
    std::string portable = name;
    std::replace(portable.begin(), portable.end(), '\\', '/');
    if (portable.empty()) return std::nullopt;
    const fs::path written(portable);
    // Absolute paths from the author's machine rarely exist here; their file name may, beside the model.
    if (!written.is_absolute()) {
        if (is_file(model_folder / written)) return model_folder / written;
        if (auto match = path_ignoring_case(model_folder, written)) return match;
    } else if (is_file(written)) {
        return written;
    }
    const fs::path file_name = written.filename();
    if (is_file(model_folder / file_name)) return model_folder / file_name;
    if (auto match = entry_ignoring_case(model_folder, file_name.string()); match && is_file(*match)) return match;
    return std::nullopt;
}

Image decode_texture_file(const fs::path& path, TextureKind kind) {
    return decode(open_image_input(path.string(), path.string(), "texture", 4), path.string(), kind);
}

Image decode_texture_memory(const void* data, std::size_t size, const std::string& format_hint,
                            TextureKind kind, const std::string& label) {
    // OpenImageIO picks the decoder by the name's extension; the bytes come from the proxy.
    OIIO::Filesystem::IOMemReader reader(data, size);
    return decode(open_image_input("embedded." + format_hint, label, "texture", 4, &reader), label, kind);
}

}  // namespace ibl::detail
