#!/usr/bin/env python3
"""Opens HTML pages in headless Chromium and checks what a reader would see.

Usage: browser_check.py CHROMIUM PAGE.html...

Chromium is driven through its DevTools protocol over a pipe (--remote-debugging-pipe: JSON
messages ended by a NUL byte on file descriptors 3 and 4), so nothing beyond Python's standard
library is needed. For every page:
  1. every image loads (the page's own script counts them into data-images and
     data-images-broken; the count must match the <img> tags in the file);
  2. the console shows no error and no script throws;
  3. every flip (.flip) and slider (.slider) changes what is shown: a screenshot of it (images
     and caption; a slider's images alone) before and after a real mouse event (a click on a
     flip's image, a click on a slider's image) differs;
  4. a click at 20 %, 50 % and 80 % of a slider's image puts its dividing line and the edge of
     the wiped image where it clicked, within 2 px.
Prints one line per page and exits 1 if any check fails.
"""
import json
import os
import re
import subprocess
import sys
import tempfile


class Chromium:
    """One headless Chromium and one tab, spoken to through the DevTools pipe."""

    def __init__(self, binary):
        to_browser_r, self.to_browser = os.pipe()
        self.from_browser, from_browser_w = os.pipe()
        self.profile = tempfile.mkdtemp()
        flags = ("--headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
                 "--disable-background-networking --disable-component-update --disable-sync "
                 "--hide-scrollbars --remote-debugging-pipe")
        # The shell puts our pipe ends on descriptors 3 (commands in) and 4 (answers out).
        command = f"exec {binary} {flags} --user-data-dir={self.profile} 3<&{to_browser_r} 4>&{from_browser_w}"
        self.process = subprocess.Popen(["bash", "-c", command], pass_fds=(to_browser_r, from_browser_w),
                                        stderr=subprocess.DEVNULL, stdout=subprocess.DEVNULL)
        os.close(to_browser_r)
        os.close(from_browser_w)
        self.buffer = b""
        self.next_id = 0
        self.events = []
        self.session = None
        target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        self.session = self.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Page", "Runtime", "Log"):
            self.call(f"{domain}.enable")
        self.call("Emulation.setDeviceMetricsOverride",
                  {"width": 1280, "height": 900, "deviceScaleFactor": 1, "mobile": False})

    def message(self):
        while b"\0" not in self.buffer:
            chunk = os.read(self.from_browser, 1 << 16)
            if not chunk:
                raise RuntimeError("chromium closed the DevTools pipe")
            self.buffer += chunk
        text, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(text)

    def call(self, method, params=None):
        self.next_id += 1
        request = {"id": self.next_id, "method": method, "params": params or {}}
        if self.session:
            request["sessionId"] = self.session
        os.write(self.to_browser, json.dumps(request).encode() + b"\0")
        while True:
            m = self.message()
            if m.get("id") == self.next_id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})
            self.events.append(m)

    def wait_for(self, method):
        while True:
            for i, e in enumerate(self.events):
                if e.get("method") == method:
                    return self.events.pop(i)
            self.events.append(self.message())

    def evaluate(self, expression):
        r = self.call("Runtime.evaluate", {"expression": expression, "returnByValue": True,
                                           "awaitPromise": True})
        if "exceptionDetails" in r:
            raise RuntimeError(f"script failed: {r['exceptionDetails']}")
        return r["result"].get("value")

    def screenshot(self, clip):
        return self.call("Page.captureScreenshot", {"format": "png", "clip": dict(clip, scale=1)})["data"]

    def click(self, x, y):
        for kind in ("mouseMoved", "mousePressed", "mouseReleased"):
            self.call("Input.dispatchMouseEvent",
                      {"type": kind, "x": x, "y": y, "button": "left", "clickCount": 1})

    def errors(self):
        """The console errors and exceptions seen so far (and forgets them)."""
        found = []
        for e in self.events:
            p = e.get("params", {})
            if e.get("method") == "Runtime.consoleAPICalled" and p.get("type") == "error":
                found.append(" ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", [])))
            elif e.get("method") == "Runtime.exceptionThrown":
                found.append(p["exceptionDetails"].get("text", "exception"))
            elif e.get("method") == "Log.entryAdded" and p["entry"].get("level") == "error":
                found.append(p["entry"].get("text", "") + " " + p["entry"].get("url", ""))
        self.events = [e for e in self.events if e.get("method") == "Page.loadEventFired"]
        return found

    def close(self):
        self.process.kill()
        self.process.wait()


