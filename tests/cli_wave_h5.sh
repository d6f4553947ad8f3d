#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# cli_wave_h5.sh - `wave --output FILE.h5`: read back with h5py (an independent reader), the wave,
# its spectrum and its continuation are bit for bit the numbers `--json` prints (%.17g) of the
# same command, with the H5MD metadata and the parameters; an existing file of another program
# (not HDF5, or HDF5 without delayswarm's /h5md/creator) is refused with exit 2 even with
# --force, and left as it was; a wave file of delayswarm is replaced with --force.
# shellcheck source=SCRIPTDIR/cli_lib.bash
. "$(dirname "$0")/cli_lib.bash" || exit 1

PY=/usr/bin/python3 # Debian's h5py is built for the system interpreter
if ! "$PY" -c 'import h5py' 2>/dev/null; then
  echo "SKIP: h5py is not importable by $PY"
  exit 0
fi

args=(wave -N 8 --sigma 0.1 --roots 4 --continue sigma --to 0.3 --points 5)
"$CLI" "${args[@]}" --output "$tmp/w.h5" --json >"$tmp/w.json" 2>"$tmp/err" &&
  "$PY" - "$tmp/w.h5" "$tmp/w.json" <<'PY' && ok "wave --output .h5: the --json numbers, bit for bit" ||
import json, math, sys
import h5py
import numpy as np
f, d = h5py.File(sys.argv[1], "r"), json.load(open(sys.argv[2]))
def same(x, y):
    return (y is None and math.isnan(x)) or float(x) == y
creator = f["h5md/creator"].attrs["name"]
assert (creator.decode() if isinstance(creator, bytes) else creator) == "delayswarm"
assert list(f["h5md"].attrs["version"]) == [1, 0]
w = f["wave"]
for k in ("omega", "com_radius", "mean_distance", "radius", "residual"):
    assert same(w.attrs[k], d[k]), k
assert int(w.attrs["iterations"]) == d["iterations"] and list(w.attrs["center"]) == d["center"]
assert [float(h) for h in w["history"][()]] == d["history"]
rho = w["rho"][()]
assert rho.shape == (8, 2)
# radius = (1/N) sum |rho_i|: the same up to the order of 8 additions (8 eps relative)
assert abs(np.mean(np.hypot(rho[:, 0], rho[:, 1])) - d["radius"]) <= 8 * 2.3e-16 * d["radius"]
s, sj = w["spectrum"], d["spectrum"]
assert int(s.attrs["unstable"]) == sj["unstable"] and s["roots"].shape == (len(sj["roots"]), 2)
names = [n.decode() if isinstance(n, bytes) else n for n in s.attrs["kind_names"]]
for k, r in enumerate(sj["roots"]):
    assert s["roots"][k, 0] == r["re"] and s["roots"][k, 1] == r["im"], k
    assert s["multiplicity"][k] == r["multiplicity"] and names[s["kind"][k]] == r["kind"]
b, bj = w["branch"], d["continuation"]
attr = lambda v: v.decode() if isinstance(v, bytes) else v
assert attr(b.attrs["param"]) == "sigma" and attr(b.attrs["end"]) == bj["end"]
assert attr(b.attrs["loss"]) == bj["loss"] and same(b.attrs["param_c"], bj["param_c"])
assert b["param"].shape == (len(bj["points"]),)
for k, p in enumerate(bj["points"]):
    for key in ("param", "omega", "com_radius", "mean_distance"):
        assert b[key][k] == p[key], (k, key)
    assert bool(b["fold"][k]) == p["fold"] and b["unstable"][k] == p.get("unstable", -1)
    assert same(b["re"][k], p.get("re")) and same(b["im"][k], p.get("im"))
assert f["parameters"].attrs["n"] == 8 and f["parameters"].attrs["sigma"] == 0.1
PY
  bad "wave --output .h5" "$(cat "$tmp/err")"

# Replacing: our own wave file with --force; another program's never (exit 2, left as it was).
"$CLI" wave -N 6 --sigma 0.1 --roots 0 --output "$tmp/w.h5" --force -q 2>"$tmp/err" &&
  "$PY" -c "import h5py,sys; assert h5py.File(sys.argv[1],'r')['wave/rho'].shape == (6, 2)" \
    "$tmp/w.h5" && ok "wave --output .h5 --force: replaces a wave file" ||
  bad "replace own" "$(cat "$tmp/err")"
echo "not hdf5" >"$tmp/text.h5"
"$PY" -c "import h5py,sys; f=h5py.File(sys.argv[1],'w'); f['data']=[1,2,3]; f.close()" "$tmp/other.h5"
"$CLI" simulate -N 4 --t-end 1 --output "$tmp/run.h5" -q # an H5MD file of delayswarm, not a wave
for f in text.h5 other.h5 run.h5; do
  sum=$(cksum <"$tmp/$f")
  "$CLI" wave -N 6 --sigma 0.1 --roots 0 --output "$tmp/$f" --force -q 2>"$tmp/err"
  r=$?
  [ $r -eq 2 ] && grep -q -- "--output.*not a wave file of delayswarm" "$tmp/err" &&
    [ "$(cksum <"$tmp/$f")" = "$sum" ] && [ ! -e "$tmp/$f.tmp" ] &&
    ok "wave --output $f --force: refused (exit 2), left as it was" ||
    bad "refuse $f" "rc=$r $(cat "$tmp/err")"
done
finish
