#!/usr/bin/env python3
"""The `sqe` program timed as users run it: whole runs and stage by stage (docs/benchmarks.md).

For every task (mesh x command) and thread count, `rounds` interleaved rounds: each round runs
every program (the build under test and, with --baseline, another build) once per thread
count, in turn. Per run: the wall time, the CPU time of the process (user + sys: on a loaded
machine the steadier figure) and the report's stage timers (read, validate, assembly,
factorization, solve, write, total). The table gives medians over the rounds, and with
--baseline the median of the per-round ratios this / baseline. The machine's load (1-minute
average) is printed before and after.

Tasks: surface deformation (arap-spokes and arap, --iterations K; handles: the lowest 10 % of
the vertices along the longest axis fixed, the highest 10 % moved by 0.2 of its length), and
parametrisation of disks (lscm; arap with --iterations K), and tet-arap: volume ARAP on a generated
box of 96 000 tets (the same handles). Per-iteration figures are
(assembly + solve) / K: assembly holds the local steps, solve the back-substitutions.

With --library (build/bench/sqe_bench_parametrize_call), every lscm task also runs the library
call the program makes (read_mesh, then parametrize(), one process per run) in the same rounds,
and a second table gives program / library: the processes' wall times, and the program's total
timer against the library's read + parametrize().

With --libigl-run (build/bench/sqe_bench_libigl_lscm_run: read, igl::lscm, write, one thread),
every lscm task also runs libigl's whole run once per round, and a third table gives each
program's wall time at each thread count over libigl's (the median of the per-round ratios).

    python3 bench/program_table.py [--sqe build/cli/sqe] [--baseline OTHER_SQE [--baseline-libs DIR]]
        [--library build/bench/sqe_bench_parametrize_call] [--libigl-run build/bench/sqe_bench_libigl_lscm_run]
        [--data $SQE_DATA_DIR] [--rounds 5] [--iterations 10] [--threads 1,2] [--tasks lscm,arap-spokes,...]
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

SURFACES = ["public/closed_nefertiti_100k.obj", "public/closed_armadillo_29k.obj"]
DISKS = ["public/disk_camelhead.off", "public/disk_horse_cut.obj"]
STAGES = ["read", "validate", "assembly", "factorization", "solve", "write", "total"]


def read_vertices(path):
    """Vertex positions of an OBJ or OFF file (the handles' source)."""
    vertices = []
    with open(path) as f:
        if path.endswith(".mesh"):
            lines = f.read().split("\n")
            at = lines.index("Vertices")
            vertices = [[float(x) for x in l.split()[:3]] for l in lines[at + 2:at + 2 + int(lines[at + 1])]]
        elif path.endswith(".obj"):
            for line in f:
                if line.startswith("v "):
                    vertices.append([float(x) for x in line.split()[1:4]])
        else:
            lines = [l for l in f.read().split("\n") if l.strip() and not l.startswith("#")]
            count = int(lines[1].split()[0])
            vertices = [[float(x) for x in l.split()[:3]] for l in lines[2:2 + count]]
    return vertices


def write_handles(mesh, out):
    vertices = read_vertices(mesh)
    extent = [max(v[a] for v in vertices) - min(v[a] for v in vertices) for a in range(3)]
    axis = extent.index(max(extent))
    low = min(v[axis] for v in vertices)
    with open(out, "w") as f:
        for i, v in enumerate(vertices):
            t = (v[axis] - low) / extent[axis]
            if t < 0.1 or t > 0.9:
                w = list(v)
                if t > 0.9:
                    w[(axis + 1) % 3] += 0.2 * extent[axis]
                f.write("%d %.17g %.17g %.17g\n" % (i, w[0], w[1], w[2]))


def write_tet_box(out, nx, ny, nz):
    """A Medit .mesh of the box [0, 2] x [0, 1] x [0, 1] cut into nx x ny x nz cubes of six Kuhn
    tets each, all positively oriented; returns its vertex positions."""
    import itertools
    vertices = [(2.0 * i / nx, j / ny, k / nz) for k in range(nz + 1) for j in range(ny + 1) for i in range(nx + 1)]
    index = lambda i, j, k: (k * (ny + 1) + j) * (nx + 1) + i
    tets = []
    for k, j, i in itertools.product(range(nz), range(ny), range(nx)):
        for order in itertools.permutations(range(3)):
            corner, path = [i, j, k], [index(i, j, k)]
            for axis in order:
                corner[axis] += 1
                path.append(index(*corner))
            a, b, c, d = (vertices[v] for v in path)
            u, v, w = ([q[x] - a[x] for x in range(3)] for q in (b, c, d))
            det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0])
            tets.append(path if det > 0 else [path[1], path[0], path[2], path[3]])
    with open(out, "w") as f:
        f.write("MeshVersionFormatted 1\nDimension 3\nVertices\n%d\n" % len(vertices))
        f.writelines("%.17g %.17g %.17g 0\n" % v for v in vertices)
        f.write("Tetrahedra\n%d\n" % len(tets))
        f.writelines("%d %d %d %d 0\n" % tuple(v + 1 for v in t) for t in tets)
        f.write("End\n")


