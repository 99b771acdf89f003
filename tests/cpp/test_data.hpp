#pragma once
// Where tests find real data nobody here made: ../shared/data (or $IBL_DATA_DIR) and the probes of
// Debian's blender-data package.
#include <filesystem>
#include <string>

namespace ibl::test {

/// $IBL_DATA_DIR, or ../shared/data beside the source tree.
std::filesystem::path data_dir();

/// A file under data_dir(). When it is missing the calling test is skipped, unless $CI is "true",
/// where a missing file fails the test: CI must never pass by testing nothing.
std::filesystem::path data_file(const std::string& relative);

/// The eight CC0 lat-long probes of blender-data (city, courtyard, forest, interior, night,
/// studio, sunrise, sunset), same skip/fail rule.
std::filesystem::path blender_probe(const std::string& name);

/// True when `program` is on PATH. When it is not, the calling test is skipped, or failed when
/// $CI is "true" (CI installs every peer tool the tests compare against).
bool require_program(const std::string& program);

/// True when $CI is "true".
bool in_ci();

/// Skips the calling test because `what` is missing, or fails it when $CI is "true" (CI installs
/// everything the tests need, so a missing piece there is a failure, not a reason to skip).
void report_missing(const std::string& what);

/// A fresh empty directory for a test's outputs, of this process alone.
std::filesystem::path scratch_dir(const std::string& test_name);

}  // namespace ibl::test

/// Resolves a data path or returns from the test (skipped or failed, as above).
#define IBL_REQUIRE_FILE(var, expr)                     \
    const std::filesystem::path var = (expr);           \
    if (var.empty()) return
