// facet/progress.cpp — see progress.h.
#include "facet/progress.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>

#include <fmt/format.h>

namespace facet {

ProgressMeter::ProgressMeter(std::FILE* out, const std::atomic<int64_t>& done, int64_t total, std::string label)
    : out_(out), done_(&done), total_(std::max<int64_t>(1, total)), label_(std::move(label)) {
  start();
}

ProgressMeter::ProgressMeter(std::FILE* out, double budget_seconds, std::string label)
    : out_(out), budget_s_(budget_seconds), label_(std::move(label)) {
  start();
}

void ProgressMeter::start() {
  const bool tty = isatty(fileno(out_)) != 0;
  thread_ = std::thread([this, tty] {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    auto last_line = t0;
    int last_decile = 0;
    bool printed = false;
    while (!stop_.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(tty ? 200 : 100));
      const double t = std::chrono::duration<double>(clock::now() - t0).count();
      const double f = std::min(1.0, done_ ? double(done_->load()) / double(total_) : t / budget_s_);
      const std::string eta = f > 0 ? fmt::format("{:.1f} s", t * (1 - f) / f) : "?";
      if (tty) {
        const int width = 30, fill = int(f * width);
        fmt::print(out_, "\r  {:3.0f}% [{}{}] {:.1f} s, ETA {}   ", 100 * f, std::string(size_t(fill), '#'),
                   std::string(size_t(width - fill), ' '), t, eta);
        std::fflush(out_);
        printed = true;
      } else if (int(f * 10) > last_decile || std::chrono::duration<double>(clock::now() - last_line).count() >= 10.0) {
        // Not a terminal (a log, CI): a line at each tenth of the work, or every 10 s.
        last_decile = int(f * 10);
        if (f < 1) fmt::print(out_, "{}: {:.0f}% after {:.1f} s, ETA {}\n", label_, 100 * f, t, eta);
        std::fflush(out_);
        last_line = clock::now();
      }
    }
    if (tty && printed) fmt::print(out_, "\r{}\r", std::string(60, ' '));
  });
}

void ProgressMeter::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

ProgressMeter::~ProgressMeter() { stop(); }

}  // namespace facet
