"""The README and docs/: links resolve, commands run, no issue numbers, the README stays short."""

from __future__ import annotations

import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
LINK = re.compile(r"!?\[(?:[^\]\[]|\[[^\]]*\])*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")


def _slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, markup and punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[`*_]|\[([^\]]*)\]\([^)]*\)", lambda m: m.group(1) or "", heading.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text, flags=re.UNICODE)
    return text.replace(" ", "-")


def _anchors(path: Path) -> set:
    out, seen = set(), {}
    in_code = False
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("```"):
            in_code = not in_code
        if in_code or not line.startswith("#"):
            continue
        slug = _slug(line.lstrip("#"))
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        out.add(slug if n == 0 else f"{slug}-{n}")
    return out


def _links(path: Path):
    text = re.sub(r"```.*?```", "", path.read_text(encoding="utf-8"), flags=re.S)   # not inside code blocks
    text = re.sub(r"`[^`\n]*`", "", text)
    return LINK.findall(text)


def test_slug_rule_on_known_headings():
    assert _slug("Dynamics-only study (no range inputs)") == "dynamics-only-study-no-range-inputs"
    assert _slug("Measured road load against the paper's estimates") == "measured-road-load-against-the-papers-estimates"
    assert _slug("`vehicle`") == "vehicle"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_every_link_resolves_to_a_file_or_anchor(page):
    links = _links(page)
    bad = []
    for target in links:
        if re.match(r"^[a-z]+://", target) or target.startswith("mailto:"):
            continue
        file_part, _, anchor = target.partition("#")
        dest = (page.parent / file_part).resolve() if file_part else page
        if not dest.exists():
            bad.append(f"{target}: no file {dest.relative_to(ROOT) if ROOT in dest.parents else dest}")
        elif anchor and dest.suffix == ".md" and anchor not in _anchors(dest):
            bad.append(f"{target}: no heading #{anchor} in {dest.name}")
    assert not bad, bad


def test_the_link_check_finds_a_broken_link(tmp_path):
    page = tmp_path / "p.md"
    page.write_text("# Top\n\n[ok](#top) [gone](missing.md) [no anchor](#nowhere) `[code](x.md)`\n")
    assert [t for t in _links(page)] == ["#top", "missing.md", "#nowhere"]
    assert "nowhere" not in _anchors(page) and "top" in _anchors(page)


def test_every_docs_page_is_reachable_from_the_table_of_contents():
    toc = {t.partition("#")[0] for t in _links(ROOT / "docs" / "README.md")}
    pages = {p.name for p in (ROOT / "docs").glob("*.md")} - {"README.md"}
    assert pages <= toc, sorted(pages - toc)


def test_no_page_or_source_refers_to_issue_numbers():
    pattern = re.compile(r"issue[ -][0-9]", re.I)
    files = [ROOT / "README.md", *(ROOT / "docs").rglob("*.md"), *(ROOT / "src").rglob("*.py"),
             *(ROOT / "src").rglob("*.md")]
    hits = [f"{f.relative_to(ROOT)}:{i}" for f in files
            for i, line in enumerate(f.read_text(encoding="utf-8").splitlines(), 1) if pattern.search(line)]
    assert not hits, hits


def test_the_readme_is_short_and_keeps_the_quick_start_commands():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    assert len(text.splitlines()) <= 200
    # .ci/run runs exactly this test command
    assert "pip install . && evbook build templates/f150.yaml\npip install -e '.[test]' && python -m pytest -n auto\n" \
        in text
    assert "pip install -e '.[test]' && python -m pytest -n auto" in (ROOT / ".ci" / "run").read_text()


def _evbook(args, cwd):
    return subprocess.run([sys.executable, "-m", "evbook", *args], cwd=cwd, capture_output=True, text=True, timeout=300)


@pytest.mark.slow
def test_the_readme_commands_run_and_print_the_papers_f150(tmp_path):
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    shutil.copytree(ROOT / "templates", tmp_path / "templates")
    (tmp_path / "docs").mkdir()
    commands = [c.strip() for block in re.findall(r"```bash\n(.*?)```", text, re.S) for line in block.splitlines()
                for c in line.split("&&") if c.strip().startswith("evbook ")]
    assert "evbook build templates/f150.yaml" in commands and any(c.startswith("evbook new") for c in commands)
    outputs = {}
    for command in commands:
        args = [a.strip('"') for a in re.findall(r'"[^"]*"|\S+', command)][1:]
        res = _evbook(args, tmp_path)
        assert res.returncode == 0, f"{command}: {res.stderr}"
        outputs[command] = res.stdout
    assert (tmp_path / "output" / "f150.xlsx").is_file() and (tmp_path / "output" / "tacoma.xlsx").is_file()
    # the README's figures for the paper's F-150 at 80 mph, by hand: P = (1/2 rho V^2 C_D A + f_r m g) V
    rho, v = 0.00236 * 14.59390294 / 0.3048 ** 3, 80 * 0.44704
    area, mass = 34 * 0.3048 ** 2, 5000 * 0.45359237
    power = (0.5 * rho * v ** 2 * 0.45 * area + 0.015 * mass * 9.80665) * v
    battery = power / 0.75
    assert f"{power / 1000:.1f} kW motor, {battery / 1000:.1f} kW battery, {battery / 300:.0f} A at" in " ".join(
        text.split())
    shown = re.search(r"cruise motor power\s+([\d.]+) kW", outputs["evbook build templates/f150.yaml"]).group(1)
    assert math.isclose(float(shown), power / 1000, abs_tol=0.006)


def test_the_readme_error_sample_is_what_evbook_prints(tmp_path):
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    sample = re.search(r"^evbook: error: f150\.yaml:.*$", readme, re.M).group(0)
    text = (ROOT / "templates" / "f150.yaml").read_text(encoding="utf-8").replace("frontal_area: 34 ft^2",
                                                                                   "frontal_area: 34 kg")
    (tmp_path / "f150.yaml").write_text(text, encoding="utf-8")
    res = _evbook(["build", "f150.yaml"], tmp_path)
    assert res.returncode == 2 and res.stderr.strip() == sample and not (tmp_path / "output").exists()
