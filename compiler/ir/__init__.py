"""The typed IR: `nodes` holds the dataclasses, `check` the well-formedness rules."""

from tgc.ir.check import TypeHierarchy, check_domain, check_problem  # noqa: F401
from tgc.ir.nodes import *  # noqa: F401,F403 - the IR is used as one vocabulary
