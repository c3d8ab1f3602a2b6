#pragma once
// The petsc solver's config keys read into one choice (private to the backend).
#include <string>
#include <vector>

#include "sqe/linear_solver.h"

namespace sqe {

/// What a petsc solver does: a direct factorisation (`direct` not empty) or a Krylov method `ksp`
/// with preconditioner `pc` to relative residual `rtol` in at most `max_iterations`.
struct PetscChoice {
  std::string direct;  // "mumps", "petsc" or "" (Krylov)
  /// MUMPS's fill-reducing ordering (direct=mumps): a name of mumps_orderings().
  std::string ordering;
  std::string ksp, pc;
  /// Unknowns per mesh node for the matrix's block size (AMG aggregates nodes, not unknowns):
  /// 0 = found from the pattern (block_size_of_pattern), else 1, 2 or 3.
  int block = 0;
  double rtol = 1e-10;
  int max_iterations = 10000;
  bool warm_start = true;
};

/// How MUMPS orders with one of the `ordering` names: ICNTL(7) for a sequential analysis, or
/// ICNTL(28) = 2 (parallel analysis) with ICNTL(29) = `parallel_tool`.
struct MumpsOrdering {
  std::string name;
  int icntl7 = 7;         // 0 amd, 2 amf, 3 scotch, 4 pord, 5 metis, 6 qamd, 7 MUMPS's choice
  int parallel_tool = 0;  // 0: sequential analysis; 1 PT-Scotch, 2 ParMETIS
};

/// The orderings the ordering key names, the default (amf) first. Which of them the MUMPS PETSc
/// links has is known only when MUMPS orders: the solver checks INFOG(7) after the analysis.
const std::vector<MumpsOrdering>& mumps_orderings();

/// The entry of mumps_orderings() named `name` (one of them).
const MumpsOrdering& mumps_ordering(const std::string& name);

/// The choice of `options` (see petsc_solver.h for the keys and defaults). Throws InvalidArgument
/// naming the key for an unknown value, a package this PETSc lacks, or direct with ksp or pc.
PetscChoice petsc_choice(const SolverOptions& options);

}  // namespace sqe
