#!/usr/bin/env bash
# How much of an interrupted `kfb data` the rerun saves, on the default config: three times, a
# full run; a run stopped by SIGTERM at half the full run's time; its rerun, which resumes from
# the parts. Checks that the resumed data set is the full run's, byte for byte, and rewrites the
# "resume-timing" block of docs/pipeline.md (dated, with the machine and the commit). About
# 3 minutes on two cores. Run it on an otherwise idle machine.
#   bash scripts/measure-resume.sh          (KFB=path/to/kfb to use a built binary)
set -euo pipefail
cd "$(dirname "$0")/.."
kfb=${KFB:-build/bin/kfb}
[[ -x $kfb ]] || bash scripts/build.sh --target kfb_cli >&2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

PYTHONPATH=scripts python3 - "$kfb" "$work" <<'PY'
import filecmp, json, pathlib, re, signal, statistics, subprocess, sys, time
from docs_block import replace_block, stamp

kfb, work = sys.argv[1], pathlib.Path(sys.argv[2])

def timed(out):
    t0 = time.monotonic()
    r = subprocess.run([kfb, "data", "--out", str(out)], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"measure-resume: kfb data --out {out} failed ({r.returncode}): {r.stderr}")
    return time.monotonic() - t0, json.loads(r.stdout)

rows = []
for k in range(3):
    full_seconds, _ = timed(work / f"full-{k}")
    cut = work / f"cut-{k}"
    p = subprocess.Popen([kfb, "data", "--out", str(cut)], stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)
    time.sleep(full_seconds / 2)
    t_signal = time.monotonic()
    p.send_signal(signal.SIGTERM)
    err = p.communicate()[1]
    stop_seconds = time.monotonic() - t_signal
    saved = re.search(r"(\d+) of (\d+) solves saved", err)
    if p.returncode != 143 or not saved:
        sys.exit(f"measure-resume: the stopped run exited {p.returncode}: {err}")
    rerun_seconds, summary = timed(cut)
    for f in ("obstacle-samples.kfbd", "lqr-samples.kfbd"):
        if not filecmp.cmp(work / f"full-{k}" / f, cut / f, shallow=False):
            sys.exit(f"measure-resume: the resumed {f} differs from the full run's")
    rows.append({"full": full_seconds, "stop": stop_seconds, "saved": int(saved.group(1)),
                 "starts": int(saved.group(2)), "resumed": summary["obstacle"]["resumed"],
                 "rerun": rerun_seconds})
    print(f"measure-resume: run {k}: {rows[-1]}", file=sys.stderr)

lines = ["| run | full run | stopped at | exit after the signal | starts saved | rerun (resumed) | rerun / full |",
         "|---|---|---|---|---|---|---|"]
for k, r in enumerate(rows):
    lines.append(f"| {k + 1} | {r['full']:.1f} s | {r['full'] / 2:.1f} s | {r['stop']:.2f} s | "
                 f"{r['saved']} of {r['starts']} | {r['rerun']:.1f} s ({r['resumed']}) | "
                 f"{r['rerun'] / r['full']:.0%} |")
ratio = statistics.median(r["rerun"] / r["full"] for r in rows)
stop = max(r["stop"] for r in rows)
lines.append("")
lines.append(f"Median rerun / full run: **{ratio:.0%}** (target ≤ 60 %); the stopped run exited "
             f"at most {stop:.2f} s after SIGTERM; every resumed data set is the full run's, byte "
             f"for byte. {stamp()}, `bash scripts/measure-resume.sh`.")
replace_block("docs/pipeline.md", "resume-timing", "\n".join(lines) + "\n")
PY
