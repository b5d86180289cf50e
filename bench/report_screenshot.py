#!/usr/bin/env python3
"""Checks that a granpen study report renders: a headless-Chromium screenshot of report.html
must be a real image with plots in it (not blank, not an error page), and the HTML must be
self-contained (no external scripts, styles or images).

  report_screenshot.py REPORT.html SHOT.png [--chromium chromium]

Exit 0 and one summary line if the checks pass; non-zero with the reason otherwise.
The PNG is decoded with the standard library (zlib), so no imaging package is needed.
"""
import argparse
import re
import struct
import subprocess
import sys
import zlib

# A rendered report is mostly white paper with dark text and coloured plot lines; a blank or
# failed page is one colour. Thresholds: at least this fraction of non-white pixels and this
# many distinct colours (the plots' line colours, anti-aliasing).
MIN_INK_FRACTION = 0.01
MIN_COLOURS = 50
WINDOW = "1200,3000"


def decode_png(path):
    """Returns (width, height, rows of RGB tuples) of an 8-bit RGB/RGBA PNG."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise SystemExit(f"{path}: not a PNG")
    pos, idat, width = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            if depth != 8 or colour not in (2, 6):
                raise SystemExit(f"{path}: unsupported PNG (bit depth {depth}, colour type {colour})")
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
            b = prev[x]
            c = prev[x - channels] if x >= channels else 0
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
        rows.append(line)
        prev = line
    return width, height, rows, channels


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("report")
    ap.add_argument("shot")
    ap.add_argument("--chromium", default="chromium")
    a = ap.parse_args()

    html = open(a.report, encoding="utf-8").read()
    external = re.findall(r'(?:src|href)\s*=\s*"(?:https?:)?//[^"]*"', html)
    if external:
        raise SystemExit(f"{a.report}: not self-contained: {external[:3]}")
    n_svg = html.count("<svg")
    if n_svg == 0:
        raise SystemExit(f"{a.report}: no inline SVG plot")

    cmd = [a.chromium, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
           f"--window-size={WINDOW}", f"--screenshot={a.shot}", "file://" + __import__("os").path.abspath(a.report)]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        raise SystemExit(f"chromium failed ({r.returncode}): {r.stderr[-500:]}")

    w, h, rows, ch = decode_png(a.shot)
    ink, colours = 0, set()
    for line in rows[::2]:
        for x in range(0, w * ch, ch * 2):
            px = (line[x], line[x + 1], line[x + 2])
            colours.add(px)
            if sum(px) < 3 * 235:
                ink += 1
    total = len(rows[::2]) * len(range(0, w * ch, ch * 2))
    frac = ink / total
    if frac < MIN_INK_FRACTION or len(colours) < MIN_COLOURS:
        raise SystemExit(f"{a.shot}: looks blank ({100 * frac:.2f} % ink, {len(colours)} colours)")
    print(f"report renders: {w} x {h} px, {100 * frac:.1f} % ink, {len(colours)} colours, "
          f"{n_svg} inline SVG plots, no external resources")


if __name__ == "__main__":
    sys.exit(main())