def tasks(data, names, iterations, folder):
    out = []
    if "tet-arap" in names:
        # A generated box of 96 000 tets (the shared tet meshes have 8 000).
        mesh = os.path.join(folder, "tet_box_40x20x20.mesh")
        write_tet_box(mesh, 40, 20, 20)
        handles = os.path.join(folder, "tet_box.handles.txt")
        write_handles(mesh, handles)
        out.append(("tet box 96k arap", iterations,
                    ["deform", mesh, "--handles", handles, "--energy", "arap", "--iterations", str(iterations)], ".vtk"))
    for rel in SURFACES:
        mesh = os.path.join(data, rel)
        if not os.path.exists(mesh):
            continue
        handles = os.path.join(folder, os.path.basename(rel) + ".handles.txt")
        write_handles(mesh, handles)
        for energy in ("arap-spokes", "arap"):
            if energy in names:
                out.append((f"{os.path.basename(rel)} {energy}", iterations,
                            ["deform", mesh, "--handles", handles, "--energy", energy, "--iterations", str(iterations)], ".obj"))
    for rel in DISKS:
        mesh = os.path.join(data, rel)
        if not os.path.exists(mesh):
            continue
        if "lscm" in names:
            out.append((f"{os.path.basename(rel)} lscm", 0, ["parametrize", mesh, "--method", "lscm"], ".obj"))
        if "arap-param" in names:
            out.append((f"{os.path.basename(rel)} arap param.", iterations,
                        ["parametrize", mesh, "--method", "arap", "--iterations", str(iterations)], ".obj"))
    return out


