#!/usr/bin/env python3
"""Checks a screenshot of a cairn report page and the pages' HTML (tests/browser_test.sh).

check_report_page.py SHOT.png DESIGN.shape PAGE.html...
  - the screenshot is not blank (many colours, not one flat page);
  - the design figure, the first black region of the page, shows each design cell in the block
    colour (white) and each other site of its box in the empty colour (black);
  - every page is well-formed XML and references nothing outside itself (no http:, no file
    outside the folder, no <link>, no CSS url() or @import).

check_report_page.py --player SHOT.png PAGE.html DOM.html PLAYER_ID
  - the player's frame that the script drew (DOM.html, the page's DOM after its script ran) has
    one face bar per face of every block standing in that frame, each in its state's colour and
    as many of each state as the page's data holds for the frame (Alg 2's face states), and one
    heading tick per robot pointing the robot's way;
  - the screenshot, taken with the player in view, shows each of those face colours.
"""
import re
import struct
import sys
import xml.etree.ElementTree as ET
import zlib


def read_png(path):
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and colour in (2, 6) and interlace == 0, "unsupported PNG"
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev, i = [], bytearray(stride), 0
    for _ in range(height):
        f, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b, c = prev[x], prev[x - channels] if x >= channels else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x:x + 3]) for x in range(0, stride, channels)])
        prev = line
    return width, height, rows


def design_grid(path):
    lines = [l.rstrip("\r\n") for l in open(path, encoding="utf-8")]
    grid = [l for l in lines if l and not l.startswith(";") and "=" not in l]
    return grid


def near(p, q, tol):
    return all(abs(a - b) <= tol for a, b in zip(p, q))


