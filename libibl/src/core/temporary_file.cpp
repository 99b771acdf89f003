#include "temporary_file.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <string>
#include <system_error>

namespace ibl::detail {

std::filesystem::path temporary_beside(const std::filesystem::path& target) {
    const std::string prefix = target.filename().string() + ".partial-";
    const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : ".";
    std::error_code error;
    for (std::filesystem::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
        const std::string name = it->path().filename().string();
        if (name.rfind(prefix, 0) != 0) continue;
        const std::string pid = name.substr(prefix.size());
        if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos || pid.size() > 9) continue;
        // Signal 0 only asks whether the process exists.
        if (::kill(pid_t(std::stol(pid)), 0) != 0 && errno == ESRCH) {
            std::error_code ignored;
            std::filesystem::remove(it->path(), ignored);
        }
    }
    std::filesystem::path temporary = target;
    temporary += ".partial-" + std::to_string(::getpid());
    return temporary;
}

}  // namespace ibl::detail
