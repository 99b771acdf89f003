#pragma once
// Internal: the name every writer of libibl writes a file under before renaming it over its
// target, so the target is replaced whole or not at all.
#include <filesystem>

namespace ibl::detail {

/// "<target>.partial-<pid>", beside the target (one file system: the rename is one step). A
/// process killed while writing leaves its temporary behind, named for what it is; each call
/// first removes those of the same target whose process no longer runs.
std::filesystem::path temporary_beside(const std::filesystem::path& target);

}  // namespace ibl::detail
