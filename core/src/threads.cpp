// core/src/threads.cpp -- thread count and deterministic parallel loop.
#include "core/threads.hpp"

#include <algorithm>
#include <exception>
#include <mutex>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace core {
namespace {
int g_threads = 0;
}

void set_threads(int n) {
  int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  g_threads = n <= 0 ? hw : n;
#ifdef _OPENMP
  omp_set_num_threads(g_threads);
#endif
}

int threads() {
  if (g_threads <= 0) set_threads(0);
  return g_threads;
}

void parallel_for(std::size_t n, const std::function<void(std::size_t)>& f) {
  const long long count = static_cast<long long>(n);
  // An exception may not leave an OpenMP region: keep the one of the lowest index (so the
  // error reported does not depend on the thread count) and rethrow it after the loop.
  std::exception_ptr first;
  long long first_index = count;
  std::mutex m;
  auto body = [&](long long i) {
    try {
      f(static_cast<std::size_t>(i));
    } catch (...) {
      std::lock_guard lock(m);
      if (i < first_index) {
        first_index = i;
        first = std::current_exception();
      }
    }
  };
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads())
  for (long long i = 0; i < count; ++i) body(i);
#else
  for (long long i = 0; i < count; ++i) body(i);
#endif
  if (first) std::rethrow_exception(first);
}

}  // namespace core
