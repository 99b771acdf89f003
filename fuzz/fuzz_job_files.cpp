// The JSON files libibl reads: byte 0 picks light set, render job or composite job, the rest is
// the file. A composite job's images and model are read from the scratch folder, where
// LLVMFuzzerInitialize puts the ones the seeds name (local.exr, sky.exr, box.obj).
#include <fstream>
#include <vector>

#include "fuzz_input.hpp"
#include "ibl/composite_job.hpp"
#include "ibl/error.hpp"
#include "ibl/image.hpp"
#include "ibl/image_io.hpp"
#include "ibl/light_set.hpp"
#include "ibl/log.hpp"
#include "ibl/render_job.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    ibl::set_warning_handler([](const std::string&) {});
    const auto& folder = ibl::fuzz::scratch();
    const auto grey = [](int w, int h, float v) {
        ibl::Image image(w, h, 3);
        for (std::size_t i = 0; i < image.pixel_count() * 3; ++i) image.data()[i] = v;
        return image;
    };
    ibl::write_image(grey(64, 48, 0.2f), folder / "local.exr");
    ibl::write_image(grey(32, 16, 0.05f), folder / "sky.exr");
    std::ofstream(folder / "box.obj") << "o body\nv -0.2 0 -0.2\nv 0.2 0 -0.2\nv 0.2 0 0.2\nv -0.2 0 0.2\nv 0 0.4 0\n"
                                         "f 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\nf 1 4 3 2\n";
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const ibl::fuzz::Input input{{data, size}};
    const std::filesystem::path path = ibl::fuzz::write_input(input.rest(1), ".json");
    try {
        switch (input.pick(3)) {
            case 0: (void)ibl::load_light_set(path); break;
            case 1: ibl::validate(ibl::load_render_job(path)); break;
            default: (void)ibl::load_composite_job(path); break;
        }
    } catch (const ibl::Error&) {
    }
    return 0;
}
