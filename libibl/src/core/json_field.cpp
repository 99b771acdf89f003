#include "json_field.hpp"

#include <fstream>
#include <sstream>

namespace ibl::detail {

Json read_json_file(const std::filesystem::path& path, const std::string& what) {
    std::ifstream in(path);
    if (!in) throw Error(path.string() + ": cannot open the " + what);
    std::stringstream text;
    text << in.rdbuf();
    try {
        return Json::parse(text.str());
    } catch (const Json::parse_error& e) {
        throw Error(path.filename().string() + ": not valid JSON: " + e.what());
    }
}

}  // namespace ibl::detail
