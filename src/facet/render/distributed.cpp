// facet/render/distributed.cpp — see distributed.h.
#include "facet/render/distributed.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <stdexcept>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "facet/error.h"

#ifdef FACET_HAVE_MPI
#include <mpi.h>
#endif

namespace facet {

bool built_with_mpi() {
#ifdef FACET_HAVE_MPI
  return true;
#else
  return false;
#endif
}

bool launched_by_mpi() {
  const auto count = [](const char* name) {
    const char* v = std::getenv(name);
    return v ? std::atoi(v) : -1;
  };
  // Open MPI's mpirun, then PMI (MPICH, Slurm's PMI2), then Slurm with PMIx.
  return count("OMPI_COMM_WORLD_SIZE") > 1 || count("PMI_SIZE") > 1 || (count("SLURM_NTASKS") > 1 && std::getenv("PMIX_RANK"));
}

OrderedMerge::OrderedMerge(Film& film, int band_rows, int spp, int pass_spp)
    : film_(film), band_rows_(std::max(1, band_rows)), bands_((film.height + band_rows_ - 1) / band_rows_), spp_(spp),
      pass_spp_(std::max(1, pass_spp)), start_(film.spp), total_passes_(film.spp >= spp ? 0 : (spp - film.spp + pass_spp_ - 1) / pass_spp_),
      merged_(size_t(bands_), 0) {}

RenderUnit OrderedMerge::unit(int id) const {
  const int pass = id / bands_, b = id % bands_;
  RenderUnit u;
  u.y0 = b * band_rows_, u.y1 = std::min(film_.height, (b + 1) * band_rows_);
  u.s0 = start_ + pass * pass_spp_, u.s1 = std::min(spp_, u.s0 + pass_spp_);
  return u;
}

void OrderedMerge::add_now(int id, const float* beauty, const float* aov) {
  film_.add(unit(id), beauty, aov);
  ++merged_[size_t(id % bands_)];
}

int OrderedMerge::add(int id, const float* beauty, const float* aov) {
  const int b = id % bands_;
  if (id / bands_ != merged_[size_t(b)]) {
    const RenderUnit u = unit(id);
    const size_t px = size_t(u.y1 - u.y0) * size_t(film_.width);
    std::vector<float>& held = early_[id];
    held.assign(beauty, beauty + 3 * px);
    if (aov) held.insert(held.end(), aov, aov + kAovChannels * px);
    return 0;
  }
  add_now(id, beauty, aov);
  for (auto it = early_.find(merged_[size_t(b)] * bands_ + b); it != early_.end(); it = early_.find(merged_[size_t(b)] * bands_ + b)) {
    const RenderUnit u = unit(it->first);
    const size_t px = size_t(u.y1 - u.y0) * size_t(film_.width);
    add_now(it->first, it->second.data(), it->second.size() > 3 * px ? it->second.data() + 3 * px : nullptr);
    early_.erase(it);
  }
  int newly = 0;
  while (complete_ < total_passes_ && *std::min_element(merged_.begin(), merged_.end()) > complete_) {
    film_.spp = unit(complete_ * bands_).s1, ++film_.passes, ++complete_, ++newly;
  }
  return newly;
}

int launched_rank() {
  if (!launched_by_mpi()) return 0;
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"})
    if (const char* v = std::getenv(name)) return std::atoi(v);
  return 0;
}

#ifndef FACET_HAVE_MPI

MpiSession::MpiSession() { throw std::runtime_error("this facet was built without MPI (libopenmpi-dev): it cannot run under mpirun"); }
MpiSession::~MpiSession() = default;
void MpiSession::abort(const std::string& message, int code) {
  std::fprintf(stderr, "%s\n", message.c_str());
  std::exit(code);
}
void render_passes_mpi(const MpiSession&, const Renderer&, Film&, RenderStats*, const std::function<void(const Film&)>&, const DistributedOptions&) {
  throw std::runtime_error("this facet was built without MPI");
}
std::string mpi_first_error(const MpiSession&, const std::string& error) { return error; }
std::vector<std::string> mpi_gather_text(const MpiSession&, const std::string& mine) { return {mine}; }

#else

namespace {

enum Tag : int { kUnit = 1, kStop = 2, kResult = 3, kError = 4 };

// What rank 0 sends: the unit, its id (pass · bands + band) and whether to compute the AOVs.
struct UnitMsg {
  int32_t id = 0, y0 = 0, y1 = 0, s0 = 0, s1 = 0, aov = 0;
};

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A result: two int64 (the unit's id, its rays) in the first four floats, then the sums.
size_t result_floats(const UnitMsg& m, int width) {
  const size_t px = size_t(m.y1 - m.y0) * size_t(width);
  return 4 + 3 * px + (m.aov ? kAovChannels * px : 0);
}

void render_into(const Renderer& r, const UnitMsg& m, std::vector<float>& buf) {
  const int width = r.settings().width;
  buf.assign(result_floats(m, width), 0.0f);
  const RenderUnit u{m.y0, m.y1, m.s0, m.s1};
  const size_t px = size_t(m.y1 - m.y0) * size_t(width);
  const int64_t rays = r.render(u, buf.data() + 4, m.aov ? buf.data() + 4 + 3 * px : nullptr);
  const int64_t id = m.id;
  std::memcpy(buf.data(), &id, 8);
  std::memcpy(buf.data() + 2, &rays, 8);
}

// A text message (an error) from `src` whose envelope `status` holds.
std::string receive_text(int src, int tag, MPI_Status& status) {
  int n = 0;
  MPI_Get_count(&status, MPI_CHAR, &n);
  std::string what(size_t(std::max(n, 0)), '\0');
  MPI_Recv(what.data(), n, MPI_CHAR, src, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return what;
}

void worker(const Renderer& renderer) {
  // Results go out with MPI_Isend from three buffers in turn: a result is large (rendezvous), and
  // a blocking send would wait for rank 0 to receive it — rank 0 may be rendering a unit of its
  // own — instead of rendering the next unit, already queued here.
  constexpr int kSlots = 3;
  std::vector<float> bufs[kSlots];
  MPI_Request sends[kSlots] = {MPI_REQUEST_NULL, MPI_REQUEST_NULL, MPI_REQUEST_NULL};
  int slot = 0;
  // For the tests of the fault path: FACET_TEST_FAIL_UNIT=k makes this rank's k-th unit throw.
  const char* fail_env = std::getenv("FACET_TEST_FAIL_UNIT");
  const int fail_at = fail_env ? std::atoi(fail_env) : -1;
  int count = 0;
  for (;;) {
    UnitMsg m;
    MPI_Status status;
    MPI_Recv(&m, int(sizeof m), MPI_BYTE, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    if (status.MPI_TAG == kStop) break;
    try {
      if (++count == fail_at) throw std::runtime_error(fmt::format("unit {} failed (FACET_TEST_FAIL_UNIT={})", m.id, fail_at));
      MPI_Wait(&sends[slot], MPI_STATUS_IGNORE);  // the buffer's previous result is out
      std::vector<float>& buf = bufs[slot];
      render_into(renderer, m, buf);
      MPI_Isend(buf.data(), int(buf.size()), MPI_FLOAT, 0, kResult, MPI_COMM_WORLD, &sends[slot]);
      slot = (slot + 1) % kSlots;
    } catch (const std::exception& e) {
      const std::string what = e.what();
      MPI_Send(what.data(), int(what.size()), MPI_CHAR, 0, kError, MPI_COMM_WORLD);
    }
  }
  MPI_Waitall(kSlots, sends, MPI_STATUSES_IGNORE);
}

}  // namespace

MpiSession::MpiSession() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (!finalised) MPI_Finalize();
}

void MpiSession::abort(const std::string& message, int code) {
  std::fprintf(stderr, "%s\n", message.c_str());
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

std::string mpi_first_error(const MpiSession& mpi, const std::string& error) {
  const int mine = error.empty() ? mpi.size() : mpi.rank();
  int first = mpi.size();
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (first == mpi.size()) return "";
  if (first == 0) return mpi.rank() == 0 ? error : "-";
  if (mpi.rank() == first) {
    MPI_Send(error.data(), int(error.size()), MPI_CHAR, 0, kError, MPI_COMM_WORLD);
    return "-";
  }
  if (mpi.rank() != 0) return "-";
  MPI_Status status;
  MPI_Probe(first, kError, MPI_COMM_WORLD, &status);
  return fmt::format("rank {}: {}", first, receive_text(first, kError, status));
}

std::vector<std::string> mpi_gather_text(const MpiSession& mpi, const std::string& mine) {
  const int n = int(mine.size());
  std::vector<int> sizes(size_t(mpi.size()), 0), offsets(size_t(mpi.size()), 0);
  MPI_Gather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  size_t total = 0;
  for (size_t r = 0; r < sizes.size(); ++r) offsets[r] = int(total), total += size_t(sizes[r]);
  std::string all(mpi.rank() == 0 ? total : 0, '\0');
  MPI_Gatherv(mine.data(), n, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  std::vector<std::string> out;
  if (mpi.rank() == 0)
    for (size_t r = 0; r < sizes.size(); ++r) out.push_back(all.substr(size_t(offsets[r]), size_t(sizes[r])));
  return out;
}

void render_passes_mpi(const MpiSession& mpi, const Renderer& renderer, Film& film, RenderStats* stats,
                       const std::function<void(const Film&)>& after_pass, const DistributedOptions& opt) {
  if (mpi.rank() != 0) {
    worker(renderer);
    return;
  }
  const auto t0 = Clock::now();
  const RenderSettings& st = renderer.settings();
  const int start = film.spp;
  OrderedMerge order(film, opt.band_rows, st.spp, renderer.pass_spp());
  const int bands = order.bands(), total_passes = order.total_passes();
  const bool aov = !film.aov.empty();
  const auto unit_of = [&](int id) {
    const RenderUnit u = order.unit(id);
    UnitMsg m;
    m.id = id;
    m.y0 = u.y0, m.y1 = u.y1, m.s0 = u.s0, m.s1 = u.s1;
    m.aov = aov;
    return m;
  };
  int limit = total_passes, next_pass = 0, next_band = 0;
  const auto issue = [&](UnitMsg* m) {
    if (next_pass >= limit) return false;
    *m = unit_of(next_pass * bands + next_band);
    if (++next_band == bands) next_band = 0, ++next_pass;
    return true;
  };
  const auto stop_issuing = [&] { limit = std::min(limit, next_band == 0 ? next_pass : next_pass + 1); };

  int64_t rays = 0;
  bool time_limited = false;
  std::string failure;
  const auto cancelled = [&] { return st.cancel && st.cancel->load(std::memory_order_relaxed); };
  const auto merge = [&](const std::vector<float>& buf) {
    int64_t id64 = 0, r = 0;
    std::memcpy(&id64, buf.data(), 8);
    std::memcpy(&r, buf.data() + 2, 8);
    rays += r;
    const int id = int(id64);
    const RenderUnit u = order.unit(id);
    const size_t px = size_t(u.y1 - u.y0) * size_t(st.width);
    // Passes complete in every band, in order: checkpoints, budget, cancel.
    for (int k = order.add(id, buf.data() + 4, aov ? buf.data() + 4 + 3 * px : nullptr); k > 0; --k) {
      if (after_pass) after_pass(film);
      if (cancelled()) stop_issuing();
      if (st.time_limit_s > 0 && film.spp < st.spp && since(t0) >= st.time_limit_s) {
        if (next_pass < limit) time_limited = true;
        stop_issuing();
      }
    }
  };

  // kQueued units to each rank at first, one for each result after: the next ones are always
  // queued there, however long rank 0 is busy with a unit of its own.
  const int ranks = mpi.size();
  std::vector<int> outstanding(size_t(ranks), 0);
  std::vector<Clock::time_point> heard(size_t(ranks), Clock::now());
  const auto send_to = [&](int rank) {
    UnitMsg m;
    if (!failure.empty() || !issue(&m)) return;
    MPI_Send(&m, int(sizeof m), MPI_BYTE, rank, kUnit, MPI_COMM_WORLD);
    ++outstanding[size_t(rank)];
  };
  constexpr int kQueued = 4;
  for (int k = 0; k < kQueued; ++k)
    for (int r = 1; r < ranks; ++r) send_to(r);
  std::vector<float> buf, own;
  for (;;) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (flag) {
      const int src = status.MPI_SOURCE;
      heard[size_t(src)] = Clock::now();
      --outstanding[size_t(src)];
      if (status.MPI_TAG == kError) {
        const std::string what = receive_text(src, kError, status);
        if (failure.empty()) failure = fmt::format("rank {}: {}", src, what);
        limit = 0;
        continue;
      }
      int n = 0;
      MPI_Get_count(&status, MPI_FLOAT, &n);
      buf.resize(size_t(std::max(n, 0)));
      MPI_Recv(buf.data(), n, MPI_FLOAT, src, kResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (failure.empty()) {
        int64_t id64 = 0;
        std::memcpy(&id64, buf.data(), 8);
        const RenderUnit u = order.unit(int(id64));
        if (st.progress) *st.progress += int64_t(u.y1 - u.y0) * st.width * (u.s1 - u.s0);
        merge(buf);
      }
      send_to(src);
      continue;
    }
    UnitMsg m;
    if (failure.empty() && issue(&m)) {  // rank 0's own share, between messages
      try {
        render_into(renderer, m, own);
      } catch (const std::exception& e) {
        failure = fmt::format("rank 0: {}", e.what());
        limit = 0;
        continue;
      }
      merge(own);
      continue;
    }
    if (std::all_of(outstanding.begin() + 1, outstanding.end(), [](int o) { return o == 0; })) break;
    for (int r = 1; r < ranks; ++r)
      if (outstanding[size_t(r)] > 0 && since(heard[size_t(r)]) > opt.unit_timeout_s)
        MpiSession::abort(fmt::format("facet: error: rank {} holds {} unit(s) and has sent nothing for {:g} s: stopping the job", r,
                                      outstanding[size_t(r)], opt.unit_timeout_s),
                          2);
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  for (int r = 1; r < ranks; ++r) MPI_Send(nullptr, 0, MPI_BYTE, r, kStop, MPI_COMM_WORLD);
  if (!failure.empty()) throw InputError(failure);
  if (stats) {
    const size_t pixels = size_t(st.width) * size_t(st.height);
    stats->seconds = since(t0);
    stats->spp = film.spp;
    stats->camera_samples = int64_t(pixels) * (film.spp - start);  // start: the film's spp on entry
    stats->rays = rays;
    stats->cancelled = film.spp < st.spp && !time_limited;
    stats->time_limited = time_limited;
    stats->passes = order.complete();
  }
}

#endif

}  // namespace facet
