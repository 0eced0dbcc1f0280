"""Scene source: Gibson 3D Scene Graph `.npz` files (Armeni et al., ICCV 2019).

`np.load(path, allow_pickle=True)['output'].item()` would run any code a hostile file asks for,
because the dict inside is a pickle. tgc reads the archive itself and unpickles with an
unpickler that admits only plain containers, numbers, strings and numpy arrays.
"""

from __future__ import annotations

import io
import math
import pickle
import zipfile
from pathlib import Path
from typing import Any

from tgc.errors import TgcError
from tgc.limits import MAX_BUILT_ELEMENTS, MAX_INFLATED_BYTES, checked_int
from tgc.scenes.derive import RawObject, RawRoom, RawScene, entity_id, point
from tgc.scenes.vocabulary import pddl_name

_ALLOWED = {
    ("builtins", name)
    for name in (
        "dict",
        "list",
        "tuple",
        "set",
        "frozenset",
        "str",
        "bytes",
        "bytearray",
        "int",
        "float",
        "complex",
        "bool",
    )
} | {
    ("collections", "OrderedDict"),
    ("numpy", "ndarray"),
    ("numpy", "dtype"),
    ("numpy.core.multiarray", "_reconstruct"),
    ("numpy.core.multiarray", "scalar"),
    ("numpy._core.multiarray", "_reconstruct"),
    ("numpy._core.multiarray", "scalar"),
    ("numpy.core.numeric", "_frombuffer"),
    ("numpy._core.numeric", "_frombuffer"),
    ("_codecs", "encode"),
}


class _SafeUnpickler(pickle.Unpickler):
    """Admits the classes in _ALLOWED only, and calls each with arguments of bounded size:
    without `range`, what a constructor can build is bounded by what the pickle already holds,
    but for sizes given as numbers (`bytes(10**10)`), which are refused past the budget."""

    def find_class(self, module: str, name: str):
        if (module, name) not in _ALLOWED:
            raise pickle.UnpicklingError(f"the file asks to run {module}.{name}, which a scene graph never needs")
        return _budgeted(super().find_class(module, name), f"{module}.{name}")


def _size(value) -> int:
    """How many elements an argument asks for: an int a count, a tuple of ints a shape."""
    if isinstance(value, int):
        return value
    if isinstance(value, tuple) and value and all(isinstance(v, int) for v in value):
        return math.prod(max(0, v) for v in value)
    return len(value) if isinstance(value, (str, bytes, bytearray, list, tuple, dict, set, frozenset)) else 0


def _budgeted(build, name: str):
    def call(*args, **kwargs):
        for value in (*args, *kwargs.values()):
            size = _size(value)
            if size > MAX_BUILT_ELEMENTS:
                raise pickle.UnpicklingError(
                    f"{name} is asked to build {size:,} elements; tgc's budget is {MAX_BUILT_ELEMENTS:,}"
                )
        return build(*args, **kwargs)

    return build if isinstance(build, type) and build.__module__ != "builtins" else call  # numpy's classes stay


def safe_load_npz(path: Path, key: str = "output") -> Any:
    """The object stored under `key` in an .npz archive, unpickled safely."""
    import numpy as np
    from numpy.lib import format as npy

    try:
        with zipfile.ZipFile(path) as archive:
            member = f"{key}.npy"
            if member not in archive.namelist():
                raise TgcError.in_file(
                    path,
                    f"the archive has no '{key}' array (it holds {', '.join(archive.namelist())})",
                    hint="a Gibson 3D scene graph .npz stores its dict under 'output'",
                )
            size = archive.getinfo(member).file_size
            if size > MAX_INFLATED_BYTES:
                raise TgcError.in_file(path, _inflation_message(member, size))
            with archive.open(member) as stream:
                raw = stream.read(MAX_INFLATED_BYTES + 1)  # the recorded size may lie
            if len(raw) > MAX_INFLATED_BYTES:
                raise TgcError.in_file(path, _inflation_message(member, len(raw)))
            data = io.BytesIO(raw)
    except (zipfile.BadZipFile, EOFError, OSError) as exc:
        raise TgcError.in_file(path, f"not a readable .npz archive ({exc})", hint="is the file truncated?") from None
    try:
        version = npy.read_magic(data)
        read_header = npy.read_array_header_1_0 if version == (1, 0) else npy.read_array_header_2_0
        shape, _, dtype = read_header(data)
        if dtype.hasobject:
            array = _SafeUnpickler(data, encoding="latin1").load()
        else:
            array = np.frombuffer(data.read(), dtype=dtype).reshape(shape)
    except pickle.UnpicklingError as exc:
        raise TgcError.in_file(
            path, f"refused to load: {exc}", hint="the file may be hostile; tgc does not run its code"
        ) from None
    except (ValueError, EOFError, TypeError, AttributeError, IndexError, KeyError) as exc:
        raise TgcError.in_file(path, f"the '{key}' array is corrupt ({exc})") from None
    if isinstance(array, np.ndarray) and array.dtype.hasobject and array.shape == ():
        return array.item()
    return array


def _inflation_message(member: str, size: int) -> str:
    return f"'{member}' inflates to {size:,} bytes or more; tgc reads at most {MAX_INFLATED_BYTES:,}"


def _field(entity: dict, key: str, what: str, path: Path):
    if key not in entity:
        raise TgcError.in_file(path, f"{what} has no '{key}'", hint=f"its keys: {', '.join(map(str, entity))}")
    return entity[key]


def _floor(value, what: str, path: Path) -> str:
    """Gibson numbers floors from 0 (floor 'a'); a label is taken as it is."""
    if isinstance(value, str) and not value.isdecimal():
        return pddl_name(value)
    number = (
        checked_int(value, where=str(path))
        if isinstance(value, str)
        else entity_id(value, f"{what}'s floor", str(path))
    )
    return pddl_name(chr(ord("a") + number)) if 0 <= number < 26 else f"f{number}"


def _entities(data: dict, key: str, path: Path) -> list[tuple[str, dict]]:
    """(key, attributes) of the dict of rooms or objects under `key`."""
    entities = _field(data, key, "the scene graph", path)
    if not isinstance(entities, dict) or not all(isinstance(e, dict) for e in entities.values()):
        raise TgcError.in_file(path, f"the scene graph's '{key}' is not a dict of {key} dicts")
    return [(str(k), e) for k, e in entities.items()]


def read_gibson(path: Path) -> RawScene:
    data = safe_load_npz(path)
    if not isinstance(data, dict):
        raise TgcError.in_file(path, f"'output' holds a {type(data).__name__}, expected the scene graph dict")
    where = str(path)
    building = _field(data, "building", "the scene graph", path) or {}
    name = str(building.get("name") or path.stem) if isinstance(building, dict) else path.stem
    rooms = []
    for key, room in _entities(data, "room", path):
        what = f"room {key}"
        rooms.append(
            RawRoom(
                entity_id(_field(room, "id", what, path), what, where),
                str(_field(room, "scene_category", what, path)),
                _floor(_field(room, "floor_number", what, path), what, path),
                point(_field(room, "location", what, path), what, where),
            )
        )
    objects = []
    for key, obj in _entities(data, "object", path):
        what = f"object {key}"
        objects.append(
            RawObject(
                entity_id(_field(obj, "id", what, path), what, where),
                str(_field(obj, "class_", what, path)),
                point(_field(obj, "location", what, path), what, where),
                entity_id(_field(obj, "parent_room", what, path), f"{what}'s parent room", where),
            )
        )
    return RawScene(pddl_name(name), rooms, objects, None, where)
