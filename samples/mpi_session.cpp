// MpiSession and SharedWork over MPI (Open MPI or MPICH; the only file that includes mpi.h).
#include "samples/mpi_session.h"

#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <cstdlib>
#include <mutex>
#include <thread>

namespace patchlight {
namespace {

// Launchers announce themselves: Open MPI's mpirun, MPICH's hydra (and Intel MPI), PMIx
// (srun --mpi=pmix, prrte). A program started otherwise stays one process without MPI.
bool LaunchedByMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(name)) return true;
  return false;
}

// The largest piece GatherToRoot sends at once: MPI counts are int.
constexpr int64_t kMaxPiece = int64_t(1) << 30;

constexpr int kTagBytes = 1;
constexpr int kTagAsk = 2;
constexpr int kTagDone = 3;
constexpr int kTagItem = 4;

}  // namespace

MpiSession::MpiSession() {
  if (!LaunchedByMpi()) return;
  const auto t0 = std::chrono::steady_clock::now();
  int provided = 0;
  // SERIALIZED: SharedWork's dispatcher thread (rank 0) and the render's worker threads
  // (other ranks) call MPI, never two at once in one process.
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
  started_ = true;
  if (provided < MPI_THREAD_SERIALIZED) {
    // Without it only the main thread may call MPI; the job cannot share work safely.
    std::fprintf(stderr, "patchlight: MPI provides no MPI_THREAD_SERIALIZED support\n");
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  startSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

MpiSession::~MpiSession() {
  if (started_) MPI_Finalize();
}

bool MpiSession::AllTrue(bool ok) {
  if (!started_) return ok;
  int in = ok ? 1 : 0, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return out == 1;
}

double MpiSession::AllMin(double value) {
  if (!started_) return value;
  double out = value;
  MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  return out;
}

double MpiSession::AllMax(double value) {
  if (!started_) return value;
  double out = value;
  MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return out;
}

std::vector<std::string> MpiSession::GatherToRoot(const std::string& mine) {
  if (!started_ || size_ == 1) return {mine};
  if (rank_ != 0) {
    const int64_t size = int64_t(mine.size());
    MPI_Send(&size, 1, MPI_INT64_T, 0, kTagBytes, MPI_COMM_WORLD);
    for (int64_t at = 0; at < size; at += kMaxPiece)
      MPI_Send(mine.data() + at, int(std::min(kMaxPiece, size - at)), MPI_BYTE, 0, kTagBytes,
               MPI_COMM_WORLD);
    return {};
  }
  std::vector<std::string> all(static_cast<size_t>(size_));
  all[0] = mine;
  for (int r = 1; r < size_; ++r) {
    int64_t size = 0;
    MPI_Recv(&size, 1, MPI_INT64_T, r, kTagBytes, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    all[r].resize(size_t(size));
    for (int64_t at = 0; at < size; at += kMaxPiece)
      MPI_Recv(all[r].data() + at, int(std::min(kMaxPiece, size - at)), MPI_BYTE, r, kTagBytes,
               MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  }
  return all;
}

// Dynamic assignment: rank 0 computes items too, taking them from the same counter its
// dispatcher thread hands out from. The dispatcher polls (MPI_Iprobe, then a 50 µs sleep when
// nothing is pending) rather than blocking in MPI_Recv: Open MPI's blocking receive busy-waits,
// which would take a core from rank 0's renderer for the whole frame, while the poll costs well
// under 1 % of a core and adds at most ~0.1 ms to a request, against milliseconds per tile. A
// rank 0 that only dispatched would idle a whole rank's cores instead.
struct SharedWork::Impl {
  MpiSession* session = nullptr;
  WorkAssignment assignment = WorkAssignment::Interleaved;
  MPI_Comm comm = MPI_COMM_NULL;  // a duplicate: its messages never meet any other's
  std::atomic<int> next{0};       // rank 0's counter (dynamic); this rank's (interleaved)
  std::atomic<int> taken{0};
  std::mutex askMutex;  // other ranks: one request in flight per process
  bool exhausted = false;
  std::thread dispatcher;
  bool finished = false;

  int TakeShared(int count) {
    const int item = next.fetch_add(1);
    return item < count ? item : -1;
  }

  void Dispatch() {
    int done = 0;
    while (done < session->Size() - 1) {
      int pending = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, comm, &pending, &status);
      if (!pending) {
        std::this_thread::sleep_for(std::chrono::microseconds(50));
        continue;
      }
      int count = 0;  // an ask carries the item count
      MPI_Recv(&count, 1, MPI_INT, status.MPI_SOURCE, status.MPI_TAG, comm, MPI_STATUS_IGNORE);
      if (status.MPI_TAG == kTagDone) {
        ++done;
        continue;
      }
      const int item = TakeShared(count);
      MPI_Send(&item, 1, MPI_INT, status.MPI_SOURCE, kTagItem, comm);
    }
  }
};

SharedWork::SharedWork(MpiSession& session, WorkAssignment assignment)
    : impl_(std::make_unique<Impl>()) {
  impl_->session = &session;
  impl_->assignment = assignment;
  if (!session.started_ || session.Size() == 1) return;
  MPI_Comm_dup(MPI_COMM_WORLD, &impl_->comm);
  if (assignment == WorkAssignment::Dynamic && session.Rank() == 0)
    impl_->dispatcher = std::thread([this] { impl_->Dispatch(); });
}

SharedWork::~SharedWork() {
  Finish();
}

int SharedWork::Next(int count) {
  Impl& w = *impl_;
  const int size = w.session->Size(), rank = w.session->Rank();
  int item = -1;
  if (w.comm == MPI_COMM_NULL) {
    item = w.TakeShared(count);
  } else if (w.assignment == WorkAssignment::Interleaved) {
    const int64_t k = int64_t(w.next.fetch_add(1)) * size + rank;
    item = k < count ? int(k) : -1;
  } else if (rank == 0) {
    item = w.TakeShared(count);
  } else {
    std::lock_guard<std::mutex> lock(w.askMutex);
    if (w.exhausted) return -1;
    MPI_Send(&count, 1, MPI_INT, 0, kTagAsk, w.comm);
    MPI_Recv(&item, 1, MPI_INT, 0, kTagItem, w.comm, MPI_STATUS_IGNORE);
    if (item < 0) w.exhausted = true;
  }
  if (item >= 0) ++w.taken;
  return item;
}

void SharedWork::Finish() {
  Impl& w = *impl_;
  if (w.finished) return;
  w.finished = true;
  if (w.comm == MPI_COMM_NULL) return;
  if (w.assignment == WorkAssignment::Dynamic) {
    if (w.session->Rank() == 0) {
      w.dispatcher.join();
    } else {
      const int done = 0;
      MPI_Send(&done, 1, MPI_INT, 0, kTagDone, w.comm);
    }
  }
  MPI_Comm_free(&w.comm);
}

int SharedWork::Taken() const {
  return impl_->taken.load();
}

}  // namespace patchlight
