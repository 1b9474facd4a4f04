"""``make docs``' last step: the built site, opened from disk in a headless Chromium with no
network, works as a reader uses it.

* every page of the navigation is a file the link names (not a folder listing);
* the search finds pages (its index loaded from disk, no server);
* the formulas are typeset (MathJax, bundled) and no raw TeX is left on a page that has some;
* no page asks for anything outside the site (each request the browser makes is a file:// URL
  inside site/: no CDN, no font service).

It drives Chromium through the DevTools protocol (a websocket, tornado's client: no other
dependency) with its network cut off (every non-file request fails). Chromium comes from
Debian's package; when it is missing and this runs as root with apt, it is installed first.
Exit status 1 with one line per failure.
"""
from __future__ import annotations

import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SITE = ROOT / "site"


def chromium() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        if shutil.which(name):
            return shutil.which(name)
    if os.geteuid() == 0 and shutil.which("apt-get"):
        print("check_site: installing Debian's chromium (once)", flush=True)
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        r = subprocess.run(["apt-get", "install", "-y", "-q", "chromium"], env=env, capture_output=True, text=True)
        if r.returncode != 0:
            subprocess.run(["apt-get", "update", "-q"], env=env, capture_output=True)
            r = subprocess.run(["apt-get", "install", "-y", "-q", "chromium"], env=env, capture_output=True, text=True)
        if r.returncode == 0 and shutil.which("chromium"):
            return shutil.which("chromium")
    raise SystemExit("check_site: no Chromium here (apt-get install chromium): the site was not checked")


class Page:
    """One browser tab over the DevTools protocol."""

    def __init__(self, ws_url: str):
        from tornado.ioloop import IOLoop
        from tornado.websocket import websocket_connect
        self.loop = IOLoop.current()
        self.ws = self.loop.run_sync(lambda: websocket_connect(ws_url, max_message_size=64 << 20))
        self.n = 0
        self.events: list[dict] = []

    def call(self, method: str, **params) -> dict:
        self.n += 1
        mid = self.n
        self.loop.run_sync(lambda: self.ws.write_message(json.dumps({"id": mid, "method": method, "params": params})))
        while True:
            msg = self.loop.run_sync(self.ws.read_message, timeout=60)
            if msg is None:
                raise RuntimeError("the browser closed the connection")
            d = json.loads(msg)
            if d.get("id") == mid:
                if "error" in d:
                    raise RuntimeError(f"{method}: {d['error']}")
                return d.get("result", {})
            self.events.append(d)

    def eval(self, expr: str):
        r = self.call("Runtime.evaluate", expression=expr, returnByValue=True, awaitPromise=True)
        return r.get("result", {}).get("value")

    def wait(self, expr: str, timeout_s: float = 15.0):
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout_s:
            v = self.eval(expr)
            if v:
                return v
            time.sleep(0.2)
        return self.eval(expr)

    def open(self, url: str) -> None:
        self.call("Page.navigate", url=url)
        self.wait("document.readyState === 'complete'")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main(argv=None) -> int:
    global SITE
    argv = sys.argv[1:] if argv is None else argv
    if argv:                                   # another built site (default: site/)
        SITE = Path(argv[0]).resolve()
    if not (SITE / "index.html").is_file():
        raise SystemExit(f"check_site: no {SITE / 'index.html'}: build the site first (make docs)")
    exe = chromium()
    port = free_port()
    profile = tempfile.mkdtemp(prefix="marsis-chromium-")
    proc = subprocess.Popen([exe, "--headless=new", "--no-sandbox", "--disable-gpu", f"--user-data-dir={profile}",
                             f"--remote-debugging-port={port}", "--remote-allow-origins=*", "--no-first-run",
                             "about:blank"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    problems: list[str] = []
    try:
        from urllib.request import urlopen
        t0 = time.monotonic()
        targets = None
        while time.monotonic() - t0 < 30:
            try:
                targets = json.loads(urlopen(f"http://127.0.0.1:{port}/json/list", timeout=2).read())
                if any(t.get("type") == "page" for t in targets):
                    break
            except OSError:
                time.sleep(0.2)
        if not targets:
            raise SystemExit("check_site: Chromium did not start")
        page = Page(next(t for t in targets if t.get("type") == "page")["webSocketDebuggerUrl"])
        page.call("Page.enable")
        page.call("Runtime.enable")
        page.call("Network.enable")
        # no network: any request that is not a file of the site fails, and is counted
        page.call("Network.emulateNetworkConditions", offline=True, latency=0, downloadThroughput=-1,
                  uploadThroughput=-1)
        base = SITE.resolve().as_uri() + "/"
        page.open(base + "index.html")
        links = page.eval("Array.from(document.querySelectorAll('nav.md-nav--primary a.md-nav__link[href]'))"
                          ".map(a => a.href)") or []
        pages = sorted({u.split("#")[0] for u in links if u.startswith("file:")})
        if len(pages) < 10:
            problems.append(f"the navigation lists {len(pages)} pages from disk (expected every page of mkdocs.yml)")
        for u in pages:
            path = Path(u[len("file://"):])
            if not path.is_file():
                problems.append(f"navigation link {u}: no such file (a folder listing when opened from disk)")
        # the search, from disk
        page.open(base + "index.html?q=campaign")
        hits = page.wait("document.querySelectorAll('.md-search-result__item').length", 20.0) or 0
        if hits < 1:
            problems.append("the search found nothing for 'campaign' opened from disk")
        # the formulas
        maths = 0
        for u in pages:
            page.open(u)
            n = page.eval("document.querySelectorAll('.arithmatex').length") or 0
            if not n:
                continue
            maths += 1
            done = page.wait(f"document.querySelectorAll('.arithmatex mjx-container').length >= {n}", 20.0)
            raw = page.eval("Array.from(document.querySelectorAll('.arithmatex')).filter(e => "
                            "!e.querySelector('mjx-container')).map(e => e.textContent.slice(0, 40))")
            if not done or raw:
                problems.append(f"{u}: {len(raw or [])} of {n} formulas not typeset (raw TeX: {(raw or [''])[0]!r})")
        if not maths:
            problems.append("no page has a formula: the formula check checked nothing")
        outside = sorted({e["params"]["request"]["url"] for e in page.events
                          if e.get("method") == "Network.requestWillBeSent"
                          and not e["params"]["request"]["url"].startswith((base, "data:", "about:", "blob:"))})
        for u in outside:
            problems.append(f"a page asked for {u} (outside the site: it fails without network)")
        print(f"check_site: {len(pages)} pages from disk, search {hits} results, formulas on {maths} pages, "
              f"{len(outside)} requests outside the site")
    finally:
        os.killpg(proc.pid, 9)
        proc.wait()
        shutil.rmtree(profile, ignore_errors=True)
    for p in problems:
        print(f"check_site: FAIL: {p}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    raise SystemExit(main())
