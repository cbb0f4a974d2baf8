// patchlight_mpi.so: MPI_COMM_WORLD's collectives and the shared work of samples/mpi_module.h
// over MPI (Open MPI or MPICH; the only file that includes mpi.h). The program loads it only
// when an MPI launcher started the process.
#include "samples/mpi_module.h"
#include "surfaces/module_entry.h"

#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>

namespace patchlight {
namespace {

// The largest piece GatherToRoot sends at once: MPI counts are int.
constexpr int64_t kMaxPiece = int64_t(1) << 30;

constexpr int kTagBytes = 1;
constexpr int kTagAsk = 2;
constexpr int kTagDone = 3;
constexpr int kTagItem = 4;

int Rank() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

int Size() {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

// Dynamic assignment: rank 0 computes items too, taking them from the same counter its
// dispatcher thread hands out from. The dispatcher polls (MPI_Iprobe, then a 50 µs sleep when
// nothing is pending) rather than blocking in MPI_Recv: Open MPI's blocking receive busy-waits,
// which would take a core from rank 0's renderer for the whole frame, while the poll costs well
// under 1 % of a core and adds at most ~0.1 ms to a request, against milliseconds per tile. A
// rank 0 that only dispatched would idle a whole rank's cores instead.
class Work final : public MpiWork {
 public:
  explicit Work(WorkAssignment assignment) : assignment_(assignment), rank_(Rank()), size_(Size()) {
    MPI_Comm_dup(MPI_COMM_WORLD, &comm_);
    if (assignment_ == WorkAssignment::Dynamic && rank_ == 0)
      dispatcher_ = std::thread([this] { Dispatch(); });
  }
  ~Work() override { Finish(); }

  int Next(int count) override {
    int item = -1;
    if (assignment_ == WorkAssignment::Interleaved) {
      const int64_t k = int64_t(next_.fetch_add(1)) * size_ + rank_;
      item = k < count ? int(k) : -1;
    } else if (rank_ == 0) {
      item = TakeShared(count);
    } else {
      std::lock_guard<std::mutex> lock(askMutex_);
      if (exhausted_) return -1;
      MPI_Send(&count, 1, MPI_INT, 0, kTagAsk, comm_);
      MPI_Recv(&item, 1, MPI_INT, 0, kTagItem, comm_, MPI_STATUS_IGNORE);
      if (item < 0) exhausted_ = true;
    }
    if (item >= 0) ++taken_;
    return item;
  }

  void Finish() override {
    if (finished_) return;
    finished_ = true;
    if (assignment_ == WorkAssignment::Dynamic) {
      if (rank_ == 0) {
        dispatcher_.join();
      } else {
        const int done = 0;
        MPI_Send(&done, 1, MPI_INT, 0, kTagDone, comm_);
      }
    }
    MPI_Comm_free(&comm_);
  }

  int Taken() const override { return taken_.load(); }

 private:
  int TakeShared(int count) {
    const int item = next_.fetch_add(1);
    return item < count ? item : -1;
  }

  void Dispatch() {
    int done = 0;
    while (done < size_ - 1) {
      int pending = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, comm_, &pending, &status);
      if (!pending) {
        std::this_thread::sleep_for(std::chrono::microseconds(50));
        continue;
      }
      int count = 0;  // an ask carries the item count
      MPI_Recv(&count, 1, MPI_INT, status.MPI_SOURCE, status.MPI_TAG, comm_, MPI_STATUS_IGNORE);
      if (status.MPI_TAG == kTagDone) {
        ++done;
        continue;
      }
      const int item = TakeShared(count);
      MPI_Send(&item, 1, MPI_INT, status.MPI_SOURCE, kTagItem, comm_);
    }
  }

  const WorkAssignment assignment_;
  const int rank_, size_;
  MPI_Comm comm_ = MPI_COMM_NULL;  // a duplicate: its messages never meet any other's
  std::atomic<int> next_{0};       // rank 0's counter (dynamic); this rank's (interleaved)
  std::atomic<int> taken_{0};
  std::mutex askMutex_;  // other ranks: one request in flight per process
  bool exhausted_ = false;
  std::thread dispatcher_;
  bool finished_ = false;
};

class Module final : public MpiModule {
 public:
  void Start(int* rank, int* size) const override {
    int provided = 0;
    // SERIALIZED: SharedWork's dispatcher thread (rank 0) and the render's worker threads
    // (other ranks) call MPI, never two at once in one process.
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
    if (provided < MPI_THREAD_SERIALIZED) {
      // Without it only the main thread may call MPI; the job cannot share work safely.
      std::fprintf(stderr, "patchlight: MPI provides no MPI_THREAD_SERIALIZED support\n");
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
    *rank = Rank();
    *size = Size();
  }

  void Stop() const override { MPI_Finalize(); }

  bool AllTrue(bool ok) const override {
    int in = ok ? 1 : 0, out = 0;
    MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    return out == 1;
  }

  double AllMin(double value) const override { return Reduce(value, MPI_MIN); }
  double AllMax(double value) const override { return Reduce(value, MPI_MAX); }

  std::vector<std::string> GatherToRoot(const std::string& mine) const override {
    const int rank = Rank(), size = Size();
    if (rank != 0) {
      const int64_t bytes = int64_t(mine.size());
      MPI_Send(&bytes, 1, MPI_INT64_T, 0, kTagBytes, MPI_COMM_WORLD);
      for (int64_t at = 0; at < bytes; at += kMaxPiece)
        MPI_Send(mine.data() + at, int(std::min(kMaxPiece, bytes - at)), MPI_BYTE, 0, kTagBytes,
                 MPI_COMM_WORLD);
      return {};
    }
    std::vector<std::string> all(static_cast<size_t>(size));
    all[0] = mine;
    for (int r = 1; r < size; ++r) {
      int64_t bytes = 0;
      MPI_Recv(&bytes, 1, MPI_INT64_T, r, kTagBytes, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      all[r].resize(size_t(bytes));
      for (int64_t at = 0; at < bytes; at += kMaxPiece)
        MPI_Recv(all[r].data() + at, int(std::min(kMaxPiece, bytes - at)), MPI_BYTE, r, kTagBytes,
                 MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
    return all;
  }

  std::unique_ptr<MpiWork> StartWork(WorkAssignment assignment) const override {
    return std::make_unique<Work>(assignment);
  }

 private:
  static double Reduce(double value, MPI_Op op) {
    double out = value;
    MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, op, MPI_COMM_WORLD);
    return out;
  }
};

}  // namespace
}  // namespace patchlight

// The module's one entry point (samples/mpi_module.h).
PATCHLIGHT_MODULE_ENTRY(patchlight_mpi_module, patchlight::kMpiModuleEntry, patchlight::MpiModule,
                        patchlight::Module, patchlight::kMpiModuleVersion)
