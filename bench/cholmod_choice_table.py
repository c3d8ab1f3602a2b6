#!/usr/bin/env python3
"""The cholmod backend's fixed choices against its automatic one, through the `sqe` program.

For every mesh and thread count, `rounds` interleaved rounds (the order of the choices reversed
every other round) of `sqe parametrize MESH --method lscm --solver cholmod:<choice>`. Per run:
the report's factorization timer (E^T W_n E, elimination, analyse, factorise), its total timer
and the process's CPU time (user + sys). The table gives medians over the rounds, and for each
choice the median over the rounds of its factorization time / the best fixed choice's in that
round (auto's row: auto / best fixed; 1.00 = as fast as the best). The load (1-minute average)
is printed before and after.

    python3 bench/cholmod_choice_table.py [--sqe build/cli/sqe [--libs DIR]] [--rounds 5] [--threads 1,2]
        [--choices 'auto;split=never;...'] MESH ...
"""
import argparse
import os
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from program_table import run_once  # noqa: E402

CHOICES = ["auto", "split=never", "split=never,ordering=amd", "split=never,ordering=nesdis",
           "split=never,ordering=metis", "split=always"]


def solver(choice):
    return "cholmod" if choice == "auto" else "cholmod:" + choice


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("meshes", nargs="+")
    parser.add_argument("--sqe", default="build/cli/sqe")
    parser.add_argument("--libs", help="LD_LIBRARY_PATH for the program (another build's shared libraries)")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--threads", default="1,2")
    parser.add_argument("--choices", default=";".join(CHOICES), help="';'-separated (a choice holds commas)")
    a = parser.parse_args()
    choices = a.choices.split(";")
    threads = [int(t) for t in a.threads.split(",")]
    print(f"load before: {os.getloadavg()[0]:.1f}")
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for mesh in a.meshes:
            for t in threads:
                runs = {c: [] for c in choices}
                for r in range(a.rounds):
                    for c in (choices if r % 2 == 0 else choices[::-1]):
                        args = ["parametrize", mesh, "--method", "lscm", "--solver", solver(c)]
                        runs[c].append(run_once(a.sqe, a.libs, args, t, folder, ".obj"))
                fixed = [c for c in choices if c != "auto"]
                for c in choices:
                    ratio = statistics.median(
                        x["factorization"] / min(runs[f][r]["factorization"] for f in fixed)
                        for r, x in enumerate(runs[c])) if fixed else float("nan")
                    med = {k: statistics.median(x[k] for x in runs[c]) for k in ("factorization", "total", "cpu")}
                    rows.append((os.path.basename(mesh), t, c, med, ratio))
    print(f"load after: {os.getloadavg()[0]:.1f}\n")
    print("| mesh | threads | cholmod choice | factorization (s) | total (s) | CPU (s) | factorization / best fixed |")
    print("|---|---:|---|---:|---:|---:|---:|")
    for mesh, t, c, med, ratio in rows:
        print(f"| {mesh} | {t} | {c} | {med['factorization']:.3f} | {med['total']:.3f} | {med['cpu']:.3f} | {ratio:.2f} |")


if __name__ == "__main__":
    main()
