"""`tgc compile` and `tgc --help` as a user runs them."""

from __future__ import annotations

import json
import subprocess
import sys

from conftest import ROOT, TINY_SAMPLE, run_tgc
from tgc.loading import load_domain, load_problem
from tgc.resources import builtin_domains

EXAMPLE = ROOT / "examples" / "apartment" / "problem.pddl"


def test_help_describes_every_option():
    top = run_tgc("--help")
    assert top.returncode == 0 and "compile" in top.stdout
    sub = run_tgc("compile", "--help")
    assert sub.returncode == 0
    for option in ("DOMAIN", "--problem", "--param", "--to", "--out"):
        assert option in sub.stdout


def test_a_command_registers_and_imports_itself_alone():
    from tgc.cli import COMMANDS, build_parser, leaf_commands

    assert {name.split()[1] for name, _ in leaf_commands(build_parser())} == set(COMMANDS)
    assert {name.split()[1] for name, _ in leaf_commands(build_parser(["plan", "x.pddl"]))} == {"plan"}
    assert {name.split()[1] for name, _ in leaf_commands(build_parser(["--version"]))} == set(COMMANDS)
    code = "import sys\nfrom tgc.cli import main\ntry:\n    main(['plan', '--help'])\nexcept SystemExit:\n    pass\n"
    code += "print('loaded:', *sorted(m for m in sys.modules if m.startswith('tgc.commands.')))"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert "usage: tgc plan" in result.stdout
    assert result.stdout.split("loaded:")[1].split() == ["tgc.commands.common", "tgc.commands.plan"]


def test_compile_builtin_to_pddl(tmp_path):
    result = run_tgc("compile", "rearrangement", "--problem", EXAMPLE, "--out", tmp_path)
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "domain.pddl").read_text().startswith("(define (domain rearrangement)")
    problem = (tmp_path / "problem.pddl").read_text()
    assert "(:domain rearrangement)" in problem
    assert sorted(p.name for p in tmp_path.iterdir()) == ["domain.pddl", "problem.pddl"]


def test_compile_every_builtin_by_name(tmp_path):
    for name in builtin_domains():
        out = tmp_path / name
        assert run_tgc("compile", name, "--out", out).returncode == 0
        assert f"(define (domain {name})" in (out / "domain.pddl").read_text()


def test_compile_yaml_path_and_pddl_path(tmp_path):
    spec = ROOT / "examples" / "authoring" / "carry.yaml"
    assert run_tgc("compile", spec, "--param", "hands=3", "--out", tmp_path / "yaml").returncode == 0
    compiled = tmp_path / "yaml" / "domain.pddl"
    assert "(:action pick3" in compiled.read_text()
    again = run_tgc("compile", compiled, "--out", tmp_path / "pddl")
    assert again.returncode == 0
    assert (tmp_path / "pddl" / "domain.pddl").read_text() == compiled.read_text()


def test_compile_to_up_prints_a_summary(tmp_path):
    result = run_tgc("compile", "rearrangement", "--problem", EXAMPLE, "--to", "up", "--out", tmp_path)
    assert result.returncode == 0, result.stderr
    assert "kind:" in result.stdout and "NEGATIVE_CONDITIONS" in result.stdout
    info = json.loads((tmp_path / "up-summary.json").read_text())
    problem = load_problem(EXAMPLE, load_domain("rearrangement"))
    assert info["actions"] == 10 and info["goals"] == 1
    assert info["objects"] == len(problem.objects) == 22
    assert info["initial_facts"] == len(problem.init) == 39


def test_pddl_commands_do_not_import_unified_planning(tmp_path):
    code = (
        "import sys; from tgc.cli import main; "
        f"main(['compile', 'courier', '--problem', {str(EXAMPLE)!r}, '--out', {str(tmp_path)!r}]); "
        "print('unified_planning' in sys.modules)"
    )
    # the apartment has no bag slots, but it is a valid courier problem (its facts are rearrangement's)
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip().splitlines()[-1] == "False"


def test_written_files_follow_the_umask(tmp_path):
    """Files are staged with mkstemp (mode 0600) and renamed into place: they get what an
    ordinary open() would, 0666 less the umask."""
    import os
    import subprocess
    import sys

    for umask, mode in ((0o022, 0o644), (0o077, 0o600), (0o002, 0o664)):
        out = tmp_path / f"{umask:o}"
        code = f"import os, sys; os.umask({umask}); from tgc.cli import main; sys.exit(main())"
        args = [sys.executable, "-c", code, "compile", "rearrangement", "--out", str(out)]
        subprocess.run(args, check=True, capture_output=True)
        assert os.stat(out / "domain.pddl").st_mode & 0o777 == mode


