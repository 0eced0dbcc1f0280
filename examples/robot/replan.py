"""A robot's loop: plan, act, see the map change, replan — with tgc.Session in this process, or
with a `tgc serve` server (--url) through tgc.client.

    python examples/robot/replan.py [--url http://127.0.0.1:8765 --token TOKEN]
"""

from __future__ import annotations

import argparse
from pathlib import Path

SCENE = Path(__file__).resolve().parent.parent / "scenes" / "flat.yaml"
GOAL = (
    "inreceptacle(item20_apple_smallitem, receptacle10_refrigerator)"
    " and inreceptacle(item21_cup_smallitem, receptacle13_bed)"
)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--url", help="a tgc serve server (default: plan in this process)")
    parser.add_argument("--token")
    args = parser.parse_args()
    if args.url:
        from tgc.client import Client

        session = Client(args.url, args.token).session("rearrangement", SCENE)
        plan = lambda: session.plan(GOAL, timeout=60)  # noqa: E731 - the same call either way
        length = lambda report: report["length"]  # noqa: E731
    else:
        import tgc

        session = tgc.Session("rearrangement", SCENE)
        plan = lambda: session.plan(GOAL, timeout=60)  # noqa: E731
        length = lambda report: report.length  # noqa: E731
    print(f"first plan: {length(plan())} steps")
    # the robot puts the apple away; its map (Hydra, say) reports the apple in the refrigerator
    fridge = "location_xneg15_ypos10_place4_room1_floora"
    session.update(move=[{"name": "item20_apple_smallitem", "location": fridge, "on": "receptacle10_refrigerator"}])
    print(f"after the apple moved: {length(plan())} steps")
    # someone took the cup away: it is gone from the map, the goal can no longer be reached
    session.update(remove=["item21_cup_smallitem"])
    try:
        plan()
    except Exception as exc:  # tgc.TgcError: the goal names an object the scene no longer has
        print(f"after the cup was removed: {str(exc).splitlines()[0]}")


if __name__ == "__main__":
    main()
