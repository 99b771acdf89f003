#pragma once
// A composite job's errors name the job and the field, as a job file's do (core/json_field.hpp):
// "job.json: lamps[0].translation: ...", so the author of the job finds what to change.
#include <cstddef>
#include <string>

#include "ibl/composite_job.hpp"
#include "ibl/error.hpp"

namespace ibl::detail {

[[noreturn]] inline void fail(const CompositeJob& job, const std::string& field, const std::string& problem) {
    throw Error(job.name + ": " + field + ": " + problem);
}

inline std::string indexed(const char* list, std::size_t i) { return std::string(list) + "[" + std::to_string(i) + "]"; }

}  // namespace ibl::detail
