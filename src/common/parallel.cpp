// The library's parallel loop and its error policy (see the header).
#include <gearopt/common/parallel.hpp>

#include <algorithm>
#include <atomic>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

namespace gearopt {

unsigned resolve_thread_count(unsigned threads) {
    if (threads > 0) return threads;
    return std::max(1u, std::thread::hardware_concurrency());
}

void parallel_for(std::size_t count, unsigned threads, const std::function<void(std::size_t)>& task) {
    if (count == 0) return;
    // One slot per task: which error is rethrown depends on the index only, never on timing.
    std::vector<std::exception_ptr> errors(count);
    std::atomic<std::size_t> next{0};
    auto work = [&] {
        for (std::size_t i = next.fetch_add(1); i < count; i = next.fetch_add(1)) {
            try {
                task(i);
            } catch (...) {
                errors[i] = std::current_exception();
            }
        }
    };
    const std::size_t workers = std::min<std::size_t>(resolve_thread_count(threads), count);
    {
        std::vector<std::jthread> pool;  // joined when the block ends, also if the calling thread's work throws
        pool.reserve(workers - 1);
        for (std::size_t t = 1; t < workers; ++t) {
            try {
                pool.emplace_back(work);
            } catch (const std::system_error&) {
                break;  // no more threads: those started and this one share the rest
            }
        }
        work();  // work() catches every task's exception, so this thread reaches the joins
    }
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
}

}  // namespace gearopt
