#include "ibl/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "ibl/error.hpp"
#include "parallel_for.hpp"

namespace ibl {

namespace {
std::atomic<int> g_thread_count{0};
}

void set_thread_count(int count) {
    if (count < 0) throw Error("thread count must be 0 (all cores) or positive, got " + std::to_string(count));
    g_thread_count = count;
}

int thread_count() {
    int n = g_thread_count;
    if (n > 0) return n;
    return std::max(1u, std::thread::hardware_concurrency());
}

namespace detail {

int worker_count(std::int64_t count, std::int64_t grain) {
    const std::int64_t chunks = std::max<std::int64_t>(1, count / std::max<std::int64_t>(1, grain));
    return int(std::min<std::int64_t>(thread_count(), chunks));
}

void parallel_for(std::int64_t count, const std::function<void(std::int64_t, std::int64_t)>& body,
                  std::int64_t grain) {
    if (count <= 0) return;
    const int workers = worker_count(count, grain);
    if (workers == 1) {
        body(0, count);
        return;
    }
    std::exception_ptr first_error;
    std::mutex error_mutex;
    auto run = [&](int w) {
        const std::int64_t begin = count * w / workers;
        const std::int64_t end = count * (w + 1) / workers;
        try {
            body(begin, end);
        } catch (...) {
            std::lock_guard lock(error_mutex);
            if (!first_error) first_error = std::current_exception();
        }
    };
    std::vector<std::thread> threads;
    threads.reserve(workers - 1);
    for (int w = 1; w < workers; ++w) threads.emplace_back(run, w);
    run(0);
    for (auto& t : threads) t.join();
    if (first_error) std::rethrow_exception(first_error);
}

}  // namespace detail
}  // namespace ibl
