#!/usr/bin/python3
"""Renders a gmaw report in headless Chromium and checks it as a reader would.

The gains table must be whole within the first screen (1200 x 900).

  report_in_browser.py REPORT.html SCREENSHOT.png

Drives Debian's chromium through chromedriver (the W3C WebDriver protocol,
spoken here with the standard library only): loads the page, waits for it,
asks the page whether every figure decoded, takes a screenshot and checks
that the screenshot is not blank. Exit 0 when the page passes, 1 with the
reasons otherwise.
"""

import base64
import json
import os
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import time
import urllib.request
import zlib

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
# The flags this machine needs: no sandbox as root, no GPU, and nothing that
# reaches for the network at start-up.
CHROMIUM_FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
    "--disable-background-networking", "--disable-component-update",
    "--disable-sync", "--window-size=1200,900",
]
# A page is "not blank" when this share of the screenshot's pixels is not
# the background: the title, a table and a figure cover far more.
MIN_INK_FRACTION = 0.01
# The report is a local file: loading and decoding take well under this.
LOAD_TIMEOUT_S = 60


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def request(port, method, path, body=None):
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(
        f"http://127.0.0.1:{port}{path}", data=data, method=method,
        headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=LOAD_TIMEOUT_S) as response:
        return json.loads(response.read())["value"]


def png_ink_fraction(png):
    """Share of pixels that differ from the top-left pixel (the background)."""
    assert png[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width, height, color_type = 8, b"", 0, 0, 0
    while pos < len(png):
        length, kind = struct.unpack(">I4s", png[pos:pos + 8])
        chunk = png[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, color_type = struct.unpack(">IIBB", chunk[:10])
            assert depth == 8, "unexpected bit depth"
        elif kind == b"IDAT":
            idat += chunk
        pos += 12 + length
    channels = {2: 3, 6: 4}[color_type]
    raw = zlib.decompress(idat)
    stride = width * channels
    previous = bytearray(stride)
    background, ink = None, 0
    for row in range(height):
        start = row * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        for i in range(stride):
            left = line[i - channels] if i >= channels else 0
            up = previous[i]
            upleft = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + left) & 255
            elif kind == 2:
                line[i] = (line[i] + up) & 255
            elif kind == 3:
                line[i] = (line[i] + (left + up) // 2) & 255
            elif kind == 4:
                p = left + up - upleft
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - upleft)
                pred = left if pa <= pb and pa <= pc else (up if pb <= pc else upleft)
                line[i] = (line[i] + pred) & 255
        for x in range(0, stride, channels):
            pixel = bytes(line[x:x + 3])
            if background is None:
                background = pixel
            elif pixel != background:
                ink += 1
        previous = line
    return ink / float(width * height)


def main():
    report, screenshot = os.path.abspath(sys.argv[1]), sys.argv[2]
    port = free_port()
    profile = tempfile.mkdtemp(prefix="gmaw-chromium-")
    driver = subprocess.Popen([CHROMEDRIVER, f"--port={port}"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    failures = []
    try:
        for _ in range(100):
            try:
                request(port, "GET", "/status")
                break
            except OSError:
                time.sleep(0.1)
        session = request(port, "POST", "/session", {"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {"binary": CHROMIUM,
                                   "args": CHROMIUM_FLAGS + [f"--user-data-dir={profile}"]}}}})
        sid = session["sessionId"]
        request(port, "POST", f"/session/{sid}/url", {"url": "file://" + report})
        state = request(port, "POST", f"/session/{sid}/execute/sync", {"script": """
            const images = Array.from(document.images);
            return {
              title: document.title,
              text: document.body ? document.body.innerText.length : 0,
              figures: images.length,
              broken: images.filter(i => !(i.complete && i.naturalWidth > 0))
                            .map(i => i.alt),
              tables: document.querySelectorAll('table').length,
              // The summary a reader wants first: the gains table, whole,
              // within the first screen without scrolling.
              gains_bottom: (() => {
                const cell = Array.from(document.querySelectorAll('th'))
                                  .find(th => th.textContent.trim() === 'Kp (V/A)');
                if (!cell) return null;
                return cell.closest('table').getBoundingClientRect().bottom;
              })(),
              screen_height: window.innerHeight,
            };""", "args": []})
        png = base64.b64decode(request(port, "GET", f"/session/{sid}/screenshot"))
        with open(screenshot, "wb") as out:
            out.write(png)
        request(port, "DELETE", f"/session/{sid}")
        ink = png_ink_fraction(png)
        print(f"{report}: title '{state['title']}', {state['text']} characters of text, "
              f"{state['tables']} tables, {state['figures']} figures, "
              f"{len(state['broken'])} not loaded; screenshot {screenshot}: "
              f"{100 * ink:.1f} % ink")
        if state["text"] < 200:
            failures.append("the page has almost no text")
        if state["figures"] == 0:
            failures.append("the page has no figure")
        if state["gains_bottom"] is None:
            failures.append("the page has no table of the gains (a 'Kp (V/A)' column)")
        elif state["gains_bottom"] > state["screen_height"]:
            failures.append(f"the gains end {state['gains_bottom']:.0f} px down the page, below "
                            f"the first screen ({state['screen_height']} px)")
        for alt in state["broken"]:
            failures.append(f"figure not loaded: {alt}")
        if ink < MIN_INK_FRACTION:
            failures.append(f"the screenshot is blank ({100 * ink:.2f} % ink)")
    finally:
        driver.terminate()
        driver.wait()
        shutil.rmtree(profile, ignore_errors=True)
    for failure in failures:
        print("FAIL: " + failure)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
