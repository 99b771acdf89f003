#include "image_input.hpp"

#include <algorithm>
#include <array>
#include <filesystem>
#include <limits>
#include <new>

#include <OpenImageIO/filesystem.h>

#include "file_extension.hpp"
#include "ibl/error.hpp"

namespace ibl::detail {

std::string oiio_message(std::string message, const std::string& otherwise) {
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
    return message.empty() ? otherwise : message;
}

void check_image_size(long long width, long long height, int channels) {
    // 2^31 floats (8 GiB) is far beyond any probe or frame this library makes; refuse rather than
    // let an absurd size exhaust memory.
    if (double(width) * double(height) * double(channels) > double(std::numeric_limits<int>::max()))
        throw Error("image of " + std::to_string(width) + "x" + std::to_string(height) + "x" + std::to_string(channels) +
                    " floats is too large");
}

namespace {

/// `name` opened with the decoder of `format`, or null with the decoder's reason in `why`.
std::unique_ptr<OIIO::ImageInput> opened(const std::string& format, const std::string& name,
                                         OIIO::Filesystem::IOProxy* proxy, std::string& why) {
    auto input = OIIO::ImageInput::create(format);
    if (!input) {
        why = oiio_message(OIIO::geterror());
        return nullptr;
    }
    if (proxy) {
        if (!input->supports("ioproxy") || !input->set_ioproxy(proxy)) {
            why = "the " + format + " decoder cannot read from memory";
            return nullptr;
        }
        proxy->seek(0);  // a decoder tried before may have read some of it
    }
    OIIO::ImageSpec spec;
    if (!input->open(name, spec)) {
        why = oiio_message(input->geterror());
        return nullptr;
    }
    return input;
}

}  // namespace

std::unique_ptr<OIIO::ImageInput> open_image_input(const std::string& name, const std::string& label,
                                                   const std::string& what, int max_channels,
                                                   OIIO::Filesystem::IOProxy* proxy) {
    static constexpr std::array<const char*, 8> common{"openexr", "hdr", "png", "jpeg", "tiff", "pnm", "targa", "bmp"};
    std::string extension = lower_extension(std::filesystem::path(name));
    if (!extension.empty()) extension.erase(0, 1);
    std::string why;
    std::string named;  // the extension's decoder, tried first
    std::unique_ptr<OIIO::ImageInput> input;
    if (!extension.empty())
        if (auto reader = OIIO::ImageInput::create(extension)) named = reader->format_name();
    if (!named.empty()) input = opened(named, name, proxy, why);
    for (const char* format : common) {
        if (input) break;
        std::string refusal;  // not the reason given: the file is not meant to be one of these
        if (format != named) input = opened(format, name, proxy, refusal);
    }
    OIIO::geterror();  // what the decoders tried left behind must not reach a later message
    if (!input)
        throw Error(label + ": cannot read " + what + ": " +
                    (why.empty() ? "not a file of a format libibl reads (OpenEXR, Radiance HDR, PNG, JPEG, TIFF, PFM, ...)"
                                 : why));
    const OIIO::ImageSpec& spec = input->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        throw Error(label + ": " + what + " has no pixels (" + std::to_string(spec.width) + "x" +
                    std::to_string(spec.height) + ", " + std::to_string(spec.nchannels) + " channels)");
    try {
        check_image_size(spec.width, spec.height, std::min(spec.nchannels, max_channels));
    } catch (const Error& e) {
        throw Error(label + ": " + e.what());
    }
    return input;
}

void decode_pixels(OIIO::ImageInput& input, int channels, float* pixels, const std::string& label, const std::string& what) {
    const OIIO::ImageSpec& spec = input.spec();
    const std::string size = std::to_string(spec.width) + "x" + std::to_string(spec.height);
    bool decoded = false;
    try {
        decoded = input.read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, pixels);
    } catch (const std::bad_alloc&) {
        throw Error(label + ": cannot decode " + what + ": out of memory for the " + size + " pixels its header gives");
    }
    if (!decoded || input.has_error())
        throw Error(label + ": cannot decode " + what + " (truncated or corrupt?): " +
                    oiio_message(input.geterror(), "the " + std::string(input.format_name()) + " decoder stopped before the " +
                                                       size + " pixels its header gives"));
}

}  // namespace ibl::detail
