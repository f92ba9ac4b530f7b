#!/usr/bin/env python3
"""`gaitlab replay` in a real browser: headless Chromium opens the trained tripod's page (the
README's command) and a two-walk page, fails on any JavaScript error (Chromium's console log and
the page's own error marker), screenshots t = 0 and t = 5 s, and checks that the picture is not
blank and that the robot moved between the two. Skips (exit 77) only when no Chromium is
installed. Also checks that the error detection itself fires on a page with an error."""
import html.parser
import json
import os
import subprocess
import sys
import tempfile

SRC = os.environ.get("GAITLAB_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.environ.get("GAITLAB_BINARY", os.path.join(SRC, "build", "gaitlab"))
sys.path.insert(0, os.path.join(SRC, "tools"))
import replay_shot as shot  # noqa: E402

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def page_errors(chromium, page, t):
    dom, console = shot.dump_dom(chromium, page, t)
    marker = None
    if 'data-replay-error="' in dom:
        marker = dom.split('data-replay-error="', 1)[1].split('"', 1)[0]
    ready = None  # the time the page shows: t, or its first traced step (one control period)
    if 'data-replay-ready="' in dom:
        ready = float(dom.split('data-replay-ready="', 1)[1].split('"', 1)[0])
    return console, marker, ready is not None and abs(ready - max(t, 5 / 720)) < 1e-3


class DomTags(html.parser.HTMLParser):
    """Every start tag of a document with its attributes (script and style text is data)."""

    def __init__(self):
        super().__init__()
        self.seen = []

    def handle_starttag(self, tag, attrs):
        self.seen.append((tag, attrs))


def main():
    chromium = shot.find_chromium()
    if not chromium:
        print("SKIP: no Chromium installed (Debian: apt-get install chromium; bash tools/setup.sh "
              "installs it)")
        return 77
    with tempfile.TemporaryDirectory(prefix="gaitlab_replay_browser_") as tmp:
        # The detector fires: an uncaught error, and a console.error marked by the page's script.
        bad = os.path.join(tmp, "bad.html")
        with open(bad, "w") as f:
            f.write("<html><body><script>undefined_function();</script></body></html>")
        console, _, _ = page_errors(chromium, bad, 0)
        check(any("undefined_function" in l for l in console),
              "an uncaught error is found in the console log")

        trained = os.path.join(SRC, "tests", "data", "params", "trained_tripod.toml")
        page = os.path.join(tmp, "trained_tripod.html")
        subprocess.run([BIN, "replay", "--params", trained, "--out", page], check=True)
        # ... and on a replay page whose player fails while it sets up.
        with open(page) as f:
            text = f.read()
        broken = os.path.join(tmp, "broken.html")
        with open(broken, "w") as f:
            f.write(text.replace("new THREE.OrbitControls(", "new THREE.NoSuchControls("))
        console, marker, ready = page_errors(chromium, broken, 5)
        check(console and marker and not ready,
              f"a broken player is caught: console {console}, marker {marker}, ready {ready}")
        size = os.path.getsize(page)
        print(f"page {size / 1e6:.2f} MB")
        check(size < 3e6, "a 5 s walk's page is under 3 MB")
        for t in (5,):  # t = 0 is checked by its screenshot's console log below
            console, marker, ready = page_errors(chromium, page, t)
            check(not console, f"no console error at t = {t} s: {console}")
            check(marker is None, f"no error marked by the page at t = {t} s: {marker}")
            check(ready, f"the page reports ready at t = {t:.3f} s")
        png0, png5 = os.path.join(tmp, "t0.png"), os.path.join(tmp, "t5.png")
        check(not shot.screenshot(chromium, page, 0, png0), "no console error (screenshot t = 0)")
        check(not shot.screenshot(chromium, page, 5, png5), "no console error (screenshot t = 5)")
        w, h, a = shot.read_png(png0)
        _, _, b = shot.read_png(png5)
        check((w, h) == (shot.WIDTH, shot.HEIGHT), f"screenshot is {w}x{h}")
        # The 3-D view alone (below the panels, above the control bar): scene, not one colour.
        colours = {p for row in a[400:760:4] for p in row[::4]}
        check(len(colours) > 50, f"t = 0 is not blank ({len(colours)} colours in the view)")
        n0, x0, y0 = shot.robot_pixels(a)
        n5, x5, y5 = shot.robot_pixels(b)
        print(f"robot pixels: t=0 {n0} at ({x0:.0f}, {y0:.0f}); t=5 {n5} at ({x5:.0f}, {y5:.0f})")
        check(n0 > 2000 and n5 > 2000, "the robot is drawn at t = 0 and t = 5 s")
        moved = ((x5 - x0) ** 2 + (y5 - y0) ** 2) ** 0.5
        # The walk goes 1.06 m forward: far more than 50 px at this camera distance.
        check(moved > 50, f"the robot moved {moved:.0f} px between t = 0 and t = 5 s")
        diff = shot.differing_pixels(a, b)
        check(diff > 0.01 * w * h, f"{diff} pixels differ between t = 0 and t = 5 s")

        # Two walks side by side: the preset against the trained tripod.
        two = os.path.join(tmp, "two.html")
        subprocess.run([BIN, "replay", "--preset", "--params", trained, "--out", two],
                       check=True)
        console, marker, ready = page_errors(chromium, two, 5)
        check(not console and marker is None and ready,
              f"two-walk page: no error, ready at t = 5 s ({console}, {marker})")
        png = os.path.join(tmp, "two.png")
        check(not shot.screenshot(chromium, two, 2.5, png), "two-walk page screenshot")
        n, _, _ = shot.robot_pixels(shot.read_png(png)[2])
        check(n > 2000, f"two-walk page draws the robots ({n} blue pixels)")

        # Text from a file never becomes markup: parameter files whose name (the panel's "gait"
        # cell) and file name (the walk's label) carry element, attribute, comment, script-end
        # and CDATA payloads and non-ASCII text. No injected element or attribute may exist in
        # the page's DOM, and the page must still reach ready.
        payloads = [
            ("<img src=x onerror=\"document.body.setAttribute('data-pwned','name')\">",
             "<svg onload=\"document.body.setAttribute('data-pwned','label')\">"),
            ("<!--<script>document.body.setAttribute('data-pwned','comment')</script>",
             "]]><![CDATA[ <b onmouseover=alert(1)>x 歩行 é"),  # no '/' in a file name
        ]
        with open(trained) as f:
            base = f.read()
        for k, (name, stem) in enumerate(payloads):
            params = os.path.join(tmp, stem + ".toml")
            with open(params, "w", encoding="utf-8") as f:
                f.write(base.replace('name = "tripod"', "name = " + json.dumps(name, ensure_ascii=False)))
            hostile = os.path.join(tmp, f"hostile{k}.html")
            subprocess.run([BIN, "replay", "--seconds", "0.5", "--params", params, "--out", hostile],
                           check=True, stdout=subprocess.DEVNULL)
            dom, console = shot.dump_dom(chromium, hostile, 0.25)
            tags = DomTags()
            tags.feed(dom)
            injected = [t for t in tags.seen if t[0] in ("img", "svg", "b")]
            handlers = [t for t in tags.seen for a in t[1] if a[0].startswith("on")]
            # The payloads' scripts would mark <body> with data-pwned: the attribute, not the text.
            pwned = [t for t in tags.seen for a in t[1] if a[0] == "data-pwned"]
            check(not injected and not handlers and not pwned,
                  f"hostile page {k}: no injected element, handler or mark "
                  f"({injected}, {handlers}, {pwned})")
            check(not console and 'data-replay-ready="' in dom,
                  f"hostile page {k}: no console error and ready ({console})")
            shown = name.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
            check(shown in dom, f"hostile page {k}: the name is shown as text")

        # The corner label shows the time of the step drawn (as the scrubber, on the same step
        # grid, does), not the clock between two steps: #t=0.253 draws step 36, t = 0.250 s.
        dom, _ = shot.dump_dom(chromium, hostile, 0.253)
        label = dom.split('id="time">', 1)[1].split("<", 1)[0] if 'id="time">' in dom else ""
        check(label == "t = 0.250 s", f"the time label shows the step drawn ({label})")
    print("FAILED: " + "; ".join(failures) if failures else "all passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
