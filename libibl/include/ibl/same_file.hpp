#pragma once
#include <filesystem>

#include "ibl/export.hpp"

namespace ibl {

/// Whether `a` and `b` name one file: the same file where both exist (through a hard or symbolic
/// link, or another spelling of the path), else the same path once made absolute and free of
/// "..", "." and links (an output not written yet may still be an input's or another output's
/// name). Empty paths name no file. Every command refuses an output that is one of its inputs
/// (or another of its outputs) with it, before any work.
IBL_API bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

}  // namespace ibl
