// patchlight — the command line: the processes of one `mpirun -np N patchlight ...` job, as far
// as the commands need them.
//
// A session is an MPI job only when the program was built with MPI (PATCHLIGHT_WITH_MPI) and an
// MPI launcher started it (mpirun/mpiexec or srun set OMPI_COMM_WORLD_SIZE, PMI_SIZE or
// PMIX_RANK); otherwise it is one rank, every collective returns its own input, and MPI is never
// loaded or initialized, so a plain run is exactly what it was without MPI and callers need no
// #ifdefs. MPI itself is in a module loaded only then (samples/mpi_module.h; mpi.h is included
// only by samples/mpi/mpi_module_impl.cpp); samples/mpi_session_none.cpp implements this header
// for builds without MPI.
//
// Threads: MPI runs at MPI_THREAD_SERIALIZED. Collectives are called by one thread of every
// rank, in the same order on all ranks; SharedWork::Next may be called by any number of threads
// at once (it serializes its own messages).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace patchlight {

/// How the items of a shared job go to the ranks.
enum class WorkAssignment {
  /// Item k to rank k mod N: no messages while working; balanced when cost varies smoothly
  /// over many items per rank.
  Interleaved,
  /// Rank 0 hands out the next item to whichever rank asks (one round trip per item): balanced
  /// whatever the cost map, in the order the items are numbered.
  Dynamic,
};

/// "interleaved" or "dynamic"; nullopt for anything else.
inline std::optional<WorkAssignment> ParseWorkAssignment(std::string_view name) {
  if (name == "interleaved") return WorkAssignment::Interleaved;
  if (name == "dynamic") return WorkAssignment::Dynamic;
  return std::nullopt;
}

/// The CPUs this process may run on (sched_getaffinity: what mpirun's binding, taskset or a
/// batch system's cgroup left it), at least 1; the thread pool of a rank is sized by it.
int AllowedCores();

class MpiSession {
 public:
  /// Starts MPI when launched by an MPI launcher in a build with MPI (see above). A launched
  /// process that cannot load the MPI module says why and exits with status 1, before any
  /// output is written: sharing no work, each rank would do the whole job.
  MpiSession();
  ~MpiSession();  ///< MPI_Finalize, if MPI was started
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int Rank() const { return rank_; }
  int Size() const { return size_; }
  /// Seconds MPI's start-up took in this process (0 without MPI).
  double StartSeconds() const { return startSeconds_; }

  // Collectives: every rank calls them, from one thread, in the same order.
  /// True when `ok` is true on every rank.
  bool AllTrue(bool ok);
  double AllMin(double value);
  double AllMax(double value);
  /// Rank 0 receives every rank's bytes, indexed by rank (its own at 0); the others get an
  /// empty list. Any size (sent in pieces below MPI's int count limit).
  std::vector<std::string> GatherToRoot(const std::string& mine);

 private:
  friend class SharedWork;
  int rank_ = 0;
  int size_ = 1;
  double startSeconds_ = 0.0;
  const class MpiModule* mpi_ = nullptr;  ///< non-null once MPI is started
};

/// The items 0..count−1 of one job shared by the session's ranks: every item goes to exactly
/// one rank, which computes it. Constructing it and Finish are collectives; between them, the
/// thread that constructed it calls no other collective.
class SharedWork {
 public:
  SharedWork(MpiSession& session, WorkAssignment assignment);
  ~SharedWork();  ///< Finish, if not called
  SharedWork(const SharedWork&) = delete;
  SharedWork& operator=(const SharedWork&) = delete;

  /// This rank's next item of 0..count−1, or −1 when there is none left (and from then on).
  /// `count` is the same in every call on every rank (a tile count known only once the render
  /// has set up, so it is given here). Thread-safe.
  int Next(int count);
  /// Collective: call once this rank asks for no more items; when it returns on rank 0, every
  /// rank has stopped asking.
  void Finish();
  /// Items this rank took.
  int Taken() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace patchlight
