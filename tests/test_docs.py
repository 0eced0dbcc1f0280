"""The documentation site builds in strict mode, and every example on its pages (and in the
README) runs: shell and Python blocks are executed, file blocks are checked against the file they
show or written for the blocks after them, and a `text` block marked as output is what the
example above it printed. Other `text` blocks are usage, never examples; an untagged block fails,
so nothing slips past unrun."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml

from conftest import ROOT

DOCS = ROOT / "docs"
PAGES = [ROOT / "README.md", *sorted(DOCS.glob("*.md"))]
RUN = {"sh", "python"}
FILES = {"yaml", "pddl", "json"}
# The markers each kind of block takes: a file block says where it lives, a text block may be output.
MARKERS = {"run": {None}, "file": {"same as", "excerpt of", "write"}, "text": {None, "output"}}
BLOCK = re.compile(
    r"(?:<!-- (?P<marker>[a-z ]+)(?:: (?P<path>\S+))? -->\n)?^```(?P<lang>\S*)\n(?P<body>.*?)^```$", re.S | re.M
)

# What a page's examples must print (a check that they did what the page says they do).
PRINTS = {
    "own-domain.md": [
        "(wipe robot sponge1 receptacle12_dining_table",
        "2 of 2 problems keep their optimal plans",
        "16 jobs: 0 already in wipe.sqlite, 16 run (16 solved)",
        "| fd-lama-first +scrub |",
    ],
    "tour.md": [
        "; status: solved",
        "| fd-lama-first +scrub |",
        "valid plan of",
        "; optimum 31, the plan 0.0 % above it",
    ],
    "api.md": ["steps;", "objects after SCRUB"],
    "planners.md": ["19 19 True 0.0"],
    "benchmarking.md": ["Gap %"],
}


@dataclass(frozen=True)
class Block:
    page: Path
    line: int
    lang: str
    body: str
    marker: str | None
    path: str | None

    def where(self) -> str:
        return f"{self.page.relative_to(ROOT)}:{self.line}"


def blocks(page: Path) -> list[Block]:
    text = page.read_text()
    return [
        Block(page, text.count("\n", 0, m.start("lang")) + 1, m["lang"], m["body"], m["marker"], m["path"])
        for m in BLOCK.finditer(text)
    ]


def run_block(block: Block, work: Path) -> str:
    if block.lang == "sh":
        script = (
            f'set -euo pipefail\ntgc() {{ "{sys.executable}" -m tgc "$@"; }}\npython() {{ "{sys.executable}" "$@"; }}\n'
            + block.body
        )
        command = ["bash", "-c", script]
    else:
        command = [sys.executable, "-c", block.body]
    result = subprocess.run(command, cwd=work, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, (
        f"{block.where()}: the example failed\n{result.stdout[-3000:]}{result.stderr[-3000:]}"
    )
    return result.stdout


def check_file_block(block: Block, work: Path, later: list[Block]) -> None:
    if block.marker == "same as":
        assert block.body == (ROOT / block.path).read_text(), f"{block.where()}: differs from {block.path}"
    elif block.marker == "excerpt of":
        assert block.body in (ROOT / block.path).read_text(), f"{block.where()}: not a part of {block.path}"
    else:  # write
        (work / block.path).parent.mkdir(parents=True, exist_ok=True)
        (work / block.path).write_text(block.body)
        assert any(block.path in b.body for b in later if b.lang in RUN), f"{block.where()}: nothing uses {block.path}"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_every_example_runs(page, tmp_path):
    """A page's blocks in order, in a folder holding a copy of examples/ (as a clone has it)."""
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    found = blocks(page)
    printed = []
    for i, block in enumerate(found):
        kind = "run" if block.lang in RUN else "file" if block.lang in FILES else block.lang
        assert kind in MARKERS, f"{block.where()}: a block is tagged sh, python, a file's language or text"
        assert block.marker in MARKERS[kind], (
            f"{block.where()}: marker {block.marker!r}; a {block.lang} block takes {sorted(map(str, MARKERS[kind]))}"
        )
        if block.page.name == "README.md" and block.body.startswith("python3 -m venv"):
            continue  # the two commands: tests/test_readme.py and tests/test_packaging.py run them
        if block.lang in RUN:
            printed.append(run_block(block, tmp_path))
        elif block.marker == "output":
            assert printed and block.body in printed[-1], f"{block.where()}: not what the example above printed"
        elif block.lang in FILES:
            check_file_block(block, tmp_path, found[i + 1 :])
    output = "".join(printed)
    for expected in PRINTS.get(page.name, []):
        assert expected in output, f"{page.name}: its examples did not print {expected!r}"


@pytest.mark.parametrize("launcher", ["module", "script"])
def test_site_builds_strictly(tmp_path, launcher):
    """mkdocs in strict mode: a broken link, anchor or API reference fails the build; the same
    from `python -m mkdocs` and from the `mkdocs` script beside the `tgc` one."""
    script = Path(sys.executable).parent / "mkdocs"
    if launcher == "script" and not script.is_file():
        pytest.skip("no mkdocs script beside this interpreter")
    mkdocs = [sys.executable, "-m", "mkdocs"] if launcher == "module" else [str(script)]
    result = subprocess.run(
        [*mkdocs, "build", "--strict", "--site-dir", str(tmp_path / "site")],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr[-5000:]
    api = (tmp_path / "site" / "api" / "index.html").read_text()
    assert "load_domain" in api and "A built-in domain by name" in api  # generated from the docstrings
    cli = (tmp_path / "site" / "cli" / "index.html").read_text()
    assert 'id="tgc-scene-info"' in cli and "--budget" in cli  # every command's help, from the parser


def test_every_page_is_in_the_navigation():
    config = yaml.safe_load((ROOT / "mkdocs.yml").read_text())
    listed = {page for entry in config["nav"] for page in entry.values()}
    assert listed == {p.name for p in DOCS.glob("*.md")}
