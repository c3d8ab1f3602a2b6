#!/usr/bin/env bash
# The misuse table: hostile files and user mistakes run against the program, each
# under a time (20 s) and memory (4 GB) limit, classified as refused cleanly (exit 1 or 2 with
# "sqe: error:" or "sqe: " naming what is wrong), a valid run (exit 0, and the check given),
# crashed (a signal, a sanitizer report), hung (the time limit), wrong output (exit 0 where a
# refusal or a warning belongs) or data lost (an existing output replaced by a failed run).
#
#   tests/tools/misuse_table.sh [PATH/TO/sqe]      # default build/cli/sqe
set -uo pipefail
cd "$(dirname "$0")/../.."
sqe="$(realpath "${1:-build/cli/sqe}")"
bad_data="${SQE_DATA_DIR:-../shared/data}/bad"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"

declare -A count=([tried]=0 [refused]=0 [valid]=0 [crashed]=0 [hung]=0 [wrong]=0 [lost]=0)
rows=""

# run KIND NAME ARGS...: KIND refuse (a clean refusal is right) or valid:CHECK (exit 0 and the
# shell test CHECK holds) or warn (exit 0 with WARNING on the summary line, or a refusal) or
# diagnose (`sqe check` of a readable but broken mesh: a refusal, or exit 0 saying what is wrong).
run() {
  local kind="$1" name="$2"
  shift 2
  echo OLD > keep.obj
  echo OLD > keep.json
  local out status verdict
  out="$( (ulimit -v 4000000; timeout 20 "$sqe" "$@") 2>&1)"
  status=$?
  count[tried]=$((count[tried] + 1))
  if [ "$status" -eq 124 ]; then verdict=hung
  elif [ "$status" -ge 128 ] || grep -q "Sanitizer\|runtime error" <<<"$out"; then verdict=crashed
  elif [ "$(cat keep.obj)" != OLD ] && [ "$status" -ne 0 ]; then verdict=lost
  elif [ "$status" -ne 0 ]; then
    if grep -q "^sqe: " <<<"$out" && ! grep -qi "std::\|bad_alloc\|basic_string\|vector::" <<<"$out"; then verdict=refused
    else verdict=wrong; fi
  else
    case "$kind" in
      refuse) verdict=wrong ;;
      warn) if grep -q "WARNING" <<<"$out"; then verdict=valid; else verdict=wrong; fi ;;
      diagnose) if grep -q ": ok$" <<<"$out"; then verdict=wrong; else verdict=valid; fi ;;
      valid:*) if eval "${kind#valid:}"; then verdict=valid; else verdict=wrong; fi ;;
    esac
  fi
  count[$verdict]=$((count[$verdict] + 1))
  rows+="$(printf '| %s | %s | %s |' "$name" "$status" "$verdict")"$'\n'
  if [ "$verdict" != refused ] && [ "$verdict" != valid ]; then echo "$name: $verdict (exit $status): $out" | head -5 >&2; fi
}

# Inputs: a grid, a disk-like patch, handles.
printf 'v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\nf 1 2 5\nf 1 5 4\nf 2 3 6\nf 2 6 5\n' > grid.obj
printf '0 0 0\n2 2.5 0.5\n' > handles.txt
printf '0 0 0\n2 0 0\n' > same_target.txt
printf '0 0 0\n0 0 0\n' > same_pin.txt

# Readers.
printf 'ply\nformat binary_little_endian 1.0\nelement foo 9000000000000000000\nend_header\n' > hang.ply
run refuse "PLY element without properties, 9e18 of them" check hang.ply
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n' > huge.ply
run refuse "PLY 4e9 vertices in an 80-byte file" check huge.ply
ply_head='ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n'
for face in "nan 0 1 2" "3 1e300 1 2" "3 nan 1 2" "3 inf 1 2" "3 0.9 1.5 2.7" "3 0 1 9" "3 -1 1 2"; do
  printf "$ply_head$face\n" > f.ply
  run refuse "PLY face '$face'" check f.ply
done
medit_head='MeshVersionFormatted 1\nDimension 3\nVertices\n3\n0 0 0 0\n1 0 0 0\n0 1 0 0\n'
for tri in "nan 2 3 0" "inf 2 3 0" "1e308 2 3 0" "-1 2 3 0" "9223372036854775807 2 3 0"; do
  printf "${medit_head}Triangles\n1\n$tri\nEnd\n" > t.mesh
  run refuse "Medit triangle '$tri'" check t.mesh
