"""Bisection of a threshold in ln E (no physics here): the one loop of the contact threshold
(``studies.contact_threshold.bisect_threshold``), the boundary tracing (``studies.boundaries.RowTracer``) and the
static edges (``statics.edge.regime_I_upper_edge``, ``studies.boundaries``).

A bracket [lo, hi] is halved in ln E: ``side(mid)`` says on which side of the threshold ``mid`` lies (True:
above, so it becomes ``hi``; False: below, so it becomes ``lo``); any other answer (None, a third outcome) stops
the bisection at ``mid``. A bracket is held either as the values E themselves (scalars; the midpoint
``sqrt(lo hi)``, ``geometric``) or as their logarithms ln E (scalars or arrays, one bracket per element; the
midpoint ``(lo + hi) / 2``, ``arithmetic``): the same midpoint in ln E, rounded differently, so each caller keeps
the representation it bisects in and its numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np


def geometric(lo, hi):
    """The midpoint in ln E of a bracket held as E: ``sqrt(lo hi)``."""
    return math.sqrt(lo * hi)


def arithmetic(lo, hi):
    """The midpoint in ln E of a bracket held as ln E (scalars or arrays): ``(lo + hi) / 2``."""
    return 0.5 * (lo + hi)


def steps_to(width: float, tol: float) -> int:
    """Halvings that take a bracket ``width`` wide to at most ``tol``: ``ceil(log2(width / tol))``."""
    return int(math.ceil(math.log2(width / tol)))


@dataclass(frozen=True)
class Bisection:
    """Where a bisection ended: the bracket [lo, hi], the midpoints asked for (``n_evaluated``) and, if a
    midpoint's side was neither True nor False, that midpoint (``stopped_at``) and its answer (``stopped_by``)."""

    lo: Any
    hi: Any
    n_evaluated: int
    stopped: bool = False
    stopped_at: Any = None
    stopped_by: Any = None


def bisect(side, lo, hi, *, narrow=None, steps=None, midpoint=geometric) -> Bisection:
    """Halve [lo, hi] (``midpoint``: ``geometric`` for a bracket held as E, ``arithmetic`` for one held as ln E)
    until ``narrow(lo, hi)`` is true, or ``steps`` times (exactly one of the two). ``side(mid)`` is True above
    the threshold and False below; any other answer stops the bisection there (scalars only). With arrays (ln E
    brackets, ``steps``) ``side`` returns a boolean array and each element's bracket is halved on its own.
    ``side`` is not asked at lo or hi: the caller has decided that they bracket the threshold."""
    if (narrow is None) == (steps is None):
        raise TypeError("give exactly one of narrow and steps")
    n = 0
    while (n < steps) if narrow is None else not narrow(lo, hi):
        mid = midpoint(lo, hi)
        above = side(mid)
        n += 1
        if isinstance(above, np.ndarray):
            lo, hi = np.where(above, lo, mid), np.where(above, mid, hi)
        elif above is True or above is np.True_:
            hi = mid
        elif above is False or above is np.False_:
            lo = mid
        else:
            return Bisection(lo, hi, n, True, mid, above)
    return Bisection(lo, hi, n)


__all__ = ["Bisection", "arithmetic", "bisect", "geometric", "steps_to"]
