"""`pip install .` gives a working `tgc` whose specs and templates ship inside the wheel."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import venv
import zipfile
from pathlib import Path

import pytest

from conftest import ROOT


def _tracked_copy(dest: Path) -> Path:
    """The checkout as a clean clone would have it (tracked and new files, no build leftovers)."""
    listing = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard"], cwd=ROOT, capture_output=True, text=True
    )
    if listing.returncode != 0:
        pytest.skip("not a git checkout")
    for name in listing.stdout.splitlines():
        source = ROOT / name
        if source.is_file():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, dest / name)
    return dest


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    src = _tracked_copy(tmp_path_factory.mktemp("src"))
    out = tmp_path_factory.mktemp("dist")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(out), str(src)], check=True)
    (path,) = out.glob("tgc-*.whl")
    return path


def test_wheel_holds_specs_templates_and_grammars(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    for domain in ("flat-rearrangement", "rearrangement", "courier", "lifted-rearrangement", "lifted-courier"):
        assert f"tgc/specs/domains/{domain}.yaml" in names
    assert {
        "tgc/templates/pddl/domain.pddl.j2",
        "tgc/templates/pddl/problem.pddl.j2",
        "tgc/dsl/expressions.lark",
        "tgc/pddl/pddl.lark",
        "tgc/backends/pddl.py",
        "tgc/cli.py",
        "tgc/py.typed",
    } <= names


def test_fresh_venv_compiles_a_builtin_spec(wheel, tmp_path):
    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True)
    python = env_dir / "bin" / "python"
    install = subprocess.run([str(python), "-m", "pip", "install", "-q", str(wheel)], capture_output=True, text=True)
    assert install.returncode == 0, install.stderr[-3000:]
    work = tmp_path / "elsewhere"  # not the checkout: nothing may be found beside the sources
    work.mkdir()
    clean_env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    result = subprocess.run(
        [str(env_dir / "bin" / "tgc"), "compile", "courier", "--out", "out"],
        cwd=work,
        capture_output=True,
        text=True,
        env=clean_env,
    )
    assert result.returncode == 0, result.stderr
    assert "(:action stowinbagthreeslot" in (work / "out" / "domain.pddl").read_text()
    # the README's main job, in the fresh environment
    sampled = subprocess.run(
        [
            str(env_dir / "bin" / "tgc"),
            "sample",
            "taskographyv2tiny1scrub",
            "--generate",
            "tiny",
            "--seed",
            "0",
            "--out",
            "suite",
        ],
        cwd=work,
        capture_output=True,
        text=True,
        env=clean_env,
    )
    assert sampled.returncode == 0, sampled.stderr
    assert len(list((work / "suite" / "test").glob("problem*.pddl"))) == 55
    where = subprocess.run(
        [str(python), "-c", "import tgc; print(tgc.__file__)"], cwd=work, capture_output=True, text=True, env=clean_env
    )
    assert str(env_dir) in where.stdout
