#!/usr/bin/env python3
"""Checks a result page (modules/report) in a real browser, headless Chromium.

    report_check.py PAGE.html RESULT.json [--png FIGURE.png] [--expect-fail WHAT]

Fails (exit 1, naming every problem) when
  * the page logs anything to the console or throws (Chromium's log and the
    page's own #rc-errors), or it is not ready, or WebGL was not available;
  * the numbers it reports drawing (#rc-status, read with --dump-dom) differ
    from the result's: rings (and per cage kind), grasps, grasps drawn (the
    page is loaded with #rejected, so every grasp with a ring sample is
    built), grasps not drawable (sample -1), accepted grasps;
  * a screenshot of the interactive page or of the figure (#still) is blank:
    too few non-background pixels or too few colours, or a colour the result
    calls for is missing (green for linked rings, orange for waists, blue for
    accepted grasps in the figure) — or present though the result has none;
  * the page asks for anything outside itself (the browser resolves no host
    name, so every request would fail and show up in the log).
With --png, the same pixel checks on a PNG that rc-plan --png wrote.
The result may be rc-plan's result.json or rc-collect's {"frames": [...]}.
Exit 77 (CTest: skipped) only when no Chromium is installed.
--expect-fail WHAT inverts the verdict for the checker's own tests: exit 0
only if the check fails and the failure message contains WHAT.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import zlib

CAGES = {"linked": "linked", "topological": "linked", "waist": "waist", "length": "waist",
         "none": "none", "unknown": "none"}
# Colours of the viewer (modules/report/assets/viewer.js), as drawn (lit): hue ranges.
HUES = {"linked": (95, 150), "waist": (22, 42), "accepted": (205, 225)}


def browser():
    env = os.environ.get("ROPECAGE_CHROMIUM")
    if env:
        return env if os.access(env, os.X_OK) else None
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def run_browser(exe, url, extra, timeout=120):
    """Runs headless Chromium like report::screenshot does; returns (stdout, console lines)."""
    profile = tempfile.mkdtemp(prefix="ropecage-check-")
    try:
        cmd = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
               "--enable-unsafe-swiftshader", "--disable-quic", "--no-first-run", "--no-default-browser-check",
               "--disable-background-networking", "--disable-component-update", "--disable-sync",
               "--disable-extensions", "--hide-scrollbars", "--mute-audio",
               "--host-resolver-rules=MAP * ~NOTFOUND",  # offline: any request would fail, and be logged
               "--user-data-dir=" + profile, "--enable-logging=stderr", "--v=0"] + extra + [url]
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout)
        console = []
        for line in p.stderr.decode("utf-8", "replace").splitlines():
            at = line.find(":CONSOLE")
            if at < 0:
                continue
            msg = line[line.find("] ", at) + 2:] if line.find("] ", at) >= 0 else line
            # ANGLE's note when the browser reads the canvas back on SwiftShader, and the browser's
            # own pages (chrome://…, e.g. "Slow network is detected" without a network): not the page's.
            if "GL Driver Message (OpenGL, Performance" in msg or "source: chrome://" in msg:
                continue
            console.append(msg)
        if p.returncode != 0:
            console.append("browser exit code %d: %s" % (p.returncode, p.stderr.decode()[-500:]))
        return p.stdout.decode("utf-8", "replace"), console
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def read_png(path):
    """(width, height, rows of RGB tuples) of an 8-bit RGB/RGBA PNG, decoded with zlib only."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(path + ": not a PNG")
    pos, idat, w = 8, b"", None
    while pos < len(data):
        n = int.from_bytes(data[pos:pos + 4], "big")
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h = int.from_bytes(body[0:4], "big"), int.from_bytes(body[4:8], "big")
            depth, ctype, interlace = body[8], body[9], body[12]
            if depth != 8 or ctype not in (2, 6) or interlace:
                raise ValueError("%s: unsupported PNG (depth %d, colour type %d)" % (path, depth, ctype))
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = w * bpp
    prev = bytearray(stride)
    rows = []
    i = 0
    for _ in range(h):
        f = raw[i]
        line = bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        if f == 1:
            for x in range(bpp, stride):
                line[x] = (line[x] + line[x - bpp]) & 255
        elif f == 2:
            for x in range(stride):
                line[x] = (line[x] + prev[x]) & 255
        elif f == 3:
            for x in range(stride):
                left = line[x - bpp] if x >= bpp else 0
                line[x] = (line[x] + ((left + prev[x]) >> 1)) & 255
        elif f == 4:
            for x in range(stride):
                a = line[x - bpp] if x >= bpp else 0
                b = prev[x]
                c = prev[x - bpp] if x >= bpp else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return w, h, rows, bpp


