"""Open any scene file, whatever its source, detected by content (not by name)."""

from __future__ import annotations

from pathlib import Path

from tgc.errors import Source, TgcError, read_source
from tgc.scenes.pddl_problem import LoadedScene, scene_from_problem

KINDS = "a Gibson 3DSG .npz, a Spark-DSG JSON, a Taskography PDDL problem or a tgc scene file (YAML/JSON)"


def detect(path: Path) -> str:
    """'gibson', 'pddl', 'spark' or 'tgc'."""
    try:
        head = path.read_bytes()[:4096]
    except FileNotFoundError:
        raise TgcError.in_file(path, "no such file") from None
    except OSError as exc:
        raise TgcError.in_file(path, f"cannot read: {exc}") from None
    if head.startswith(b"PK"):
        return "gibson"
    text = head.decode("utf-8", errors="replace")
    for line in text.splitlines():
        stripped = line.strip()
        if not stripped or stripped.startswith((";", "#")):
            continue
        if stripped.startswith("("):
            return "pddl"
        break
    if text.lstrip().startswith("{") and (
        "SPARK_DSG_header" in text or '"layer_names"' in text or '"layer_keys"' in text
    ):
        return "spark"
    if "tgc_scene" in text:
        return "tgc"
    raise TgcError.in_file(path, "cannot tell what kind of scene file this is", hint=f"tgc reads {KINDS}")


def load_scene(path: str | Path) -> LoadedScene:
    path = Path(path)
    kind = detect(path)
    if kind == "gibson":
        from tgc.scenes.gibson import load_gibson

        return LoadedScene(load_gibson(path))
    source: Source = read_source(path)
    if kind == "pddl":
        return scene_from_problem(source)
    if kind == "spark":
        from tgc.scenes.spark import load_spark

        return LoadedScene(load_spark(source))
    from tgc.scenes.scenefile import load_scene_file

    return LoadedScene(load_scene_file(source))
