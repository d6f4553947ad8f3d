#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# cli_stencils.sh - --stencils stored|regenerate|auto and --checkpoint-every: regenerated
# stencils give the stored ones' bits (simulate: odd N, symmetric and ordered draws, 1 and 2
# threads; a sweep's CSV), auto picks regenerate under a small --max-memory (and says so in the
# JSON parameters), the refusals name their option, and a run interrupted after a periodic
# checkpoint continues with --restart to the uninterrupted run's bits; attractors and continue
# give the same outputs either way.
# shellcheck source=SCRIPTDIR/cli_lib.bash
. "$(dirname "$0")/cli_lib.bash" || exit 1

# expect_usage NAME OPTION-NAMED ARGS...: simulate exits 2, exactly one stderr line, naming OPTION.
expect_usage() {
  check_usage "$1" "$2" "$CLI" simulate --quiet "${@:3}"
}

same_final() {
  local name=$1
  shift
  if "$CLI" simulate --quiet --force --stencils stored --final "$tmp/a.csv" "$@" &&
    "$CLI" simulate --quiet --force --stencils regenerate --final "$tmp/b.csv" "$@" &&
    cmp -s "$tmp/a.csv" "$tmp/b.csv"; then
    ok "$name"
  else
    bad "$name" "final states differ (or a run failed)"
  fi
}

same_final "N=301 symmetric, 1 thread" -N 301 --sigma 0.5 --t-end 1
same_final "N=301 symmetric, 2 threads" -N 301 --sigma 0.5 --t-end 1 --threads 2
same_final "N=413 ordered draws, 2 threads" -N 413 --sigma 0.5 --asymmetric-draws --t-end 0.7 --threads 2
same_final "N=7 short delays (mu 0.1)" -N 7 --mu 0.1 --sigma 0.05 --t-end 2

# auto: the run of N = 4000 needs about 98 MB with stored stencils, 53 MB with regenerated ones.
if "$CLI" simulate --quiet -N 4000 --t-end 0.05 --max-memory 0.07 --json >"$tmp/auto.json" &&
  python3 -c 'import json,sys; sys.exit(json.load(open(sys.argv[1]))["parameters"]["stencils"] != "regenerate")' "$tmp/auto.json"; then
  ok "auto regenerates under --max-memory"
else
  bad "auto regenerates under --max-memory" "$(head -c 300 "$tmp/auto.json")"
fi
if "$CLI" simulate --quiet -N 30 --t-end 0.05 --json >"$tmp/auto2.json" &&
  python3 -c 'import json,sys; sys.exit(json.load(open(sys.argv[1]))["parameters"]["stencils"] != "stored")' "$tmp/auto2.json"; then
  ok "auto stores when they fit"
else
  bad "auto stores when they fit" "$(head -c 300 "$tmp/auto2.json")"
fi

expect_usage "unknown mode" --stencils --stencils sometimes
expect_usage "regenerate with a graph" --stencils --stencils regenerate --graph er:p=0.5 -N 20 --t-end 1
expect_usage "stored beyond --max-memory" --max-memory -N 4000 --t-end 1 --max-memory 0.07 --stencils stored
expect_usage "--checkpoint-every without --checkpoint" --checkpoint-every --checkpoint-every 0.5 -N 20 --t-end 1
expect_usage "--checkpoint-every 0" --checkpoint-every --checkpoint-every 0 --checkpoint "$tmp/c0" -N 20 --t-end 1

# Interrupted at step 170 after the checkpoint of t = 1.5, continued: the uninterrupted bits.
args=(-N 101 --sigma 0.5 --t-end 3 --window 2:3 --stencils regenerate)
"$CLI" simulate --quiet "${args[@]}" --final "$tmp/full.csv"
DS_TEST_SIGNAL_AT=step:170 "$CLI" simulate --quiet "${args[@]}" --checkpoint "$tmp/ck" \
  --checkpoint-every 0.5 --final "$tmp/part.csv" 2>"$tmp/err"
rc=$?
if [ $rc -eq 1 ] && [ -f "$tmp/ck" ] && [ ! -e "$tmp/part.csv" ] && grep -q "t = 1.5" "$tmp/err"; then
  ok "interrupted run leaves the periodic checkpoint (and says which)"
else
  bad "interrupted run leaves the periodic checkpoint" "rc=$rc $(cat "$tmp/err")"
fi
if "$CLI" simulate --quiet --restart "$tmp/ck" --t-end 3 --stencils regenerate --final "$tmp/cont.csv" &&
  cmp -s "$tmp/full.csv" "$tmp/cont.csv"; then
  ok "continued from the periodic checkpoint: bit-identical"
else
  bad "continued from the periodic checkpoint" "differs from the uninterrupted run"
fi
if "$CLI" simulate --quiet --restart "$tmp/ck" --t-end 3 --stencils stored --final "$tmp/cont2.csv" &&
  cmp -s "$tmp/full.csv" "$tmp/cont2.csv"; then
  ok "a regenerated run's checkpoint continued with stored stencils: bit-identical"
else
  bad "continued with stored stencils" "differs"
fi

# A sweep: the same records whichever the stencils.
sw=(-N 31 --sigma 0:0.5:3 -R 2 --t-end 2 --quiet)
# Every column but the last (wall_time).
if "$CLI" sweep "${sw[@]}" --stencils stored --output "$tmp/s1.h5" --csv "$tmp/s1.csv" &&
  "$CLI" sweep "${sw[@]}" --stencils regenerate --output "$tmp/s2.h5" --csv "$tmp/s2.csv" &&
  cut -d, -f1-22 "$tmp/s1.csv" >"$tmp/s1c" && cut -d, -f1-22 "$tmp/s2.csv" >"$tmp/s2c" &&
  cmp -s "$tmp/s1c" "$tmp/s2c"; then
  ok "sweep records identical"
else
  bad "sweep records identical" "differ (or a sweep failed)"
fi

# attractors and continue take --stencils too (their JSON without the wall time, their CSV).
for m in stored regenerate; do
  "$CLI" attractors -N 21 --sigma 0.3 --t-end 5 --json --quiet --stencils $m 2>/dev/null |
    python3 -c 'import json,sys; d=json.load(sys.stdin); d.pop("wall_time",None); print(json.dumps(d,sort_keys=True))' >"$tmp/att_$m.json"
  "$CLI" continue -N 20 --sigma 0,0.1 --t-step 5 --csv "$tmp/cont_$m.csv" --quiet --stencils $m
done
if [ -s "$tmp/att_stored.json" ] && cmp -s "$tmp/att_stored.json" "$tmp/att_regenerate.json"; then
  ok "attractors identical"
else
  bad "attractors identical" "differ (or empty)"
fi
if [ -s "$tmp/cont_stored.csv" ] && cmp -s "$tmp/cont_stored.csv" "$tmp/cont_regenerate.csv"; then
  ok "continue identical"
else
  bad "continue identical" "differ (or empty)"
fi

finish
