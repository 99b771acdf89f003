#pragma once
// Symbols of the shared library are hidden unless marked IBL_API: the public surface is exactly
// what include/ibl/ declares with it.
#define IBL_API __attribute__((visibility("default")))
