#!/usr/bin/env python3
"""Peak memory of `sqe deform` (ASAP, cholmod) on planar grids, and its model per element:
peak RSS = c0 + a * triangles + b * factor_entries, fitted by least squares over every run
(factor_entries: the report's count of the values the factor stores). Each run is one process
under /usr/bin/time; the grids (n x n squares, two triangles each, four corner handles) are
written to a scratch folder (docs/benchmarks.md, "Memory at 1M triangles").

    python3 bench/memory_table.py [--sqe build/cli/sqe] [--sizes 177,354,707] [--betas 0,0.4]
"""
import argparse
import json
import os
import subprocess
import tempfile


def write_grid(n, path):
    """An n x n grid of the unit square, each square split along one diagonal."""
    with open(path, "w") as f:
        for j in range(n + 1):
            f.write("".join(f"v {i / n:.9g} {j / n:.9g} 0\n" for i in range(n + 1)))
        for j in range(n):
            faces = []
            for i in range(n):
                a = j * (n + 1) + i + 1
                c = a + n + 1
                faces.append(f"f {a} {a + 1} {c + 1}\nf {a} {c + 1} {c}\n")
            f.write("".join(faces))
    vertices = (n + 1) * (n + 1)
    handles = path[:-4] + "_handles.txt"
    with open(handles, "w") as f:
        f.write(f"0 0 0\n{n} 1 0\n{vertices - n - 1} 0.2 1.3\n{vertices - 1} 1.4 0.9\n")
    return handles


def least_squares(rows, values):
    """x minimising |rows x - values| (normal equations; a few unknowns)."""
    n = len(rows[0])
    a = [[sum(r[i] * r[j] for r in rows) for j in range(n)] for i in range(n)]
    b = [sum(r[i] * v for r, v in zip(rows, values)) for i in range(n)]
    for i in range(n):
        p = max(range(i, n), key=lambda k: abs(a[k][i]))
        a[i], a[p], b[i], b[p] = a[p], a[i], b[p], b[i]
        for k in range(n):
            if k != i:
                f = a[k][i] / a[i][i]
                a[k] = [x - f * y for x, y in zip(a[k], a[i])]
                b[k] -= f * b[i]
    return [b[i] / a[i][i] for i in range(n)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sqe", default="build/cli/sqe")
    parser.add_argument("--sizes", default="177,354,707")
    parser.add_argument("--betas", default="0,0.4")
    args = parser.parse_args()
    work = tempfile.mkdtemp(prefix="sqe_memory_")
    runs = []
    for n in [int(s) for s in args.sizes.split(",")]:
        mesh = os.path.join(work, f"grid{n}.obj")
        handles = write_grid(n, mesh)
        for beta in args.betas.split(","):
            report, timing = os.path.join(work, "report.json"), os.path.join(work, "time.txt")
            subprocess.run(["/usr/bin/time", "-f", "%M", "-o", timing, args.sqe, "deform", mesh, "--handles", handles,
                            "--energy", "asap", "--solver", "cholmod", "--beta", beta, "--out",
                            os.path.join(work, "out.obj"), "--quiet", "--report", report], check=True)
            r = json.load(open(report))
            rss = int(open(timing).read().split()[-1]) * 1024
            runs.append((r["triangles"], float(beta), rss, r["factor_entries"], r["timings"]["total"]))
        os.remove(mesh)
    c0, a, b = least_squares([[1, t, f] for t, _, _, f, _ in runs], [rss for _, _, rss, _, _ in runs])
    print(f"model: peak RSS = {c0 / 1e6:.1f} MB + {a:.0f} B x triangles + {b:.2f} B x factor entries\n")
    print("| triangles | beta | factor entries | per triangle | peak RSS (MB) | model (MB) | model / measured | total (s) |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|")
    for t, beta, rss, f, seconds in runs:
        model = c0 + a * t + b * f
        print(f"| {t} | {beta:g} | {f} | {f / t:.0f} | {rss / 1e6:.0f} | {model / 1e6:.0f} | {model / rss:.3f} | {seconds:.2f} |")


if __name__ == "__main__":
    main()
