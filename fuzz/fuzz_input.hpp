#pragma once
// What every fuzz target shares: libibl's readers take files, so each input is written to a file
// (in a folder of this process's own) with the extension its first byte picks, and read from there.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace ibl::fuzz {

/// This process's scratch folder (made on first use, under $TMPDIR or /tmp).
const std::filesystem::path& scratch();

/// Writes `bytes` to scratch()/"input<extension>" and returns that path.
std::filesystem::path write_input(std::span<const std::uint8_t> bytes, const std::string& extension);

/// `data` as a span, and the choice its first byte makes among `choices` (0 for no input).
struct Input {
    std::span<const std::uint8_t> bytes;
    std::size_t pick(std::size_t choices) const { return bytes.empty() ? 0 : bytes[0] % choices; }
    std::span<const std::uint8_t> rest(std::size_t skip) const { return bytes.subspan(std::min(skip, bytes.size())); }
};

}  // namespace ibl::fuzz