done
printf "${medit_head}Edges\n3074457345618258603\nTriangles\n1\n1 2 3 0\nEnd\n" > edges.mesh
run refuse "Medit Edges count that overflows n*size" check edges.mesh
printf 'MeshVersionFormatted 1\nDimension 4294967298\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\nTriangles\n1\n1 2 3 0\nEnd\n' > dim.mesh
run refuse "Medit Dimension 4294967298" check dim.mesh
printf '4 3 0 0\n9223372036854775806 0 0 0\n9223372036854775807 1 0 0\n0 0 1 0\n1 1 1 1\n' > limits.node
printf '1 4 0\n0 9223372036854775806 9223372036854775807 0 1\n' > limits.ele
run refuse "TetGen indices near the limits of long" check limits.node
printf '$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 999999999999 1 3\n' > n.msh
run refuse "Gmsh 4.1 node count 1e12 in a tiny file" check n.msh
mkdir -p d.obj
run refuse "a folder named d.obj" check d.obj
printf 'v 0 0 0\nv 1e200 0 0\nv 0 1e200 0\nf 1 2 3\n' > overflow.obj
run refuse "a triangle whose area overflows" check overflow.obj
for f in "$bad_data"/*; do
  [ -f "$f" ] || continue
  run diagnose "shared bad/$(basename "$f")" check "$f"
done

# Outputs.
run refuse "--report in /proc, existing --out kept" deform grid.obj --handles handles.txt --out keep.obj --report /proc/x.json
run refuse "--png with an unknown extension" deform grid.obj --handles handles.txt --out keep.obj --png x.bmp
run refuse "--report missing folder" deform grid.obj --handles handles.txt --out keep.obj --report no/such/r.json
run refuse "--report equal to the input mesh" deform grid.obj --handles handles.txt --out keep.obj --report grid.obj
run refuse "--report equal to --out" deform grid.obj --handles handles.txt --out keep.obj --report keep.obj
run refuse "--out equal to the handles file" deform grid.obj --handles handles.txt --out handles.txt
ln -sf grid.obj link.obj
run refuse "--out a symlink to the input" deform grid.obj --handles handles.txt --out link.obj
chmod 444 keep.json 2>/dev/null
run 'valid:[ "$(stat -c %a keep.json)" = 444 ]' "a read-only report replaced keeps its mode" deform grid.obj --handles handles.txt --out o.obj --report keep.json
chmod 644 keep.json
run 'valid:grep -q "$(sha256sum o.obj | cut -c1-64)" r.json' "the report names its mesh by content" deform grid.obj --handles handles.txt --out o.obj --report r.json

# Degenerate constraints and unchecked options.
run refuse "two ASAP handles at the same target" deform grid.obj --handles same_target.txt --out o.obj
run refuse "two handles on one vertex" deform grid.obj --handles same_pin.txt --out o.obj
run refuse "one handle only (similarity kernel)" deform grid.obj --handles <(printf '0 0 0\n') --out o.obj
run warn "cg:tolerance=1e300" deform grid.obj --handles handles.txt --out o.obj --solver cg:tolerance=1e300
run refuse "cg:max_iterations=0" deform grid.obj --handles handles.txt --out o.obj --solver cg:max_iterations=0
run refuse "a solver name that does not exist" deform grid.obj --handles handles.txt --out o.obj --solver nosuch
run refuse "--soft-handles /nonexistent" deform grid.obj --handles handles.txt --soft-handles /nonexistent --out o.obj
run refuse "--soft-weight -5" deform grid.obj --handles handles.txt --soft-handles handles.txt --soft-weight -5 --out o.obj
run refuse "--tolerance -5 (arap)" deform grid.obj --energy arap --handles handles.txt --tolerance -5 --out o.obj
run refuse "--tolerance inf (arap)" deform grid.obj --energy arap --handles handles.txt --tolerance inf --out o.obj
run refuse "--beta 1" deform grid.obj --handles handles.txt --beta 1 --out o.obj
run refuse "--beta nan" deform grid.obj --handles handles.txt --beta nan --out o.obj
run refuse "--beta -0.1" deform grid.obj --handles handles.txt --beta -0.1 --out o.obj
run refuse "a handle index out of range" deform grid.obj --handles <(printf '0 0 0\n99 1 1\n') --out o.obj
run refuse "a handle target NaN" deform grid.obj --handles <(printf '0 0 0\n2 nan 1\n') --out o.obj
run 'valid:grep -q "\"threads\": [12]," r.json' "--threads 1000000 clamped and reported" deform grid.obj --handles handles.txt --threads 1000000 --out o.obj --report r.json
run refuse "an unknown command" nosuchcommand grid.obj
run refuse "an unknown option" deform grid.obj --handles handles.txt --out o.obj --bogus 3

echo "| input | exit | verdict |"
echo "|---|---:|---|"
printf '%s' "$rows"
echo
echo "| tried | refused cleanly | valid runs correct | crashed | hung | wrong output | data lost |"
echo "|---:|---:|---:|---:|---:|---:|---:|"
echo "| ${count[tried]} | ${count[refused]} | ${count[valid]} | ${count[crashed]} | ${count[hung]} | ${count[wrong]} | ${count[lost]} |"
[ $((count[crashed] + count[hung] + count[wrong] + count[lost])) -eq 0 ]