def pixel_stats(path):
    """Non-white fraction, number of distinct colours (4 bits a channel), pixels per hue family."""
    w, h, rows, bpp = read_png(path)
    non_bg = 0
    colours = set()
    hue_px = {k: 0 for k in HUES}
    for line in rows:
        for x in range(0, w * bpp, bpp):
            r, g, b = line[x], line[x + 1], line[x + 2]
            colours.add((r >> 4, g >> 4, b >> 4))
            if r < 245 or g < 245 or b < 245:
                non_bg += 1
            mx, mn = max(r, g, b), min(r, g, b)
            if mx < 90 or mx - mn < 0.45 * mx:  # dark or greyish: no hue
                continue
            if mx == r:
                hue = (60 * (g - b) / (mx - mn)) % 360
            elif mx == g:
                hue = 60 * (b - r) / (mx - mn) + 120
            else:
                hue = 60 * (r - g) / (mx - mn) + 240
            for k, (lo, hi) in HUES.items():
                if lo <= hue <= hi:
                    hue_px[k] += 1
    return {"size": (w, h), "non_background": non_bg / float(w * h), "colours": len(colours), "hues": hue_px}


def comps_of(result):
    """The components of a result: rc-plan's, or rc-collect's frames as the page sees them."""
    comps = result.get("components")
    if comps is None and "frames" in result:
        comps = []
        for f in result["frames"]:
            if f.get("buffered") or (f.get("rings") is None and not f.get("errors")):
                continue
            if f.get("rings") is None:
                comps.append({})
            else:
                comps.append({"rings": f["rings"]["rings"], "grasps": (f.get("grasps") or {}).get("grasps", [])})
    return comps


def expected(result):
    """What the page must report for a result (rc-plan's, or rc-collect's frames)."""
    comps = comps_of(result)
    e = {"rings": 0, "linked": 0, "waist": 0, "none": 0, "grasps": 0, "drawable": 0, "undrawn": 0, "accepted": 0}
    for c in comps:
        for r in c.get("rings", []):
            e["rings"] += 1
            if "cage" in r:
                kind = CAGES[r["cage"]]
            elif not r.get("simple", True) or r.get("separating") is None:
                kind = "none"
            else:
                kind = "waist" if r["separating"] else "linked"
            e[kind] += 1
        for g in c.get("grasps", []):
            e["grasps"] += 1
            drawable = g.get("sample", 0) >= 0
            e["drawable" if drawable else "undrawn"] += 1
            e["accepted"] += bool(g["accepted"])
    return e


def check_pixels(stats, what, e, problems, figure):
    if stats["non_background"] < 0.02:
        problems.append("%s: blank (%.2f %% non-background pixels)" % (what, 100 * stats["non_background"]))
    if stats["colours"] < 12:
        problems.append("%s: only %d colours" % (what, stats["colours"]))
    if e is None:
        return
    needs = {"linked": e["linked"] > 0, "waist": e["waist"] > 0}
    if figure:
        needs["accepted"] = e["accepted"] > 0
    for k, need in needs.items():
        n = stats["hues"][k]
        if need and n < 20:
            problems.append("%s: %s colour missing (%d pixels) though the result has some" % (what, k, n))
        if not need and n > 0:
            problems.append("%s: %d pixels of the %s colour though the result has none" % (what, n, k))


