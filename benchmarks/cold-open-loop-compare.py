#!/usr/bin/env python3
"""Cold `kfb open-loop` processes of several variants, alternated round by round so that the
VM's drift hits them alike (issue 20). Prints per test start and variant the median whole-process
wall time and the median solve time of the JSON ("seconds"). A benchmark, not a test.

Usage: benchmarks/cold-open-loop-compare.py ROUNDS LABEL=COMMAND [LABEL=COMMAND ...]
  e.g. benchmarks/cold-open-loop-compare.py 11 parent="old/kfb open-loop" \\
         one="build/bin/kfb open-loop --threads 1" two="build/bin/kfb open-loop"
Each COMMAND gets --x0 X --tol 1e-6 appended, for x0,1, x0,2 and x0,3.
"""
import json
import shlex
import statistics
import subprocess
import sys
import time

rounds = int(sys.argv[1])
variants = dict(arg.split("=", 1) for arg in sys.argv[2:])
print("| start | " + " | ".join(f"{v}: process / solve s" for v in variants) + " |")
print("|---" * (len(variants) + 1) + "|")
for name, x0 in (("x0,1", "8,4,0,0"), ("x0,2", "9,0,0,0"), ("x0,3", "8,4,0,-10")):
    wall = {v: [] for v in variants}
    solve = {v: [] for v in variants}
    for _ in range(rounds):
        for label, command in variants.items():
            start = time.perf_counter()
            out = subprocess.run(shlex.split(command) + ["--x0", x0, "--tol", "1e-6"],
                                 capture_output=True, text=True, check=True).stdout
            wall[label].append(time.perf_counter() - start)
            solve[label].append(json.loads(out)["seconds"])
    cells = [f"{statistics.median(wall[v]):.3f} / {statistics.median(solve[v]):.3f}" for v in variants]
    print(f"| {name} | " + " | ".join(cells) + " |")
