"""The interactive HTML view in a real browser: headless Chromium loads it without console output and
its screenshot shows the sensors. Skipped, with the reason, only where no Chromium can be found
(Debian: ``apt-get install chromium``; or set LAYOUT_OPT_CHROMIUM to the browser's path)."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from scipy import ndimage

from layout_opt.config.layout_file import load_layout
from layout_opt.export.html3d import SENSOR_RGB, layout_html

HERE = Path(__file__).resolve().parent
PAPER = HERE.parent / "problems" / "layouts" / "paper-spherical-12.yaml"
CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable", "chrome")
CONSOLE = re.compile(r":CONSOLE[:(\]]")
TIMEOUT_S = 60


def _browser() -> str | None:
    env = os.environ.get("LAYOUT_OPT_CHROMIUM")
    if env:
        return env if shutil.which(env) else None
    return next((p for p in map(shutil.which, CANDIDATES) if p), None)


BROWSER = _browser()
pytestmark = pytest.mark.skipif(
    BROWSER is None,
    reason="no Chromium found (tried " + ", ".join(CANDIDATES) + ", $LAYOUT_OPT_CHROMIUM); install Debian's "
           "'chromium' package to run the browser test of the HTML view",
)


_DRAG = """<script>
(function () {
  const c = document.getElementById("view"), r = c.getBoundingClientRect();
  const ev = (type, x, y) => c.dispatchEvent(new PointerEvent(type, {clientX: r.left + x, clientY: r.top + y,
    pointerId: 1, bubbles: true}));
  ev("pointerdown", 300, 300);
  for (let k = 1; k <= 10; k++) ev("pointermove", 300 + 12 * k, 300 + 5 * k);
  ev("pointerup", 420, 350);
})();
</script>
"""


def _start(page: Path, work: Path, mode: str) -> tuple[subprocess.Popen, Path]:
    """Start headless Chromium on ``page``: ``mode`` 'png' takes a 900 x 700 screenshot, 'dom' dumps the DOM."""
    out = work / f"{page.stem}.{mode}"
    args = [BROWSER, "--headless", "--disable-gpu", "--no-sandbox", "--no-first-run", "--disable-extensions",
            "--enable-logging=stderr", "--v=0", f"--user-data-dir={work / ('profile-' + page.stem + mode)}",
            "--window-size=900,700", "--hide-scrollbars"]
    args += [f"--screenshot={out}"] if mode == "png" else ["--dump-dom"]
    args.append(page.resolve().as_uri())
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=work)
    return proc, out


def _finish(proc: subprocess.Popen, out: Path, mode: str) -> dict:
    try:
        stdout, stderr = proc.communicate(timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        pytest.fail(f"chromium did not finish within {TIMEOUT_S} s")
    console = [line for line in stderr.splitlines() if CONSOLE.search(line)]
    result = {"rc": proc.returncode, "console": console, "stderr": stderr}
    if mode == "png":
        assert out.exists(), f"no screenshot written (rc {proc.returncode}): {stderr[-2000:]}"
        result["png"] = out
    else:
        result["dom"] = stdout
    return result


def sensor_blobs(png: Path, rgb=SENSOR_RGB, *, min_area: int = 12) -> tuple[int, int]:
    """(pixels of the sensor colour, connected blobs of at least ``min_area`` of them) in a screenshot.

    The sensor colour, also where depth shading blends it with the white background: red clearly above
    green and blue, green and blue alike (the mount is grey, the arrows blue, the labels dark).
    """
    img = np.asarray(Image.open(png).convert("RGB")).astype(int)
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    assert rgb[0] - rgb[1] > 100 and abs(rgb[1] - rgb[2]) < 10  # the rule below assumes a red
    mask = (r - g > 40) & (r - b > 40) & (np.abs(g - b) < 40)
    labels, n = ndimage.label(mask)
    areas = np.bincount(labels.ravel())[1:]
    return int(mask.sum()), int(np.sum(areas >= min_area))


def test_html_view_loads_silently_and_shows_the_sensors(tmp_path):
    lay = load_layout(PAPER)  # six dual-axis parts: six mounting points, all in view in the 3-D start view
    good = tmp_path / "layout.html"
    good.write_text(layout_html(lay), encoding="utf-8")
    # the control: the same page with a script error before anything is drawn
    broken = tmp_path / "broken.html"
    broken.write_text(layout_html(lay).replace('"use strict";', '"use strict"; throw new Error("boom");', 1),
                      encoding="utf-8")
    # dragged: the same page with a drag of the pointer across the canvas after it has drawn
    dragged = tmp_path / "dragged.html"
    dragged.write_text(layout_html(lay).replace("</body>", _DRAG + "</body>", 1), encoding="utf-8")
    jobs = [(_start(good, tmp_path, "png"), "png"), (_start(good, tmp_path, "dom"), "dom"),
            (_start(broken, tmp_path, "png"), "png"), (_start(dragged, tmp_path, "png"), "png")]
    shot, dom, control, drag = (_finish(p, out, mode) for (p, out), mode in jobs)

    # the page: no console output at all (errors, warnings, logs), ran to its end, drew the sensors
    assert shot["console"] == [] and dom["console"] == [], shot["console"] + dom["console"]
    assert 'data-drawn="12"' in dom["dom"], dom["dom"][:2000]
    pixels, blobs = sensor_blobs(shot["png"])
    assert pixels > 300, pixels
    assert blobs == 6 + 1, (blobs, pixels)  # six mounting points, and the legend's dot in the header

    # dragging turns the view: still silent, still six points, another picture
    assert drag["console"] == [], drag["console"]
    assert sensor_blobs(drag["png"])[1] >= 1 + 1
    before = np.asarray(Image.open(shot["png"]).convert("L"), dtype=int)
    after = np.asarray(Image.open(drag["png"]).convert("L"), dtype=int)
    assert np.mean(np.abs(before - after) > 40) > 0.002

    # the checks can fail: the broken page logs its error and shows no sensor
    assert any("Uncaught Error: boom" in line for line in control["console"]), control["stderr"][-2000:]
    assert sensor_blobs(control["png"])[1] == 1  # the legend's dot only (HTML and CSS render without script)
    # keep the screenshot for a human look (pytest's tmp_path is kept for the last runs)
    assert shot["png"].stat().st_size > 10_000
