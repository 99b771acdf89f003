#include "json_field.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "temporary_file.hpp"

namespace ibl::detail {

Json read_json_file(const std::filesystem::path& path, const std::string& what) {
    std::ifstream in(path);
    if (!in) throw Error(path.string() + ": cannot open the " + what);
    std::stringstream text;
    text << in.rdbuf();
    try {
        return Json::parse(text.str());
    } catch (const Json::exception& e) {  // parse errors, and numbers beyond a double's range (fuzz_job_files)
        throw Error(path.filename().string() + ": not valid JSON: " + e.what());
    }
}

void write_json_file(const std::filesystem::path& path, const std::string& text) {
    const std::filesystem::path temporary = temporary_beside(path);
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (!out) throw Error(path.string() + ": cannot write: " + std::strerror(errno));
        out << text;
        out.close();
        if (!out) {
            std::error_code ignored;
            std::filesystem::remove(temporary, ignored);
            throw Error(path.string() + ": writing failed");
        }
    }
    std::error_code error;
    std::filesystem::rename(temporary, path, error);
    if (error) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        throw Error(path.string() + ": cannot replace: " + error.message());
    }
}

}  // namespace ibl::detail
