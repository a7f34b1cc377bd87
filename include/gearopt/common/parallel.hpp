// The one parallel loop of the library (issue 13): the FE compliance of both gears, a population's
// exact evaluations, a reliability study's samples and the dynamics sweeps all run through it.
//
// parallel_for(count, threads, task) calls task(i) once for every i in [0, count), on at most
// `threads` threads (0 = std::thread::hardware_concurrency(), at least 1; never more than count). The
// calling thread is one of them. Indices are handed out in increasing order from a shared counter and
// task(i) must write only its own result slot i, so results are by index and the same for every
// thread count (what runs where and when is not).
//
// Error policy, one for every caller: every task runs, also after another one threw (the work done does
// not depend on which task fails or on timing). When all threads have joined, the exception of the
// lowest index that threw is rethrown and the others are dropped; nothing is rethrown while a worker
// still runs. If the system refuses to start a thread, the threads already started and the calling
// thread share the work (the result is the same).
#pragma once

#include <cstddef>
#include <functional>

namespace gearopt {

/// The thread count `threads` stands for: itself if > 0, else the hardware concurrency (at least 1).
[[nodiscard]] unsigned resolve_thread_count(unsigned threads);

/// Runs task(0) ... task(count - 1) on up to `threads` threads (see the header comment for the order of
/// results and the error policy).
void parallel_for(std::size_t count, unsigned threads, const std::function<void(std::size_t)>& task);

}  // namespace gearopt
