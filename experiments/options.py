"""Command-line option types the experiments share: comma-separated lists of numbers."""

from __future__ import annotations


def int_list(text: str) -> list[int]:
    """'1-20' or '1,4,5' or '1-5,8' -> list of ints."""
    out = []
    for part in text.split(","):
        lo, _, hi = part.partition("-")
        out += list(range(int(lo), int(hi) + 1)) if hi else [int(lo)]
    return out


def float_list(text: str) -> list[float]:
    """'1.2,1.5' -> list of floats."""
    return [float(v) for v in text.split(",")]
