"""tgc against Fast Downward and unified-planning on generated PDDL: tests/differential.py's
cases on a range of seeds, split over processes; prints each failure and the counts. With
--up-examples, each of tgc's UP engines on every example of unified-planning's test suite its
supported_kind claims (CI runs most engines on a covering few).

    python benchmarks/differential.py --cases 1200 --workers 2
    python benchmarks/differential.py --up-examples
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from differential import check, up_example_failures, up_examples_claimed  # noqa: E402


def up_examples() -> int:
    from tgc.backends.up_engines import ENGINES

    failures = 0
    for engine in ENGINES:
        claimed = up_examples_claimed(engine)
        failed = up_example_failures(engine, claimed)
        failures += len(failed)
        print(f"{engine:26s} {len(claimed) - len(failed):3d} of {len(claimed):3d} claimed examples solved")
        for name, (status, messages) in failed.items():
            print(f"  {name}: {status} {' | '.join(messages)[-300:]}")
    return 1 if failures else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=0, help="the first case's seed")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--up-examples", action="store_true", help="UP's examples through tgc's engines instead")
    args = parser.parse_args()
    if args.up_examples:
        return up_examples()
    notes, failed = Counter(), []
    with ProcessPoolExecutor(args.workers) as pool:
        for outcome in pool.map(check, range(args.seed, args.seed + args.cases), chunksize=8):
            notes.update(outcome.notes)
            failed += [(outcome.seed, f) for f in outcome.failures]
    for seed, failure in failed:
        print(f"seed {seed}: {failure[:400]}")
    seeds = f"seeds {args.seed}-{args.seed + args.cases - 1}"
    print(f"{args.cases} cases ({seeds}): {len({s for s, _ in failed})} with a failure")
    for what, count in sorted(notes.items()):
        print(f"  {what}: {count}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
