#pragma once
// The "petsc" solver (sqe::backend_petsc, built when PETSc is found): PETSc's Krylov methods with
// algebraic multigrid, or its parallel direct Cholesky (MUMPS), on every process of
// MPI_COMM_WORLD. Under `mpirun -np P` each process passes the same global matrix; the solver
// keeps the rows it owns (a contiguous block, PETSc's split) in a distributed AIJ matrix, every
// process takes part in the factorisation and the solves, and every process gets the whole
// solution back. Without mpirun it runs on one process. Config keys:
//   direct=mumps|petsc     Cholesky by MUMPS (parallel) or PETSc's own (one process only);
//                          the default when no key is given (mumps when this PETSc has it)
//   ordering=amf|amd|qamd|pord|scotch|metis|auto|ptscotch|parmetis
//                          MUMPS's fill-reducing ordering (default amf; ptscotch and parmetis:
//                          its parallel analysis); one its MUMPS lacks fails, naming it
//   ksp=cg                 conjugate gradients instead (pc=gamg when pc is not given)
//   pc=gamg|hypre|jacobi|none  its preconditioner (hypre: BoomerAMG, when this PETSc has it)
//   rtol=R                 the Krylov relative residual |A x - b| / |b| (default: tolerance)
//   block=auto|1|2|3       unknowns per node, the matrix's block size (AMG aggregates nodes);
//                          auto: 2 or 3 when the pattern is made of such blocks, else 1
// The environment variable PETSC_OPTIONS is read after these (e.g. "-ksp_monitor").
#include <memory>
#include <string>
#include <vector>

#include "sqe/element_partitioner.h"
#include "sqe/linear_solver.h"

namespace sqe {

/// The keys of the petsc solver's config: direct, ordering, ksp, pc, rtol, block.
const std::vector<std::string>& petsc_option_keys();

/// A petsc solver for `options` (SolverOptions::backend holds the keys above). Starts PETSc (and
/// MPI) on first use. Throws InvalidArgument naming the key for an unknown value, a package this
/// PETSc lacks, or direct together with ksp or pc.
std::unique_ptr<LinearSolver> make_petsc_solver(const SolverOptions& options);

/// This process's rank and the size of MPI_COMM_WORLD; initialises PETSc (MPI too when it is not
/// initialised yet) the first time, and finalises it at exit. Throws Error when PETSc cannot start.
SolverProcesses petsc_processes();

/// PETSc's MatPartitioning of a mesh's elements over MPI_COMM_WORLD (ParMETIS where this PETSc
/// has it, else PT-Scotch), computed on rank 0 and broadcast; an empty `partition` when this PETSc
/// has neither (the program then splits the elements in contiguous blocks).
ElementPartitioner petsc_element_partitioner();

/// The external packages this PETSc was built with, of those the backend can use or the docs
/// mention: e.g. {"hypre", "mumps", "ptscotch", "superlu_dist"}.
std::vector<std::string> petsc_packages();

}  // namespace sqe
