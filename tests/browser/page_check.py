#!/usr/bin/env python3
"""Opens covey's HTML pages in headless Chromium and fails on what a user would see go wrong.

Usage: page_check.py COVEY_BINARY WORK_DIR [--screenshot-dir DIR] [--runs RUN_DIR ...]

Trains three tiny runs of two configurations (or takes the --runs given), writes their
`covey report`, a `covey render` replay of the first, one of random drones on the rescue
board and one of random vehicles at the drive intersection, then checks each page in Debian's
chromium (headless; --no-sandbox as root):
  - the page's script ran to its end (the DOM after it holds its marker and one canvas per chart);
  - the console shows no error, and the page made no network request: Chromium's net log lists
    every request, and one whose network isolation key is the page's (file://) and whose URL is
    not a file or data URL fails the check (the browser's own background requests have other
    keys); every request goes to a proxy that does not exist, so none leaves the machine;
  - a screenshot is not blank: the variance of its pixels' grey levels is well above zero;
  - the replay's frame counter stays at 0 when the page opens and advances when it plays (opened
    with #play, which presses play on load).
Exits 1 with what failed; 77 (CTest's skip) never: a missing chromium is a failure, since
`make test` installs it.
"""
import json
import os
import shutil
import struct
import subprocess
import sys
import zlib


def fail(message):
    print("page_check: FAIL: " + message, file=sys.stderr)
    sys.exit(1)


def run(args, **kw):
    r = subprocess.run(args, capture_output=True, text=True, timeout=180, **kw)
    if r.returncode != 0:
        fail(" ".join(args) + " exited " + str(r.returncode) + ":\n" + r.stdout + r.stderr)
    return r


def chromium_args():
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        fail("chromium is not installed (make deps installs Debian's chromium)")
    args = [browser, "--headless", "--disable-gpu", "--hide-scrollbars", "--no-first-run",
            "--proxy-server=127.0.0.1:9", "--proxy-bypass-list=<-loopback>",
            "--enable-logging=stderr", "--v=0"]
    if os.geteuid() == 0:
        args.append("--no-sandbox")
    return args


def png_grey_levels(path):
    """The grey level of every pixel of an 8-bit RGB or RGBA, non-interlaced PNG."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail(path + " is not a PNG")
    pos, idat, width, height, channels = 8, b"", 0, 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace:
                fail(path + ": unexpected PNG format")
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev, at = [], bytearray(stride), 0
    for _ in range(height):
        f, line = raw[at], bytearray(raw[at + 1:at + 1 + stride])
        at += 1 + stride
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return [sum(row[i:i + 3]) / 3 for row in rows[::4] for i in range(0, stride, channels * 4)]


def page_requests(net_log):
    """The URLs a page opened from disk requested, from a Chromium net log."""
    log, _ = json.JSONDecoder().raw_decode(open(net_log).read())  # the file may end unfinished
    urls = set()
    for event in log.get("events", []):
        params = event.get("params", {})
        url = params.get("url", "")
        if url and "file://" in params.get("network_isolation_key", "") and \
                not url.startswith(("file:", "data:", "blob:")):
            urls.add(url)
    return sorted(urls)


def frame_shown(dom):
    """The replay's frame counter in a dumped DOM."""
    at = dom.find('id="frame">')
    if at < 0:
        return None
    return int(dom[at + len('id="frame">'):].split("<", 1)[0])


def check_page(page, screenshot, expect_canvases, shot_at=""):
    """Checks `page` (its script ran, no request, no console error, the canvases expected), takes a
    screenshot of it opened at address fragment `shot_at`, and returns the dumped DOM."""
    base = chromium_args()
    net_log = screenshot + ".netlog.json"
    dom = run(base + ["--virtual-time-budget=5000", "--log-net-log=" + net_log, "--dump-dom", "file://" + page])
    requests = page_requests(net_log)
    os.remove(net_log)
    if requests:
        fail(page + " made network requests: " + ", ".join(requests))
    if 'id="status" hidden="">drawn<' not in dom.stdout:
        fail(page + ": its script did not run to the end:\n" + dom.stderr[-3000:])
    canvases = dom.stdout.count("<canvas")
    if canvases != expect_canvases:
        fail(page + ": " + str(canvases) + " canvases drawn, " + str(expect_canvases) + " expected")
    for line in dom.stderr.splitlines():
        if ":CONSOLE(" in line or "Uncaught" in line or "net::ERR" in line:
            fail(page + ": the browser reported: " + line)
    shot = run(base + ["--window-size=1400,1000", "--virtual-time-budget=5000", "--screenshot=" + screenshot,
                       "file://" + page + shot_at])
    for line in shot.stderr.splitlines():
        if ":CONSOLE(" in line or "net::ERR" in line:
            fail(page + ": the browser reported: " + line)
    grey = png_grey_levels(screenshot)
    mean = sum(grey) / len(grey)
    variance = sum((g - mean) ** 2 for g in grey) / len(grey)
    if variance < 50:
        fail(screenshot + " looks blank: grey-level variance " + format(variance, ".1f"))
    print("page_check: " + page + ": " + str(canvases) + " canvases, screenshot variance " + format(variance, ".0f"))
    return dom.stdout


