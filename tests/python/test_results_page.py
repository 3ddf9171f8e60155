"""The results page of `biofish render` works in a real browser (headless Debian
chromium through chromedriver): moving the time slider redraws the canvas from
the snapshot data embedded in the page, with the body where the snapshot puts
it, and needs no network. Fails, never skips, when chromium is missing."""

import json
import math
import os
import pathlib
import shutil
import subprocess

import pytest

from conftest import ROOT

BODY_FILL = (0x8C, 0x8C, 0x8C)  # biofish::io::plot::colours::BODY_FILL


def biofish_bin():
    path = pathlib.Path(os.environ.get("BIOFISH_BIN", ROOT / "target" / "release" / "biofish"))
    if not path.is_file():
        pytest.fail(f"{path} is missing: build it with `cargo build --release` (cargo xtask test does)")
    return str(path)


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    d = tmp_path_factory.mktemp("page")
    run = lambda *a: subprocess.run([biofish_bin(), *a], check=True, capture_output=True)
    # A turn: the body moves and rotates between the first and the last snapshot.
    run("maneuver", "turn", "--duration", "1.5", "--dt", "0.01", "--snapshots", "0.1",
        "--csv", str(d / "turn.csv"), "--plot", str(d))
    run("render", str(d), "--size", "240x160")
    return d / "index.html"


@pytest.fixture(scope="module")
def browser():
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver_path = shutil.which("chromedriver")
    if not chromium or not driver_path:
        pytest.fail("chromium and chromedriver are needed (apt-get install chromium chromium-driver; .ci/run does)")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"):
        options.add_argument(arg)
    driver = webdriver.Chrome(service=Service(driver_path), options=options)
    yield driver
    driver.quit()


READ_BACK = """
const c = document.getElementById('view');
const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
let n = 0, sx = 0, sy = 0;
for (let i = 0; i < d.length; i += 4) {
  if (d[i] === arguments[0] && d[i + 1] === arguments[1] && d[i + 2] === arguments[2]) {
    const p = i / 4; n += 1; sx += p % c.width; sy += Math.floor(p / c.width);
  }
}
return [n, sx, sy, c.width, c.height, c.toDataURL()];
"""

MOVE = """
const s = document.getElementById('slider');
s.value = String(arguments[0]);
s.dispatchEvent(new Event('input'));
return document.getElementById('time').textContent;
"""


def polygon_centroid_area(xy):
    """Area centroid and area of a closed polygon given as a flat [x0, y0, ...] list."""
    pts = list(zip(xy[0::2], xy[1::2]))
    a = cx = cy = 0.0
    for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1]):
        cross = x0 * y1 - x1 * y0
        a += cross
        cx += (x0 + x1) * cross
        cy += (y0 + y1) * cross
    a *= 0.5
    return cx / (6 * a), cy / (6 * a), abs(a)


def fixed_view(data, width, height):
    """The fixed camera as the page documents it (src/render/page.rs)."""
    xs = [x for f in data["frames"] for x in f["body"][0::2]]
    ys = [y for f in data["frames"] for y in f["body"][1::2]]
    m = 0.5 * data["chord"]
    x0, x1, y0, y1 = min(xs) - m, max(xs) + m, min(ys) - m, max(ys) + m
    s = min(width / (x1 - x0), height / (y1 - y0))
    return 0.5 * (x0 + x1), 0.5 * (y0 + y1), s


def test_the_slider_draws_the_body_where_the_snapshot_puts_it(page, browser):
    html = page.read_text()
    assert "http://" not in html.replace("http://www.w3.org", "") and "<link" not in html, "self-contained"
    browser.get(page.as_uri())
    data = browser.execute_script("return JSON.parse(document.getElementById('snapshot-data').textContent);")
    last = len(data["frames"]) - 1
    assert last == 15, "snapshots at 0, 0.1, ..., 1.5 s"
    pictures = []
    for k in (0, last // 2, last):
        stamp = browser.execute_script(MOVE, k)
        assert stamp == f"t = {data['frames'][k]['t']:.2f} s"
        n, sx, sy, w, h, url = browser.execute_script(READ_BACK, *BODY_FILL)
        cx, cy, s = fixed_view(data, w, h)
        bx, by, area = polygon_centroid_area(data["frames"][k]["body"])
        expected = (0.5 * w + (bx - cx) * s, 0.5 * h - (by - cy) * s)
        # The fill covers the body's area less its anti-aliased edge and outline.
        assert 0.4 * area * s * s < n < 1.1 * area * s * s, (n, area * s * s)
        got = (sx / n, sy / n)
        assert math.dist(got, expected) < 2.0, (k, got, expected)
        pictures.append(url)
    assert len(set(pictures)) == 3, "the picture changes with the slider"


def test_the_follow_camera_keeps_the_vehicle_centred(page, browser):
    browser.get(page.as_uri())
    browser.execute_script("const c = document.getElementById('camera'); c.value = 'follow'; c.dispatchEvent(new Event('change'));")
    data = browser.execute_script("return JSON.parse(document.getElementById('snapshot-data').textContent);")
    for k in (0, len(data["frames"]) - 1):
        browser.execute_script(MOVE, k)
        n, sx, sy, w, h, _ = browser.execute_script(READ_BACK, *BODY_FILL)
        f = data["frames"][k]
        s = min(w, h) / (4 * data["chord"])
        bx, by, _ = polygon_centroid_area(f["body"])
        expected = (0.5 * w + (bx - f["pose"][0]) * s, 0.5 * h - (by - f["pose"][1]) * s)
        assert math.dist((sx / n, sy / n), expected) < 2.0
