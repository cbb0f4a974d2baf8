// patchlight — the command line: the MPI module. Open MPI's libraries cost every process that
// links them 2.5–3.5 ms at start-up (docs/performance.md), and almost no process is an MPI rank,
// so the program links none of them: the MPI code lives in patchlight_mpi.so
// (samples/mpi/mpi_module_impl.cpp, the only file that includes mpi.h), which MpiSession loads
// with dlopen only when an MPI launcher started the process (samples/mpi_session.h).
//
// The module exports one C function, kMpiModuleEntry, which stores the kMpiModuleVersion it was
// built with and returns its MpiModule (owned by the module, alive until the process ends); the
// loader refuses another version. It is looked for as the other modules are
// (surfaces/dynamic_module.h): kMpiModuleEnv, next to the program, <prefix>/<libdir>/patchlight.
#pragma once

#include "samples/mpi_session.h"

#include <memory>
#include <string>
#include <vector>

namespace patchlight {

/// Bumped whenever MpiModule, MpiWork or the types they pass change.
inline constexpr int kMpiModuleVersion = 1;
inline constexpr const char* kMpiModuleFile = "patchlight_mpi.so";
/// extern "C" MpiModule* patchlight_mpi_module(int* version).
inline constexpr const char* kMpiModuleEntry = "patchlight_mpi_module";
inline constexpr const char* kMpiModuleEnv = "PATCHLIGHT_MPI_MODULE";

/// One shared job's items on this rank (SharedWork's contract, for two ranks or more).
class MpiWork {
 public:
  virtual ~MpiWork() = default;
  virtual int Next(int count) = 0;
  virtual void Finish() = 0;
  virtual int Taken() const = 0;
};

/// MPI_COMM_WORLD's collectives, as MpiSession offers them.
class MpiModule {
 public:
  /// MPI_Init_thread at MPI_THREAD_SERIALIZED (without it, a message and MPI_Abort); this
  /// process's rank and the job's size.
  virtual void Start(int* rank, int* size) const = 0;
  virtual void Stop() const = 0;  ///< MPI_Finalize
  virtual bool AllTrue(bool ok) const = 0;
  virtual double AllMin(double value) const = 0;
  virtual double AllMax(double value) const = 0;
  virtual std::vector<std::string> GatherToRoot(const std::string& mine) const = 0;
  /// Collective: the items of one job shared by the ranks.
  virtual std::unique_ptr<MpiWork> StartWork(WorkAssignment assignment) const = 0;

 protected:
  ~MpiModule() = default;  // owned by the module: never deleted through this interface
};

/// The module, loaded on the first call; null with a one-line *error naming what is missing.
const MpiModule* LoadMpiModule(std::string* error);

}  // namespace patchlight