def documented_json_keys() -> dict[str, tuple[set[str], dict[str, set[str]]]]:
    """Per command of docs/cli.md's `--json` table: its top-level keys, and the keys of the
    objects in each of its lists (`key`: [{...}]), as the table writes them."""
    import re

    from conftest import ROOT

    table = {}
    for row in re.findall(r"^\| `(tgc [a-z ]+)` \| (.*) \|$", (ROOT / "docs" / "cli.md").read_text(), re.M):
        command, keys = row
        lists = {
            name: set(re.findall(r"`(\w+)`", inner)) for name, inner in re.findall(r"`(\w+)`: \[\{(.*?)\}\]", keys)
        }
        top = re.sub(r"\[\{.*?\}\]|\([^()]*\)", "", keys)
        table[command] = (set(re.findall(r"`(\w+)`", top)), lists)
    return table


def test_every_result_command_prints_json(tmp_path):
    """--json on each command that prints results: one object, with exactly the keys docs/cli.md
    documents, and the same facts as the text output."""
    import re

    from conftest import ROOT, run_tgc

    documented = documented_json_keys()
    assert set(documented) == {
        "tgc plan",
        "tgc validate",
        "tgc planners",
        "tgc suites",
        "tgc scene info",
        "tgc scrub",
        "tgc bench",
        "tgc report",
    }

    def as_json(*args):
        result = run_tgc(*args, "--json")
        assert result.returncode in (0, 1), result.stderr
        printed = json.loads(result.stdout)
        command = "tgc " + " ".join(str(a) for a in args[: 2 if args[0] == "scene" else 1])
        top, items = documented[command]
        assert set(printed) == top, f"{command} --json: {sorted(set(printed) ^ top)} differ from docs/cli.md"
        listed = {k: v for k, v in printed.items() if isinstance(v, list) and v and isinstance(v[0], dict)}
        for key, value in listed.items():
            assert set(value[0]) == items[key], f"{command} --json: {key}'s items differ from docs/cli.md"
        return printed

    planners = as_json("planners")
    assert "fd-lama-first" in {p["name"] for p in planners["planners"]}
    suites = as_json("suites")["suites"]
    assert ("taskographyv2tiny1", 40) in {(s["name"], s["train"]) for s in suites}
    scene = as_json("scene", "info", ROOT / "examples" / "scenes" / "flat.yaml")
    assert scene["counts"]["room"] == 3 and scene["doors"] == 2 and scene["floors"] == [{"label": "a", "rooms": 3}]
    apartment = ROOT / "examples" / "apartment" / "problem.pddl"
    plan = tmp_path / "plan"
    assert as_json("plan", "rearrangement", apartment, "--out", plan)["status"] == "solved"
    bounded = json.loads(run_tgc("plan", "rearrangement", apartment, "--bound", "10", "--json").stdout)
    with_bound = (ROOT / "docs" / "cli.md").read_text().split("with `--bound` also (")[1].split(")")[0]
    assert set(bounded) - documented["tgc plan"][0] == set(re.findall(r"`(\w+)`", with_bound))
    verdict = as_json("validate", "rearrangement", apartment, plan)
    assert verdict["valid"] and verdict["length"] == verdict["cost"] > 0 and verdict["failed_step"] is None
    plan.write_text("(gotolocation nobody)\n")
    assert as_json("validate", "rearrangement", apartment, plan)["valid"] is False
    scrubbed = as_json("scrub", "rearrangement", apartment, "--out", tmp_path / "s.pddl", "--stats")
    assert scrubbed["out"] == str(tmp_path / "s.pddl") and set(scrubbed["stats"]) == {"full", "scrubbed"}
    suite = tmp_path / "suite"
    assert run_tgc(*TINY_SAMPLE, "--out", suite).returncode == 0
    bench = as_json(
        "bench",
        "--suite",
        suite,
        "--planners",
        "fd-lama-first",
        "--scrub",
        "on",
        "--db",
        tmp_path / "r.sqlite",
        "--quiet",
    )
    assert bench["jobs"] == 1 and bench["statuses"] == {"solved": 1}
    as_json(
        "bench", "--suite", suite, "--planners", "fd-lama-first", "--timeout", "0.001", "--db", tmp_path / "r.sqlite"
    )
    report = as_json("report", "--db", tmp_path / "r.sqlite")
    assert len(report["table"]) == 2 and [f["status"] for f in report["failures"]] == ["timeout"]
    text = run_tgc("report", "--db", tmp_path / "r.sqlite", "--failures").stdout
    assert "Jobs not solved, and why:" in text and "| timeout |" in text


def test_quiet_by_default_and_verbose_says_what_it_does():
    """tgc's log goes to stderr: nothing but warnings by default, what it does with -v, the
    commands it runs with -vv."""
    from conftest import OFFICIAL_PDDL, ROOT, run_tgc

    domain = OFFICIAL_PDDL / "taskographyv2tiny1.pddl"
    domain = domain if domain.is_file() else "rearrangement"
    problem = ROOT / "examples" / "apartment" / "problem.pddl"
    quiet = run_tgc("plan", domain, problem, "--scrub")
    assert quiet.returncode == 0 and quiet.stderr == ""
    verbose = run_tgc("plan", domain, problem, "--scrub", "-v")
    assert "tgc: SCRUB (instances) kept" in verbose.stderr and "tgc: fd-lama-first on" in verbose.stderr
    assert "tgc: running" not in verbose.stderr
    assert "tgc: running" in run_tgc("plan", domain, problem, "-vv").stderr
