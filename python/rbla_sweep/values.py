"""The numbers a user gives, checked where they enter: a real number (not a bool, not too
large for a float) or a whole number in a range, the error naming the argument."""

from __future__ import annotations

import math
from typing import Any

from ._core import ArgumentError

__all__ = ["real", "whole", "safety_factor"]


def real(name: str, x: Any) -> float:
    """``x`` as a float; NaN and infinities pass (the core says which it refuses)."""
    if isinstance(x, bool):
        raise ArgumentError(f"{name}: must be a number, not {x!r}")
    try:
        return float(x)
    except (TypeError, ValueError, OverflowError):
        raise ArgumentError(f"{name}: must be a number (got {str(x)[:40]!r})") from None


def whole(name: str, x: Any, lo: int, hi: int) -> int:
    """``x`` as a whole number in lo..hi."""
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not (math.isfinite(x) and x == int(x) and lo <= x <= hi):
        raise ArgumentError(f"{name}: must be a whole number in {lo}..{hi:,} (got {str(x)[:40]!r})")
    return int(x)


def safety_factor(x: Any) -> float:
    """A design factor: a finite number >= 1."""
    n = real("safety_factor", x)
    if not (math.isfinite(n) and n >= 1):
        raise ArgumentError(f"safety_factor: must be a number >= 1 (got {x!r})")
    return n
