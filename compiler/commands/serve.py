"""`tgc serve`: tgc.Session over HTTP/JSON (tgc.serve)."""

from __future__ import annotations

import argparse
import os

from tgc.commands.common import EXIT_OK, bounded
from tgc.errors import TgcError


def cmd_serve(args: argparse.Namespace) -> int:
    try:
        import uvicorn  # noqa: F401 - what serve runs on

        from tgc.serve import serve
    except ImportError:
        raise TgcError("tgc serve needs FastAPI and uvicorn", hint="pip install 'tgc[serve]'") from None
    serve(args.host, args.port, args.token or os.environ.get("TGC_SERVE_TOKEN"), args.max_sessions)
    return EXIT_OK


def register(commands) -> None:
    parser = commands.add_parser(
        "serve",
        help="serve resident planning sessions over HTTP/JSON (OpenAPI at /openapi.json)",
        description="Serve tgc.Session over HTTP/JSON: POST /sessions, /sessions/ID/update, /sessions/ID/plan; "
        "GET /health, /metrics. Loopback by default; any other host needs a token. Exit code 2 on bad input.",
    )
    parser.add_argument("--host", default="127.0.0.1", help="the address to listen on (default: 127.0.0.1)")
    parser.add_argument("--port", type=bounded(int, 1, 65535), default=8765, help="the port (default: 8765)")
    parser.add_argument("--token", help="the token clients send as Authorization: Bearer TOKEN (or TGC_SERVE_TOKEN)")
    parser.add_argument(
        "--max-sessions",
        type=bounded(int, 1, 10_000),
        default=50,
        help="sessions held at most; past it the least recently used is closed (default: 50)",
    )
    parser.set_defaults(run=cmd_serve)
