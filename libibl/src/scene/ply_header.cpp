#include "ply_header.hpp"

#include <cstdint>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "ibl/error.hpp"

namespace ibl::detail {

void check_ply_header(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    const auto bytes = std::filesystem::file_size(path);
    std::string line;
    int number = 0;
    std::set<std::string> elements;
    const auto fail = [&](const std::string& problem) {
        throw Error(path.string() + ": not a valid PLY header: " + (number > 0 ? "line " + std::to_string(number) + ": " : "") +
                    problem);
    };
    // A header is a few hundred bytes: past 64 KiB without end_header it is not one.
    for (std::size_t read = 0; read <= 65536 && std::getline(in, line); read += line.size() + 1) {
        ++number;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream words(line);
        std::string keyword;
        words >> keyword;
        if (number == 1) {
            if (line != "ply") fail("the file must start with \"ply\"");
        } else if (number == 2) {
            std::string format, version;
            words >> format >> version;
            if (keyword != "format" ||
                (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") ||
                version != "1.0")
                fail("expected \"format ascii|binary_little_endian|binary_big_endian 1.0\"");
        } else if (keyword == "end_header") {
            return;
        } else if (keyword == "element") {
            std::string name, rest;
            long long count = -1;
            if (!(words >> name >> count) || (words >> rest) || count < 0)
                fail("expected \"element NAME COUNT\", got \"" + line.substr(0, 60) + "\"");
            if (std::uintmax_t(count) > bytes)
                fail("element " + name + " claims " + std::to_string(count) + " items, more than the file's " +
                     std::to_string(bytes) + " bytes");
            // Assimp 5.2 writes past its buffers on a second "vertex" element (a fuzzed input,
            // silent outside a checked allocator); no writer names an element twice.
            if (!elements.insert(name).second) fail("a second element \"" + name + "\" (each element is named once)");
        } else if (keyword == "format") {
            fail("a second \"format\" line");
        }
        // Other lines ("property", "comment", and what writers put there, e.g. Blender 2.47's
        // "Created by Blender3D ...") Assimp reads or skips as they come.
    }
    const bool ended = !in;
    number = 0;
    fail(ended ? "the file ends before end_header" : "no end_header in the first 64 KiB");
}

}  // namespace ibl::detail
