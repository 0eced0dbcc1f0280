"""The learned planners: graphs, a small trained model, the threshold schedules, SEEK's closure,
the replanning counter, and plans of tiny official test problems."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from conftest import OFFICIAL_PDDL, ROOT, needs_official, run_tgc
from tgc.attempt import PlanReport
from tgc.learning.graphs import Vocabulary, problem_graph
from tgc.learning.incremental import incremental, kept_objects, object_thresholds, room_thresholds
from tgc.loading import load_domain, load_problem
from tgc.passes.scrub import ancestors, rooms_by_object
from tgc.planning import plan

torch = pytest.importorskip("torch")
TRAIN = OFFICIAL_PDDL / "taskographyv2tiny1"
TEST = OFFICIAL_PDDL / "taskographyv2tiny1_test"


@pytest.fixture(scope="module")
def model(tmp_path_factory):
    if not TRAIN.is_dir():
        pytest.skip(f"needs the official benchmark at {OFFICIAL_PDDL}")
    out = tmp_path_factory.mktemp("model") / "model.pt"
    result = run_tgc("train", TRAIN, "--epochs", "4", "--limit", "6", "--seed", "1", "--policy", "--out", out)
    assert result.returncode == 0, result.stderr
    assert "trained on 6 of 6 training problems" in result.stdout and "best validation loss" in result.stdout
    assert "relational policy: best validation loss" in result.stdout
    return out


def test_graph_features():
    domain = load_domain("rearrangement")
    problem = load_problem(ROOT / "examples" / "apartment" / "problem.pddl", domain)
    vocabulary = Vocabulary.of(domain)
    graph = problem_graph(domain, problem, vocabulary)
    assert len(graph.nodes) == len(problem.objects) and all(len(r) == vocabulary.node_features for r in graph.nodes)
    binary = sum(1 for f in problem.init if len(f.args) == 2)
    assert 0 < len(graph.edges) <= 2 * binary + 4 and len(graph.senders) == len(graph.receivers) == len(graph.edges)


def test_a_graph_without_edges_scores():
    from tgc.learning.graphs import Graph
    from tgc.learning.model import Scorer, tensors

    graph = Graph(("a", "b"), [[1.0, 0.0], [0.0, 1.0]], [], [], [], 4)
    assert Scorer(2, 4)(*tensors(graph)).shape == (2,)


@needs_official
def test_scores_are_probabilities(model):
    from tgc.learning.model import Model

    loaded = Model.load(model)
    domain = load_domain("rearrangement")
    problem = load_problem(TEST / "problem90.pddl", domain)
    for which in ("objects", "rooms"):
        scores = loaded.scores(problem_graph(domain, problem, loaded.vocabulary), which)
        assert set(scores) == {o.name for o in problem.objects} and all(0 <= s <= 1 for s in scores.values())


def test_threshold_schedules():
    scores = {"a": 0.95, "b": 0.5, "c": 0.5, "d": 0.01}
    thresholds = list(object_thresholds(scores))
    assert thresholds[0] == 0.9 and len(thresholds) == 3  # 0.9 (a), 0.9^7 (b, c), 0.9^44 (d)
    assert thresholds[1] == pytest.approx(0.9**7) and thresholds[2] == pytest.approx(0.9**44)
    assert list(room_thresholds()) == [0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1, 0.0]


def apartment():
    domain = load_domain("rearrangement")
    return domain, load_problem(ROOT / "examples" / "apartment" / "problem.pddl", domain)


def test_seek_adds_hierarchy_ancestors():
    """SEEK's closure of the shelf is the shelf, its location, place and room: ancestors only,
    not the room's door (that is SCRUB's follow_back)."""
    domain, problem = apartment()
    seed = "receptacle3_shelf"
    kept = ancestors(domain, problem, {seed})
    location = next(
        f.args[1].name for f in problem.init if f.predicate == "receptacleatlocation" and f.args[0].name == seed
    )
    place = next(
        f.args[1].name for f in problem.init if f.predicate == "locationinplace" and f.args[0].name == location
    )
    room = next(f.args[1].name for f in problem.init if f.predicate == "placeinroom" and f.args[0].name == place)
    assert kept == {seed, location, place, room}
    assert rooms_by_object(domain, problem)[seed] == {room}


def test_the_replanning_counter_counts_distinct_attempts():
    """A solver that succeeds only once the object 'late' is in: thresholds that add nothing
    new are skipped, and each planner call counts."""
    domain, problem = apartment()
    names = sorted(o.name for o in problem.objects)
    late = names[-1]
    scores = {n: 0.95 if i % 3 == 0 else 0.5 for i, n in enumerate(names)}
    scores[late] = 0.2
    calls = []

    def solve(sub, left):
        calls.append({o.name for o in sub.objects})
        return PlanReport("solved" if late in calls[-1] else "unsolvable", "fake")

    choose = lambda t, always: kept_objects(problem, scores, t, always)
    report, steps, used = incremental(domain, problem, choose, object_thresholds(scores), False, solve, None)
    assert report.status == "solved" and steps == len(calls) == 3 and late in calls[-1]
    assert used == len(calls[-1]) and len(calls[0]) < len(calls[1]) < len(calls[2])


@needs_official
@pytest.mark.parametrize("name", ["ploi", "ploi+seek", "hier+seek", "random+seek"])  # random: ~26 calls
def test_learned_planners_solve_tiny_test_problems(model, name):
    domain = load_domain("rearrangement")
    for number in (90,):
        problem = load_problem(TEST / f"problem{number}.pddl", domain)
        report = plan(domain, problem, name, timeout=120, model=str(model))
        assert report.status == "solved", report.message  # validated on the full problem
        assert report.replanning_steps >= 1 and 0 < report.objects_used <= len(problem.objects)


@needs_official
def test_plan_json_and_bad_models(model, tmp_path):
    problem = TEST / "problem90.pddl"
    result = run_tgc("plan", "rearrangement", problem, "--planner", "ploi+seek", "--model", model, "--json")
    report = json.loads(result.stdout)
    assert result.returncode == 0 and report["status"] == "solved"
    assert report["replanning_steps"] >= 1 and 0 < report["objects_used"] <= report["objects_total"]
    missing = run_tgc("plan", "rearrangement", problem, "--planner", "ploi")
    assert missing.returncode == 2 and "needs a trained model" in missing.stderr
    (tmp_path / "junk.pt").write_text("junk")
    junk = run_tgc("plan", "rearrangement", problem, "--planner", "ploi", "--model", tmp_path / "junk.pt")
    assert junk.returncode == 2 and "not a model written by `tgc train`" in junk.stderr


@needs_official
def test_the_relational_policy_plans_tiny_scrubbed_problems(model, tmp_path):
    """Greedy on the trained policy, its own process under the limits: valid plans of scrubbed
    tiny test problems; without a policy in the model file, or without a model, exit 2."""
    from tgc.learning.model import Model

    solved = 0
    for number in (90, 91, 92):
        result = run_tgc(
            "plan", "rearrangement", TEST / f"problem{number}.pddl", "--planner", "relational-policy",
            "--model", model, "--scrub", "--json", "--timeout", "60",
        )  # fmt: skip
        report = json.loads(result.stdout)
        assert report["status"] in ("solved", "error"), report["message"]  # never "unsolvable": it proves nothing
        solved += report["status"] == "solved"  # validated on the full problem
    assert solved >= 2
    loaded = Model.load(model)
    loaded.policy = None
    loaded.save(tmp_path / "scorers.pt")
    problem = TEST / "problem90.pddl"
    without = (([], "needs a trained policy"), (["--model", tmp_path / "scorers.pt"], "no relational policy"))
    for extra, message in without:
        result = run_tgc("plan", "rearrangement", problem, "--planner", "relational-policy", *extra)
        assert result.returncode == 2 and message in result.stderr


def test_the_core_runs_without_torch():
    code = (
        "import sys; sys.modules['torch'] = None\n"
        "from tgc.backends.planners import PLANNERS\n"
        "print(PLANNERS['ploi'].unavailable()); print(PLANNERS['random'].unavailable())\n"
        "from tgc.errors import TgcError\n"
        "try:\n    import tgc.learning.model\nexcept TgcError as error:\n    print(error.hint)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.splitlines()
    assert out == [
        "PyTorch is not installed (pip install 'tgc[learn]')",
        "None",
        "pip install 'tgc[learn]' (CPU build: torch)",
    ]


def test_the_relational_policy_learns_a_users_domain(tmp_path):
    """Not Taskography's: the wipe example, its sampler's quick suite (2 training problems, 4
    test ones on generated scenes), a policy trained on the teacher's 2 plans, and valid plans
    of scrubbed test problems it never saw."""
    wipe = ROOT / "examples" / "wipe"
    suite = tmp_path / "suite"
    assert run_tgc("sample", wipe / "wipe-sampler.yaml", "--generate", "tiny", "--out", suite).returncode == 0
    model = tmp_path / "wipe.pt"
    trained = run_tgc("train", suite, "--policy", "--epochs", "10", "--quiet", "--out", model)
    assert trained.returncode == 0 and "relational policy: best validation loss" in trained.stdout, trained.stderr
    statuses = []
    for problem in sorted((suite / "test").glob("*.pddl")):
        result = run_tgc(
            "plan", wipe / "wipe.yaml", problem, "--planner", "relational-policy", "--model", model,
            "--scrub", "--json", "--timeout", "60",
        )  # fmt: skip
        report = json.loads(result.stdout)
        assert report["status"] in ("solved", "error"), report["message"]  # solved: validated on the full problem
        statuses.append(report["status"])
    assert len(statuses) == 4 and statuses.count("solved") >= 1
