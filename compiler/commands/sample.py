"""`tgc sample`: a suite's problems from scenes, into a folder with its manifest."""

from __future__ import annotations

import argparse
from pathlib import Path

from tgc.commands.common import (
    COUNT,
    EXIT_OK,
    OUT_FOLDER,
    SCENE_KINDS,
    parse_params,
)


def cmd_sample(args: argparse.Namespace) -> int:
    from tgc.suites import sample

    manifest = sample(
        args.suite,
        Path(args.out),
        args.seed,
        Path(args.scenes) if args.scenes else None,
        args.generate,
        args.split,
        parse_params(args.param),
        args.quiet,
        {
            part: {
                key: value for key in ("problems", "scenes") if (value := getattr(args, f"{part}_{key}")) is not None
            }
            for part in ("train", "test")
        },
    )
    counts = {part: sum(p["split"] == part for p in manifest["problems"]) for part in ("train", "test")}
    skipped = manifest["skipped_scenes"]
    print(
        f"{args.out}: {manifest['suite']} ({manifest['sampler']} {manifest['params']}), "
        f"{counts['train']} train and {counts['test']} test problems, seed {args.seed}"
        + (
            f"; {len(skipped)} scene(s) skipped that could not give its tasks (manifest.json says why)"
            if skipped
            else ""
        )
    )
    return EXIT_OK


def register(commands) -> None:
    sample = commands.add_parser(
        "sample",
        help="sample a benchmark suite's train and test problems from scenes",
        description="Sample SUITE_OR_SPEC (a suite of `tgc suites`, a built-in sampler or a sampler YAML) on the "
        "scenes of DIR or on generated ones; writes DIR/domain.pddl, DIR/train/, DIR/test/ and "
        "DIR/manifest.json. The same inputs give byte-identical files.",
    )
    sample.add_argument("suite", metavar="SUITE_OR_SPEC", help="e.g. taskographyv2tiny10, or rearrangement")
    source = sample.add_mutually_exclusive_group(required=True)
    source.add_argument("--scenes", metavar="DIR", help=f"a folder of scene files ({SCENE_KINDS})")
    source.add_argument("--generate", choices=["tiny", "medium"], help="generate the scenes with this preset")
    sample.add_argument("--seed", type=int, default=0, help="random seed (default: 0)")
    sample.add_argument("--out", metavar="DIR", required=True, type=OUT_FOLDER, help="output folder")
    sample.add_argument("--split", choices=["tiny", "medium"], help="the split of a sampler given by name or file")
    sample.add_argument(
        "--param",
        metavar="NAME=VALUE",
        action="append",
        default=[],
        help="override a sampler parameter, e.g. k=3 (repeatable)",
    )
    for part in ("train", "test"):
        sample.add_argument(
            f"--{part}-problems",
            type=COUNT,
            metavar="N",
            help=f"{part} problems (default: the split's, or the sampler's suite: key)",
        )
        sample.add_argument(
            f"--{part}-scenes",
            type=COUNT,
            metavar="N",
            help=f"{part} scenes; any number of scenes splits the source by count",
        )
    sample.add_argument("--quiet", action="store_true", help="no progress bar (also without a terminal)")
    sample.set_defaults(run=cmd_sample)
