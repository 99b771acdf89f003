#pragma once
// Internal: a PLY file's header, checked before Assimp reads the file.
#include <filesystem>

namespace ibl::detail {

/// Throws ibl::Error naming the file and line unless it opens with a PLY header (Turk, "The PLY
/// Polygon File Format", 1994): "ply", a "format" line (ascii, binary_little_endian or
/// binary_big_endian 1.0) and no other, "element NAME COUNT" lines, each NAME once, whose counts
/// do not exceed the file's bytes, and "end_header" within 64 KiB. Assimp 5.2 reads a header without end_header for
/// minutes, allocating all the while (a fuzzed input).
void check_ply_header(const std::filesystem::path& path);

}  // namespace ibl::detail
