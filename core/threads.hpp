// core/threads.hpp -- thread count and a deterministic parallel loop.
//
// parallel_for(n, f) calls f(i) for i in [0, n) over the configured number of threads (OpenMP
// when built with it). Each f(i) must write only its own slot of the output; the result then
// does not depend on the thread count.
#pragma once

#include <cstddef>
#include <functional>

namespace core {

//! Sets the number of threads (0 = all cores). Called by the CLI from --threads.
void set_threads(int n);
//! The number of threads in use.
int threads();
//! Calls f(i) for every i in [0, n), spread over threads(), dynamic schedule.
void parallel_for(std::size_t n, const std::function<void(std::size_t)>& f);

}  // namespace core