# Where a widget is (document coordinates, for the screenshot) and where to click it
# (viewport coordinates), after scrolling it into view.
LOCATE = """(() => {
  const w = document.querySelectorAll('.flip, .slider')[%d];
  w.scrollIntoView({block: 'center'});
  // A flip's whole figure, caption included: a flip between two equal images (a golden and a
  // run that matches it) still changes its label. A slider's images only: its line moving
  // is not the picture changing.
  const wipe = w.querySelector('.wipe');
  const shown = (wipe || w).getBoundingClientRect();
  const target = (wipe || w.querySelector('.lens') || w.querySelector('img:not([hidden])')).getBoundingClientRect();
  return {kind: wipe ? 'slider' : 'flip',
          clip: {x: shown.x + scrollX, y: shown.y + scrollY, width: shown.width, height: shown.height},
          // A slider is clicked a fifth of the way along: far from the middle it starts at.
          at: [target.x + target.width * (wipe ? 0.2 : 0.5), target.y + target.height / 2]};
})()"""

# Where a slider's line, and the edge of its clipped image, stand after a click (viewport x),
# and the images' own left and width.
SLIDER_STATE = """(() => {
  const w = document.querySelectorAll('.flip, .slider')[%d];
  const wipe = w.querySelector('.wipe'), line = w.querySelector('.line');
  const img = wipe.querySelector('img').getBoundingClientRect();
  const l = line.getBoundingClientRect();
  const inset = parseFloat((w.querySelector('.over').style.clipPath.match(/inset\\(0(?:px)? ([0-9.]+)%%/) || [0, NaN])[1]);
  return {line: l.x + l.width / 2, edge: img.x + img.width * (1 - inset / 100),
          left: img.x, width: img.width, wipe: wipe.getBoundingClientRect().width};
})()"""


def check_slider_line(browser, i, y):
    """A click at 20 %, 50 % and 80 % of a slider's image puts its line, and the edge of the
    clipped image, where it clicked (within 2 px), and the slider is exactly as wide as its
    image."""
    problems = []
    for fraction in (0.2, 0.5, 0.8):
        state = browser.evaluate(SLIDER_STATE % i)
        x = state["left"] + state["width"] * fraction
        browser.click(x, y)
        browser.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")
        state = browser.evaluate(SLIDER_STATE % i)
        if abs(state["wipe"] - state["width"]) > 1:
            problems.append(f"slider {i}: {state['wipe']:.0f} px wide, its image {state['width']:.0f}")
        for what in ("line", "edge"):
            if not abs(state[what] - x) <= 2:
                problems.append(f"slider {i}: a click at {fraction:.0%} ({x:.0f} px) put the {what} at {state[what]:.0f} px")
    return problems


def check_page(browser, path):
    problems = []
    browser.call("Page.navigate", {"url": "file://" + os.path.abspath(path)})
    browser.wait_for("Page.loadEventFired")
    counts = browser.evaluate("({images: document.body.dataset.images, broken: document.body.dataset.imagesBroken,"
                              " widgets: document.querySelectorAll('.flip, .slider').length})")
    with open(path, encoding="utf-8") as f:
        tags = len(re.findall(r"<img\b", f.read()))
    if counts["images"] is None:
        problems.append("the page's image count did not run")
    elif int(counts["images"]) != tags or int(counts["broken"]) != 0:
        problems.append(f"{counts['broken']} of {counts['images']} images broken ({tags} <img> tags)")
    changed = 0
    for i in range(counts["widgets"]):
        where = browser.evaluate(LOCATE % i)
        if where["clip"]["width"] < 1 or where["clip"]["height"] < 1:
            problems.append(f"{where['kind']} {i} has no size")
            continue
        before = browser.screenshot(where["clip"])
        browser.click(*where["at"])
        browser.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")
        after = browser.screenshot(where["clip"])
        if before == after:
            problems.append(f"{where['kind']} {i}: a click did not change what it shows")
        else:
            changed += 1
        if where["kind"] == "slider":
            problems += check_slider_line(browser, i, where["at"][1])
    problems += [f"console: {e}" for e in browser.errors()]
    return counts, changed, problems


def main():
    if len(sys.argv) < 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    browser = Chromium(sys.argv[1])
    failed = 0
    try:
        for page in sys.argv[2:]:
            counts, changed, problems = check_page(browser, page)
            status = "ok" if not problems else "FAILED"
            print(f"{status}: {page}: {counts['images']} images loaded, "
                  f"{changed} of {counts['widgets']} flips and sliders change on a click")
            for p in problems:
                print(f"    {p}")
            failed += bool(problems)
    finally:
        browser.close()
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
