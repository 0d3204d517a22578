#!/usr/bin/env bash
# Reruns the measurements that README.md and docs/ show and rewrites their generated blocks in
# place, each dated with the machine and the commit:
#   docs/pipeline.md          Table 1 and the timings of `kfb reproduce --force` (default config)
#   docs/math/bvp-collocation.md  the open-loop benchmark (Google Benchmark, median of 3)
#   README.md                 the two README commands timed from a fresh clone (--fresh-clone)
# A generated block sits between "<!-- generated: NAME -->" and "<!-- end generated: NAME -->";
# the text around it is prose and stays as written. Run on an otherwise idle machine:
#   bash scripts/refresh-docs-numbers.sh [--fresh-clone]      (~3 min; ~15 min more with the clone)
set -euo pipefail
cd "$(dirname "$0")/.."
fresh_clone=0
for arg in "$@"; do
  case "$arg" in
    --fresh-clone) fresh_clone=1 ;;
    *) echo "usage: $0 [--fresh-clone]" >&2; exit 2 ;;
  esac
done

bash scripts/install-deps.sh
cmake -S . -B build-docs -DCMAKE_BUILD_TYPE=Release -DKFB_NATIVE_ARCH=ON -DKFB_BUILD_TESTS=OFF \
  -DKFB_BUILD_BENCHMARKS=ON >&2
cmake --build build-docs -j "$(nproc)" --target kfb_cli kfb-bench-open-loop >&2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "refresh: kfb reproduce --force (default config)" >&2
build-docs/bin/kfb reproduce --force --out "$work/results" >"$work/reproduce.json"
echo "refresh: open-loop benchmark" >&2
build-docs/bin/kfb-bench-open-loop --benchmark_filter='^openLoop/' --benchmark_repetitions=3 \
  --benchmark_format=json --benchmark_report_aggregates_only=true >"$work/bench.json"

if ((fresh_clone)); then
  # The README's two commands exactly as a newcomer runs them, each in a clone of its own.
  for job in main tests; do
    echo "refresh: bash scripts/run-$job.sh in a fresh clone" >&2
    git clone -q . "$work/clone-$job"
    start=$SECONDS
    (cd "$work/clone-$job" && bash "scripts/run-$job.sh" >"$work/$job.log" 2>&1)
    echo $((SECONDS - start)) >"$work/$job.seconds"
    rm -rf "$work/clone-$job"
  done
fi

python3 - "$work" <<'PY'
import datetime, json, os, pathlib, re, subprocess, sys

work = pathlib.Path(sys.argv[1])

def run(*cmd):
    return subprocess.run(cmd, capture_output=True, text=True).stdout.strip()

cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "unknown CPU")
commit = run("git", "rev-parse", "--short", "HEAD") + ("-dirty" if run("git", "status", "--porcelain", "--untracked-files=no") else "")
stamp = f"Measured {datetime.date.today().isoformat()} on {os.cpu_count()} cores of an {cpu}, commit {commit}, by `bash scripts/refresh-docs-numbers.sh`."

def replace_block(path, name, body):
    text = pathlib.Path(path).read_text()
    pattern = re.compile(rf"(<!-- generated: {name} -->\n).*?(<!-- end generated: {name} -->)", re.S)
    if not pattern.search(text):
        sys.exit(f"refresh: {path} has no generated block '{name}'")
    pathlib.Path(path).write_text(pattern.sub(lambda m: m.group(1) + body.rstrip() + "\n\n" + stamp + "\n" + m.group(2), text))
    print(f"refresh: {path}: {name}", file=sys.stderr)

# Table 1 and the run's timings.
summary = json.loads((work / "reproduce.json").read_text())
table = (work / "results" / "table1.md").read_text()
data, seconds = summary["data"], summary["seconds"]
ob = data["obstacle"]
cv = summary["train"]["cross_validation"]
timings = (f"**{seconds['total']:.0f} s wall time** for everything: data {seconds['data']:.0f} s "
           f"(the {ob['starts']} grid solves {ob['seconds']:.0f} s of solver time on the threads, "
           f"median {ob['solve_seconds_median']:.2f} s, max {ob['solve_seconds_max']:.2f} s per solve, "
           f"{ob['failed']} failed), cross-validation of γ {cv['seconds']:.0f} s (chose γ = {cv['best_gamma']}), "
           f"stage-2 fit {summary['train']['stage2']['seconds']:.1f} s; "
           f"{summary['table1_failed_rows']} of {len(summary['table1'])} Table 1 rows failed.")
replace_block("docs/pipeline.md", "table1", timings + "\n\n" + table)

# The open-loop benchmark: medians per configuration.
bench = json.loads((work / "bench.json").read_text())
median = {}
for b in bench["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    args = dict(re.findall(r"(\w+):(\d+)", b["run_name"]))
    if not {"start", "obstacle", "elimination", "order", "threads"} <= args.keys():
        continue  # another family (the replan benchmark)
    key = tuple(int(args[k]) for k in ("start", "obstacle", "elimination", "order", "threads"))
    median[key] = (b["real_time"], int(b.get("nodes", 0)), int(b.get("factorizations", 0)))
names = ["x0,1 = [8 4 0 0]", "x0,2 = [9 0 0 0]", "x0,3 = [8 4 0 −10]"]
rows = ["| start | order 4, block LU | the same on 2 threads | order 4, block QR | order 6, block LU | nodes (order 4 / 6) | factorisations (4 / 6) |",
        "|---|---|---|---|---|---|---|"]
def row(label, s, obstacle):
    lu4, lu4_two, qr4, lu6 = (median[(s, obstacle, e, o, t)]
                              for e, o, t in ((0, 4, 1), (0, 4, 2), (1, 4, 1), (0, 6, 1)))
    return (f"| {label} | **{lu4[0]:.0f} ms** | {lu4_two[0]:.0f} ms | {qr4[0]:.0f} ms | "
            f"{lu6[0]:.0f} ms | {lu4[1]} / {lu6[1]} | {lu4[2]} / {lu6[2]} |")
rows += [row(names[s], s, 1) for s in range(3)] + [row("x0,1 without obstacle", 0, 0)]
replace_block("docs/math/bvp-collocation.md", "open-loop-benchmark", "\n".join(rows))

# The README's two commands from a fresh clone.
if (work / "main.seconds").exists():
    main_s, tests_s = (float((work / f"{j}.seconds").read_text()) for j in ("main", "tests"))
    replace_block("README.md", "readme-commands",
                  f"From a fresh clone: the main job took **{main_s / 60:.1f} min** "
                  f"(building `kfb` included; the pipeline itself {seconds['total']:.0f} s), "
                  f"the test command **{tests_s / 60:.1f} min**.")
PY
