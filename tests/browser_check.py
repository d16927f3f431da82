"""Loads report pages in headless Chromium, served over loopback, and reads back what the
loaded page holds: every image decoded (natural width > 0), the rows of every gate
table, and the console's errors (from Chromium's log)."""

from __future__ import annotations

import functools
import http.server
import json
import re
import subprocess
import threading
from pathlib import Path

HARNESS = """<!doctype html><html><body><pre id="out">pending</pre><script>
const page = new URLSearchParams(location.search).get("page");
const f = document.createElement("iframe");
f.style.width = "1200px"; f.style.height = "2000px";
f.onload = () => {
  const d = f.contentDocument, imgs = [...d.images];
  Promise.all(imgs.map(i => i.complete ? null : new Promise(r => { i.onload = r;
                                                             i.onerror = r; })))
    .then(() => { document.getElementById("out").textContent = "RESULT " + JSON.stringify({
      images: imgs.length,
      undecoded: imgs.filter(i => !(i.naturalWidth > 0)).map(i => i.getAttribute("src")),
      gate_rows: [...d.querySelectorAll("table.gates")].map(
        t => t.querySelectorAll("tr").length - 1),
      h1: d.querySelectorAll("h1").length,
      matrix: (t => t ? {first: d.querySelector("table") === t,
                         methods: t.rows[0].querySelectorAll("th.m").length,
                         cases: [...t.rows].slice(1).map(r => r.cells[0].textContent),
                         cells: [...t.rows].slice(1).map(
                           r => r.querySelectorAll("td[data-method]").length)}
                     : null)(d.getElementById("verdict-matrix"))}); });
};
f.src = page; document.body.appendChild(f);
</script></body></html>"""
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run",
         "--enable-logging=stderr", "--v=0", "--virtual-time-budget=20000"]
CONSOLE_ERROR = re.compile(r"CONSOLE.*(Uncaught|Failed to load|Error)", re.I)


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


def serve(folder: Path):
    """An HTTP server on a free loopback port serving ``folder``; call .shutdown()."""
    handler = functools.partial(_Quiet, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server


def inspect(browser: str, folder: Path, server, page: str, profile: Path) -> dict:
    """{"images", "undecoded", "gate_rows", "h1", "matrix", "console_errors"} of
    ``page`` ("matrix": the verdict matrix's methods, cases and cells per row, and
    whether it is the page's first table; null when the page has none)."""
    (folder / "_check.html").write_text(HARNESS)
    url = f"http://127.0.0.1:{server.server_address[1]}/_check.html?page={page}"
    proc = subprocess.run([browser, *FLAGS, f"--user-data-dir={profile}", "--dump-dom", url],
                          capture_output=True, text=True, timeout=180)
    found = re.search(r"RESULT (\{.*?\})</pre>", proc.stdout.replace("&quot;", '"'))
    if not found:
        raise AssertionError(f"{page}: the harness did not report ({proc.stderr[-1500:]})")
    out = json.loads(found.group(1))
    out["console_errors"] = [line for line in proc.stderr.splitlines()
                             if CONSOLE_ERROR.search(line)]
    return out
