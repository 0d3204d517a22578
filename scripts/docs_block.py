# SPDX-License-Identifier: BSD-3-Clause
"""Helpers of the scripts that regenerate docs/: the stamp of a measurement, the rewrite of a
generated block ("<!-- generated: NAME -->" … "<!-- end generated: NAME -->") in place, and the
medians of a Google Benchmark run."""
import datetime
import json
import os
import pathlib
import re
import subprocess
import sys


def _git(*args):
    return subprocess.run(["git", *args], capture_output=True, text=True).stdout.strip()


def machine():
    """'N cores of an <CPU>' of this machine."""
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo")
                if l.startswith("model name")), "unknown CPU")
    return f"{os.cpu_count()} cores of an {cpu}"


def commit():
    """The short commit hash, '-dirty' if tracked files differ from it."""
    dirty = _git("status", "--porcelain", "--untracked-files=no")
    return _git("rev-parse", "--short", "HEAD") + ("-dirty" if dirty else "")


def stamp():
    """'<date>, <machine>, commit <commit>' for a figure's title or a table's footer."""
    return f"{datetime.date.today().isoformat()}, {machine()}, commit {commit()}"


def replace_block(path, name, body):
    """Rewrites the generated block NAME of `path` with `body`; exits if there is none."""
    doc = pathlib.Path(path)
    text = doc.read_text()
    pattern = re.compile(rf"(<!-- generated: {name} -->\n).*?(<!-- end generated: {name} -->)", re.S)
    if not pattern.search(text):
        sys.exit(f"{doc}: no generated block '{name}'")
    doc.write_text(pattern.sub(lambda m: m.group(1) + body + m.group(2), text))


def benchmark_medians(path):
    """(arguments, run) per median of a --benchmark_format=json file: arguments maps each
    name of the run's ArgNames to its integer value."""
    for run in json.load(open(path))["benchmarks"]:
        if run.get("aggregate_name") != "median":
            continue
        parts = run["run_name"].split("/")[1:]
        yield {k: int(v) for k, v in (p.split(":") for p in parts if ":" in p)}, run
