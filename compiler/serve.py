"""`tgc serve`: tgc.Session over HTTP/JSON, for a robot stack in another process or language.

A FastAPI application (its OpenAPI description at /openapi.json, pages at /docs) served by
uvicorn; both are the optional extra `serve`. A client creates a session (a domain and a
scene graph, sent as the scene file's JSON), updates it and asks for plans; each session has a
random id and its own lock, so clients never see each other's state. Limits: request bodies
(TGC_SERVE_MAX_MB), sessions (--max-sessions, the least recently used one closed past it) and
plans in flight (one at a time: a planner is a forked process, and forking a process whose
other threads are planning could leave a child waiting on a lock one of them held). A bad
request gets {"error", "hint"} with 400 (bad input), 401 (no token), 404 (no such session),
413 (too large), 422 (malformed JSON), never a traceback.
"""

from __future__ import annotations

import hmac
import json
import secrets
import threading
import time
from collections import OrderedDict

from pydantic import BaseModel, Field  # the optional extra `serve` (FastAPI's own models)

from tgc.errors import TgcError

MAX_BODY_MB = 64  # a 20,000-object Spark-DSG graph is 17 MB of JSON
LOOPBACK = ("127.0.0.1", "::1", "localhost")


def max_body_bytes() -> int:
    from tgc.limits import megabytes_setting

    return megabytes_setting("TGC_SERVE_MAX_MB", MAX_BODY_MB)


class NoSession(Exception):
    """A session id the server does not hold (never made, closed, or closed as least recently used)."""


class _Sessions:
    """The server's sessions, least recently used first, each with its own lock."""

    def __init__(self, limit: int):
        self.limit, self.lock = limit, threading.Lock()
        self.held: OrderedDict[str, tuple[object, threading.Lock]] = OrderedDict()

    def add(self, session) -> str:
        key = secrets.token_urlsafe(16)
        with self.lock:
            self.held[key] = (session, threading.Lock())
            while len(self.held) > self.limit:
                self.held.popitem(last=False)
        return key

    def get(self, key: str):
        with self.lock:
            if key not in self.held:
                raise NoSession(key)
            self.held.move_to_end(key)
            return self.held[key]

    def close(self, key: str) -> None:
        with self.lock:
            if self.held.pop(key, None) is None:
                raise NoSession(key)


class NewSession(BaseModel):
    domain: str = Field(description="a built-in domain (rearrangement, courier, ...)")
    scene: dict = Field(description="a scene graph: a tgc scene file's or a Spark-DSG graph's JSON")
    inputs: dict[str, str] = Field(default_factory=dict, description="the domain's scene inputs (start)")
    params: dict[str, str] = Field(default_factory=dict, description="the domain's parameters (bag_slots)")


class Update(BaseModel):
    add: list[dict] = []
    remove: list[str] = []
    move: list[dict] = []
    inputs: dict[str, str] | None = None
    true: list[str] = []
    false: list[str] = []
    clear_feedback: bool = False


class PlanRequest(BaseModel):
    goal: str
    planner: str | None = None
    scrub: str | None = "instances"
    timeout: float | None = Field(default=60, gt=0, le=3600)
    budget: float | None = Field(default=None, gt=0, le=3600)
    improve: bool | None = None
    bound: float | None = Field(default=None, gt=0, le=3600)  # seconds for a lower bound (tgc plan --bound)


