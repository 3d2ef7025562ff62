// facet/render/distributed.h — one render over many processes with Open MPI (`mpirun -n N facet
// render …`), bit-identical to the one-process render for every N and thread count.
//
// Every rank loads the scene and builds its Renderer. Rank 0 hands out units — a band of rows ×
// one pass (render/integrator.h) — dynamically: two to each rank at first, then one for each
// result it gets back, so a slow rank is given less and never holds the others; it renders units
// itself between messages. Results are merged into the Film in a fixed order — each band's passes
// in pass order, a result that arrives early held until its turn — so the sums, and the image,
// do not depend on which rank rendered what or when. Rank 0 alone keeps the film, makes the
// checkpoints, reports progress and writes the outputs. Cancel (SIGINT, SIGTERM) and the time
// budget are rank 0's: it stops handing out passes, finishes those begun, and stops the ranks.
//
// Faults: a unit that fails on a rank (an exception) is reported to rank 0, which prints one line
// naming the rank and the cause, stops every rank and throws it (exit 2); a rank that sends
// nothing for `unit_timeout_s` while holding units is named as overdue and the job is aborted
// (MPI_Abort, exit 2); a rank that dies is reported by mpirun, which ends the job. No output is
// written before the end, so none is left half-made.
//
//   launched_by_mpi()      whether this process is one of several started by mpirun / srun
//                          (Open MPI's, PMIx's or PMI's environment), without calling MPI
//   MpiSession             MPI_Init_thread (funneled) … MPI_Finalize; rank(), size()
//   render_passes_mpi(…)   render_passes over every rank (collective: every rank calls it)
#pragma once

#include <functional>
#include <map>
#include <vector>
#include <string>

#include "facet/render/integrator.h"

namespace facet {

bool launched_by_mpi();
// This process's rank as the launcher's environment says (0 when not launched by one): for what
// must be said once before MPI is started (an argument error is every rank's).
int launched_rank();
bool built_with_mpi();

class MpiSession {
 public:
  MpiSession();  // throws std::runtime_error where facet was built without MPI
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // Ends every rank now (MPI_Abort) with `code`, after `message` on this rank's stderr.
  [[noreturn]] static void abort(const std::string& message, int code);

 private:
  int rank_ = 0, size_ = 1;
};

// Collective, at a step every rank takes (loading the scene, the set-up): each passes its error
// ("" for none). Returns "" when no rank has one; otherwise, on rank 0, the lowest failing rank's
// message ("rank R: …", rank 0's own as it is), so that rank 0 prints one line for the job, and
// on the other ranks "-" (they end quietly, with status 0: MpiQuietExit, kMpiQuietStatus).
std::string mpi_first_error(const MpiSession& mpi, const std::string& error);

// Collective: every rank's text, in rank order, on rank 0 (the others get an empty list).
std::vector<std::string> mpi_gather_text(const MpiSession& mpi, const std::string& mine);

// The status of a rank other than 0 that ends quietly while rank 0 reports the job's error: 0, so
// that rank 0's status is the job's. A non-zero one would make mpirun tear the job down as soon as
// that rank exits — before rank 0 has printed its line, when rank 0 is the slower (seen under ASan).
inline constexpr int kMpiQuietStatus = 0;

// Thrown on ranks other than 0 to end without a message when rank 0 reports the job's error.
struct MpiQuietExit {
  int code = kMpiQuietStatus;
};

// The merge rank 0 does, apart from MPI (and tested on its own): units numbered id = pass · bands
// + band over passes of `pass_spp` from the film's spp on; results added to the film in a fixed
// order — each band's passes in pass order, a result that arrives early held until its turn — so
// the film does not depend on the order results arrive in. `add` returns how many passes it
// completed in every band (the film's spp and passes then count them).
class OrderedMerge {
 public:
  OrderedMerge(Film& film, int band_rows, int spp, int pass_spp);
  int bands() const { return bands_; }
  int total_passes() const { return total_passes_; }
  RenderUnit unit(int id) const;
  // `beauty` and `aov` (null without AOVs) as Renderer::render writes them for unit(id).
  int add(int id, const float* beauty, const float* aov);
  int complete() const { return complete_; }  // passes done in every band

 private:
  void add_now(int id, const float* beauty, const float* aov);
  Film& film_;
  int band_rows_, bands_, spp_, pass_spp_, start_, total_passes_, complete_ = 0;
  std::vector<int> merged_;                       // passes added, per band
  std::map<int, std::vector<float>> early_;       // id → beauty then aov, ahead of its turn
};

struct DistributedOptions {
  int band_rows = 16;            // rows per unit
  double unit_timeout_s = 600;   // a rank holding units that sends nothing for this long is overdue
};

void render_passes_mpi(const MpiSession& mpi, const Renderer& renderer, Film& film, RenderStats* stats,
                       const std::function<void(const Film&)>& after_pass, const DistributedOptions& options = {});

}  // namespace facet
