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

# A design of real size: a 20 x 20 square (400 cells). Its page must stay small (the players
# hold data, not pictures), be drawn right, and every player's script must have drawn a frame.
python3 - "$dir/sq20.shape" <<'PY'
import sys
rows = ["#" * 20] * 19 + ["#" * 10 + "M" + "#" * 9]
open(sys.argv[1], "w").write("name = sq20\n" + "\n".join(rows) + "\n")
PY
"$cairn" report "$dir/sq20.shape" -o "$dir/sq20.html" --runs 1 2>"$dir/sq20.err" \
  || { echo "report on the 400-cell square failed:"; cat "$dir/sq20.err"; exit 1; }
size=$(stat -c %s "$dir/sq20.html")
[ "$size" -le 2000000 ] || { echo "the 400-cell page has $size bytes (more than 2 MB)"; exit 1; }
timeout 60 "$browser" "${flags[@]}" --screenshot="$dir/sq20.png" "file://$dir/sq20.html" \
  >"$dir/chromium.log" 2>&1 || { cat "$dir/chromium.log"; exit 1; }
python3 "$src/tests/check_report_page.py" "$dir/sq20.png" "$dir/sq20.shape" "$dir/sq20.html"
timeout 60 "$browser" "${flags[@]}" --dump-dom "file://$dir/sq20.html" >"$dir/sq20.dom" \
  2>"$dir/chromium.log" || { cat "$dir/chromium.log"; exit 1; }
players=$(grep -o 'class="player drawn"' "$dir/sq20.html" | wc -l)
drawn=$(grep -o 'class="caption">1 of [0-9]*' "$dir/sq20.dom" | wc -l)
[ "$players" -ge 4 ] && [ "$drawn" -eq "$players" ] \
  || { echo "the script drew $drawn of $players players"; exit 1; }
echo "sq20.html: $size bytes, $drawn players drawn by the page's script"

# Alg 2's player at its middle frame: the script must draw the face states and the robots'
# headings that the page's data holds. A copy of the page gets a script, run after the page's
# own, that moves the player's slider and the player to the top (a headless screenshot shows the
# top of the page, whatever was scrolled).
python3 - "$dir/sq20.html" "$dir/sq20-mid.html" <<'PY'
import sys
page = open(sys.argv[1], encoding="utf-8").read()
move = ("<script>var p=document.getElementById('build-2'),r=p.querySelector('input');"
        "r.value=Math.floor(Number(r.max)/2);r.dispatchEvent(new Event('input'));"
        "document.body.insertBefore(p,document.body.firstChild)</script>")
open(sys.argv[2], "w", encoding="utf-8").write(page.replace("</body>", move + "</body>"))
PY
timeout 60 "$browser" "${flags[@]}" --screenshot="$dir/sq20-mid.png" "file://$dir/sq20-mid.html" \
  >"$dir/chromium.log" 2>&1 || { cat "$dir/chromium.log"; exit 1; }
timeout 60 "$browser" "${flags[@]}" --dump-dom "file://$dir/sq20-mid.html" >"$dir/sq20-mid.dom" \
  2>"$dir/chromium.log" || { cat "$dir/chromium.log"; exit 1; }
python3 "$src/tests/check_report_page.py" --player "$dir/sq20-mid.png" "$dir/sq20.html" \
  "$dir/sq20-mid.dom" build-2
