"""Truth of IR formulas, shared by everything that evaluates them (the plan validator on
states, scene binding and task sampling on scene relations). A subclass says what an atom's
truth and a quantifier's range are; the connectives are the same everywhere."""

from __future__ import annotations

from typing import Any

from tgc.ir import nodes as ir


class Evaluator:
    def value(self, term: ir.Term, binding: dict[str, str]) -> str | None:
        return binding.get(term.name) if isinstance(term, ir.Variable) else term.name

    def atom(self, a: ir.Atom, binding: dict[str, str], context: Any) -> bool:
        raise NotImplementedError

    def quantified(self, f: ir.Exists | ir.Forall, binding: dict[str, str], context: Any) -> bool:
        raise NotImplementedError

    def holds(self, f: ir.Formula, binding: dict[str, str], context: Any = None) -> bool:
        if isinstance(f, ir.Atom):
            return self.atom(f, binding, context)
        if isinstance(f, ir.Equals):
            return self.value(f.left, binding) == self.value(f.right, binding)
        if isinstance(f, ir.Not):
            return not self.holds(f.operand, binding, context)
        if isinstance(f, ir.And):
            return all(self.holds(o, binding, context) for o in f.operands)
        if isinstance(f, ir.Or):
            return any(self.holds(o, binding, context) for o in f.operands)
        if isinstance(f, ir.Imply):
            return not self.holds(f.condition, binding, context) or self.holds(f.consequence, binding, context)
        if isinstance(f, (ir.Exists, ir.Forall)):
            return self.quantified(f, binding, context)
        raise TypeError(f"not a formula: {f!r}")
