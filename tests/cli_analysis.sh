#!/usr/bin/env bash
# cli_analysis.sh - the analysis subcommands: bad input exits 2 with one line naming the option;
# the JSON keys the issue names are present. Prints one line per case and "N passed, M failed".
cli=${DS_CLI:?DS_CLI must name the delayswarm binary}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
bad() { # name option args...
    local name=$1 opt=$2; shift 2
    "$cli" "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
    if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- "$opt" "$tmp/err"; then
        echo "ok   $name"; pass=$((pass+1))
    else echo "FAIL $name: rc $rc, stderr: $(cat "$tmp/err")"; fail=$((fail+1)); fi
}
keys() { # name keys... -- args...
    local name=$1; shift; local k=(); while [ "$1" != "--" ]; do k+=("$1"); shift; done; shift
    if "$cli" "$@" >"$tmp/out" 2>"$tmp/err"; then
        local miss=""; for key in "${k[@]}"; do grep -q "\"$key\":" "$tmp/out" || miss="$miss $key"; done
        if [ -z "$miss" ]; then echo "ok   $name"; pass=$((pass+1)); else echo "FAIL $name: missing$miss"; fail=$((fail+1)); fi
    else echo "FAIL $name: rc $?"; fail=$((fail+1)); fi
}
bad "stability: sigma < 0" --sigma stability --sigma -0.1
bad "stability: non-finite a" --coupling stability -a nan
bad "stability: unknown option" --bogus stability --bogus 1
bad "meanfield: dt <= 0" --dt meanfield --dt 0
bad "meanfield: non-finite mu" --mu meanfield --mu inf
bad "meanfield: too long for memory" --t-end meanfield --t-end 1e12
bad "bifurcation: sigma < 0" --sigma bifurcation --sigma 0.2,-1
bad "bifurcation: empty list" --sigma bifurcation --sigma ""
bad "stability-map: empty range" --coupling stability-map --sigma 0 -a 2:1:3 --mu 1:2:2
bad "stability-map: grid too large" --coupling stability-map --sigma 0 -a 0.1:5:10000 --mu 0.1:5:10000
bad "stability-map: missing --mu" --mu stability-map --sigma 0 -a 1:2:2
keys "stability JSON" unstable_roots rightmost re im -- stability -a 2 --mu 2 --sigma 0.2 --json
keys "meanfield JSON" state speed radius frequency closed_form -- meanfield -a 2 --mu 2 --sigma 0.2 --t-end 100 --json
keys "bifurcation JSON" zfh approximate exact a mu -- bifurcation --sigma 0,0.6 --json
"$cli" bifurcation --sigma 0.4 --csv "$tmp/b.csv" >/dev/null 2>&1
if head -1 "$tmp/b.csv" | grep -qx "sigma,curve,n,omega,a,mu" && grep -q ",hopf_exact," "$tmp/b.csv" \
   && grep -q ",pitchfork," "$tmp/b.csv" && grep -q ",global," "$tmp/b.csv" && grep -q ",hopf," "$tmp/b.csv"; then
    echo "ok   bifurcation CSV columns and curves"; pass=$((pass+1))
else echo "FAIL bifurcation CSV"; fail=$((fail+1)); fi
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
