// facet/parallel.h — parallel_indices(n, threads, fn): fn(i) for every i < n, on `threads` threads
// (0: all hardware threads; never more than n), each taking the next index as it finishes. For a
// handful of independent, unequal jobs (verify's materials, fit's starts): which thread runs an
// index does not change what fn(i) computes, so results do not depend on the thread count.
#pragma once

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace facet {

template <typename Fn>
void parallel_indices(size_t n, int threads, const Fn& fn) {
  const size_t wanted = threads > 0 ? size_t(threads) : size_t(std::max(1u, std::thread::hardware_concurrency()));
  const size_t count = std::min(wanted, std::max<size_t>(n, 1));
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i = next++; i < n; i = next++) fn(i);
  };
  std::vector<std::thread> pool;
  for (size_t t = 1; t < count; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

}  // namespace facet
