"""A set's reward from its quantities, in pure Python: the product's reader of a RewardSpec.

The simulator's reward is generated numba code (``compile.codegen``); a log read back, such
as a live ``physio serve`` session's, needs the same value without the kernels. Each term
is evaluated as the generated code does: ``reps_ratio`` as the achieved reps over the
capacity (below 1 counts as 1) to its power, ``pe_deviation`` with the first alpha band
whose bound holds, and an ``expression`` by running its compiled postfix program
(:func:`~physio_dsl.schema.expression.compile_expression`,
:func:`~physio_dsl.schema.expression.evaluate_program`); the weighted sum is clipped.
"""

from collections.abc import Mapping

from .expression import VARIABLES, Op, compile_expression, evaluate_program
from .reward import ExpressionTerm, PEDeviationTerm, RepsRatioTerm, RewardSpec

__all__ = ["SetReward", "term_variables"]

RewardTermSpec = RepsRatioTerm | PEDeviationTerm | ExpressionTerm


def term_variables(term: RewardTermSpec) -> list[str]:
    """The per-set variables (names of :data:`VARIABLES`) a term reads, in that order."""
    if isinstance(term, RepsRatioTerm):
        return ["achieved", "baseline"]
    if isinstance(term, PEDeviationTerm):
        return ["pe"]
    names = list(VARIABLES)
    read = {names[int(arg)] for op, arg in compile_expression(term.expr) if op == Op.VAR}
    return [name for name in VARIABLES if name in read]


def _alpha(term: PEDeviationTerm, pe: float) -> float:
    """The steepness of the first band whose bound holds (the last band holds always)."""
    for band in term.bands[:-1]:
        if pe < band.upper or (band.at_most is not None and pe == band.upper):
            return band.alpha
    return term.bands[-1].alpha


class SetReward:
    """A reward spec ready to evaluate sets: its expressions compiled once."""

    def __init__(self, reward: RewardSpec) -> None:
        self.reward = reward
        self._programs = {
            term.name: (compile_expression(term.expr), set(term_variables(term)))
            for term in reward.terms
            if isinstance(term, ExpressionTerm)
        }

    def terms(self, values: Mapping[str, float]) -> list[float]:
        """Each term's raw value for one set whose quantities (by variable name) are
        ``values`` (a variable no term reads may be left out)."""
        out: list[float] = []
        for term in self.reward.terms:
            if isinstance(term, RepsRatioTerm):
                out.append((values["achieved"] / max(values["baseline"], 1.0)) ** term.power)
            elif isinstance(term, PEDeviationTerm):
                pe = values["pe"]
                out.append(1.0 - (pe - term.target) ** 2 / _alpha(term, pe))
            else:
                program, read = self._programs[term.name]
                slots = [float(values[name]) if name in read else 0.0 for name in VARIABLES]
                out.append(evaluate_program(program, slots))
        return out

    def __call__(self, values: Mapping[str, float]) -> float:
        """The set's reward: the weighted sum of :meth:`terms`, clipped to the spec's range."""
        raw = self.terms(values)
        total = sum(term.weight * v for term, v in zip(self.reward.terms, raw, strict=True))
        low, high = self.reward.clip
        return min(max(total, low), high)
