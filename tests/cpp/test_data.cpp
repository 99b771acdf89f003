#include "test_data.hpp"

#include <cstdlib>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

namespace ibl::test {

bool in_ci() {
    const char* ci = std::getenv("CI");
    return ci && std::string(ci) == "true";
}

void report_missing(const std::string& what) {
    if (in_ci()) {
        ADD_FAILURE() << what << " missing in CI";
        return;
    }
    GTEST_SKIP() << what << " missing";
}

namespace {

std::filesystem::path require(const std::filesystem::path& p) {
    if (std::filesystem::exists(p)) return p;
    report_missing("test data " + p.string());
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

bool require_program(const std::string& program) {
    if (std::system(("command -v '" + program + "' >/dev/null 2>&1").c_str()) == 0) return true;
    report_missing("program " + program);
    return false;
}

std::filesystem::path scratch_dir(const std::string& test_name) {
    // The process id too: ctest runs every test in a process of its own, several at once, and
    // helpers that several tests call (VRML's probe for VTK support) ask for the same name.
    auto dir = std::filesystem::temp_directory_path() / ("ibl_test_" + test_name + "_" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace ibl::test
