#!/usr/bin/env bash
# The PETSc table of docs/scaling.md: planar ASAP at about 250k triangles (or $1), beta 0 and
# 0.4, cholmod on one process for reference, petsc (MUMPS, its default ordering), CG + GAMG and
# CG + BoomerAMG (block size found from the pattern) on P = 1 and 2 processes. The comparison
# with cholmod (--check, a second factorisation in the P = 1 process) is made up to 300k
# triangles. Build first: cmake --build build --target sqe_bench_petsc
set -euo pipefail
bench=${BENCH:-build/bench/sqe_bench_petsc}
triangles=${1:-250000}
solvers=${SOLVERS:-petsc petsc:ksp=cg,pc=gamg,rtol=1e-8 petsc:pc=hypre,rtol=1e-8}
check=()
[ "$triangles" -le 300000 ] && check=(--check)
mpirun=(mpirun --oversubscribe)
[ "$(id -u)" -eq 0 ] && mpirun+=(--allow-run-as-root)
echo "| solver | P | beta | triangles | unknowns | set-up s | analysis s | factorisation / AMG set-up s | solve s | Krylov its | vs cholmod | peak RSS MB per rank |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
for beta in 0 0.4; do
  echo "<!-- $(uptime) -->"
  "$bench" cholmod "$beta" "$triangles"
  for solver in $solvers; do
    echo "<!-- $(uptime) -->"
    "$bench" "$solver" "$beta" "$triangles" "${check[@]}"
    "${mpirun[@]}" -np 2 "$bench" "$solver" "$beta" "$triangles"
  done
done
