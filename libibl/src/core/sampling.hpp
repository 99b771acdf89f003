#pragma once
// Internal: the deterministic number sequences the library samples with, so that a result is
// the same on any number of threads.
#include <cstdint>

namespace ibl::detail {

/// Radical inverse in base 2 (van der Corput): the second coordinate of a Hammersley set.
inline double radical_inverse_2(std::uint32_t k) noexcept {
    k = (k << 16) | (k >> 16);
    k = ((k & 0x00ff00ffu) << 8) | ((k & 0xff00ff00u) >> 8);
    k = ((k & 0x0f0f0f0fu) << 4) | ((k & 0xf0f0f0f0u) >> 4);
    k = ((k & 0x33333333u) << 2) | ((k & 0xccccccccu) >> 2);
    k = ((k & 0x55555555u) << 1) | ((k & 0xaaaaaaaau) >> 1);
    return double(k) * 0x1p-32;
}

/// splitmix64's output function (Steele, Lea & Flood 2014, "Fast Splittable Pseudorandom Number
/// Generators"): a well-mixed 64-bit hash of x.
inline std::uint64_t splitmix64_mix(std::uint64_t x) noexcept {
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

}  // namespace ibl::detail
