// facet/parallel.h — parallel_indices(n, threads, fn): fn(i) for every i < n, on `threads` threads
// (0: all hardware threads; never more than n), each taking the next index as it finishes. For a
// handful of independent, unequal jobs (verify's materials and files, fit's starts, .brdf tables): which thread runs an
// index does not change what fn(i) computes, so results do not depend on the thread count.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace facet {

// An exception from fn(i) stops no other index; after all have run, the one of the smallest index
// is rethrown on the calling thread (an error reads as it would in a serial loop).
template <typename Fn>
void parallel_indices(size_t n, int threads, const Fn& fn) {
  const size_t wanted = threads > 0 ? size_t(threads) : size_t(std::max(1u, std::thread::hardware_concurrency()));
  const size_t count = std::min(wanted, std::max<size_t>(n, 1));
  std::atomic<size_t> next{0};
  std::mutex mutex;
  size_t failed_index = n;
  std::exception_ptr failure;
  auto worker = [&] {
    for (size_t i = next++; i < n; i = next++) {
      try {
        fn(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (i < failed_index) failed_index = i, failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (size_t t = 1; t < count; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace facet
