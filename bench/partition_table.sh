#!/usr/bin/env bash
# The partitioned-assembly table of docs/scaling.md: `sqe deform` of a planar grid of about
# 250k triangles (354 x 354 cells, or $1 x $1) with --solver petsc on P = 1 and 2 processes,
# ASAP and ARAP (4 iterations) at beta 0, rounds interleaved (A B A B): the peak resident memory
# of every rank (GNU time), the report's stage seconds (rank 0's: assembly = E and the local
# steps' targets, factorization = E^T W_n E, elimination, factorisation; solve) and, under P = 2,
# its "partition" (per rank: elements owned, ghosts, nonzeros of its share, seconds of its E rows). SQE: the program (default build/cli/sqe); BEFORE: another build's program to
# compare with (optional). ROUNDS: rounds (default 2).
set -euo pipefail
sqe=${SQE:-build/cli/sqe}
before=${BEFORE:-}
cells=${1:-354}
rounds=${ROUNDS:-2}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
python3 - "$cells" "$dir" <<'PY'
import sys
n, d = int(sys.argv[1]), sys.argv[2]
with open(d + "/grid.obj", "w") as f:
    for j in range(n + 1):
        for i in range(n + 1):
            f.write(f"v {i / n} {j / n} 0\n")
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i + 1
            f.write(f"f {a} {a + 1} {a + n + 2}\nf {a} {a + n + 2} {a + n + 1}\n")
with open(d + "/handles.txt", "w") as f:
    top = n * (n + 1)
    f.write(f"0 0 0\n{n} 1 0\n{top} -0.2 1.1\n{top + n} 1.3 0.8\n")
PY
mpirun=(mpirun --oversubscribe)
[ "$(id -u)" -eq 0 ] && mpirun+=(--allow-run-as-root)
run() {  # label program P energy
  local label=$1 program=$2 P=$3 energy=$4 extra=""
  [ "$energy" = arap ] && extra="--iterations 4"
  local start=$SECONDS
  "${mpirun[@]}" -np "$P" /usr/bin/time -f "rss_kb %M" "$program" deform "$dir/grid.obj" --handles "$dir/handles.txt" \
    --energy "$energy" $extra --beta 0 --solver petsc --threads 1 --out "$dir/out.obj" --report "$dir/r.json" \
    2> "$dir/err.txt" > /dev/null
  local rss
  rss=$(grep -o 'rss_kb [0-9]*' "$dir/err.txt" | awk '{printf "%s%.0f", sep, $2 / 1024; sep=" / "}')
  python3 - "$dir/r.json" "$label" "$P" "$energy" "$rss" "$((SECONDS - start))" "$(cut -d' ' -f1 /proc/loadavg)" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
label, P, energy, rss, wall, load = sys.argv[2:]
t = r["timings"]
part = r.get("partition")
if part:
    ranks = part["ranks"]
    owned = " / ".join(str(k["elements_owned"]) for k in ranks)
    ghosts = " / ".join(str(k["ghost_elements"]) for k in ranks)
    nnz = " / ".join(str(k["partial_nonzeros"]) for k in ranks)
    per_rank = " / ".join(f'{k["assembly_seconds"]:.2f}' for k in ranks)
else:
    owned, ghosts, nnz, per_rank = str(r.get("triangles", "")), "0", "(whole)", "-"
print(f'| {label} | {P} | {energy} | {owned} | {ghosts} | {nnz} | {per_rank} | {t["assembly"]:.2f} | '
      f'{t["factorization"]:.2f} | {t["solve"]:.2f} | {rss} | {wall} | {load} |')
PY
}
echo "| program | P | energy | elements owned | ghosts | partial nnz | E rows s per rank | assembly s | factorization s | solve s | peak RSS MB per rank | wall s | load |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for round in $(seq "$rounds"); do
  for energy in asap arap; do
    for P in 1 2; do
      [ -n "$before" ] && run before "$before" "$P" "$energy"
      run after "$sqe" "$P" "$energy"
    done
  done
done
