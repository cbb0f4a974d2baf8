// MpiSession and SharedWork in a build with MPI: one rank unless an MPI launcher started the
// process, and then MPI through the module (samples/mpi_module.h), loaded only in that case.
#include "samples/mpi_session.h"

#include "samples/mpi_module.h"
#include "surfaces/dynamic_module.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace patchlight {
namespace {

// Launchers announce themselves: Open MPI's mpirun, MPICH's hydra (and Intel MPI), PMIx
// (srun --mpi=pmix, prrte). A program started otherwise stays one process without MPI.
const char* MpiLauncherVariable() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(name)) return name;
  return nullptr;
}

}  // namespace

const MpiModule* LoadMpiModule(std::string* error) {
  static const detail::DynamicModuleSpec spec = detail::DynamicModuleSpecFor<MpiModule>(
      kMpiModuleFile, kMpiModuleEntry, kMpiModuleEnv, kMpiModuleVersion,
      std::string("patchlight's MPI module ") + kMpiModuleFile);
  static detail::DynamicModuleState state;
  return static_cast<const MpiModule*>(LoadDynamicModule(spec, &state, error));
}

MpiSession::MpiSession() {
  const char* launcher = MpiLauncherVariable();
  if (!launcher) return;
  const auto t0 = std::chrono::steady_clock::now();
  std::string error;
  const MpiModule* mpi = LoadMpiModule(&error);
  if (!mpi) {
    std::fprintf(stderr, "patchlight: started by an MPI launcher (%s is set), but %s\n", launcher,
                 error.c_str());
    std::exit(1);
  }
  mpi->Start(&rank_, &size_);
  mpi_ = mpi;
  startSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

MpiSession::~MpiSession() {
  if (mpi_) mpi_->Stop();
}

bool MpiSession::AllTrue(bool ok) {
  return mpi_ ? mpi_->AllTrue(ok) : ok;
}

double MpiSession::AllMin(double value) {
  return mpi_ ? mpi_->AllMin(value) : value;
}

double MpiSession::AllMax(double value) {
  return mpi_ ? mpi_->AllMax(value) : value;
}

std::vector<std::string> MpiSession::GatherToRoot(const std::string& mine) {
  if (!mpi_ || size_ == 1) return {mine};
  return mpi_->GatherToRoot(mine);
}

// One rank takes every item from its own counter; two or more share them through the module.
struct SharedWork::Impl {
  std::unique_ptr<MpiWork> shared;
  std::atomic<int> next{0};
  std::atomic<int> taken{0};
};

SharedWork::SharedWork(MpiSession& session, WorkAssignment assignment)
    : impl_(std::make_unique<Impl>()) {
  if (session.mpi_ && session.Size() > 1) impl_->shared = session.mpi_->StartWork(assignment);
}

SharedWork::~SharedWork() {
  Finish();
}

int SharedWork::Next(int count) {
  if (impl_->shared) return impl_->shared->Next(count);
  const int item = impl_->next.fetch_add(1);
  if (item >= count) return -1;
  ++impl_->taken;
  return item;
}

void SharedWork::Finish() {
  if (impl_->shared) impl_->shared->Finish();
}

int SharedWork::Taken() const {
  return impl_->shared ? impl_->shared->Taken() : impl_->taken.load();
}

}  // namespace patchlight
