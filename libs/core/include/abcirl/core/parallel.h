#pragma once

#include <cstddef>
#include <functional>

namespace abcirl {

// Calls task(0), ..., task(count - 1), each once, on up to `threads` threads (the calling thread
// among them), taking the indices in order as threads come free. Each task writes only its own
// output, so the results are the same whatever the thread count. The interrupt flag is polled
// before every task. The first exception a task throws stops the tasks not yet started and is
// rethrown here once every thread has finished.
void for_each_in_parallel(std::size_t count, int threads,
                          const std::function<void(std::size_t)>& task);

}  // namespace abcirl
