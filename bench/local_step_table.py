#!/usr/bin/env python3
"""The local steps of local/global ARAP compared through the `sqe` program (docs/local-global.md).

For every mesh of the shared data that the table names, both local steps (independent: the
paper's; coupled) at beta 0, 0.2 and 0.4: the objective reached (the run's own, and the one with
every rotation fitted to its own element, which both runs share), steps to the tolerance, whether
it converged, the step returned, steps whose objective rose, flips, max isometric distortion and
the time per step (assembly + solve timers of the report over the steps). Handles: the 10% of the
vertices lowest along the longest axis fixed, the 10% highest turned by 60 degrees about their
centre (planar, surfaces, tets, through a region file); disks are parametrised with the default
pins. Prints a Markdown table.

    python3 bench/local_step_table.py [--sqe build/cli/sqe] [--data ../shared/data] [--max-iterations 300]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

MESHES = [
    ("planar", "public/planar_giraffe.off"),
    ("planar", "public/planar_woody.obj"),
    ("planar", "public/planar_octopus.obj"),
    ("surface", "public/closed_bunny_npm.obj"),
    ("surface", "public/closed_spot_23k.obj"),
    ("surface", "public/closed_armadillo_29k.obj"),
    ("surface", "public/closed_nefertiti_100k.obj"),
    ("disk", "public/disk_mushroom.off"),
    ("disk", "public/disk_camelhead.off"),
    ("tets", "public/tet_bar.mesh"),
    ("tets", "public/tet_spot.mesh"),
]


def vertices_of(path):
    """The vertex positions of an OBJ, OFF or Medit .mesh file (only what the bounding box needs)."""
    points = []
    with open(path) as f:
        if path.endswith(".obj"):
            for line in f:
                if line.startswith("v "):
                    points.append([float(x) for x in line.split()[1:4]])
        elif path.endswith(".off"):
            words = f.read().split()
            start = 1 if words[0] == "OFF" else 0
            n = int(words[start])
            first = start + 3
            for i in range(n):
                points.append([float(x) for x in words[first + 3 * i:first + 3 * i + 3]])
        elif path.endswith(".mesh"):
            words = f.read().split()
            i = words.index("Vertices")
            n = int(words[i + 1])
            for k in range(n):
                points.append([float(x) for x in words[i + 2 + 4 * k:i + 2 + 4 * k + 3]])
    return points


def region_file(points, planar, folder):
    """Fixed bottom 10% and moved (turned) top 10% along the longest axis, as a region file."""
    d = 2 if planar else 3
    lo = [min(p[a] for p in points) for a in range(d)]
    hi = [max(p[a] for p in points) for a in range(d)]
    axis = max(range(d), key=lambda a: hi[a] - lo[a])
    values = sorted(p[axis] for p in points)
    cut_low = values[len(values) // 10]
    cut_high = values[len(values) - 1 - len(values) // 10]
    pad = [0.01 * (hi[a] - lo[a]) + 1e-9 for a in range(d)]

    def box(a0, a1):
        low = [lo[a] - pad[a] for a in range(d)]
        high = [hi[a] + pad[a] for a in range(d)]
        low[axis], high[axis] = a0, a1
        return " ".join("%.9g" % x for x in low + high)

    centre = [(lo[a] + hi[a]) / 2 for a in range(d)]
    centre[axis] = (cut_high + hi[axis]) / 2
    turn_axis = "" if planar else " axis " + " ".join("1" if a == (axis + 1) % 3 else "0" for a in range(3))
    text = "fixed box %s\nmoved box %s rotate 60%s about %s\n" % (
        box(lo[axis] - pad[axis], cut_low), box(cut_high, hi[axis] + pad[axis]), turn_axis,
        " ".join("%.9g" % x for x in centre))
    path = os.path.join(folder, "handles.txt")
    with open(path, "w") as f:
        f.write(text)
    return path


def run(sqe, kind, mesh, handles, beta, step, max_iterations, folder):
    report = os.path.join(folder, "report.json")
    out = os.path.join(folder, "out.obj" if kind != "tets" else "out.vtk")
    if kind == "disk":
        command = [sqe, "parametrize", mesh, "--method", "arap"]
    else:
        command = [sqe, "deform", mesh, "--handles", handles, "--energy", "arap"]
    command += ["--beta", str(beta), "--local-step", step, "--tolerance", "1e-6", "--max-iterations",
                str(max_iterations), "--out", out, "--report", report, "--quiet"]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        return {"error": done.stderr.strip().splitlines()[-1] if done.stderr.strip() else "rc %d" % done.returncode}
    with open(report) as f:
        return json.load(f)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser()
    parser.add_argument("--sqe", default=os.path.join(here, "..", "build", "cli", "sqe"))
    parser.add_argument("--data", default=os.environ.get("SQE_DATA_DIR", os.path.join(here, "..", "..", "shared", "data")))
    parser.add_argument("--max-iterations", type=int, default=300)
    parser.add_argument("--betas", default="0,0.2,0.4")
    parser.add_argument("--only", default="", help="comma-separated substrings of the mesh names to run")
    args = parser.parse_args()
    print("| mesh | beta | local step | E (own) | E fitted | steps | conv. | best | rises | flips | max iso | ms/step |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for kind, name in MESHES:
        if args.only and not any(s in name for s in args.only.split(",")):
            continue
        mesh = os.path.join(args.data, name)
        if not os.path.exists(mesh):
            print("| %s | absent |" % name)
            continue
        with tempfile.TemporaryDirectory() as folder:
            handles = None if kind == "disk" else region_file(vertices_of(mesh), kind == "planar", folder)
            for beta in [float(b) for b in args.betas.split(",")]:
                for step in ("independent", "coupled"):
                    r = run(args.sqe, kind, mesh, handles, beta, step, args.max_iterations, folder)
                    label = os.path.basename(name)
                    if "error" in r:
                        print("| %s | %g | %s | error: %s |" % (label, beta, step, r["error"]))
                        continue
                    steps = r["iterations"]
                    t = r["timings"]
                    per_step = 1000 * (t.get("assembly", 0) + t.get("solve", 0)) / max(steps, 1)
                    iso = (r.get("distortion") or {}).get("isometric", {}).get("max")
                    iso = "-" if iso is None else "%.4g" % iso  # surfaces report no distortion
                    print("| %s | %g | %s | %.6g | %.6g | %d | %s | %d | %d | %d | %s | %.1f |" % (
                        label, beta, step, r["E"], r.get("fitted_objective", float("nan")), steps,
                        "yes" if r["converged"] else "no", r.get("best_step", steps), r.get("increases", 0),
                        r["flips"], iso, per_step))
                    sys.stdout.flush()


if __name__ == "__main__":
    main()
