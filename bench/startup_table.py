#!/usr/bin/env python3
"""The `sqe` program's fixed costs, against another build: runs that do little besides start and
exit (`--version`, a run that fails at once on a missing mesh) and small LSCM runs, in
interleaved rounds (the two builds alternate first). Wall times of whole processes; the table
gives the medians and the median of the per-round ratios this / baseline (docs/benchmarks.md).

    python3 bench/startup_table.py --baseline OTHER_BUILD/cli/sqe [--sqe build/cli/sqe]
        [--data $SQE_DATA_DIR] [--rounds 15]
"""
import argparse
import os
import statistics
import subprocess
import tempfile
import time


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sqe", default="build/cli/sqe")
    parser.add_argument("--baseline", required=True, help="the other build's sqe program")
    parser.add_argument("--data", default=os.environ.get("SQE_DATA_DIR", ""), help="the shared meshes (../shared/data)")
    parser.add_argument("--rounds", type=int, default=15)
    args = parser.parse_args()
    out = tempfile.mkdtemp(prefix="sqe_startup_")
    cases = {"--version": ["--version"],
             "missing mesh": ["parametrize", os.path.join(out, "missing.obj"), "--out", os.path.join(out, "x.obj")]}
    for mesh in ["public/disk_camelhead.off", "public/disk_horse_cut.obj"]:
        path = os.path.join(args.data, mesh)
        if args.data and os.path.exists(path):
            cases[os.path.basename(mesh) + " lscm, 1 thread"] = [
                "parametrize", path, "--method", "lscm", "--out", os.path.join(out, "uv.obj"), "--threads", "1", "--quiet"]
    programs = [("this", args.sqe), ("baseline", args.baseline)]
    times = {(case, name): [] for case in cases for name, _ in programs}
    print(f"load {os.getloadavg()[0]:.2f}")
    for r in range(args.rounds):
        for case, arguments in cases.items():
            for name, program in (programs if r % 2 == 0 else programs[::-1]):
                start = time.perf_counter()
                subprocess.run([program] + arguments, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                times[(case, name)].append(time.perf_counter() - start)
    print(f"load {os.getloadavg()[0]:.2f}, {args.rounds} rounds\n")
    print("| run | baseline (ms) | this (ms) | this / baseline |")
    print("|---|---:|---:|---:|")
    for case in cases:
        this, base = times[(case, "this")], times[(case, "baseline")]
        ratio = statistics.median(a / b for a, b in zip(this, base))
        print(f"| {case} | {statistics.median(base) * 1e3:.1f} | {statistics.median(this) * 1e3:.1f} | {ratio:.2f} |")


if __name__ == "__main__":
    main()
