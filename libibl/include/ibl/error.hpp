#pragma once
#include <stdexcept>
#include <string>

#include "ibl/export.hpp"

namespace ibl {

/// Every failure in libibl is reported as an ibl::Error whose message a user can act on: it names
/// the file (or parameter) and the problem, e.g. "probe.hdr: 12 pixels are NaN (first at x=3, y=7)".
/// Nothing in the library aborts the process.
class IBL_API Error : public std::runtime_error {
public:
    explicit Error(const std::string& message);
};

}  // namespace ibl
