// Probe files of every format and layout: byte 0 picks the format, byte 1 the layout (or
// detection), the rest is the file. Then the probe is resampled, so each layout's mapping runs.
#include <array>
#include <optional>

#include "fuzz_input.hpp"
#include "ibl/error.hpp"
#include "ibl/log.hpp"
#include "ibl/probe.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    ibl::set_warning_handler([](const std::string&) {});
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static constexpr std::array<const char*, 6> formats{".hdr", ".pfm", ".exr", ".png", ".tif", ".jpg"};
    const ibl::fuzz::Input input{{data, size}};
    const auto& layouts = ibl::all_layouts();
    ibl::ProbeLoadOptions options;
    if (size > 1 && data[1] % (layouts.size() + 1) < layouts.size()) options.layout = layouts[data[1] % (layouts.size() + 1)];
    try {
        const ibl::Probe probe = ibl::Probe::load(ibl::fuzz::write_input(input.rest(2), formats[input.pick(formats.size())]), options);
        (void)probe.resampled(ibl::ProbeLayout::LatLong, 16, 8);
    } catch (const ibl::Error&) {
    }
    return 0;
}
