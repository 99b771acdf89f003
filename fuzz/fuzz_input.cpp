#include "fuzz_input.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace ibl::fuzz {

const std::filesystem::path& scratch() {
    static const std::filesystem::path folder = [] {
        const char* tmp = std::getenv("TMPDIR");
        std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/ibl_fuzz_XXXXXX";
        if (!::mkdtemp(pattern.data())) throw std::runtime_error("cannot make a scratch folder");
        return std::filesystem::path(pattern);
    }();
    return folder;
}

std::filesystem::path write_input(std::span<const std::uint8_t> bytes, const std::string& extension) {
    const std::filesystem::path path = scratch() / ("input" + extension);
    std::ofstream(path, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    return path;
}

}  // namespace ibl::fuzz
