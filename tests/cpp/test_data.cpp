#include "test_data.hpp"

#include <cstdlib>

#include <gtest/gtest.h>

namespace ibl::test {

namespace {

bool in_ci() {
    const char* ci = std::getenv("CI");
    return ci && std::string(ci) == "true";
}

void report_missing(const std::filesystem::path& p) {
    if (in_ci()) {
        ADD_FAILURE() << "test data missing in CI: " << p;
        return;
    }
    GTEST_SKIP() << "test data missing: " << p;
}

std::filesystem::path require(const std::filesystem::path& p) {
    if (std::filesystem::exists(p)) return p;
    report_missing(p);
    return {};
}

}  // namespace

std::filesystem::path data_dir() {
    if (const char* env = std::getenv("IBL_DATA_DIR"); env && *env) return env;
    return std::filesystem::path(IBL_SOURCE_DIR) / ".." / "shared" / "data";
}

std::filesystem::path data_file(const std::string& relative) { return require(data_dir() / relative); }

std::filesystem::path blender_probe(const std::string& name) {
    return require(std::filesystem::path("/usr/share/blender/datafiles/studiolights/world") / (name + ".exr"));
}

std::filesystem::path scratch_dir(const std::string& test_name) {
    auto dir = std::filesystem::temp_directory_path() / ("ibl_test_" + test_name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace ibl::test
