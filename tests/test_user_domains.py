"""A user's own domain, scene and files end to end: the official PDDL files with SCRUB and the
learned planners, relations files for any domain, and no silent failure in between."""

from __future__ import annotations

from pathlib import Path

import pytest

from conftest import OFFICIAL_PDDL, ROOT, assert_bad_input, needs_official, tgc_in_process

CARRY = ROOT / "examples" / "authoring" / "carry.yaml"
CARRY_PROBLEM = ROOT / "examples" / "authoring" / "problem.pddl"
OFFICIAL_DOMAIN = OFFICIAL_PDDL / "taskographyv2tiny1scrub.pddl"
OFFICIAL_PROBLEM = OFFICIAL_PDDL / "taskographyv2tiny1scrub_test" / "problem90.pddl"


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


@needs_official
@pytest.mark.parametrize(
    "args",
    [
        ["plan", OFFICIAL_DOMAIN, OFFICIAL_PROBLEM, "--scrub", "--timeout", "60"],
        ["plan", OFFICIAL_DOMAIN, OFFICIAL_PROBLEM, "--planner", "random+seek", "--timeout", "60"],
        ["scrub", OFFICIAL_DOMAIN, OFFICIAL_PROBLEM, "--out", "{tmp}/scrubbed.pddl"],
        ["compile", OFFICIAL_DOMAIN, "--scene", OFFICIAL_PROBLEM, "--out", "{tmp}/out"],
    ],
    ids=lambda args: " ".join(str(a) for a in args[:1] + args[3:4]),
)
def test_official_domain_files_take_their_builtins_sections(tmp_path, args):
    code, _, stderr = tgc_in_process(*(str(a).replace("{tmp}", str(tmp_path)) for a in args), deadline=120)
    assert code == 0, stderr
    assert stderr.count("is the built-in domain 'rearrangement'") <= 1


def pddl_carry(tmp_path) -> tuple[Path, Path]:
    """carry.yaml compiled to PDDL: a domain that is no built-in, with no sections of its own."""
    code, _, stderr = tgc_in_process("compile", CARRY, "--problem", CARRY_PROBLEM, "--out", tmp_path)
    assert code == 0, stderr
    return tmp_path / "domain.pddl", tmp_path / "problem.pddl"


def test_a_domain_without_relations_names_both_ways_to_give_them(tmp_path):
    domain, problem = pddl_carry(tmp_path)
    code, _, stderr = tgc_in_process("scrub", domain, problem, "--out", tmp_path / "s.pddl")
    assert_bad_input(code, stderr, "does not declare the relations SCRUB follows", "--relations FILE.yaml", "spec")
    assert "is the built-in" not in stderr


def test_a_relations_file_gives_any_domain_scrub_and_scene_sections(tmp_path):
    domain, problem = pddl_carry(tmp_path)
    relations = write(
        tmp_path / "relations.yaml", "scrub:\n  keep: [robot]\n  follow: [at, lies]\n  connectivity: [door]\n"
    )
    for spec in (domain, CARRY):  # a PDDL domain, and a YAML spec that has no scrub: section
        code, stdout, stderr = tgc_in_process("plan", spec, problem, "--relations", relations, "--scrub")
        assert code == 0 and "status: solved, length 12" in stdout, stderr


@pytest.mark.parametrize(
    "text,message",
    [
        ("scrubb:\n  keep: [robot]\n", "relations.yaml:1:1: error: unknown key 'scrubb'"),
        ("scrub:\n  follow: [att]\n", "relations.yaml:2:12: error: unknown predicate 'att'"),
        ("scene:\n  objects: {room: roomz}\n", "unknown scene kind 'roomz'"),
        ("{}\n", "needs a 'scene:' or a 'scrub:' section"),
    ],
)
def test_a_bad_relations_file(tmp_path, text, message):
    domain, problem = pddl_carry(tmp_path)
    relations = write(tmp_path / "relations.yaml", text)
    code, _, stderr = tgc_in_process("plan", domain, problem, "--relations", relations)
    assert_bad_input(code, stderr, message)
