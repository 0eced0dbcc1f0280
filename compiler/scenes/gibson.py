"""Scene source: Gibson 3D Scene Graph `.npz` files (Armeni et al., ICCV 2019).

`np.load(path, allow_pickle=True)['output'].item()` would run any code a hostile file asks for,
because the dict inside is a pickle. tgc reads the archive itself and unpickles with an
unpickler that admits only plain containers, numbers, strings and numpy arrays.
"""

from __future__ import annotations

import io
import pickle
import zipfile
from pathlib import Path
from typing import Any

from tgc.errors import TgcError
from tgc.scenes.derive import RawObject, RawRoom, RawScene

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
        "slice",
        "range",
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
    def find_class(self, module: str, name: str):
        if (module, name) not in _ALLOWED:
            raise pickle.UnpicklingError(f"the file asks to run {module}.{name}, which a scene graph never needs")
        return super().find_class(module, name)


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
            data = io.BytesIO(archive.read(member))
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


def _field(entity: dict, key: str, what: str, path: Path):
    if key not in entity:
        raise TgcError.in_file(path, f"{what} has no '{key}'", hint=f"its keys: {', '.join(map(str, entity))}")
    return entity[key]


def _point(value, what: str, path: Path) -> tuple[float, float, float]:
    try:
        x, y, z = (float(v) for v in list(value)[:3])
    except (TypeError, ValueError):
        raise TgcError.in_file(path, f"{what} has no 3D location ({value!r})") from None
    return x, y, z


def _floor(value) -> str:
    if isinstance(value, (int, float)) or (isinstance(value, str) and value.isdigit()):
        return chr(ord("a") + int(value))
    return str(value).strip().lower() or "a"


def read_gibson(path: Path) -> RawScene:
    data = safe_load_npz(path)
    if not isinstance(data, dict):
        raise TgcError.in_file(path, f"'output' holds a {type(data).__name__}, expected the scene graph dict")
    for key in ("building", "room", "object"):
        _field(data, key, "the scene graph", path)
    building = data["building"] or {}
    name = str(building.get("name") or path.stem) if isinstance(building, dict) else path.stem
    rooms = []
    for key, room in dict(data["room"]).items():
        what = f"room {key}"
        rooms.append(
            RawRoom(
                int(_field(room, "id", what, path)),
                str(_field(room, "scene_category", what, path)),
                _floor(_field(room, "floor_number", what, path)),
                _point(_field(room, "location", what, path), what, path),
            )
        )
    objects = []
    for key, obj in dict(data["object"]).items():
        what = f"object {key}"
        parent = _field(obj, "parent_room", what, path)
        objects.append(
            RawObject(
                int(_field(obj, "id", what, path)),
                str(_field(obj, "class_", what, path)),
                _point(_field(obj, "location", what, path), what, path),
                int(parent),
            )
        )
    return RawScene(name, rooms, objects, None, str(path))
