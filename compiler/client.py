"""A small client of `tgc serve` (standard library only): sessions created, updated and planned
over HTTP/JSON, errors raised as TgcError with the server's message and hint."""

from __future__ import annotations

import http.client
import json
import time
import urllib.error
import urllib.request
from pathlib import Path

from tgc.errors import TgcError


class Client:
    """The server at `url` (http://127.0.0.1:8765 by default), with its `token` where it has one."""

    def __init__(self, url: str = "http://127.0.0.1:8765", token: str | None = None, timeout: float = 600):
        self.url, self.token, self.timeout = url.rstrip("/"), token, timeout

    def _call(self, method: str, path: str, body: dict | None = None) -> dict:
        data = json.dumps(body).encode() if body is not None else None
        request = urllib.request.Request(self.url + path, data=data, method=method)
        request.add_header("Content-Type", "application/json")
        if self.token:
            request.add_header("Authorization", f"Bearer {self.token}")
        try:
            with urllib.request.urlopen(request, timeout=self.timeout) as response:
                text = response.read().decode()
        except urllib.error.HTTPError as exc:
            try:
                said = json.loads(exc.read().decode())
            except ValueError:
                said = {"error": exc.reason}
            raise TgcError(f"{exc.code}: {said.get('error')}", hint=said.get("hint")) from None
        except urllib.error.URLError as exc:
            raise TgcError(f"cannot reach {self.url}: {exc.reason}", hint="is `tgc serve` running?") from None
        except (http.client.HTTPException, OSError) as exc:  # the server went away mid-request
            raise TgcError(f"{self.url} closed the connection: {exc or type(exc).__name__}") from None
        return json.loads(text) if text.startswith("{") else {"text": text}

    def health(self) -> dict:
        return self._call("GET", "/health")

    def wait(self, seconds: float = 20) -> dict:
        """/health once the server answers (a server just started), else the TgcError of the last try."""
        deadline = time.monotonic() + seconds
        while True:
            try:
                return self.health()
            except TgcError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.1)

    def session(self, domain: str, scene: str | Path | dict, **options) -> "RemoteSession":
        """A session of `domain` on `scene` (a scene file's path, or its JSON as a dict)."""
        if isinstance(scene, dict):
            data = scene
        else:  # a tgc scene file (YAML or JSON) or a Spark-DSG graph (JSON)
            import yaml

            text = Path(scene).read_text()
            data = json.loads(text) if text.lstrip().startswith("{") else yaml.safe_load(text)
        made = self._call("POST", "/sessions", {"domain": domain, "scene": data, **options})
        return RemoteSession(self, made["session"])


class RemoteSession:
    """tgc.Session's update and plan, on the server."""

    def __init__(self, client: Client, key: str):
        self.client, self.key = client, key

    def update(self, **changes) -> dict:
        return self.client._call("POST", f"/sessions/{self.key}/update", changes)

    def plan(self, goal: str, **options) -> dict:
        return self.client._call("POST", f"/sessions/{self.key}/plan", {"goal": goal, **options})

    def close(self) -> None:
        self.client._call("DELETE", f"/sessions/{self.key}")
