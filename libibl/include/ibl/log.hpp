#pragma once
#include <functional>
#include <string>

#include "ibl/export.hpp"

namespace ibl {

/// Receives each warning the library emits (a clamped parameter, negative pixels set to zero, an
/// LDR image linearised from sRGB). The default handler prints "libibl: warning: ..." to stderr.
using WarningHandler = std::function<void(const std::string& message)>;

/// Installs a handler and returns the previous one; an empty handler restores the default.
IBL_API WarningHandler set_warning_handler(WarningHandler handler);

/// Emits a warning through the installed handler.
IBL_API void warn(const std::string& message);

}  // namespace ibl
