// facet/progress.h — ProgressMeter: the progress of long work (a render, verify, fit, a plot) with
// an ETA, from a counter the work advances (or the time spent of a budget): a bar on a terminal, otherwise a plain line
// "LABEL: 40% after 12.3 s, ETA 18.5 s" at each tenth of the work (or every 10 s). One reporter
// for every command, so they all look alike.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>

namespace facet {

// Long work stopped from outside (Python's Ctrl-C): the work polls a flag where it advances its
// progress and throws Cancelled when the flag is set; the caller that set it catches it.
struct Cancelled {};
inline void throw_if_cancelled(const std::atomic<bool>* cancel) {
  if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled{};
}

class ProgressMeter {
 public:
  // Starts a thread that reads `done` (of `total`) and prints to `out` until stop().
  ProgressMeter(std::FILE* out, const std::atomic<int64_t>& done, int64_t total, std::string label = "facet render");
  // Work for a time budget (render --time): the progress is the time spent of `budget_seconds`.
  ProgressMeter(std::FILE* out, double budget_seconds, std::string label = "facet render");
  ~ProgressMeter();
  void stop();

 private:
  std::FILE* out_;
  void start();
  const std::atomic<int64_t>* done_ = nullptr;  // null: a time budget
  int64_t total_ = 1;
  double budget_s_ = 0;
  std::string label_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace facet
