#pragma once
#include "ibl/export.hpp"

namespace ibl {

/// Number of worker threads the library's loops use. 0 (the default) means all hardware threads;
/// 1 runs everything on the calling thread.
IBL_API void set_thread_count(int count);
IBL_API int thread_count();

}  // namespace ibl
