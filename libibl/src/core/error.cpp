#include "ibl/error.hpp"

namespace ibl {

Error::Error(const std::string& message) : std::runtime_error(message) {}

}  // namespace ibl
