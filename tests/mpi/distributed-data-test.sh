#!/usr/bin/env bash
# kfb data under MPI and in shards gives the single-process data set, bit for bit; a killed rank
# fails the job with a report, and the rerun resumes from the parts and still gives that data set.
# Usage: distributed-data-test.sh KFB MPIEXEC WORKDIR
set -euo pipefail
kfb=$1 mpiexec=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work"
# Open MPI: root in CI containers, more ranks than cores, no CMA between container processes.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_rmaps_base_oversubscribe=1
cat > small.json <<'JSON'
{"pipeline": {"grid": {"dx": [9, 11, 1], "dy": [0, 1, 1]}, "lqr": {"trajectories": 10},
              "threads": 1}}
JSON
fail() { echo "FAILED: $*" >&2; exit 1; }
same() {  # the data set in $1 is the reference's: sample files identical, records equal but times
  for f in obstacle-samples.kfbd lqr-samples.kfbd; do
    cmp -s reference/$f "$1/$f" || fail "$1/$f differs from the single-process $f"
  done
  python3 - reference/data.json "$1/data.json" <<'PY' || fail "$1/data.json records differ"
import json, sys
def records(path):
    rs = json.load(open(path))["obstacle"]["records"]
    for r in rs: r.pop("seconds")
    return rs
a, b = records(sys.argv[1]), records(sys.argv[2])
sys.exit(0 if a == b and len(a) == 6 else 1)
PY
  echo "ok: $1 is the single-process data set"
}

"$kfb" data --config small.json --out reference > /dev/null
for np in 2 3; do
  "$mpiexec" -np $np "$kfb" data --config small.json --out mpi$np > mpi$np.json
  same mpi$np
  python3 -c "import json,sys; m=json.load(open('mpi$np.json'))['mpi']; \
sys.exit(0 if m['ranks']==$np and sum(m['solved_per_rank'])==6 else 1)" \
    || fail "mpi$np.json does not account for 6 solves on $np ranks"
done

"$kfb" data --config small.json --out shards --shard 0/2 > /dev/null
if "$kfb" data merge --config small.json --out shards 2> merge.err; then
  fail "merge succeeded with shard 1/2 missing"
fi
grep -q "3 of 6 parts are missing" merge.err || fail "merge did not name the missing parts"
"$kfb" data --config small.json --out shards --shard 1/2 > /dev/null
"$kfb" data merge --config small.json --out shards > /dev/null
same shards

# Kill rank 1 once the first part is on disk (a fixed delay raced the machine's load: killed before
# any part, or after the last): mpirun must fail and say so; the rerun resumes from the parts.
set +e
"$mpiexec" -np 2 bash -c 'if [ "$OMPI_COMM_WORLD_RANK" = 1 ]; then
    (until compgen -G "crashed/parts/start-*.json" > /dev/null; do
      kill -0 $$ 2> /dev/null || exit 0; sleep 0.05  # rank 1 ended on its own: stop watching
    done; kill -9 $$) &
  fi
  exec "$0" data --config small.json --out crashed' "$kfb" > crash.out 2> crash.err
status=$?
set -e
[ $status -ne 0 ] || fail "mpirun exited 0 although rank 1 was killed"
# mpirun names the killed rank, or — if rank 0 noticed first — our abort names the MPI failure.
grep -qi "signal 9\|killed\|MPI_ABORT" crash.err ||
  fail "the killed rank was not reported: $(cat crash.err)"
shopt -s nullglob
left=(crashed/parts/start-*.json)
done_before=${#left[@]}
[ "$done_before" -ge 1 ] || fail "no part was left although rank 1 was killed after the first"
"$mpiexec" -np 2 "$kfb" data --config small.json --out crashed > resumed.json
python3 -c "import json,sys; m=json.load(open('resumed.json'))['mpi']; \
sys.exit(0 if m['resumed_parts']==$done_before else 1)" \
  || fail "the rerun did not resume from the $done_before parts left"
same crashed
echo "ok: a killed rank is reported ($status) and the rerun resumed from $done_before parts"
