// MpiSession and SharedWork for a build without MPI: one rank, which takes every item.
#include "samples/mpi_session.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>

namespace patchlight {

// Started by mpirun all the same: say once (rank 0) that every process does the whole job.
MpiSession::MpiSession() {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
  if (size && std::atoi(size) > 1 && rank && std::atoi(rank) == 0)
    std::fprintf(stderr,
                 "patchlight: built without MPI (PATCHLIGHT_WITH_MPI off): each of the %s "
                 "processes does the whole job\n",
                 size);
}
MpiSession::~MpiSession() = default;

bool MpiSession::AllTrue(bool ok) {
  return ok;
}
double MpiSession::AllMin(double value) {
  return value;
}
double MpiSession::AllMax(double value) {
  return value;
}
std::vector<std::string> MpiSession::GatherToRoot(const std::string& mine) {
  return {mine};
}

struct SharedWork::Impl {
  std::atomic<int> next{0};
  std::atomic<int> taken{0};
};

SharedWork::SharedWork(MpiSession&, WorkAssignment) : impl_(std::make_unique<Impl>()) {}
SharedWork::~SharedWork() = default;

int SharedWork::Next(int count) {
  const int item = impl_->next.fetch_add(1);
  if (item >= count) return -1;
  ++impl_->taken;
  return item;
}
void SharedWork::Finish() {}
int SharedWork::Taken() const {
  return impl_->taken.load();
}

}  // namespace patchlight
