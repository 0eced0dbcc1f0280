"""`tgc serve` started and stopped by the tests themselves on a free loopback port: sessions
over HTTP give the plans tgc.Session gives, concurrent clients never see each other's state,
bad requests get a clean error body, a token is required where one is set."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from concurrent.futures import ThreadPoolExecutor

import pytest
import yaml

from conftest import ROOT, run_tgc
from tgc import Session
from tgc.errors import TgcError

pytest.importorskip("fastapi")
pytest.importorskip("uvicorn")
from tgc.client import Client  # noqa: E402

FLAT = ROOT / "examples" / "scenes" / "flat.yaml"
GOAL = "inreceptacle(item20_apple_smallitem, receptacle10_refrigerator)"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def server():
    port = _free_port()
    env = {**os.environ, "TGC_SERVE_MAX_MB": "1"}
    process = subprocess.Popen(
        [sys.executable, "-m", "tgc", "serve", "--port", str(port), "--token", "s3cret", "--max-sessions", "8"],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    client = Client(f"http://127.0.0.1:{port}", token="s3cret", timeout=120)
    try:
        client.wait(20)
    except TgcError:
        process.kill()
        pytest.fail(f"tgc serve did not start: {process.stderr.read().decode()[-2000:]}")
    yield client
    process.send_signal(signal.SIGINT)
    try:
        process.wait(timeout=20)
    except subprocess.TimeoutExpired:
        process.kill()
        pytest.fail("tgc serve did not stop on SIGINT")


def test_a_remote_session_plans_what_a_local_one_plans(server):
    remote = server.session("rearrangement", FLAT)
    local = Session("rearrangement", FLAT)
    assert remote.plan(GOAL, timeout=60)["plan"] == local.plan(GOAL, timeout=60).plan
    bounded = remote.plan(GOAL, timeout=60, bound=10)  # a lower bound on the optimum, as tgc plan --bound
    assert bounded["lower_bound"] == local.plan(GOAL, timeout=60, bound=10).bound.value <= bounded["cost"]
    move = {"name": "item20_apple_smallitem", "location": local.scene.parent("receptacle10_refrigerator")}
    remote.update(move=[{**move, "on": "receptacle10_refrigerator"}])
    local.update(move=[{**move, "on": "receptacle10_refrigerator"}])
    assert remote.plan(GOAL, timeout=60)["length"] == local.plan(GOAL, timeout=60).length == 0
    remote.close()
    with pytest.raises(TgcError, match="404: no session"):
        remote.plan(GOAL)


def test_concurrent_clients_keep_their_own_state(server):
    """Eight sessions at once, each moving the apple somewhere of its own: each plan is the
    one its own state gives."""
    targets = ["receptacle10_refrigerator", "receptacle11_sink", "receptacle13_bed", "receptacle12_dining_table"] * 2
    local = Session("rearrangement", FLAT)

    def one(target):
        remote = server.session("rearrangement", FLAT)
        location = local.scene.parent(target)
        remote.update(move=[{"name": "item20_apple_smallitem", "location": location, "on": target}])
        goal = f"inreceptacle(item20_apple_smallitem, {target})"
        return target, remote.plan(goal, timeout=60)

    with ThreadPoolExecutor(8) as pool:
        for target, report in pool.map(one, targets):
            assert report["status"] == "solved" and report["length"] == 0, (target, report["message"])
    metrics = urllib.request.Request(server.url + "/metrics", headers={"Authorization": "Bearer s3cret"})
    text = urllib.request.urlopen(metrics).read().decode()
    assert "tgc_sessions" in text and "tgc_plans" in text


@pytest.mark.parametrize(
    "method, path, body, status, message",
    [
        ("POST", "/sessions", {"domain": "rearrangement"}, 422, "scene"),
        ("POST", "/sessions", {"domain": "nosuch", "scene": yaml.safe_load(FLAT.read_text())}, 400, "nosuch"),
        ("POST", "/sessions", {"domain": "rearrangement", "scene": {"tgc_scene": 1}}, 400, "scene.json"),
        ("POST", "/sessions/nope/plan", {"goal": GOAL}, 404, "no session"),
        ("POST", "/sessions/nope/update", {"move": []}, 404, "no session"),
        ("POST", "/sessions", "x" * (2 << 20), 413, "larger than"),
        ("POST", "/sessions", "{not json", 422, ""),
    ],
)
def test_bad_requests_get_a_clean_error_body(server, method, path, body, status, message):
    data = (body if isinstance(body, str) else json.dumps(body)).encode()
    request = urllib.request.Request(server.url + path, data=data, method=method)
    request.add_header("Authorization", "Bearer s3cret")
    request.add_header("Content-Type", "application/json")
    with pytest.raises(urllib.error.HTTPError) as failed:
        urllib.request.urlopen(request)
    said = json.loads(failed.value.read().decode())
    assert failed.value.code == status and message in said["error"] and "Traceback" not in json.dumps(said)


def test_a_bad_update_is_a_clean_error_and_changes_nothing(server):
    remote = server.session("rearrangement", FLAT)
    with pytest.raises(TgcError, match="400: .*not in the scene"):
        remote.update(move=[{"name": "nothing", "location": "x"}])
    assert remote.plan(GOAL, timeout=60)["status"] == "solved"


def test_the_token_is_required(server):
    anonymous = Client(server.url)
    assert anonymous.health()["status"] == "ok"  # health needs none
    with pytest.raises(TgcError, match="401"):
        anonymous.session("rearrangement", FLAT)
    with pytest.raises(TgcError, match="401"):
        Client(server.url, token="wrong").session("rearrangement", FLAT)


def test_another_host_needs_a_token():
    result = run_tgc("serve", "--host", "0.0.0.0", "--port", str(_free_port()))
    assert result.returncode == 2 and "needs a token" in result.stderr and "Traceback" not in result.stderr


def test_a_chunked_body_past_the_limit_is_refused_as_it_streams(server):
    chunks = (b"x" * 65536 for _ in range(40))  # 2.5 MB without a Content-Length
    request = urllib.request.Request(server.url + "/sessions", data=chunks, method="POST")
    request.add_header("Authorization", "Bearer s3cret")
    with pytest.raises(urllib.error.HTTPError) as failed:
        urllib.request.urlopen(request)
    assert failed.value.code == 413 and "larger than" in json.loads(failed.value.read().decode())["error"]


def test_a_port_in_use_is_bad_input():
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        result = run_tgc("serve", "--port", str(taken.getsockname()[1]))
    assert result.returncode == 2 and "cannot listen on" in result.stderr and "Traceback" not in result.stderr


def _default_signals() -> None:
    """The five signals at their default action in a child, whatever this process inherited (a
    suite started under nohup, or in the background of a script, ignores SIGHUP or SIGQUIT)."""
    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP, signal.SIGQUIT):
        signal.signal(sig, signal.SIG_DFL)


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM, signal.SIGINT, signal.SIGHUP, signal.SIGQUIT])
def test_a_server_killed_while_planning_leaves_no_process(tmp_path, sig):
    """A long plan in flight (an optimal planner on a medium building's full problem), the server
    killed by `sig`: its planner and supervisor go with it, within seconds."""
    psutil = pytest.importorskip("psutil")
    from tgc.scenes.generator import generate
    from tgc.scenes.scenefile import dump_scene

    port = _free_port()
    process = subprocess.Popen(
        [sys.executable, "-m", "tgc", "serve", "--port", str(port)],
        stderr=subprocess.DEVNULL,
        preexec_fn=_default_signals,  # as a service starts: not ignoring what nohup or `&` ignore
    )
    client = Client(f"http://127.0.0.1:{port}", timeout=120)
    client.wait(20)
    scene = generate("medium", 0)
    items, receptacles = scene.of_kind("item"), scene.of_kind("receptacle")
    goal = " and ".join(f"inreceptacle({i}, {r})" for i, r in zip(items[:6], reversed(receptacles)))
    remote = client.session("rearrangement", json.loads(dump_scene(scene, "json")))
    with ThreadPoolExecutor(1) as pool:
        pending = pool.submit(remote.plan, goal, planner="fd-opt-lmcut", scrub=None, timeout=300)
        descendants = []
        for _ in range(300):
            descendants = psutil.Process(process.pid).children(recursive=True)
            if descendants:
                break
            time.sleep(0.1)
        assert descendants, "no planner started"
        process.send_signal(sig)
        process.wait(timeout=30)
        try:  # SIGTERM and SIGINT end the plan and answer (not solved); the others answer nothing
            assert pending.result(timeout=60)["status"] != "solved" and sig in (signal.SIGTERM, signal.SIGINT)
        except TgcError as exc:
            assert "closed the connection" in str(exc) or "cannot reach" in str(exc)
    gone, alive = psutil.wait_procs(descendants, timeout=15)
    assert not alive, [p.cmdline()[:3] for p in alive]
