"""Render the documentation's images from the templates: python docs/render_images.py [--dpi 110].

Builds ``templates/f150.yaml``, prints it to PDF with LibreOffice headless (which recalculates every
formula on load, so the picture is what a person sees on opening the workbook), finds the pages by their
text (``pdftotext``) and writes them as PNG with ``pdftoppm`` (poppler-utils) under ``docs/images/``:

- ``summary.png``: the Summary page, the design review;
- ``fig<N>.png``: the page that holds each of the paper's figures (Sweeps: Figs. 2-4; Trace: Fig. 8;
  Dynamic: Fig. 9); figures that share a page share its image (``fig2-3.png``).

It also prints the pages of each sheet, the total and each sheet's print scale: the figures the docs
state about printing.
Regenerated on purpose (the images are committed), not by the tests. Needs LibreOffice (``soffice``)
and poppler-utils.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from evbook.verify.engines import LIBREOFFICE_RECALC_XCU, find_soffice  # noqa: E402
from evbook.io.loader import load  # noqa: E402
from evbook.model.pipeline import compute_models  # noqa: E402
from evbook.workbook import layout  # noqa: E402
from evbook.workbook.writer import render  # noqa: E402
from evbook.workbook.build import build_workbook  # noqa: E402

SHEETS = {v for k, v in vars(layout).items() if k.startswith("SHEET_") and isinstance(v, str)}

#: image -> (sheet whose header the page carries, words the page must show)
IMAGES = {
    "summary": ("Summary", None),
    "fig2": ("Sweeps", "Fig. 2"),
    "fig3": ("Sweeps", "Fig. 3"),
    "fig4": ("Sweeps", "Fig. 4"),
    "fig8": ("Trace", "Fig. 8"),
    "fig9": ("Dynamic", "Fig. 9"),
}


def render_pdf(book: Path, outdir: Path) -> Path:
    """The workbook printed to PDF by LibreOffice headless, with formulas recalculated on load."""
    with tempfile.TemporaryDirectory(prefix="evbook-render-profile-") as profile:
        user = Path(profile) / "user"
        user.mkdir()
        (user / "registrymodifications.xcu").write_text(LIBREOFFICE_RECALC_XCU, encoding="utf-8")
        subprocess.run([find_soffice(), f"-env:UserInstallation={Path(profile).as_uri()}", "--headless",
                        "--norestore", "--nologo", "--convert-to", "pdf:calc_pdf_Export", "--outdir", str(outdir),
                        str(book)], stdin=subprocess.DEVNULL, capture_output=True, timeout=600, check=True,
                       env=dict(os.environ, HOME=profile))
    return outdir / (book.stem + ".pdf")


def page_texts(pdf: Path) -> list[str]:
    text = subprocess.run(["pdftotext", "-layout", str(pdf), "-"], capture_output=True, text=True, check=True).stdout
    pages = text.split("\f")
    return pages[:-1] if pages and not pages[-1].strip() else pages


def sheet_of(page: str) -> str:
    """The sheet a page belongs to, from its footer ``<sheet> ... Page n of N``."""
    lines = page.rstrip("\n").splitlines()
    m = re.match(r"^\s*(\S+)", lines[-1]) if lines else None
    return m.group(1) if m else "?"


def print_report() -> dict:
    """``{sheet: {"scale", "breaks", "pages"}}``: what the page setup decided for the F-150 (its estimate)."""
    inp = load(ROOT / "templates" / "f150.yaml")
    m = compute_models(inp)
    _, book = render(inp, m.results, m.dynamic, m.derived, m.studies, m.acceleration, m.cycles, package=False)
    return book.print_report


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dpi", type=int, default=110, help="resolution of the PNGs (default 110)")
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "images")
    args = ap.parse_args(argv)
    for tool in ("pdftotext", "pdftoppm"):
        if shutil.which(tool) is None:
            sys.exit(f"render_images: {tool} not found (apt-get install poppler-utils)")
    args.out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="evbook-render-") as tmp:
        book = Path(tmp) / "f150.xlsx"
        build_workbook(ROOT / "templates" / "f150.yaml", book)
        pdf = render_pdf(book, Path(tmp))
        pages = page_texts(pdf)
        sheets = []
        for p in pages:                 # a page of charts only has no footer text: its sheet is the one before
            sheets.append(sheet_of(p) if sheet_of(p) in SHEETS or not sheets else sheets[-1])
        counts: dict = {}
        for s in sheets:
            counts[s] = counts.get(s, 0) + 1
        print(f"F-150: {len(pages)} pages: " + ", ".join(f"{s} {n}" for s, n in counts.items()))
        print("print scale [%] of each sheet: " + ", ".join(f"{s} {v['scale']}" for s, v in print_report().items()))
        by_page: dict = {}
        for name, (sheet, words) in IMAGES.items():
            hits = [i for i, (p, s) in enumerate(zip(pages, sheets), 1) if s == sheet and (words is None or words in p)]
            if not hits:
                print(f"  {name}: no {sheet} page shows {words!r}; not rendered", file=sys.stderr)
                continue
            by_page.setdefault(hits[0], []).append(name)
        for old in args.out.glob("*.png"):
            old.unlink()
        for page, names in by_page.items():
            # fig2 and fig3 on one page: fig2-3.png
            name = names[0] + "".join("-" + n.removeprefix("fig") for n in names[1:])
            stem = Path(tmp) / name
            subprocess.run(["pdftoppm", "-png", "-r", str(args.dpi), "-f", str(page), "-l", str(page),
                            "-singlefile", str(pdf), str(stem)], check=True)
            shutil.copyfile(stem.with_suffix(".png"), args.out / f"{name}.png")
            print(f"  {name}.png: page {page} ({sheets[page - 1]})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
