#!/usr/bin/env python3
"""Renders a gearopt report.html in headless Chromium and checks what a reader would see.

    python3 scripts/check_report.py RUN/report.html [--screenshot FILE.png] [--min-figures N]

Chromium (Debian's `chromium` package) is driven over its DevTools protocol by the small WebSocket client
below (standard library only). The page passes when
  - it loads without a console message, an uncaught exception, a failed request or a log entry of level
    error (the page has no script, so any console message is a fault);
  - it requests nothing but itself and data: URIs (self-contained, readable offline);
  - it has at least N figures, none of them a "not drawn" note, and every figure's image decoded
    (naturalWidth > 0) and laid out at a readable size;
  - the screenshot of every figure shows a plot: at least 1 % of its pixels are not white and some are in
    colour (the curves), decoded from Chromium's own PNG screenshot of the figure's box;
  - the screenshot of the whole page (written to --screenshot) is not blank.
Prints one line per figure and exits 1 on the first page that fails, 0 otherwise.
"""
import argparse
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
import zlib

WIDTH = 1100  # CSS pixels of the window: the page's one column (980 px) fits
SCALE = 0.5   # of the figure screenshots: enough for thin lines, fast to decode


# ---- a minimal WebSocket client (RFC 6455), enough for the DevTools protocol ----
class WebSocket:
    def __init__(self, url, timeout=60):
        assert url.startswith("ws://")
        hostport, _, path = url[5:].partition("/")
        host, _, port = hostport.partition(":")
        self.sock = socket.create_connection((host, int(port)), timeout=timeout)
        key = base64.b64encode(os.urandom(16)).decode()
        request = (f"GET /{path} HTTP/1.1\r\nHost: {hostport}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                   f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n")
        self.sock.sendall(request.encode())
        head = b""
        while b"\r\n\r\n" not in head:
            chunk = self.sock.recv(4096)
            if not chunk:
                raise RuntimeError("DevTools closed the connection during the handshake")
            head += chunk
        status, _, rest = head.partition(b"\r\n\r\n")
        if b" 101 " not in status.split(b"\r\n")[0]:
            raise RuntimeError("DevTools refused the WebSocket: " + status.decode(errors="replace"))
        self.buffer = rest

    def _read(self, n):
        while len(self.buffer) < n:
            chunk = self.sock.recv(1 << 20)
            if not chunk:
                raise RuntimeError("DevTools closed the connection")
            self.buffer += chunk
        data, self.buffer = self.buffer[:n], self.buffer[n:]
        return data

    def send(self, text):
        payload = text.encode()
        head = bytes([0x81])
        n = len(payload)
        if n < 126:
            head += bytes([0x80 | n])
        elif n < 1 << 16:
            head += bytes([0x80 | 126]) + struct.pack(">H", n)
        else:
            head += bytes([0x80 | 127]) + struct.pack(">Q", n)
        mask = os.urandom(4)
        self.sock.sendall(head + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))

    def recv(self):
        message = b""
        while True:
            b0, b1 = self._read(2)
            n = b1 & 0x7F
            if n == 126:
                n, = struct.unpack(">H", self._read(2))
            elif n == 127:
                n, = struct.unpack(">Q", self._read(8))
            mask = self._read(4) if b1 & 0x80 else None
            data = self._read(n)
            if mask:
                data = bytes(b ^ mask[i % 4] for i, b in enumerate(data))
            opcode = b0 & 0x0F
            if opcode == 0x8:
                raise RuntimeError("DevTools closed the WebSocket")
            if opcode == 0x9:  # ping
                continue
            message += data
            if b0 & 0x80:
                return message.decode()


