"""`tgc scene`: inspect, convert, draw and generate 3D scene graphs."""

from __future__ import annotations

import argparse
from pathlib import Path

from tgc.commands.common import (
    EXIT_OK,
    OUT_FILE,
    SCENE_KINDS,
    VOXEL_HELP,
    add_json,
    print_json,
)
from tgc.files import write_files


def cmd_scene_info(args: argparse.Namespace) -> int:
    from tgc.scenes.load import detect, load_scene

    loaded = load_scene(args.file, args.voxel)
    scene = loaded.scene
    info = {
        "scene": scene.name,
        "file": str(args.file),
        "format": detect(Path(args.file)),
        "counts": dict(scene.counts()),
        "floors": [
            {"label": scene.attrs(floor)["label"], "rooms": len(scene.children(floor))}
            for floor in scene.children(scene.name)
        ],
        "doors": scene.room_graph().number_of_edges(),
        "start": loaded.start,
        "bag_slots": loaded.params.get("bag_slots"),
    }
    if args.json:
        return print_json(info)
    print(f"scene '{info['scene']}' from {info['file']} ({info['format']})")
    for kind, count in info["counts"].items():
        print(f"  {kind + 's':12s} {count}")
    for floor in info["floors"]:
        print(f"  floor {floor['label']}: {floor['rooms']} rooms")
    print(f"  doors        {info['doors']} (rooms connected: {'yes' if info['doors'] else 'n/a'})")
    if info["start"]:
        slots = f", {info['bag_slots']} bag slots" if info["bag_slots"] is not None else ""
        print(f"  task: agent starts at {info['start']}{slots}")
    return EXIT_OK


def cmd_scene_convert(args: argparse.Namespace) -> int:
    from tgc.scenes.load import load_scene
    from tgc.scenes.scenefile import dump_scene

    text = dump_scene(load_scene(args.file, args.voxel).scene, args.to)
    out = Path(args.out)
    write_files(out.parent, {out.name: text})
    print(out)
    return EXIT_OK


def cmd_scene_draw(args: argparse.Namespace) -> int:
    from tgc.scenes.draw import draw_scene
    from tgc.scenes.load import load_scene

    draw_scene(load_scene(args.file, args.voxel).scene, Path(args.out))
    print(args.out)
    return EXIT_OK


def cmd_scene_generate(args: argparse.Namespace) -> int:
    from tgc.scenes.generator import generate
    from tgc.scenes.scenefile import dump_scene

    out = Path(args.out)
    fmt = "json" if out.suffix.lower() == ".json" else "yaml"
    write_files(out.parent, {out.name: dump_scene(generate(args.preset, args.seed), fmt)})
    print(out)
    return EXIT_OK


def register(commands) -> None:
    scene = commands.add_parser(
        "scene",
        help="inspect, convert, draw and generate 3D scene graphs",
        description=f"Scene graph files: {SCENE_KINDS}, detected by content.",
    )
    sub = scene.add_subparsers(dest="scene_command", metavar="SUBCOMMAND")
    sub.required = True
    info = sub.add_parser("info", help="counts per level, floors and connectivity of a scene")
    info.add_argument("file", metavar="FILE", help=f"a scene: {SCENE_KINDS}")
    info.add_argument("--voxel", type=float, metavar="M", help=VOXEL_HELP)
    add_json(info, "counts per kind, floors, doors, the task's start and bag slots")
    info.set_defaults(run=cmd_scene_info)
    convert = sub.add_parser("convert", help="write a scene as a tgc scene file (full form, lossless)")
    convert.add_argument("file", metavar="FILE", help=f"a scene: {SCENE_KINDS}")
    convert.add_argument("--voxel", type=float, metavar="M", help=VOXEL_HELP)
    convert.add_argument("--to", choices=["yaml", "json"], default="yaml", help="output format (default: yaml)")
    convert.add_argument("--out", metavar="OUT", required=True, type=OUT_FILE, help="the file to write")
    convert.set_defaults(run=cmd_scene_convert)
    draw = sub.add_parser("draw", help="draw a scene's floors, rooms, doors, places, receptacles and items (PNG)")
    draw.add_argument("file", metavar="FILE", help=f"a scene: {SCENE_KINDS}")
    draw.add_argument("--voxel", type=float, metavar="M", help=VOXEL_HELP)
    draw.add_argument("--out", metavar="PNG", required=True, type=OUT_FILE, help="the picture to write")
    draw.set_defaults(run=cmd_scene_draw)
    generate = sub.add_parser("generate", help="generate a Gibson-like building from a seed")
    generate.add_argument(
        "--preset",
        choices=["tiny", "medium"],
        default="tiny",
        help="statistics of the official tiny or medium scenes (default: tiny)",
    )
    generate.add_argument("--seed", type=int, default=0, help="random seed (default: 0)")
    generate.add_argument(
        "--out", metavar="FILE", required=True, type=OUT_FILE, help="the scene file to write (.yaml or .json)"
    )
    generate.set_defaults(run=cmd_scene_generate)
