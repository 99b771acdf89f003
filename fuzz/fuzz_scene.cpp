// Model files of the formats libibl imports: byte 0 picks the format, the rest is the file.
#include <array>

#include "fuzz_input.hpp"
#include "ibl/error.hpp"
#include "ibl/log.hpp"
#include "ibl/scene.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    ibl::set_warning_handler([](const std::string&) {});
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static constexpr std::array<const char*, 7> formats{".obj", ".3ds", ".gltf", ".glb", ".ply", ".stl", ".wrl"};
    const ibl::fuzz::Input input{{data, size}};
    try {
        (void)ibl::load_scene(ibl::fuzz::write_input(input.rest(1), formats[input.pick(formats.size())]));
    } catch (const ibl::Error&) {
    }
    return 0;
}
