# Sourced by the bench scripts that pick library designs by size. cellsOf FILE prints the design's
# cell count when `$bin validate` accepts it, 0 otherwise (invalid, unreadable, or no answer).
cellsOf() {
  "$bin" validate "$1" --json 2>/dev/null |
    python3 -c 'import json,sys
try:
  d = json.load(sys.stdin)
  print(d["cells"] if d["valid"] else 0)
except Exception:
  print(0)'
}