def check(page, result_path, png):
    exe = browser()
    if not exe:
        print("SKIP: chromium not installed")
        sys.exit(77)
    result = json.load(open(result_path))
    e = expected(result)
    problems = []
    html = open(page, encoding="utf-8").read()
    for pattern in (r"<script[^>]+src=", r"<link[^>]+href=", r"<img[^>]+src=\"http", r"url\(\s*['\"]?http"):
        if re.search(pattern, html):
            problems.append("page refers to an outside file (%s)" % pattern)
    url = "file://" + os.path.abspath(page)
    # One mesh per component (rc-collect's frames): the page shows one component at a time.
    m = re.search(r'<script type="application/json" id="rc-data">(.*?)</script>', html, re.S)
    meshes = json.loads(m.group(1))["meshes"] if m else []
    one_at_a_time = len(meshes) > 1 and all(x["component"] >= 0 for x in meshes)

    dom, console = run_browser(exe, url + "#rejected", ["--virtual-time-budget=5000", "--dump-dom"])
    problems += ["console (interactive page): " + c for c in console]
    m = re.search(r'<div id="rc-status"([^>]*)>', dom)
    if not m:
        problems.append("no #rc-status in the page")
        attrs = {}
    else:
        attrs = dict(re.findall(r'data-([a-z-]+)="([^"]*)"', m.group(1)))
    errs = re.search(r'<pre id="rc-errors"[^>]*>(.*?)</pre>', dom, re.S)
    if errs and errs.group(1).strip():
        problems.append("page errors: " + errs.group(1).strip())
    want = {"ready": "1", "errors": "0", "webgl": "1", "rings": e["rings"], "rings-linked": e["linked"],
            "rings-waist": e["waist"], "rings-none": e["none"], "grasps": e["grasps"],
            "grasps-drawn": e["drawable"], "grasps-drawable": e["drawable"], "grasps-undrawn": e["undrawn"],
            "grasps-accepted": e["accepted"]}
    for k, v in want.items():
        if attrs.get(k) != str(v):
            problems.append("data-%s is %r, the result says %r" % (k, attrs.get(k), str(v)))

    # The interaction paths: hovering the first ring, clicking a ring row and a grasp row.
    probes = []
    first = next((i for i, c in enumerate(comps_of(result)) if c.get("rings")), None)
    if first is not None and not one_at_a_time:
        probes.append(("probe&grasps=none", "hover", "ring 1"))
        probes.append(("select=ring:%d:0" % first, "selected", "ring:%d:0" % first))
    last = [(i, len(c.get("grasps", [])) - 1) for i, c in enumerate(comps_of(result)) if c.get("grasps")]
    if last:
        probes.append(("select=grasp:%d:%d" % last[-1], "selected", "grasp:%d:%d" % last[-1]))
    for fragment, key, value in probes:
        dom, console = run_browser(exe, url + "#" + fragment, ["--virtual-time-budget=5000", "--dump-dom"])
        problems += ["console (#%s): %s" % (fragment, c) for c in console]
        m = re.search(r'<div id="rc-status"([^>]*)>', dom)
        got = dict(re.findall(r'data-([a-z-]+)="([^"]*)"', m.group(1))) if m else {}
        if got.get("errors") != "0":
            problems.append("#%s: page errors %s" % (fragment, got.get("errors")))
        if not got.get(key, "").startswith(value):
            problems.append("#%s: data-%s is %r, not %r…" % (fragment, key, got.get(key), value))

    work = tempfile.mkdtemp(prefix="ropecage-check-shots-")
    try:
        # The interactive page without grasps (they may hide rings), and the figure.
        for fragment, figure in (("#bare&grasps=none", False), ("#still&bare", True)):
            shot = os.path.join(work, "shot.png")
            _, console = run_browser(exe, url + fragment, ["--window-size=900,600", "--virtual-time-budget=5000",
                                                           "--screenshot=" + shot])
            what = "screenshot of " + ("the figure" if figure else "the interactive page")
            problems += ["console (%s): %s" % (what, c) for c in console]
            if not os.path.isfile(shot):
                problems.append(what + ": no PNG written")
                continue
            stats = pixel_stats(shot)
            print("%s: %.1f %% non-background, %d colours, hues %s" % (what, 100 * stats["non_background"],
                                                                      stats["colours"], stats["hues"]))
            # One component at a time (one mesh per component, e.g. rc-collect's frames): the
            # colours on screen are that component's, not the result's, so only blankness is checked.
            check_pixels(stats, what, None if one_at_a_time else e, problems, figure)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    if png:
        stats = pixel_stats(png)
        print("%s: %dx%d, %.1f %% non-background, %d colours, hues %s" % (png, stats["size"][0], stats["size"][1],
              100 * stats["non_background"], stats["colours"], stats["hues"]))
        check_pixels(stats, png, None if one_at_a_time else e, problems, True)
    print("expected from %s: %s" % (result_path, e))
    return problems


def main():
    args = sys.argv[1:]
    png = expect_fail = None
    if "--png" in args:
        i = args.index("--png")
        png = args[i + 1]
        del args[i:i + 2]
    if "--expect-fail" in args:
        i = args.index("--expect-fail")
        expect_fail = args[i + 1]
        del args[i:i + 2]
    if len(args) != 2:
        print(__doc__)
        sys.exit(2)
    problems = check(args[0], args[1], png)
    for p in problems:
        print("FAIL: " + p)
    if expect_fail is not None:
        hit = any(expect_fail in p for p in problems)
        print("expected failure containing %r: %s" % (expect_fail, "seen" if hit else "NOT seen"))
        sys.exit(0 if hit else 1)
    if problems:
        sys.exit(1)
    print("report-check: OK")


if __name__ == "__main__":
    main()
