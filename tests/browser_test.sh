#!/usr/bin/env bash
# Renders cairn report pages in a real browser (Debian's chromium, headless) and checks what a
# person would see: tests/check_report_page.py reads the screenshot and the HTML.
#   browser_test.sh CAIRN SOURCE_DIR [SCREENSHOT_OUT]
# Exit 77 (ctest's skip) only when chromium is not installed.
set -euo pipefail
cairn=$1 src=$2 keep=${3:-}
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
  echo "SKIPPED: chromium is not installed (./cairn.sh installs it; apt-get install chromium)"
  exit 77
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
# Two designs: the demo's (valid) and one with a hole, so the index has two rows.
printf 'name = holed\n###\n#.#\n#M#\n' > "$dir/holed.shape"
"$cairn" report "$src/shapes/default.shape" "$dir/holed.shape" -o "$dir/out" --runs 1 \
  --no-plan 2>"$dir/report.err" || [ $? -eq 1 ]
# As root chromium refuses to start without --no-sandbox.
flags=(--headless --disable-gpu --hide-scrollbars --force-device-scale-factor=1
       --window-size=1000,760 --no-first-run --user-data-dir="$dir/profile")
[ "$(id -u)" -eq 0 ] && flags+=(--no-sandbox)
timeout 60 "$browser" "${flags[@]}" --screenshot="$dir/shot.png" "file://$dir/out/default.html" \
  >"$dir/chromium.log" 2>&1 || { cat "$dir/chromium.log"; exit 1; }
[ -s "$dir/shot.png" ] || { echo "chromium wrote no screenshot"; cat "$dir/chromium.log"; exit 1; }
if [ -n "$keep" ]; then cp "$dir/shot.png" "$keep"; echo "screenshot: $keep"; fi
python3 "$src/tests/check_report_page.py" "$dir/shot.png" "$src/shapes/default.shape" \
  "$dir/out/default.html" "$dir/out/holed.html" "$dir/out/index.html"
