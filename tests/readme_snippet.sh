#!/usr/bin/env bash
# readme_snippet.sh - runs the README's Python snippet on a file made by the CLI, as a user would.
set -u
CLI=${DS_CLI:-build/delayswarm}
SRC=${DS_SOURCE_DIR:-.}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if ! /usr/bin/python3 -c "import h5py, matplotlib" 2>/dev/null; then
  echo "FAIL readme snippet: h5py or matplotlib missing (./setup.sh installs python3-h5py python3-matplotlib)"
  echo "0 passed, 1 failed"
  exit 1
fi
mkdir -p "$tmp/out"
"$CLI" simulate -N 10 --sigma 0.2 --t-end 10 --output "$tmp/out/fig1.h5" --quiet
sed -n '/<!-- readme-snippet: python -->/,/<!-- \/readme-snippet -->/p' "$SRC/README.md" |
  sed '/^<!--/d; /^```/d' >"$tmp/snippet.py"
(cd "$tmp" && /usr/bin/python3 snippet.py >"$tmp/stdout" 2>"$tmp/stderr")
rc=$?
if [ $rc -eq 0 ] && [ -s "$tmp/out/agent0.png" ] && grep -q "0.2" "$tmp/stdout"; then
  echo "ok   README python snippet reads the H5MD file and plots"
  echo "1 passed, 0 failed"
else
  echo "FAIL README python snippet: rc=$rc $(cat "$tmp/stderr" "$tmp/stdout")"
  echo "0 passed, 1 failed"
  exit 1
fi
