"""Headless Chromium driven over the DevTools protocol on a pipe
(--remote-debugging-pipe: JSON messages ended by NUL on fds 3 and 4), with
nothing but the standard library: open a page, evaluate JavaScript, move the
mouse, take a screenshot, and list every request the page made.

As a script it opens liegraph.view() pages and prints when each was drawn
(docs/view.md's load times):

    /usr/bin/python3 python/tests/headless_chromium.py [--runs=3] PAGE.html...
"""
import base64
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

# Debian's chromium, headless as root in a container: no sandbox, no GPU
# (WebGL through SwiftShader, which has to be asked for), and none of the
# background connections (updates, sync, field trials) a profile makes.
FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
         "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--disable-extensions",
         "--disable-default-apps", "--mute-audio", "--hide-scrollbars")


def find_chromium():
    """The chromium binary, or None."""
    for name in (os.environ.get("LIEGRAPH_CHROMIUM"), "chromium", "chromium-browser"):
        path = name and shutil.which(name)
        if path:
            return path
    return None


class BrowserError(Exception):
    pass


class HeadlessChromium:
    """One browser with one page (a fresh profile, removed on close)."""

    def __init__(self, width=1200, height=800, binary=None, timeout=60):
        # The window, in CSS pixels at a device pixel ratio of 1.
        self.timeout = timeout
        self.profile = tempfile.mkdtemp(prefix="liegraph-chromium-")
        to_browser, self._commands = os.pipe()
        self._replies, from_browser = os.pipe()

        def onto_3_and_4():  # in the child, before exec
            a, b = os.dup(to_browser), os.dup(from_browser)
            os.dup2(a, 3)
            os.dup2(b, 4)

        command = [binary or find_chromium(), *FLAGS, "--remote-debugging-pipe",
                   f"--user-data-dir={self.profile}", f"--window-size={width},{height}",
                   "about:blank"]
        self._log = open(os.path.join(self.profile, "stderr.txt"), "w")
        self.process = subprocess.Popen(command, pass_fds=(3, 4), preexec_fn=onto_3_and_4,
                                        stdin=subprocess.DEVNULL, stdout=self._log,
                                        stderr=self._log)
        os.close(to_browser)
        os.close(from_browser)
        self._buffer = b""
        self._next_id = 0
        self.events = []
        target = self.command("Target.createTarget", url="about:blank")["targetId"]
        self.session = self.command("Target.attachToTarget", targetId=target,
                                    flatten=True)["sessionId"]
        self.page("Page.enable")
        self.page("Network.enable")
        self.page("Runtime.enable")
        self.page("Emulation.setDeviceMetricsOverride", width=width, height=height,
                  deviceScaleFactor=1, mobile=False)

    def _read_message(self, deadline):
        while b"\0" not in self._buffer:
            if time.monotonic() > deadline:
                raise BrowserError("chromium did not answer in time")
            chunk = os.read(self._replies, 1 << 20)
            if not chunk:
                raise BrowserError("chromium exited: " + self.stderr()[-2000:])
            self._buffer += chunk
        message, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(message)

    def command(self, method, session=None, **params):
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params}
        if session:
            message["sessionId"] = session
        os.write(self._commands, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + self.timeout
        while True:
            reply = self._read_message(deadline)
            if reply.get("id") == self._next_id:
                if "error" in reply:
                    raise BrowserError(f"{method}: {reply['error']}")
                return reply["result"]
            self.events.append(reply)

    def page(self, method, **params):
        return self.command(method, session=self.session, **params)

    def evaluate(self, expression, await_promise=False):
        result = self.page("Runtime.evaluate", expression=expression, returnByValue=True,
                           awaitPromise=await_promise)
        if "exceptionDetails" in result:
            details = result["exceptionDetails"]
            raise BrowserError(details.get("exception", {}).get("description")
                               or details.get("text"))
        return result["result"].get("value")

    def open(self, path):
        self.page("Page.navigate", url="file://" + os.path.abspath(path))

    def wait_for(self, expression, timeout=None):
        """Polls `expression` until it is truthy; returns its value."""
        deadline = time.monotonic() + (timeout or self.timeout)
        while time.monotonic() < deadline:
            value = self.evaluate(expression)
            if value:
                return value
            time.sleep(0.05)
        raise BrowserError(f"timed out waiting for {expression}")

    def move_mouse(self, x, y):
        self.page("Input.dispatchMouseEvent", type="mouseMoved", x=float(x), y=float(y))

    def screenshot(self, path):
        data = self.page("Page.captureScreenshot", format="png")["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))

    def requested_urls(self):
        return [e["params"]["request"]["url"] for e in self.events
                if e.get("method") == "Network.requestWillBeSent"]

    def console_errors(self):
        return [e["params"] for e in self.events
                if e.get("method") == "Runtime.exceptionThrown"]

    def cpu_seconds(self):
        """CPU time (user + system) the browser's processes have used so far,
        by kind: {"renderer": s, "gpu": s, "other": s} (Linux' /proc)."""
        children = {}
        for entry in os.listdir("/proc"):
            if entry.isdigit():
                try:
                    with open(f"/proc/{entry}/stat") as f:
                        fields = f.read().rsplit(")", 1)[1].split()
                    with open(f"/proc/{entry}/cmdline", "rb") as f:
                        command = f.read().replace(b"\0", b" ").decode(errors="replace")
                except OSError:
                    continue
                seconds = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
                children.setdefault(int(fields[1]), []).append((int(entry), command, seconds))
        totals = {"renderer": 0.0, "gpu": 0.0, "other": 0.0}
        stack = [self.process.pid]
        while stack:
            for pid, command, seconds in children.get(stack.pop(), []):
                kind = ("gpu" if "--type=gpu-process" in command else
                        "renderer" if "--type=renderer" in command else "other")
                totals[kind] += seconds
                stack.append(pid)
        return totals

    def stderr(self):
        self._log.flush()
        with open(os.path.join(self.profile, "stderr.txt"), errors="replace") as f:
            return f.read()

    def close(self):
        try:
            self.command("Browser.close")
        except BrowserError:
            pass
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        os.close(self._commands)
        os.close(self._replies)
        self._log.close()
        shutil.rmtree(self.profile, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def main(arguments):
    import argparse
    import statistics
    parser = argparse.ArgumentParser(description="Opens liegraph.view() pages in headless "
                                     "Chromium and prints when each was drawn.")
    parser.add_argument("pages", nargs="+", metavar="PAGE.html")
    parser.add_argument("--runs", type=int, default=3, help="browsers per page (default 3)")
    args = parser.parse_args(arguments)
    for path in args.pages:
        drawn_times = []
        for run in range(args.runs):
            with HeadlessChromium() as browser:
                load = os.getloadavg()[0]
                started = time.monotonic()
                browser.open(path)
                drawn = browser.wait_for(
                    "document.body && document.body.getAttribute('data-liegraph-drawn-ms')",
                    timeout=300)
                wall = time.monotonic() - started
                loaded, plotly, filled = (
                    browser.evaluate(f"document.body.getAttribute('data-liegraph-{n}-ms')")
                    for n in ("loaded", "plotly", "filled"))
                fetched = [u for u in browser.requested_urls()
                           if not u.startswith(("file:", "data:"))]
                cpu = browser.cpu_seconds()
                drawn_times.append(float(drawn))
                print(f"{path}: {os.path.getsize(path) / 1e6:.1f} MB; ms after navigation "
                      f"start: HTML and data read {loaded}, plotly.js run {plotly}, traces "
                      f"made {filled}, drawn {drawn} "
                      f"({wall:.2f} s wall; load average {load:.2f}; CPU s: renderer "
                      f"{cpu['renderer']:.2f}, GPU process {cpu['gpu']:.2f}, other "
                      f"{cpu['other']:.2f}; {len(fetched)} requests off the file)")
        if args.runs > 1:
            print(f"{path}: drawn after {statistics.median(drawn_times) / 1000:.2f} s (median "
                  f"of {args.runs}; {min(drawn_times) / 1000:.2f} to "
                  f"{max(drawn_times) / 1000:.2f} s)")


if __name__ == "__main__":
    main(sys.argv[1:])
