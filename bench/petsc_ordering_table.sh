#!/usr/bin/env bash
# MUMPS's orderings on the planar ASAP of bench_petsc (about 250k triangles, or $1), beta 0 and
# 0.4, P = 1 and 2: factorisation time and peak memory per rank for each ordering=... of the
# petsc backend (docs/scaling.md). Build first: cmake --build build --target sqe_bench_petsc
set -euo pipefail
bench=${BENCH:-build/bench/sqe_bench_petsc}
triangles=${1:-250000}
orderings=${ORDERINGS:-amf amd qamd pord}
mpirun=(mpirun --oversubscribe)
[ "$(id -u)" -eq 0 ] && mpirun+=(--allow-run-as-root)
echo "| solver | P | beta | triangles | unknowns | set-up s | analysis s | factorisation s | solve s | Krylov its | vs cholmod | peak RSS MB per rank |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
for beta in 0 0.4; do
  for ordering in $orderings; do
    echo "<!-- $(uptime) -->"
    "$bench" "petsc:ordering=$ordering" "$beta" "$triangles"
    "${mpirun[@]}" -np 2 "$bench" "petsc:ordering=$ordering" "$beta" "$triangles"
  done
done
