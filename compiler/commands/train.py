"""`tgc train`: the learned planners' scorers and the relational policy."""

from __future__ import annotations

import argparse

from tgc.commands.common import (
    COUNT,
    EXIT_OK,
    OUT_FILE,
    SECONDS,
)


def cmd_train(args: argparse.Namespace) -> int:
    from tgc.learning.train import train

    result = train(
        args.suite,
        args.planner_teacher,
        args.epochs,
        args.seed,
        args.out,
        args.limit,
        args.timeout,
        args.quiet,
        args.policy,
    )
    for which, losses in result.losses.items():
        best = min(losses, key=lambda pair: pair[1])
        what = "relational policy" if which == "policy" else f"{which} scorer"
        print(f"{what}: best validation loss {best[1]:.4f} (train {best[0]:.4f}) of {len(losses)} epochs")
    print(f"{args.out}: trained on {result.labelled} of {result.problems} training problems")
    return EXIT_OK


def register(commands) -> None:
    train = commands.add_parser(
        "train",
        help="train the learned planners' object and room scorers (and the relational policy) on a suite's "
        "training problems",
        description="Labels are the objects of a teacher planner's plans; the checkpoint with the lowest "
        "validation loss (a fifth of the problems held out) is kept.",
    )
    train.add_argument("suite", metavar="SUITE", help="a suite name, a `tgc sample` folder or an official folder")
    train.add_argument("--planner-teacher", default="fd-lama-first", help="the teacher (default: fd-lama-first)")
    train.add_argument("--epochs", type=COUNT, default=20, help="training epochs (default: 20)")
    train.add_argument("--seed", type=int, default=0, help="seed of the split, the shuffles and the weights")
    train.add_argument("--out", metavar="MODEL.pt", required=True, type=OUT_FILE, help="the model file to write")
    train.add_argument("--limit", type=COUNT, metavar="N", help="the first N training problems")
    train.add_argument("--timeout", type=SECONDS, default=30.0, help="the teacher's limit per problem (default: 30)")
    train.add_argument("--quiet", action="store_true", help="no progress bars (also without a terminal)")
    train.add_argument(
        "--policy",
        action="store_true",
        help="also train the relational policy (planner relational-policy) on the teacher's choice in each state",
    )
    train.set_defaults(run=cmd_train)
