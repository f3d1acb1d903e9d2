"""A results table drawn: the rate of a yes/no metric per group, with 95 % confidence intervals.

``cpgflow sweep SWEEP.yaml`` draws it at the end when the sweep file has ``report:``;
``cpgflow sweep --plot OUT --rate escaped --by condition`` draws any finished table.
The interval is Wilson's score interval, which stays inside [0, 1] and is honest for rates
near 0 or 1 and for small groups.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from cpgflow.runtime.files import write_atomic

from .spec import SweepError

Z95 = 1.959963984540054  # the two-sided 95 % quantile of the normal distribution


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson's score interval for ``k`` successes in ``n`` trials."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    d = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / d
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, min(p, centre - half)), min(1.0, max(p, centre + half))


def mcnemar_p(b: int, c: int) -> float:
    """One-sided exact McNemar test for paired trials: the probability of ``b`` or more of the
    ``b + c`` discordant pairs going the first condition's way if both were equally good."""
    n = b + c
    return 1.0 if n == 0 else sum(math.comb(n, k) for k in range(b, n + 1)) / 2**n


def _truth(v: Any) -> bool | None:
    if isinstance(v, bool):
        return v
    if isinstance(v, (int, float)) and v in (0, 1):
        return bool(v)
    if isinstance(v, str) and v.lower() in ("true", "false"):
        return v.lower() == "true"
    return None


def rates(rows: Sequence[dict[str, Any]], rate: str, by: Sequence[str]) -> list[dict[str, Any]]:
    """Per group (the values of ``by``, in the order they first appear): successes, runs (the
    ``ok`` runs with a true/false ``rate``), the rate and its 95 % interval, and failed runs."""
    groups: dict[tuple, dict[str, Any]] = {}
    for r in rows:
        key = tuple(r.get(b) for b in by)
        g = groups.setdefault(key, {"group": dict(zip(by, key)), "k": 0, "n": 0, "failed": 0})
        if r.get("status") != "ok":
            g["failed"] += 1
            continue
        t = _truth(r.get(rate))
        if t is None:
            raise SweepError(f"report: '{rate}' of run {r.get('run')} is {r.get(rate)!r}, not true or false")
        g["n"] += 1
        g["k"] += int(t)
    out = []
    for g in groups.values():
        lo, hi = wilson(g["k"], g["n"])
        out.append(g | {"rate": g["k"] / g["n"] if g["n"] else float("nan"), "low": lo, "high": hi})
    return out


def _label(group: dict[str, Any]) -> str:
    return ", ".join(f"{k} = {v}" for k, v in group.items()) or "all runs"


def paired(
    rows: Sequence[dict[str, Any]], rate: str, by: str, pair: str | Sequence[str], baseline: Any
) -> dict[Any, tuple[int, int, float]]:
    """Each group of ``by`` against the ``baseline`` group over the runs with the same value of
    ``pair`` (a seed; or of every axis of a list, such as the world and the seed): (pairs only
    the baseline had ``rate`` true, pairs only this group had, the one-sided exact McNemar p of
    the baseline being the better)."""
    axes = [pair] if isinstance(pair, str) else list(pair)
    table: dict[Any, dict[Any, bool]] = {}
    for r in rows:
        t = _truth(r.get(rate)) if r.get("status") == "ok" else None
        if t is not None:
            table.setdefault(r.get(by), {})[tuple(r.get(a) for a in axes)] = t
    base = table.get(baseline, {})
    out = {}
    for g, runs in table.items():
        if g == baseline:
            continue
        common = [k for k in runs if k in base]
        b = sum(1 for k in common if base[k] and not runs[k])
        c = sum(1 for k in common if runs[k] and not base[k])
        out[g] = (b, c, mcnemar_p(b, c))
    return out


