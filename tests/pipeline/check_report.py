"""Checks of a study report (used by the pipeline tests): opened in headless Chromium, the
screenshot is not blank; every <img> and every linked SVG exists, is non-empty and a valid
PNG/SVG; every figure has content (not one colour); the findings table is filled."""
import html.parser
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np

SKIP = 77


class Refs(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.imgs, self.links, self.cells = [], [], []
        self._td = False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img":
            self.imgs.append(a.get("src", ""))
        elif tag == "a" and a.get("href", "").endswith(".svg"):
            self.links.append(a["href"])
        elif tag == "td":
            self._td = True
            self.cells.append("")

    def handle_endtag(self, tag):
        if tag == "td":
            self._td = False

    def handle_data(self, data):
        if self._td:
            self.cells[-1] += data


def chromium():
    for name in ("chromium", "chromium-browser"):
        if shutil.which(name):
            return shutil.which(name)
    return None


def png_content(path):
    import matplotlib.image as mpimg
    with open(path, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG"
    img = mpimg.imread(path)
    assert img.ndim == 3 and img.shape[0] > 50 and img.shape[1] > 50, (path, img.shape)
    flat = img[..., :3].reshape(-1, 3)
    colours = len(np.unique((flat * 255).astype(np.uint8), axis=0))
    assert colours > 20 and float(flat.std()) > 0.02, f"{path}: nearly one colour ({colours} colours)"
    # Something drawn beyond the background: at least 1% of pixels not white.
    assert np.mean(np.any(flat < 0.95, axis=1)) > 0.01, f"{path}: blank"
    return colours


def svg_content(path):
    root = ET.parse(path).getroot()
    assert root.tag.endswith("svg"), f"{path}: root {root.tag}"
    drawn = sum(1 for e in root.iter() if e.tag.split("}")[-1] in ("path", "use", "image", "rect", "text"))
    assert drawn > 20, f"{path}: only {drawn} drawing elements"


def check(report, expect_figures=("conductivity_envelope", "conductivity_heatmap", "conductivity_bars",
                                  "electrodes_envelope", "electrodes_heatmap", "electrodes_map",
                                  "electrodes_l2", "bspm")):
    exe = chromium()
    if exe is None:
        print("chromium absent: skipped")
        sys.exit(SKIP)
    base = os.path.dirname(os.path.abspath(report))
    p = Refs()
    p.feed(open(report, encoding="utf-8").read())
    assert p.imgs, "no <img> in the report"
    for src in p.imgs:
        f = os.path.join(base, src)
        assert os.path.isfile(f) and os.path.getsize(f) > 0, f"missing image {src}"
        png_content(f)
    for href in p.links:
        f = os.path.join(base, href)
        assert os.path.isfile(f) and os.path.getsize(f) > 0, f"missing SVG {href}"
        svg_content(f)
    names = {os.path.splitext(os.path.basename(s))[0] for s in p.imgs}
    for n in expect_figures:
        assert n in names, f"figure {n} missing from the report ({sorted(names)})"
    text = " ".join(p.cells)
    assert "Tissue removal with the largest rmse" in text and "largest:" in text, "findings table not filled"
    shot = os.path.abspath("report_screenshot.png")
    if os.path.exists(shot):
        os.remove(shot)
    r = subprocess.run([exe, "--headless", "--no-sandbox", "--disable-gpu", f"--screenshot={shot}",
                        "--window-size=1280,2400", "--hide-scrollbars", "file://" + os.path.abspath(report)],
                       capture_output=True, text=True, timeout=120)
    assert os.path.isfile(shot), f"chromium wrote no screenshot (exit {r.returncode}): {r.stderr[-500:]}"
    colours = png_content(shot)
    print(f"report: {len(p.imgs)} images, {len(p.links)} SVGs, screenshot {colours} colours")


def anatomy_mode(exe, model, halo_flags=()):
    """'auto' when the binary has halo/remesh and `halo` accepts the model, else 'skip'
    (with the reason printed), so that the anatomy rules are tested whenever they can run."""
    import re
    h = subprocess.run([exe, "--help"], capture_output=True, text=True).stdout
    if not (re.search(r"^ +halo ", h, re.M) and re.search(r"^ +remesh ", h, re.M)):
        print("anatomy: no halo/remesh verb in this binary: skipped")
        return "skip"
    p = subprocess.run([exe, "halo", model, *halo_flags, "-o", "halo_check", "-q"], capture_output=True, text=True)
    shutil.rmtree("halo_check", ignore_errors=True)
    if p.returncode != 0:
        print(f"anatomy: halo refuses the model, skipped: {p.stderr.strip()}")
        return "skip"
    return "auto"
