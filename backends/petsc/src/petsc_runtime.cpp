#include "petsc_runtime.h"

#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include "petsc_module.h"
#include "sqe/backends/petsc_solver.h"
#include "sqe/errors.h"

namespace sqe {
namespace {

SolverProcesses started_processes;

void finalize_petsc() { PetscFinalize(); }

/// ProcessSum over PETSC_COMM_WORLD: every process's values gathered, then added in rank order,
/// so that every process gets the same bits and a fixed P the same bits run to run.
void sum_over_world(double* values, std::size_t count) {
  PetscMPIInt size = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  if (size == 1 || count == 0) return;
  std::vector<double> all(count * static_cast<std::size_t>(size));
  if (MPI_Allgather(values, static_cast<int>(count), MPI_DOUBLE, all.data(), static_cast<int>(count), MPI_DOUBLE,
                    PETSC_COMM_WORLD) != MPI_SUCCESS)
    throw Error("petsc: MPI_Allgather of " + std::to_string(count) + " values failed");
  for (std::size_t i = 0; i < count; ++i) {
    double sum = all[i];
    for (PetscMPIInt r = 1; r < size; ++r) sum += all[static_cast<std::size_t>(r) * count + i];
    values[i] = sum;
  }
}

void start_petsc() {
  PetscBool initialized = PETSC_FALSE;
  petsc_check(PetscInitialized(&initialized), "PetscInitialized");
  // Scotch 7 partitions with several threads by default, and then differently run to run; on one
  // thread (unless the user asked otherwise) a fixed P gives the same partition every run.
  setenv("SCOTCH_PTHREAD_NUMBER", "1", 0);
  if (!initialized) {
    // Solves may come from any thread, one at a time (the solver's lock).
    PETSC_MPI_THREAD_REQUIRED = MPI_THREAD_SERIALIZED;
    // sqe handles its own signals; PETSC_OPTIONS from the environment is still read.
    static char program[] = "sqe", no_signals[] = "-no_signal_handler";
    static char* arguments[] = {program, no_signals, nullptr};
    int argc = 2;
    char** argv = arguments;
    if (PetscInitialize(&argc, &argv, nullptr, nullptr) != 0) throw Error("petsc: PetscInitialize failed");
    std::atexit(finalize_petsc);
  }
  // Errors come back as codes (turned into statuses and exceptions here), not printed tracebacks.
  petsc_check(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr), "PetscPushErrorHandler");
  PetscMPIInt rank = 0, size = 1;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  started_processes.rank = rank;
  started_processes.size = size;
  if (size > 1) started_processes.sum = sum_over_world;
}

}  // namespace

void petsc_check(PetscErrorCode code, const char* what) {
  if (code == 0) return;
  const char* text = nullptr;
  PetscErrorMessage(code, &text, nullptr);
  throw Error(std::string("petsc: ") + what + ": " + (text ? text : "error " + std::to_string(code)));
}

bool petsc_finalized() {
  PetscBool finalized = PETSC_FALSE;
  PetscFinalized(&finalized);
  return finalized;
}

void ensure_petsc_started() {
  static std::once_flag once;
  std::call_once(once, start_petsc);
}

SolverProcesses petsc_processes() {
  ensure_petsc_started();
  return started_processes;
}

const std::vector<std::string>& petsc_option_keys() { return petsc_config_keys(); }

std::vector<std::string> petsc_packages() {
  std::vector<std::string> packages;
#ifdef PETSC_HAVE_HYPRE
  packages.push_back("hypre");
#endif
#ifdef PETSC_HAVE_MUMPS
  packages.push_back("mumps");
#endif
#ifdef PETSC_HAVE_PARMETIS
  packages.push_back("parmetis");
#endif
#ifdef PETSC_HAVE_PTSCOTCH
  packages.push_back("ptscotch");
#endif
#ifdef PETSC_HAVE_SUPERLU_DIST
  packages.push_back("superlu_dist");
#endif
  return packages;
}

}  // namespace sqe