def markdown(
    stats: Sequence[dict[str, Any]],
    rate: str,
    vs: dict[Any, tuple[int, int, float]] | None = None,
    baseline: Any = None,
) -> str:
    """The table: per group its count, runs, rate, interval, failed runs (and with ``vs``, from
    :func:`paired`, the discordant pairs and McNemar's p against the baseline)."""
    head, rule = f"| group | {rate} | runs | rate | 95 % interval | failed |", "|---|---|---|---|---|---|"
    if vs is not None:
        head += f" only {baseline} / only this | p ({baseline} better) |"
        rule += "---|---|"
    lines = [head, rule]
    for s in stats:
        line = (
            f"| {_label(s['group'])} | {s['k']} | {s['n']} | {s['rate']:.3f} | "
            f"[{s['low']:.3f}, {s['high']:.3f}] | {s['failed']} |"
        )
        if vs is not None:
            g = next(iter(s["group"].values()), None)
            line += f" {vs[g][0]} / {vs[g][1]} | {vs[g][2]:.3g} |" if g in vs else " — | — |"
        lines.append(line)
    note = "\np: one-sided exact McNemar test over the paired runs.\n" if vs is not None else ""
    return "\n".join(lines) + "\n" + note


def text_chart(stats: Sequence[dict[str, Any]], rate: str, width: int = 50) -> str:
    """The rates as a chart of text that reads anywhere (a terminal, a package index): per
    group a bar to its rate and, beneath it, its 95 % interval ├──┤ on the same 0-1 scale."""
    labels = [", ".join(f"{v}" for v in s["group"].values()) or "all" for s in stats]
    pad = max((len(x) for x in labels), default=3)
    scale = " " * (pad + 2) + "0" + " " * (width // 2 - 1) + "0.5" + " " * (width - width // 2 - 3) + "1"
    lines = [f"{rate}: rate (bar) and 95 % Wilson interval (├─┤), runs per group", scale]
    for label, s in zip(labels, stats):
        bar = "█" * round(s["rate"] * width)
        lines.append(f"{label:>{pad}}  {bar:<{width}} {s['rate']:.3f}  {s['k']}/{s['n']}")
        lo, hi = round(s["low"] * width), round(s["high"] * width)
        ci = " " * lo + ("├" + "─" * max(hi - lo - 1, 0) + "┤" if hi > lo else "│")
        lines.append(f"{'':>{pad}}  {ci:<{width}} [{s['low']:.3f}, {s['high']:.3f}]")
    return "\n".join(lines) + "\n"


def plot(stats: Sequence[dict[str, Any]], rate: str, path: Path, title: str = "") -> Path:
    """A bar per group: the rate, its 95 % interval as an error bar, ``k/n`` above it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(max(4.0, 1.2 * len(stats) + 2), 3.6))
    x = list(range(len(stats)))
    r = [s["rate"] for s in stats]
    err = [[s["rate"] - s["low"] for s in stats], [s["high"] - s["rate"] for s in stats]]
    ax.bar(x, r, color="0.7", edgecolor="black", lw=0.6)
    ax.errorbar(x, r, yerr=err, fmt="none", ecolor="black", capsize=4, lw=1)
    for i, s in enumerate(stats):
        ax.text(i, min(s["high"] + 0.03, 1.04), f"{s['k']}/{s['n']}", ha="center", va="bottom", fontsize=8)
    ax.set_xticks(x, ["\n".join(f"{v}" for v in s["group"].values()) or "all" for s in stats], fontsize=8)
    ax.set_ylim(0, 1.12)
    ax.set_ylabel(f"{rate} (rate, 95 % Wilson interval)")
    if stats and stats[0]["group"]:
        ax.set_xlabel(", ".join(stats[0]["group"]))
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format=path.suffix.lstrip(".") or "png", dpi=120)
    plt.close(fig)
    write_atomic(path, buf.getvalue())
    return path


def report(
    rows: Sequence[dict[str, Any]],
    rate: str,
    by: Sequence[str],
    out: Path,
    title: str = "",
    pair: str | Sequence[str] | None = None,
    baseline: Any = None,
) -> list[Path]:
    """``results.png`` and ``summary.md`` in ``out``; with ``pair`` (an axis such as the seed)
    and ``baseline`` (a value of the one ``by`` axis), the paired comparison with the baseline."""
    stats = rates(rows, rate, by)
    png = plot(stats, rate, out / "results.png", title)
    vs = paired(rows, rate, by[0], pair, baseline) if pair and len(by) == 1 else None
    md = out / "summary.md"
    text = (f"## {title}\n\n" if title else "") + markdown(stats, rate, vs, baseline)
    text += "\n```\n" + text_chart(stats, rate) + "```\n"
    write_atomic(md, text + "\n![results](results.png)\n")
    return [png, md]
