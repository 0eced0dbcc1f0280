"""A seeded mutation fuzzer over every reader of untrusted input, run through the CLI in-process.

Each reader has seed inputs (built-in specs and samplers, PDDL domains and problems, scene
files, Spark-DSG JSON, Gibson archives, option strings); each input is a seed with a few
random edits, among them the shapes that broke tgc before (deep nesting, huge integers, NaN,
wrong types, names that are PDDL). An outcome is `ok` (exit 0), `bad input` (exit 2 with a
located message) or `other`: a traceback, an internal error, a hang past the deadline, any
other exit. The contract is that `other` never happens.

    python tests/fuzzing.py --inputs 10000        # on demand: every reader, docs/input.md's figure
    tests/test_fuzz.py                            # in CI: a bounded run of the same readers
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import io
import json
import os
import random
import shutil
import signal
import sys
import tempfile
import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
OFFICIAL = ROOT.parent / "shared" / "benchmark" / "taskography-pddl"
COSTS_DOMAIN = ROOT / "tests" / "data" / "costs" / "roads-domain.pddl"  # action costs, static functions
DEADLINE = 20.0  # seconds one input may take before it counts as a hang

HOSTILE = [
    "(" * 1000,
    "not " * 1000,
    "[" * 1000,
    "- " * 1000,
    "9" * 5000,
    ".nan",
    ".inf",
    "-1e999",
    "\x00",
    "\n",
    "é",
    "²",
    "define",
    "either",
    "domain",
    "x)(:init (evil)) ;",
    "!!python/name:os.system",
    "&a",
    "*a",
    "{n}",
]
PLAIN = list("()[]{}:,;#?-=!\"' \n\t.") + ["and", "not", "forall(x: item): ", "for k in 1..n", "?x", "0", "-1"]


def mutate(text: str, rng: random.Random) -> str:
    """One to four edits: insert, delete, replace, duplicate a line, swap two words."""
    for _ in range(rng.randint(1, 4)):
        payload = rng.choice(HOSTILE if rng.random() < 0.3 else PLAIN)
        at = rng.randint(0, len(text))
        kind = rng.choice(("insert", "delete", "replace", "duplicate-line", "swap-words"))
        if kind == "insert":
            text = text[:at] + payload + text[at:]
        elif kind == "delete":
            text = text[:at] + text[at + rng.randint(1, 12) :]
        elif kind == "replace":
            text = text[:at] + payload + text[at + rng.randint(1, 12) :]
        elif kind == "duplicate-line":
            lines = text.splitlines(keepends=True) or [""]
            i = rng.randrange(len(lines))
            lines.insert(i, lines[i])
            text = "".join(lines)
        else:
            words = text.split(" ")
            i, j = rng.randrange(len(words)), rng.randrange(len(words))
            words[i], words[j] = words[j], words[i]
            text = " ".join(words)
    return text


# ---------------------------------------------------------------- structured values (JSON, npz)

ODD_VALUES = [None, "x", "", -1, 0, 1.5, float("nan"), float("inf"), 10**40, [], {}, [1], {"a": 1}, True, "9" * 5000]


def mutate_value(value, rng: random.Random):
    """A deep copy of a JSON-like value (numpy arrays included) with one to three parts
    replaced by values of other types, deleted, or nested past the budget."""
    value = copy.deepcopy(value)
    for _ in range(rng.randint(1, 3)):
        places = list(_places(value))
        if not places:
            break
        container, key = rng.choice(places)
        roll = rng.random()
        if roll < 0.2:
            del container[key]
        elif roll < 0.3:
            deep = container[key]
            for _ in range(rng.choice((50, 200))):  # past the budget, within what json and pickle write
                deep = [deep]
            container[key] = deep
        else:
            container[key] = rng.choice(ODD_VALUES)
    return value


def _places(value):
    """(container, key) of every part of a value, the value itself excluded."""
    stack = [value]
    while stack:
        node = stack.pop()
        keys = list(node) if isinstance(node, dict) else range(len(node)) if isinstance(node, list) else []
        for key in keys:
            yield node, key
            stack.append(node[key])


# ---------------------------------------------------------------- readers


@dataclass
class Reader:
    name: str
    seeds: list  # texts, or values for structured readers
    write: Callable[[Path, object], Path]  # writes one input, returns its path
    run: Callable[[Path, Path], tuple[str, str]]  # reads an input's path (output to a folder): the outcome
    structured: bool = False
    share: float = 1.0  # of the inputs asked for: a reader of large inputs takes fewer
    mutated: bool = True  # False: each seed is a case as it is (the outputs)


def cli(*args) -> Callable[[Path, Path], tuple[str, str]]:
    """A reader run through `tgc ARGS`; "{input}" and "{out}" stand for the input and the output folder."""

    def run(path: Path, out: Path) -> tuple[str, str]:
        filled = []
        for arg in args:
            if arg == "{input}":
                filled.append(path)
            elif arg == "{out}":
                filled.append(out)
            elif arg == "{options}":
                filled += _options(path)
            else:
                filled.append(arg)
        return run_cli(filled)

    return run


def _read_sampler(path: Path, out: Path) -> tuple[str, str]:
    """No command only reads a sampler (`tgc sample` samples next): its reader and its check
    against its domain, classified as the CLI classifies what they raise."""
    from tgc.dsl.sampler import check_sampler, load_sampler
    from tgc.loading import load_domain

    def read():
        sampler = load_sampler(str(path), {})
        check_sampler(sampler, load_domain(sampler.domain, sampler.domain_params))

    return run_guarded(read)


def _text_file(suffix: str):
    def write(folder: Path, text) -> Path:
        path = folder / f"input{suffix}"
        path.write_text(text, encoding="utf-8", errors="surrogatepass")
        return path

    return write


def _json_file(folder: Path, value) -> Path:
    path = folder / "input.json"
    text = json.dumps(value, default=str)
    path.write_text(text.replace('"' + "9" * 5000 + '"', "9" * 5000))  # a huge integer literal, not a string
    return path


def _npz_file(folder: Path, value) -> Path:
    path = folder / "input.npz"
    np.savez(path, output=np.array(value, dtype=object), allow_pickle=True)
    return path


def _spark_seed() -> dict:
    nodes = [{"id": 5 << 56, "layer": 5, "attributes": {"name": "house", "position": [0, 0, 0]}}]
    edges = []
    for room in range(3):
        room_id = (ord("R") << 56) + room
        nodes.append({"id": room_id, "layer": 4, "attributes": {"name": "kitchen", "position": [4.0 * room, 0, 0]}})
        if room:
            edges.append({"source": room_id - 1, "target": room_id})
        for k, cls in enumerate(("refrigerator", "cup")):
            object_id = (ord("O") << 56) + 10 * room + k
            position = [4.0 * room + 0.3 * k, 0.2, 0.5]
            nodes.append({"id": object_id, "layer": 2, "attributes": {"name": cls, "position": position}})
            edges.append({"source": object_id, "target": room_id})
    return {"SPARK_DSG_header": "json", "nodes": nodes, "edges": edges}


def _gibson_seed() -> dict:
    rooms = {
        i: {"id": i, "scene_category": c, "floor_number": "A", "location": np.array([4.0 * i, 0, 1])}
        for i, c in ((1, "kitchen"), (2, "living_room"))
    }
    objects = {
        10: {"id": 10, "class_": "refrigerator", "location": np.array([4.0, 1, 1]), "parent_room": 1},
        11: {"id": 11, "class_": "apple", "location": np.array([4.2, 1, 1.2]), "parent_room": 1},
        12: {"id": 12, "class_": "couch", "location": np.array([8.0, 0, 0.5]), "parent_room": 2},
    }
    return {"building": {"name": "Fuzzville"}, "room": rooms, "object": objects}


def _big_scene(objects: int) -> str:
    """A legal raw tgc scene of `objects` objects in JSON (1.5 MB at 20,000): no YAML budget applies."""
    rng = random.Random(0)
    rooms = [
        {
            "id": i,
            "category": rng.choice(["kitchen", "bedroom", "bathroom", "corridor"]),
            "centroid": [6.0 * (i % 40), 6.0 * (i // 40), 0],
        }
        for i in range(objects // 20)
    ]
    placed = []
    for k in range(objects):
        room = rooms[k % len(rooms)]
        cls = rng.choice(["refrigerator", "couch", "bed", "sink"]) if k % 2 else rng.choice(["apple", "book", "cup"])
        x, y = room["centroid"][0] + rng.uniform(-2, 2), room["centroid"][1] + rng.uniform(-2, 2)
        placed.append(
            {"id": 100_000 + k, "class": cls, "position": [round(x, 2), round(y, 2), 0.5], "room": room["id"]}
        )
    return json.dumps({"tgc_scene": 1, "name": "large", "rooms": rooms, "objects": placed})


def _read_scene(path: Path, out: Path) -> tuple[str, str]:
    """A scene file read and checked (not derived: deriving 20,000 objects is a benchmark's job)."""
    from tgc.errors import read_source
    from tgc.scenes.scenefile import read_scene_file

    return run_guarded(lambda: read_scene_file(read_source(path)))


# where an output goes wrong: each command's --out at a folder meant as a file and a file meant
# as a folder, a device, a path below a file, a folder it may not write to, and a disk that
# fills (RLIMIT_FSIZE, as `ulimit -f`): each is exit 2 with the path, never a traceback
OUTPUT_TARGETS = ("a-folder", "a-file", "/dev/null", "below-a-file", "read-only", "full-disk")
OUTPUT_COMMANDS = {
    "compile": ("compile", "rearrangement", "--problem", ROOT / "examples" / "apartment" / "problem.pddl", "--out"),
    "plan": (
        "plan",
        ROOT / "tests" / "data" / "features" / "negative.pddl",
        ROOT / "tests" / "data" / "features" / "negative-problem.pddl",
        "--out",
    ),
    "scene-convert": ("scene", "convert", ROOT / "examples" / "scenes" / "flat.yaml", "--to", "json", "--out"),
    "scene-generate": ("scene", "generate", "--preset", "tiny", "--out"),
    "scrub": ("scrub", "rearrangement", ROOT / "examples" / "apartment" / "problem.pddl", "--out"),
}
OUTPUT_CASES = [(command, target) for command in OUTPUT_COMMANDS for target in OUTPUT_TARGETS]


def _case_file(folder: Path, case) -> Path:
    path = folder / "case.json"
    path.write_text(json.dumps(case))
    return path


def _write_output(path: Path, out: Path) -> tuple[str, str]:
    """One (command, target) of OUTPUT_CASES: the target made, the command run at it."""
    import resource

    command, target = json.loads(path.read_text())
    folder_meant = command == "compile"
    base = out.parent / f"target-{command}-{target.replace('/', '_')}"
    shutil.rmtree(base, ignore_errors=True)
    base.mkdir()
    where = base / ("out" if folder_meant else "out.txt")
    if target == "a-folder":
        where.mkdir()
        where = where if not folder_meant else base / "file"
        where.touch() if folder_meant else None
    elif target == "a-file" or target == "below-a-file":
        (base / "file").write_text("")
        where = base / "file" if target == "a-file" and folder_meant else base / "file" / "out"
    elif target == "/dev/null":
        where = Path("/dev/null")
    elif target == "read-only":
        os.chmod(base, 0o555)
    limits = resource.getrlimit(resource.RLIMIT_FSIZE)
    try:
        if target == "full-disk":
            resource.setrlimit(resource.RLIMIT_FSIZE, (64, limits[1]))
        outcome, detail = run_cli([*OUTPUT_COMMANDS[command], where])
        if command == "plan" and target == "full-disk" and detail == "exit 1: ":
            return "bad input", "the planner's input could not be written: status error, exit 1"  # as documented
        return outcome, detail
    finally:
        resource.setrlimit(resource.RLIMIT_FSIZE, limits)
        os.chmod(base, 0o755)


def readers() -> list[Reader]:
    from tgc.dsl.sampler import builtin_samplers
    from tgc.resources import builtin_domains

    flat = ROOT / "examples" / "scenes" / "flat.yaml"
    apartment = ROOT / "examples" / "apartment" / "problem.pddl"
    domains = sorted(builtin_domains().values())
    general = [ROOT / "examples" / "pddl", ROOT / "tests" / "data" / "features"]
    general_domains = sorted(p for folder in general for p in folder.glob("*.pddl") if "problem" not in p.name)
    pddl_domains = sorted((OFFICIAL.parent / "taskography-domains").glob("*.pddl")) if OFFICIAL.is_dir() else []
    locks = ROOT / "examples" / "locks"
    spec_text = [p.read_text() for p in domains] + [(ROOT / "examples" / "authoring" / "carry.yaml").read_text()]
    spec_text.append((locks / "locks.yaml").read_text())  # set inputs
    locks_sampler = (
        (locks / "locks-sampler.yaml").read_text().replace("domain: locks.yaml", f"domain: {locks / 'locks.yaml'}")
    )
    goal = "inreceptacle(item1_apple_smallitem, receptacle3_shelf)"
    wipe = (ROOT / "examples" / "wipe" / "wipe.yaml").read_text()
    return [
        Reader("spec", spec_text, _text_file(".yaml"), cli("compile", "{input}", "--out", "{out}")),
        Reader(
            "sampler",
            [p.read_text() for p in builtin_samplers().values()] + [locks_sampler],
            _text_file(".yaml"),
            _read_sampler,
        ),
        Reader(
            "relations",
            ["scene:" + wipe.split("\nscene:")[1]],
            _text_file(".yaml"),
            cli("compile", ROOT / "examples" / "wipe" / "wipe.yaml", "--relations", "{input}", "--out", "{out}"),
        ),
        Reader(
            "pddl-domain",
            (
                [p.read_text() for p in pddl_domains]
                or [p.read_text() for p in (ROOT / "tests" / "golden" / "domains").glob("*.pddl")]
            )
            + [COSTS_DOMAIN.read_text()]
            + [p.read_text() for p in general_domains],  # either, several :derived rules, recursion
            _text_file(".pddl"),
            cli("compile", "{input}", "--out", "{out}"),
        ),
        Reader(
            "pddl-problem",
            [apartment.read_text()],
            _text_file(".pddl"),
            cli("compile", "rearrangement", "--problem", "{input}", "--out", "{out}"),
        ),
        Reader(
            "costs-problem",
            [(COSTS_DOMAIN.parent / "roads-problem.pddl").read_text()],
            _text_file(".pddl"),
            cli("compile", COSTS_DOMAIN, "--problem", "{input}", "--to", "sas", "--out", "{out}"),
        ),
        *(
            [
                Reader(
                    "official-problem",
                    [(OFFICIAL / "taskographyv2tiny1scrub_test" / "problem90.pddl").read_text()],
                    _text_file(".pddl"),
                    cli("compile", OFFICIAL / "taskographyv2tiny1scrub.pddl", "--problem", "{input}", "--out", "{out}"),
                )
            ]
            if OFFICIAL.is_dir()
            else []
        ),
        Reader(
            "scene-yaml",
            [flat.read_text(), json.dumps(yaml.safe_load(flat.read_text()))],
            _text_file(".yaml"),
            cli("scene", "info", "{input}"),
        ),
        Reader("spark-json", [_spark_seed()], _json_file, cli("scene", "info", "{input}"), structured=True),
        Reader("scene-json-20k", [_big_scene(20_000)], _text_file(".json"), _read_scene, share=0.04),
        Reader("outputs", OUTPUT_CASES, _case_file, _write_output, mutated=False),
        Reader("gibson-npz", [_gibson_seed()], _npz_file, cli("scene", "info", "{input}"), structured=True),
        Reader(
            "options",
            [f"--param=max_item_slots=2 --goal={goal} --input=start=place1_door_room1_kitchen"],
            _text_file(".txt"),
            cli("compile", "courier", "--scene", apartment, "--out", "{out}", "{options}"),
        ),
    ]


def _options(path: Path) -> list[str]:
    """The option strings of an `options` input: --param, --goal and --input values, mutated."""
    parts = path.read_text().split(" --")
    return [part if i == 0 else "--" + part for i, part in enumerate(parts) if part]


# ---------------------------------------------------------------- running


def run_cli(args: list, deadline: float = DEADLINE) -> tuple[str, str]:
    """(outcome, detail) of `tgc ARGS`: 'ok', 'bad input' or 'other', with the message where
    it is not ok."""
    from tgc.cli import main

    return run_guarded(lambda: main([a if isinstance(a, str) else str(a) for a in args]), deadline)


def run_guarded(call: Callable[[], object], deadline: float = DEADLINE) -> tuple[str, str]:
    """Classify what `call` does as the CLI's contract does: an exit code (0, 2 with a message)
    where it returns one, a TgcError as bad input, anything else (or a hang) as `other`."""
    from tgc.errors import TgcError

    def hang(*_):
        raise TimeoutError

    stderr = io.StringIO()
    previous = signal.signal(signal.SIGALRM, hang)
    signal.setitimer(signal.ITIMER_REAL, deadline)
    try:
        with contextlib.redirect_stderr(stderr), contextlib.redirect_stdout(io.StringIO()):
            result = call()
            code = result if isinstance(result, int) else 0
    except TgcError as error:
        return "bad input", error.render()
    except TimeoutError:
        return "other", f"no answer in {deadline} s"
    except BaseException as exc:  # SystemExit from argparse included: any escape is a defect
        if isinstance(exc, SystemExit) and exc.code == 2:
            return "bad input", stderr.getvalue()  # argparse's own usage error
        return "other", f"{type(exc).__name__}: {exc}"
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    message = stderr.getvalue()
    if code == 0:
        return "ok", ""
    if code == 2 and "error:" in message and "Traceback" not in message and "internal error" not in message:
        return "bad input", message
    return "other", f"exit {code}: {message[-1500:]}"


def fuzz(reader: Reader, inputs: int, seed: int = 0) -> tuple[Counter, list[tuple[object, str]]]:
    """Outcomes of `inputs` mutated inputs, and the failing inputs with what happened."""
    rng = random.Random(f"{reader.name}-{seed}")
    outcomes: Counter = Counter()
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        count = max(1, round(inputs * reader.share)) if reader.mutated else len(reader.seeds)
        for index in range(count):
            base = rng.choice(reader.seeds) if reader.mutated and index else reader.seeds[index % len(reader.seeds)]
            if not reader.mutated or index == 0:  # the first input is a seed as it is: it reads
                data = base
            else:
                data = mutate_value(base, rng) if reader.structured else mutate(base, rng)
            outcome, detail = reader.run(reader.write(folder, data), folder / "out")
            outcomes[outcome] += 1
            if outcome == "other":
                failures.append((data, detail))
    return outcomes, failures


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--inputs", type=int, default=10_000, help="inputs per reader (default: 10000)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--reader", action="append", help="only these readers (repeatable)")
    args = parser.parse_args()
    print(f"{'reader':16s} {'inputs':>7s} {'bad input':>9s} {'ok':>6s} {'other':>6s} {'seconds':>8s}")
    total_other = 0
    for reader in readers():
        if args.reader and reader.name not in args.reader:
            continue
        start = time.perf_counter()
        outcomes, failures = fuzz(reader, args.inputs, args.seed)
        seconds = time.perf_counter() - start
        print(
            f"{reader.name:16s} {args.inputs:7d} {outcomes['bad input']:9d} {outcomes['ok']:6d} "
            f"{outcomes['other']:6d} {seconds:8.0f}",
            flush=True,
        )
        for data, detail in failures[:3]:
            print(f"  other: {detail[:300]!r}\n    input: {str(data)[:300]!r}")
        total_other += outcomes["other"]
    return 1 if total_other else 0


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT / "tests"))
    sys.exit(main())