def check_replay(page, screenshot, own_charts=0):
    replay = json.loads(open(page).read().split("const REPLAY = ", 1)[1].split(";\nconst DRAWINGS", 1)[0])
    groups = len(set(a["group"] for a in replay["agents"]))
    frames = len(replay["episodes"][0]["frames"])
    # The world, a reward chart per group, one per metric and the drawing's own charts (MPE and
    # the rescue board draw none; the drive family one).
    dom = check_page(page, screenshot, 1 + groups + len(replay["metric_names"]) + own_charts,
                     "#frame=" + str(frames // 2))
    if frame_shown(dom) != 0:
        fail(page + ": opened without playing, it shows frame " + str(frame_shown(dom)) + ", not 0")
    played = run(chromium_args() + ["--virtual-time-budget=5000", "--dump-dom", "file://" + page + "#play"])
    shown = frame_shown(played.stdout)
    if shown is None or shown < 1:
        fail(page + ": played for 5 s of virtual time, its frame counter shows " + str(shown))
    print("page_check: " + page + ": played to frame " + str(shown) + " of " + str(frames - 1))


def main():
    if len(sys.argv) < 3:
        fail("usage: page_check.py COVEY_BINARY WORK_DIR [--screenshot-dir DIR]")
    covey, work = sys.argv[1], os.path.abspath(sys.argv[2])
    rest = sys.argv[3:]
    given = []
    if "--runs" in rest:
        given = rest[rest.index("--runs") + 1:]
        rest = rest[:rest.index("--runs")]
    shots = os.path.abspath(rest[1]) if len(rest) > 1 and rest[0] == "--screenshot-dir" else work
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    os.makedirs(shots, exist_ok=True)
    config = os.path.join(work, "c.toml")
    with open(config, "w") as f:
        f.write('name = "spread"\nalgo = "ippo"\n[env]\nname = "mpe/simple_spread"\nnum_envs = 4\n'
                "[algo_params]\nrollout_steps = 25\nepochs = 1\n[model]\nhidden = 16\n"
                "[train]\ntotal_env_steps = 2000\nlog_every = 200\neval_every = 1000\neval_episodes = 5\n"
                "final_eval_episodes = 10\ntorch_threads = 1\n")
    runs = list(given)
    for name, sets in [] if given else [("a0", []), ("a1", ["--set", "seed=1"]), ("b0", ["--set", "algo_params.lr=0.001"])]:
        d = os.path.join(work, name)
        run([covey, "train", config, "--run-dir", d, "--quiet"] + sets)
        runs.append(d)
    page = os.path.join(work, "report.html")
    out = run([covey, "report"] + runs + ["--out", page])
    report = json.loads(open(page).read().split("const REPORT = ", 1)[1].split(";</script>", 1)[0])
    check_page(page, os.path.join(shots, "report.png"), len(report["charts"]))
    print(out.stdout.strip())
    replay = os.path.join(work, "replay.html")
    run([covey, "render", runs[0], "--episodes", "2", "--out", replay])
    check_replay(replay, os.path.join(shots, "replay.png"))
    # Another family's drawing: random drones on the rescue board, each flying until its own end.
    rescue = os.path.join(work, "rescue.html")
    run([covey, "render", "--env", "rescue/grid", "--param", "team_ends=false", "--out", rescue])
    check_replay(rescue, os.path.join(shots, "rescue.png"))
    # The drive family's: random vehicles at the intersection (the map rides on the first frame).
    drive = os.path.join(work, "drive.html")
    run([covey, "render", "--env", "drive/intersection", "--param", "horizon=40", "--out", drive])
    check_replay(drive, os.path.join(shots, "drive.png"), own_charts=1)


if __name__ == "__main__":
    main()
