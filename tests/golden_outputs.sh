#!/usr/bin/env bash
# golden_outputs.sh - default-model outputs are bit-identical to those recorded before the
# restructuring (tests/golden/, made by tests/golden/record.sh with the earlier build): simulate
# --final with 1 and 2 threads, the JSON summary, sweep CSV columns and values, stability roots,
# bifurcation curves, the mean field and continuation.
set -u
CLI=${DS_CLI:-build/delayswarm}
SRC=${DS_SOURCE_DIR:-.}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1: $2"; }

if bash "$SRC/tests/golden/record.sh" "$CLI" "$tmp" 2>"$tmp/err"; then
  ok "every recorded command runs"
else
  bad "record.sh" "$(cat "$tmp/err")"
fi
for f in "$SRC"/tests/golden/*.csv; do
  name=$(basename "$f")
  cmp -s "$f" "$tmp/$name" && ok "$name identical" || bad "$name" "differs from the recording"
done
# JSON: every recorded key holds the identical value (numbers compared as the doubles they
# denote, which %.17g round-trips); keys added since (new model parameters) are allowed.
for f in "$SRC"/tests/golden/*.json; do
  name=$(basename "$f")
  if why=$(python3 - "$f" "$tmp/$name" <<'PY'
import json, sys
def sub(old, new, path):
    if isinstance(old, dict):
        if not isinstance(new, dict):
            return path + " is no longer an object"
        for k in old:
            if k not in new:
                return path + "." + k + " is missing"
            w = sub(old[k], new[k], path + "." + k)
            if w:
                return w
        return None
    if isinstance(old, list):
        if not isinstance(new, list) or len(new) != len(old):
            return path + " changed length"
        for i, (a, b) in enumerate(zip(old, new)):
            w = sub(a, b, "%s[%d]" % (path, i))
            if w:
                return w
        return None
    return None if type(old) == type(new) and old == new else "%s: %r became %r" % (path, old, new)
try:
    old = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
    new = [json.loads(l) for l in open(sys.argv[2]) if l.strip()]
except (OSError, ValueError) as e:
    print(e); sys.exit(1)
w = "line count changed" if len(old) != len(new) else None
for a, b in zip(old, new):
    w = w or sub(a, b, "")
print(w or ""); sys.exit(1 if w else 0)
PY
  ); then ok "$name: every recorded value identical"; else bad "$name" "$why"; fi
done
"$CLI" simulate -N 40 --sigma 0.15 --t-end 30 --final "$tmp/two.csv" --threads 2 -q &&
  cmp -s "$tmp/two.csv" "$SRC/tests/golden/simulate_final.csv" &&
  ok "simulate --final with 2 threads identical" || bad "2 threads" "differs"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
