#!/usr/bin/env python3
"""Opens a `gaitlab replay` page in headless Chromium: screenshots at a time, JavaScript errors,
and what a screenshot shows. Used by tests/tools/test_replay_browser.py and for the README's
screenshot:

    python3 tools/replay_shot.py PAGE.html --t 5 --out PNG

Standard library only (the PNG reader is a small decoder), so any python3 runs it.
"""
import argparse
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

WIDTH, HEIGHT = 1280, 800
# Found on Debian 12 as root: no sandbox (root), SwiftShader's software GL through ANGLE (no GPU).
FLAGS = ["--headless=new", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--disable-gpu-sandbox", "--hide-scrollbars", "--no-first-run", "--mute-audio",
         "--enable-logging=stderr", "--v=0"]


def find_chromium():
    """The Chromium binary ($GAITLAB_CHROMIUM, else chromium on PATH or /usr/bin), or None."""
    if os.environ.get("GAITLAB_CHROMIUM"):
        return os.environ["GAITLAB_CHROMIUM"]
    for name in ("chromium", "chromium-browser"):
        found = shutil.which(name)
        if found:
            return found
    return "/usr/bin/chromium" if os.access("/usr/bin/chromium", os.X_OK) else None


def run_chromium(chromium, url, extra, timeout=180):
    """(stdout, stderr) of one headless run; its own profile folder, so runs can overlap."""
    with tempfile.TemporaryDirectory(prefix="gaitlab_chromium_") as profile:
        cmd = [chromium, *FLAGS, f"--window-size={WIDTH},{HEIGHT}", f"--user-data-dir={profile}",
               *extra, url]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        return p.stdout, p.stderr


def page_url(page, t=None):
    url = "file://" + os.path.abspath(page)
    return url if t is None else f"{url}#t={t:g}"


def console_errors(stderr):
    """Chromium's logged console lines that report an uncaught error."""
    return [l for l in stderr.splitlines() if ":CONSOLE" in l and "Uncaught" in l]


def screenshot(chromium, page, t, png):
    """Screenshot of the page at time t (s); returns the console errors logged."""
    _, err = run_chromium(chromium, page_url(page, t), [f"--screenshot={png}"])
    if not os.path.isfile(png):
        raise RuntimeError(f"chromium wrote no screenshot {png}:\n{err[-2000:]}")
    return console_errors(err)


def dump_dom(chromium, page, t):
    """(DOM after load, console errors) at time t."""
    out, err = run_chromium(chromium, page_url(page, t), ["--dump-dom"])
    return out, console_errors(err)


def read_png(path):
    """(width, height, rows): rows of (r, g, b) tuples; 8-bit RGB or RGBA, non-interlaced."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG")
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace:
                raise ValueError(f"{path}: only 8-bit RGB/RGBA non-interlaced PNGs")
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, stride = zlib.decompress(idat), width * channels
    rows, prev, i = [], bytearray(stride), 0
    for _ in range(height):
        ftype, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b, c = prev[x], prev[x - channels] if x >= channels else 0
            if ftype == 1:
                line[x] = (line[x] + a) & 255
            elif ftype == 2:
                line[x] = (line[x] + b) & 255
            elif ftype == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif ftype == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x:x + 3]) for x in range(0, stride, channels)])
        prev = line
    return width, height, rows


def robot_pixels(rows, walk_rgb=(0x3b, 0x6f, 0xb6)):
    """Pixels of the first walk's robot: the page draws it blue (palette[0]), lit between dark and
    light; the panel's corner (top left) is left out. Returns (count, centroid x, centroid y)."""
    n = sx = sy = 0
    for y, row in enumerate(rows):
        for x, (r, g, b) in enumerate(row):
            if x < 360 and y < 380:
                continue  # the fields panel
            if b > r + 50 and b > g + 15:
                n, sx, sy = n + 1, sx + x, sy + y
    return n, (sx / n if n else float("nan")), (sy / n if n else float("nan"))


def differing_pixels(a, b, threshold=40):
    return sum(1 for ra, rb in zip(a, b) for pa, pb in zip(ra, rb)
               if sum(abs(u - v) for u, v in zip(pa, pb)) > threshold)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("page")
    ap.add_argument("--t", type=float, default=5.0, help="time shown, s")
    ap.add_argument("--out", required=True, help="PNG to write")
    ap.add_argument("--force", action="store_true", help="replace an existing --out file")
    a = ap.parse_args()
    if not os.path.isfile(a.page):
        print(f"replay_shot: error: page '{a.page}' is not a file", file=sys.stderr)
        sys.exit(2)
    if os.path.exists(a.out) and not a.force:
        print(f"replay_shot: error: --out '{a.out}' exists (--force replaces it)", file=sys.stderr)
        sys.exit(2)
    chromium = find_chromium()
    if not chromium:
        sys.exit("replay_shot: no Chromium found (Debian: apt-get install chromium; "
                 "bash tools/setup.sh installs it)")
    errors = screenshot(chromium, a.page, a.t, a.out)
    if errors:
        sys.exit("replay_shot: JavaScript errors:\n" + "\n".join(errors))
    print(f"replay_shot: {a.out} at t = {a.t:g} s")


if __name__ == "__main__":
    main()