def create_app(token: str | None = None, max_sessions: int = 50):
    """The application; with `token`, every request but /health needs `Authorization: Bearer TOKEN`."""
    from fastapi import FastAPI, Request
    from fastapi.concurrency import run_in_threadpool
    from fastapi.exceptions import RequestValidationError
    from fastapi.responses import JSONResponse, PlainTextResponse

    from tgc import __version__
    from tgc.errors import Source
    from tgc.scenes.load import load_scene_source
    from tgc.session import Session

    app = FastAPI(title="tgc", version=__version__, description="tgc.Session over HTTP: plan, update, replan.")
    sessions = _Sessions(max_sessions)
    planning = threading.Lock()
    counts = {"requests": 0, "errors": 0, "plans": 0, "plan_seconds": 0.0, "updates": 0, "update_seconds": 0.0}
    limit = max_body_bytes()

    def error(status: int, message: str, hint: str | None = None) -> JSONResponse:
        counts["errors"] += 1
        return JSONResponse({"error": message, "hint": hint}, status_code=status)

    def too_large() -> JSONResponse:
        return error(413, f"the request is larger than {limit // 2**20} MB", "TGC_SERVE_MAX_MB raises the limit")

    @app.middleware("http")
    async def guard(request: Request, call_next):
        counts["requests"] += 1
        if token is not None and request.url.path != "/health":
            given = request.headers.get("authorization", "")
            if not hmac.compare_digest(given.encode(), f"Bearer {token}".encode()):
                return error(401, "a token is required", "send Authorization: Bearer TOKEN (tgc serve --token)")
        length = request.headers.get("content-length")
        if length is not None and (not length.isdigit() or int(length) > limit):
            async for _ in request.stream():  # drained, never held: the client reads the answer
                pass
            return too_large()
        if length is None and request.method in ("POST", "PUT", "PATCH"):
            chunks, size = [], 0
            async for chunk in request.stream():  # past the limit, the rest is drained, not held
                size += len(chunk)
                if size <= limit:
                    chunks.append(chunk)
            if size > limit:
                return too_large()
            request._body = b"".join(chunks)  # read once, within the limit, for the handler
        try:
            return await call_next(request)
        except Exception as exc:  # a bug in tgc: one line, no traceback to the client
            return error(500, f"internal error: {type(exc).__name__}", "this is a bug in tgc; please report it")

    @app.exception_handler(TgcError)
    async def bad_input(_request, exc: TgcError):
        return error(400, exc.message if not exc.span else exc.render().split("\n")[0], exc.hint)

    @app.exception_handler(RequestValidationError)
    async def malformed(_request, exc: RequestValidationError):
        first = exc.errors()[0] if exc.errors() else {}
        where = ".".join(str(p) for p in first.get("loc", ()))
        return error(422, f"{where}: {first.get('msg', 'malformed request')}", "see /openapi.json for the schema")

    @app.exception_handler(NoSession)
    async def missing(_request, exc: NoSession):
        return error(404, f"no session '{exc}'", "create one with POST /sessions (the least recently used go first)")

    @app.get("/health")
    def health() -> dict:
        return {"status": "ok", "version": __version__}

    @app.get("/metrics", response_class=PlainTextResponse)
    def metrics() -> str:
        lines = [f"tgc_sessions {len(sessions.held)}"] + [f"tgc_{key} {value:g}" for key, value in counts.items()]
        return "\n".join(lines) + "\n"

    @app.post("/sessions")
    async def create(request: NewSession) -> dict:
        def make():  # the body's scene read as the file it was, named for the request's field
            scene = load_scene_source(Source("scene.json", json.dumps(request.scene)))
            return Session(request.domain, scene, request.inputs, request.params)

        session = await run_in_threadpool(make)
        return {"session": sessions.add(session), "objects": len(session.objects), "scene": session.scene.counts()}

    @app.post("/sessions/{key}/update")
    async def update(key: str, request: Update) -> dict:
        session, lock = sessions.get(key)

        def run():
            with lock:
                start = time.perf_counter()
                changed = session.update(**request.model_dump())
                counts["updates"] += 1
                counts["update_seconds"] += time.perf_counter() - start
                return changed

        return await run_in_threadpool(run)

    @app.post("/sessions/{key}/plan")
    async def plan(key: str, request: PlanRequest) -> dict:
        session, lock = sessions.get(key)

        def run():
            with lock, planning:
                start = time.perf_counter()
                report = session.plan(**request.model_dump())
                counts["plans"] += 1
                counts["plan_seconds"] += time.perf_counter() - start
                return report.as_json()

        return await run_in_threadpool(run)

    @app.delete("/sessions/{key}")
    def close(key: str) -> dict:
        sessions.close(key)
        return {"closed": key}

    return app


def serve(host: str, port: int, token: str | None, max_sessions: int) -> None:
    """Serve until interrupted; a host other than loopback needs a token."""
    if host not in LOOPBACK and not token:
        raise TgcError(
            f"serving on {host} needs a token",
            hint="give --token TOKEN (or TGC_SERVE_TOKEN); clients send Authorization: Bearer TOKEN",
        )
    import socket

    import uvicorn

    try:  # said here as bad input, before uvicorn would log it and exit
        socket.create_server((host, port)).close()
    except OSError as exc:
        raise TgcError(f"cannot listen on {host}:{port}: {exc.strerror or exc}", hint="choose another --port") from None
    from tgc.backends.planners.runner import stop_all

    class Server(uvicorn.Server):
        def handle_exit(self, sig, frame) -> None:  # SIGINT, SIGTERM: plans in flight end now, not in minutes
            stop_all()
            super().handle_exit(sig, frame)

    config = uvicorn.Config(create_app(token, max_sessions), host=host, port=port, log_level="warning")
    Server(config).run()