def check_screenshot(png, shape):
    width, height, px = read_png(png)
    colours = {c for row in px[::7] for c in row[::7]}
    assert len(colours) > 20, f"the screenshot looks blank ({len(colours)} colours)"
    black = (0x11, 0x11, 0x11)
    grid = design_grid(shape)
    rows, cols = len(grid) + 2, max(len(r) for r in grid) + 2
    cell = max(4, min(28, 480 // max(rows, cols)))
    # The top-left empty site of the design figure: the first run of black as wide as a site
    # (text, even black text, has no such runs).
    def run_at(x, y):
        return x + cell - 2 <= width and all(near(px[y][x + k], black, 8) for k in range(cell - 2))
    first = next(((x, y) for y in range(height) for x in range(width)
                  if near(px[y][x], black, 8) and run_at(x, y)), None)
    assert first, "no site-wide black run (empty sites): the design figure is missing"
    x0, y0 = first[0] - 1, first[1] - 1
    bad = []
    for j in range(rows):
        for i in range(cols):
            inside = 0 < j < rows - 1 and 0 < i < cols - 1 and i - 1 < len(grid[j - 1]) \
                and grid[j - 1][i - 1] in "#M"
            # A fifth of the way in: clear of the marker's ring and of the grid lines.
            # Near the corner of the site: clear of the marker's ring at every cell size.
            x, y = x0 + i * cell + cell // 8 + 1, y0 + j * cell + cell // 8 + 1
            p = px[y][x]
            ok = near(p, (255, 255, 255), 12) if inside else near(p, black, 12)
            if not ok:
                bad.append(f"site col {i} row {j} at ({x}, {y}) is {p}, expected "
                           f"{'white (block)' if inside else 'black (empty)'}")
    assert not bad, "design figure wrong:\n  " + "\n  ".join(bad[:10])
    print(f"screenshot {width}x{height}: {len(colours)} colours; design figure at {first}, "
          f"{cols}x{rows} sites of {cell} px, every site the right colour")


def check_page(path):
    text = open(path, encoding="utf-8").read()
    root = ET.fromstring(text)  # raises on anything not well-formed
    # Namespace names are identifiers, not references: the browser fetches nothing for them.
    bare = re.sub(r'xmlns(:\w+)?="[^"]*"', "", text)
    for needle in ("http:", "https:", "file:", "url(", "@import", "<link", "<iframe"):
        assert needle not in bare, f"{path}: references something external ({needle})"
    for el in root.iter():
        for key, value in el.attrib.items():
            if key.split("}")[-1] in ("href", "src"):
                assert value.startswith("#") or ("/" not in value and ":" not in value), \
                    f"{path}: {key}={value} points outside the page's folder"
    ids = {el.attrib.get("id") for el in root.iter()}
    return ids


FACE_COLOURS = {"closed": "#d62728", "open": "#2ca02c", "corner": "#f2b33d", "done": "#1f77b4"}
FACE_NAMES = ["closed", "open", "corner", "done"]


def player_div(text, player):
    start = text.index(f'id="{player}"')
    start = text.rindex("<div", 0, start)
    end = text.index('<div class="player', start + 1) if '<div class="player' in text[start + 1:] \
        else len(text)
    return text[start:end]


def check_player(png, page, dom, player):
    html = open(page, encoding="utf-8").read()
    tag = re.search(r'<div class="player drawn" id="%s"[^>]*>' % re.escape(player), html)
    assert tag, f"{page}: no player {player} drawn by the script"
    tag = tag.group(0)
    def attr(name):
        found = re.search(r'data-%s="([^"]*)"' % name, tag)
        assert found, f"{player}: the player has no data-{name}"
        return found.group(1)
    counts = [int(c) for c in attr("counts").split(",")]
    frames = attr("faces").split("|")
    robots = attr("robots").split("|")
    assert len(frames) == len(counts), f"{player}: {len(frames)} face frames, {len(counts)} frames"
    drawn = player_div(open(dom, encoding="utf-8").read(), player)
    shown = re.search(r'class="caption">(\d+) of (\d+)', drawn)
    assert shown, f"{player}: the script drew no frame"
    k = int(shown.group(1)) - 1
    # The data holds each frame's changes: replay them up to the frame shown.
    state = {}
    for f in frames[:k + 1]:
        for item in filter(None, f.split(";")):
            block, faces = item.split(":")
            state[int(block)] = faces
    expected = {name: 0 for name in FACE_NAMES}
    for block in range(counts[k]):
        assert block in state and len(state[block]) == 4, f"{player}: block {block} has no faces"
        for digit in state[block]:
            expected[FACE_NAMES[int(digit)]] += 1
    bars = re.findall(r'<rect class="face-bar (\w+)"[^>]*fill="([^"]*)"', drawn)
    got = {name: 0 for name in FACE_NAMES}
    for name, fill in bars:
        assert fill == FACE_COLOURS[name], f"{player}: a {name} face bar is {fill}"
        got[name] += 1
    assert got == expected, f"{player} frame {k + 1}: face bars {got}, the data holds {expected}"
    present = [n for n in FACE_NAMES if expected[n]]
    assert len(present) >= 2, f"{player} frame {k + 1}: only {present} faces, pick a busier frame"
    # Headings: one tick per robot, from its centre towards east, north, west or south.
    marks = [r.split(",") for r in filter(None, robots[k].split(";"))]
    ticks = re.findall(r'<line class="heading" x1="([-\d.e]+)" y1="([-\d.e]+)" '
                       r'x2="([-\d.e]+)" y2="([-\d.e]+)"', drawn)
    assert len(ticks) == len(marks), f"{player}: {len(ticks)} heading ticks, {len(marks)} robots"
    for m, (x1, y1, x2, y2) in zip(marks, ticks):
        dx, dy = float(x2) - float(x1), float(y2) - float(y1)
        way = ["east", "north", "west", "south"][int(m[3])]
        want = {"east": dx > 0 and dy == 0, "north": dy < 0 and dx == 0,
                "west": dx < 0 and dy == 0, "south": dy > 0 and dx == 0}[way]
        assert want, f"{player}: the robot at {m[0]},{m[1]} heads {way}, its tick is ({dx}, {dy})"
    # Robots sharing a site stand in slots of it: every robot drawn at a centre of its own.
    centres = re.findall(r'<g class="robot"><title>[^<]*</title><circle cx="([-\d.e]+)" '
                         r'cy="([-\d.e]+)"', drawn)
    assert len(set(centres)) == len(marks), \
        f"{player}: {len(marks)} robots drawn at {len(set(centres))} distinct centres"
    shared = len(marks) - len({(m[0], m[1]) for m in marks})
    width, height, px = read_png(png)
    seen = {}
    for n in present:
        rgb = tuple(int(FACE_COLOURS[n][i:i + 2], 16) for i in (1, 3, 5))
        seen[n] = sum(1 for row in px for p in row if near(p, rgb, 10))
        assert seen[n] >= 8, f"{player}: the screenshot shows no {n} faces ({FACE_COLOURS[n]})"
    print(f"{player} frame {k + 1} of {len(counts)}: face bars {got}, {len(ticks)} heading ticks "
          f"({shared} robots on a site shared with another); "
          f"screenshot pixels {seen}")


def main():
    if sys.argv[1] == "--player":
        check_player(*sys.argv[2:6])
        return
    png, shape, pages = sys.argv[1], sys.argv[2], sys.argv[3:]
    check_screenshot(png, shape)
    for page in pages:
        ids = check_page(page)
        if not page.endswith("index.html"):
            missing = {"validation", "verification", "simulation", "plan", "reproduce"} - ids
            assert not missing, f"{page}: sections missing: {sorted(missing)}"
        print(f"{page}: well-formed, nothing external")


if __name__ == "__main__":
    try:
        main()
    except AssertionError as e:
        print("FAILED:", e)
        sys.exit(1)