class Browser:
    """Chromium in headless mode, one page attached to a session."""

    def __init__(self, chromium):
        self.profile = tempfile.mkdtemp(prefix="gearopt-chromium-")
        args = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                "--disable-background-networking", "--disable-component-update", "--disable-sync",
                "--disable-extensions", "--hide-scrollbars", f"--user-data-dir={self.profile}",
                "--remote-debugging-port=0", "about:blank"]
        self.process = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        url, deadline = None, time.time() + 60
        while url is None and time.time() < deadline:
            line = self.process.stderr.readline()
            if not line:
                if self.process.poll() is not None:
                    break
                continue
            if "DevTools listening on " in line:
                url = line.split("DevTools listening on ", 1)[1].strip()
        if url is None:
            self.close()
            raise RuntimeError("chromium did not start (no DevTools endpoint)")
        # Keep reading stderr so that Chromium never blocks on a full pipe.
        import threading
        threading.Thread(target=lambda: [None for _ in self.process.stderr], daemon=True).start()
        self.ws = WebSocket(url)
        self.next_id = 0
        self.events = []
        target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        self.session = self.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]

    def call(self, method, params=None, session=None, timeout=120):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        self.ws.send(json.dumps(message))
        deadline = time.time() + timeout
        while time.time() < deadline:
            reply = json.loads(self.ws.recv())
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            if "method" in reply:
                self.events.append(reply)
        raise RuntimeError(f"{method}: no answer from Chromium")

    def page(self, method, params=None):
        return self.call(method, params, session=self.session)

    def wait_for(self, event, timeout=60):
        deadline = time.time() + timeout
        while time.time() < deadline:
            for e in self.events:
                if e.get("method") == event:
                    return e
            reply = json.loads(self.ws.recv())
            if "method" in reply:
                self.events.append(reply)
        raise RuntimeError(f"the page did not fire {event}")

    def close(self):
        if getattr(self, "process", None) and self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(10)
            except subprocess.TimeoutExpired:
                self.process.kill()
        shutil.rmtree(self.profile, ignore_errors=True)