def run_once(program, libs, args, threads, folder, suffix):
    out, report = os.path.join(folder, "out" + suffix), os.path.join(folder, "report.json")
    env = dict(os.environ)
    if libs:
        env["LD_LIBRARY_PATH"] = libs
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run([program] + args + ["--threads", str(threads), "--out", out, "--report", report], env=env,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    with open(report) as f:
        timings = json.load(f)["timings"]
    timings["wall"] = wall
    timings["cpu"] = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
    return timings


def run_library(program, mesh, threads):
    """One run of the library call (sqe_bench_parametrize_call): its timers and wall time."""
    start = time.perf_counter()
    out = subprocess.run([program, mesh, str(threads)], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                         check=True, text=True).stdout
    timings = json.loads(out)
    timings["wall"] = time.perf_counter() - start
    return timings


def run_peer(command):
    """Wall and CPU (user + sys) seconds of one run of a peer's whole program."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return {"wall": wall, "cpu": after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime}


def library_rows(runs, library, programs, threads):
    """Rows program / library for one lscm task: medians over the rounds of the per-round ratios."""
    rows = []
    for t in threads:
        lib = library[t]
        cells = []
        for p, _, _ in programs:
            prog = runs[(p, t)]
            wall = statistics.median(x["wall"] / y["wall"] for x, y in zip(prog, lib))
            total = statistics.median(x["total"] / (y["read"] + y["parametrize"]) for x, y in zip(prog, lib))
            cells.append("%.3f / %.3f" % (wall, total))
        med = statistics.median(y["read"] + y["parametrize"] for y in lib)
        rows.append((t, "%.3f" % statistics.median(y["wall"] for y in lib), "%.3f" % med, cells))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sqe", default="build/cli/sqe")
    parser.add_argument("--baseline", help="another sqe program to compare against, run in the same rounds")
    parser.add_argument("--baseline-libs", help="LD_LIBRARY_PATH for the baseline (a build's shared libraries)")
    parser.add_argument("--data", default=os.environ.get("SQE_DATA_DIR", "../shared/data"))
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--iterations", type=int, default=10)
    parser.add_argument("--threads", default="1,2")
    parser.add_argument("--tasks", default="lscm,arap-spokes,arap,arap-param")
    parser.add_argument("--libigl-run", help="sqe_bench_libigl_lscm_run: libigl's whole lscm run, in the same rounds")
    parser.add_argument("--library", help="sqe_bench_parametrize_call: the lscm tasks' library call, in the same rounds")
    a = parser.parse_args()
    threads = [int(t) for t in a.threads.split(",")]
    programs = [("this", a.sqe, None)] + ([("baseline", a.baseline, a.baseline_libs)] if a.baseline else [])
    print(f"load before: {os.getloadavg()[0]:.1f}")
    with tempfile.TemporaryDirectory() as folder:
        rows, versus_library, versus_peer = [], [], []
        for name, iterations, args, suffix in tasks(a.data, a.tasks.split(","), a.iterations, folder):
            runs = {(p, t): [] for p, _, _ in programs for t in threads}
            with_library = a.library and name.endswith(" lscm")
            library = {t: [] for t in threads}
            with_peer = a.libigl_run and name.endswith(" lscm")
            peer = []
            for r in range(a.rounds):
                order = programs if r % 2 == 0 else programs[::-1]
                if with_peer:
                    peer.append(run_peer([a.libigl_run, args[1], os.path.join(folder, "libigl.obj")]))
                for t in threads:
                    if with_library and r % 2 == 1:
                        library[t].append(run_library(a.library, args[1], t))
                    for p, program, libs in order:
                        runs[(p, t)].append(run_once(program, libs, args, t, folder, suffix))
                    if with_library and r % 2 == 0:
                        library[t].append(run_library(a.library, args[1], t))
            if with_peer:
                for t in threads:
                    versus_peer.append((name, t, statistics.median(y["wall"] for y in peer),
                                        statistics.median(y["cpu"] for y in peer), [
                        (statistics.median(x["wall"] / y["wall"] for x, y in zip(runs[(p, t)], peer)),
                         statistics.median(x["cpu"] / y["cpu"] for x, y in zip(runs[(p, t)], peer))) for p, _, _ in programs]))
            if with_library:
                versus_library += [(name,) + row for row in library_rows(runs, library, programs, threads)]
            for t in threads:
                this = runs[("this", t)]
                med = {k: statistics.median(x[k] for x in this) for k in STAGES + ["wall", "cpu"]}
                per_iteration = (statistics.median((x["assembly"] + x["solve"]) / iterations for x in this) if iterations else None)
                ratio = ""
                if a.baseline:
                    base = runs[("baseline", t)]
                    ratio = " / ".join("%.3f" % statistics.median(x[k] / max(y[k], 1e-12) for x, y in zip(this, base))
                                       for k in ("wall", "cpu", "assembly", "solve"))
                rows.append((name, t, med, per_iteration, ratio))
        print(f"load after: {os.getloadavg()[0]:.1f}\n")
        head = "| task | threads | wall (s) | CPU (s) | " + " | ".join(STAGES) + " | per iteration (ms) |"
        if a.baseline:
            head += " this / baseline: wall / CPU / assembly / solve |"
        print(head)
        print("|---|---:|" + "---:|" * (len(STAGES) + 3) + ("---|" if a.baseline else ""))
        for name, t, med, per_iteration, ratio in rows:
            cells = [name, str(t), "%.3f" % med["wall"], "%.3f" % med["cpu"]] + ["%.3f" % med[k] for k in STAGES]
            cells.append("%.1f" % (1e3 * per_iteration) if per_iteration is not None else "")
            if a.baseline:
                cells.append(ratio)
            print("| " + " | ".join(cells) + " |")
        if versus_library:
            print("\n| task | threads | library wall (s) | library read + parametrize() (s) | " +
                  " | ".join(f"{p} / library: wall / total timer" for p, _, _ in programs) + " |")
            print("|---|---:|---:|---:|" + "---|" * len(programs))
            for name, t, wall, call, cells in versus_library:
                print(f"| {name} | {t} | {wall} | {call} | " + " | ".join(cells) + " |")
        if versus_peer:
            print("\n| task | sqe threads | libigl run (1 thread): wall / CPU (s) | " +
                  " | ".join(f"{p} / libigl: wall / CPU" for p, _, _ in programs) + " |")
            print("|---|---:|---:|" + "---:|" * len(programs))
            for name, t, wall, cpu, ratios in versus_peer:
                print(f"| {name} | {t} | {wall:.3f} / {cpu:.3f} | " + " | ".join("%.3f / %.3f" % x for x in ratios) + " |")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
