#pragma once
// Internal: the one threading primitive the library uses.
#include <cstdint>
#include <functional>

namespace ibl::detail {

/// Calls body(begin, end) on disjoint chunks covering [0, count), spread over thread_count()
/// threads (ibl/parallel.hpp); returns when all are done. The first exception a chunk throws is
/// rethrown on the calling thread. `grain` is the smallest chunk worth a thread.
void parallel_for(std::int64_t count, const std::function<void(std::int64_t, std::int64_t)>& body,
                  std::int64_t grain = 1024);

/// Threads parallel_for will use for `count` items of `grain`.
int worker_count(std::int64_t count, std::int64_t grain);

}  // namespace ibl::detail
