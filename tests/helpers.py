"""Test helpers, one per idea, shared by several test modules (kept out of the library)."""

from __future__ import annotations

import math


def rounds_to(value: float, quoted: str) -> bool:
    """``value`` agrees with a figure quoted in the README to the digits quoted: within half a unit of the
    last quoted digit (``"25.3"``: +-0.05; ``"92"``: +-0.5; ``"9.5e-6"``: +-0.05e-6)."""
    mantissa, _, exponent = quoted.lower().partition("e")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    unit = 10.0 ** (int(exponent or 0) - decimals)
    return abs(value - float(quoted)) <= 0.5 * unit * (1 + 1e-12)


def convergence(coarse: float, medium: float, fine: float) -> tuple[float, float, float]:
    """Three values at N, 2N and 4N nodes: the observed order log2(|coarse - medium| / |medium - fine|), the
    Richardson limit of the two finest for a second-order method, fine + (fine - medium) / 3, and the
    relative distance |medium - limit| / |limit| of the middle resolution from it."""
    order = math.log2(abs(coarse - medium) / abs(medium - fine))
    limit = fine + (fine - medium) / 3.0
    return order, limit, abs(medium - limit) / abs(limit)
