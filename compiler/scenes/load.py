"""Open any scene file, whatever its source, detected by content (not by name)."""

from __future__ import annotations

from pathlib import Path

from tgc.errors import Source, TgcError, input_file, read_source
from tgc.scenes.derive import build_scene
from tgc.scenes.model import SceneGraph
from tgc.scenes.pddl_problem import LoadedScene, scene_from_problem

KINDS = "a Gibson 3DSG .npz, a Spark-DSG JSON, a Taskography PDDL problem or a tgc scene file (YAML/JSON)"


def detect(path: Path) -> str:
    """'gibson', 'pddl', 'spark' or 'tgc'."""
    input_file(path)  # within the input limit: never /dev/zero
    if not path.is_file():  # a pipe: its head read here could not be read again below
        raise TgcError.in_file(path, "a scene must be a regular file, not a pipe", hint="write it to a file first")
    try:
        with open(path, "rb") as f:
            head = f.read(65536)
    except OSError as exc:
        raise TgcError.in_file(path, f"cannot read: {exc.strerror or exc}") from None
    if head.startswith(b"PK"):
        return "gibson"
    return kind_of_text(head.decode("utf-8", errors="replace"), path)


def kind_of_text(text: str, where) -> str:
    """'pddl', 'spark' or 'tgc' by a text's first lines."""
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
    raise TgcError.in_file(where, "cannot tell what kind of scene file this is", hint=f"tgc reads {KINDS}")


def load_scene(path: str | Path, voxel: float | None = None) -> LoadedScene:
    """The scene in `path`; `voxel` (metres) overrides the grid of a raw scene's derivation."""
    path = Path(path)
    kind = detect(path)
    if kind == "gibson":
        from tgc.scenes.gibson import read_gibson

        return _built(read_gibson(path), voxel, path)
    return load_scene_source(read_source(path), voxel, kind)


def load_scene_source(source: Source, voxel: float | None = None, kind: str | None = None) -> LoadedScene:
    """A scene given as text (a tgc scene file, a Spark-DSG graph or a PDDL problem), named as
    its `source` is (`tgc serve`'s request body: no file of its own)."""
    kind = kind or kind_of_text(source.text[:65536], source.name)
    if kind == "pddl":
        if voxel is not None:
            raise TgcError.in_file(source.name, "--voxel applies to raw scenes; a PDDL problem's locations are fixed")
        return scene_from_problem(source)
    if kind == "spark":
        from tgc.scenes.spark import read_spark

        return _built(read_spark(source), voxel, source.name)
    from tgc.scenes.scenefile import read_scene_file

    return _built(read_scene_file(source), voxel, source.name)


def _built(read, voxel: float | None, path) -> LoadedScene:
    if isinstance(read, SceneGraph):
        if voxel is not None:
            raise TgcError.in_file(path, "--voxel applies to raw scenes; this full-form file's locations are fixed")
        return LoadedScene(read)
    if voxel is not None:
        read.voxel = voxel  # checked where the derivation takes it
    return LoadedScene(build_scene(read))