# ---- PNG decoding (8-bit RGB/RGBA, no interlace: what Chromium writes) ----
def decode_png(data):
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width, height, bpp = 8, b"", 0, 0, 0
    while pos < len(data):
        n, = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or interlace != 0 or colour not in (2, 6):
                raise RuntimeError(f"unexpected PNG format (depth {depth}, colour type {colour})")
            bpp = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev, i = [], bytearray(stride), 0
    for _ in range(height):
        f, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        if f == 1:
            for x in range(bpp, stride):
                line[x] = (line[x] + line[x - bpp]) & 255
        elif f == 2:
            line = bytearray((a + b) & 255 for a, b in zip(line, prev))
        elif f == 3:
            for x in range(stride):
                line[x] = (line[x] + ((line[x - bpp] if x >= bpp else 0) + prev[x]) // 2) & 255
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
    return width, height, bpp, rows


def pixel_stats(png):
    """(fraction of pixels not white, pixels in colour) of a PNG screenshot."""
    width, height, bpp, rows = decode_png(png)
    ink = colour = 0
    for line in rows:
        for x in range(0, width * bpp, bpp):
            r, g, b = line[x], line[x + 1], line[x + 2]
            if r < 235 or g < 235 or b < 235:
                ink += 1
                if max(r, g, b) - min(r, g, b) > 60:
                    colour += 1
    return ink / max(1, width * height), colour


FIGURES_JS = """JSON.stringify({
  height: Math.ceil(document.documentElement.scrollHeight),
  missing: document.querySelectorAll('.missing').length,
  figures: Array.from(document.querySelectorAll('figure')).map(f => {
    const img = f.querySelector('img'), r = (img || f).getBoundingClientRect();
    return {x: r.left + window.scrollX, y: r.top + window.scrollY, w: r.width, h: r.height,
            decoded: !!img && img.complete && img.naturalWidth > 0,
            name: (f.querySelector('figcaption i') || {textContent: '?'}).textContent.replace(/[()]/g, '')};
  })})"""


def check(path, screenshot, min_figures, chromium):
    problems = []
    browser = Browser(chromium)
    try:
        for domain in ("Page", "Runtime", "Log", "Network"):
            browser.page(f"{domain}.enable")
        browser.page("Emulation.setDeviceMetricsOverride",
                     {"width": WIDTH, "height": 1400, "deviceScaleFactor": 1, "mobile": False})
        url = "file://" + os.path.abspath(path)
        browser.page("Page.navigate", {"url": url})
        browser.wait_for("Page.loadEventFired")
        time.sleep(0.5)  # late console messages
        info = json.loads(browser.page("Runtime.evaluate", {"expression": FIGURES_JS, "returnByValue": True})
                          ["result"]["value"])
        for e in browser.events:
            m, p = e.get("method"), e.get("params", {})
            if m == "Runtime.consoleAPICalled":
                problems.append("console message: " + " ".join(str(a.get("value", a.get("description", "")))
                                                               for a in p.get("args", [])))
            elif m == "Runtime.exceptionThrown":
                problems.append("exception: " + p.get("exceptionDetails", {}).get("text", ""))
            elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                problems.append("log error: " + p["entry"].get("text", ""))
            elif m == "Network.requestWillBeSent":
                req = p.get("request", {}).get("url", "")
                if not (req == url or req.startswith("data:")):
                    problems.append("requests a resource outside the page: " + req[:100])
            elif m == "Network.loadingFailed":
                problems.append("a request failed: " + p.get("errorText", ""))
        figures = info["figures"]
        if len(figures) < min_figures:
            problems.append(f"{len(figures)} figures, expected at least {min_figures}")
        if info["missing"]:
            problems.append(f"{info['missing']} plot(s) not drawn")
        for f in figures:
            if not f["decoded"] or f["w"] < 300 or f["h"] < 150:
                problems.append(f"{f['name']}: image not shown ({f['w']:.0f} x {f['h']:.0f} px, decoded "
                                f"{f['decoded']})")
                continue
            shot = browser.page("Page.captureScreenshot", {
                "format": "png", "captureBeyondViewport": True,
                "clip": {"x": f["x"], "y": f["y"], "width": f["w"], "height": f["h"], "scale": SCALE}})
            ink, colour = pixel_stats(base64.b64decode(shot["data"]))
            ok = ink >= 0.01 and colour >= 20
            print(f"  {f['name']:42s} {f['w']:.0f} x {f['h']:.0f} px: {100 * ink:5.1f} % ink, {colour:6d} px in "
                  f"colour{'' if ok else '  <- blank?'}")
            if not ok:
                problems.append(f"{f['name']}: the screenshot shows no plot ({100 * ink:.2f} % ink, {colour} px "
                                "in colour)")
        # The whole page, for the record, and a small copy to check that it is not blank.
        page = {"x": 0, "y": 0, "width": WIDTH, "height": info["height"]}
        full = browser.page("Page.captureScreenshot",
                            {"format": "png", "captureBeyondViewport": True, "clip": dict(page, scale=1)})
        with open(screenshot, "wb") as out:
            out.write(base64.b64decode(full["data"]))
        small = browser.page("Page.captureScreenshot",
                             {"format": "png", "captureBeyondViewport": True, "clip": dict(page, scale=0.1)})
        ink, colour = pixel_stats(base64.b64decode(small["data"]))
        print(f"  whole page {WIDTH} x {info['height']} px: {100 * ink:.1f} % ink; screenshot {screenshot}")
        if ink < 0.02:
            problems.append(f"the page's screenshot is blank ({100 * ink:.2f} % ink)")
    finally:
        browser.close()
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("report")
    ap.add_argument("--screenshot", default=None, help="where to write the page's screenshot (PNG)")
    ap.add_argument("--min-figures", type=int, default=1)
    ap.add_argument("--chromium", default=shutil.which("chromium") or shutil.which("chromium-browser") or "chromium")
    a = ap.parse_args()
    if not os.path.isfile(a.report):
        print(f"check_report: {a.report}: no such file")
        return 1
    screenshot = a.screenshot or os.path.splitext(a.report)[0] + ".png"
    print(f"check_report: {a.report}")
    problems = check(a.report, screenshot, a.min_figures, a.chromium)
    for p in problems:
        print("  FAIL: " + p)
    if problems:
        return 1
    print("check_report: the page loads clean, is self-contained and shows every plot")
    return 0


if __name__ == "__main__":
    sys.exit(main())
