#!/usr/bin/env python3
"""Digests of what the example run files (examples/runs/*.json) write, for checking that a
change leaves them byte-identical.

    run_file_digests.py SQE SOURCE_DIR WORK_DIR            print the digests
    run_file_digests.py SQE SOURCE_DIR WORK_DIR EXPECTED   compare with a recorded list (exit 1 on a difference)

Runs `sqe demo --out-dir demo` and then every run file in WORK_DIR (emptied first). Meshes and
figures are hashed as written. Reports are hashed after dropping what measures the machine rather
than the result: "timings", every "seconds" and "*_seconds", and the outputs' list (it repeats the other files'
hashes), and the program's "version" (a release changes it, not what the runs compute). Runs are
deterministic for any thread count, so any other difference is a change of what sqe computes or
writes.
"""
import hashlib
import json
import os
import shutil
import subprocess
import sys


def strip_times(value):
    if isinstance(value, dict):
        return {k: strip_times(v) for k, v in value.items() if k not in ("timings", "outputs", "version") and not k.endswith("seconds")}
    if isinstance(value, list):
        return [strip_times(v) for v in value]
    return value


def digest(path):
    data = open(path, "rb").read()
    if path.endswith(".json"):
        data = json.dumps(strip_times(json.loads(data)), sort_keys=False).encode()
    return hashlib.sha256(data).hexdigest()


def main():
    sqe, source, work = (os.path.abspath(a) for a in sys.argv[1:4])
    expected = sys.argv[4] if len(sys.argv) > 4 else None
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    os.symlink(os.path.join(source, "examples"), os.path.join(work, "examples"))
    commands = [["demo", "--out-dir", "demo"]]
    runs = os.path.join(source, "examples", "runs")
    for name in sorted(os.listdir(runs)):
        if name.endswith(".json"):
            commands.append([name.split("-")[0], "--config", "examples/runs/" + name])
    for args in commands:
        run = subprocess.run([sqe] + args, cwd=work, capture_output=True, text=True)
        if run.returncode != 0:
            sys.exit("sqe %s failed (%d):\n%s%s" % (" ".join(args), run.returncode, run.stdout, run.stderr))
    lines = []
    for folder, _, files in sorted(os.walk(os.path.join(work, "demo"))):
        for name in sorted(files):
            path = os.path.join(folder, name)
            lines.append("%s  %s" % (digest(path), os.path.relpath(path, work)))
    if expected is None:
        print("\n".join(lines))
        return
    recorded = [line.strip() for line in open(expected) if line.strip() and not line.startswith("#")]
    if recorded != lines:
        missing = sorted(set(recorded) - set(lines))
        new = sorted(set(lines) - set(recorded))
        sys.exit("the run files' outputs changed (regenerate %s with this script if that is intended):\n"
                 "recorded, now different or gone:\n  %s\nnow:\n  %s" % (expected, "\n  ".join(missing), "\n  ".join(new)))
    print("%d outputs of %d runs as recorded" % (len(lines), len(commands)))


main()
