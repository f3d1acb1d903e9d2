"""A sweep file expanded into its runs, every run checked before the first one starts."""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import ValidationError

from cpgflow.runtime.errors import CpgflowError, did_you_mean

from . import kinds
from .kinds import Kind, RunSpec, SpecError, spec_key
from .spec import (
    Choice,
    Integers,
    Linspace,
    Logspace,
    LogUniform,
    Range,
    Samples,
    SweepError,
    SweepFile,
    Uniform,
)

#: the most runs one sweep may hold (each is a row of the table)
MAX_RUNS = 10_000_000


@dataclass
class Plan:
    """The runs of a sweep, in the order of its axes (the first axis outermost, then the draws)."""

    sweep: SweepFile
    kind: Kind
    runs: list[RunSpec]
    columns: list[str]  # the axes' and draws' names, the table's first columns
    metrics: list[str]

    @property
    def name(self) -> str:
        return self.sweep.name


def axis_values(axis: Any) -> list[Any]:
    """The values of one axis."""
    if isinstance(axis, Range):
        lo, hi, *step = axis.range
        return list(range(lo, hi + 1, step[0] if step else 1))
    if isinstance(axis, Linspace):
        a, b, n = axis.linspace
        return [_decimal(v) for v in np.linspace(a, b, n)]
    if isinstance(axis, Logspace):
        a, b, n = axis.logspace
        return [_decimal(v) for v in np.logspace(a, b, n)]
    return list(axis)


def _decimal(v: float) -> float:
    """``v`` to 15 significant digits: linspace [1.2, 6.3, 18] gives 1.5, 1.8, ... as written,
    not 1.5000000000000002."""
    return float(f"{v:.15g}")


def draw_values(samples: Samples) -> dict[str, list[Any]]:
    """The seeded joint draws: name -> n values (drawn in the file's order of the names)."""
    rng = np.random.default_rng(samples.seed)
    out: dict[str, list[Any]] = {}
    for name, d in samples.draws.items():
        if isinstance(d, Uniform):
            lo, hi = d.uniform
            out[name] = [float(v) for v in rng.uniform(lo, hi, samples.n)]
        elif isinstance(d, LogUniform):
            lo, hi = np.log(d.loguniform)
            out[name] = [float(v) for v in np.exp(rng.uniform(lo, hi, samples.n))]
        elif isinstance(d, Integers):
            out[name] = [int(v) for v in rng.integers(d.integers[0], d.integers[1] + 1, samples.n)]
        elif isinstance(d, Choice):
            out[name] = [d.choice[int(i)] for i in rng.integers(0, len(d.choice), samples.n)]
    return out


def _is_set_path(name: str, kind: Kind) -> bool:
    return "." in name and not (kind.name == "graph" and name.startswith("inputs."))


def expand(sweep: SweepFile, out: Path | None = None) -> Plan:
    """Expand and check ``sweep``: the kind, every name, every run's parameters (at the line of
    the axis or value that made them), the metrics and the report."""
    spec = sweep.spec
    try:
        kind = kinds.get(spec.run)
    except CpgflowError as exc:
        raise SweepError(exc.message, sweep.at("run")) from None
    fields = kind.Params.model_fields

    def where(section: str, name: str, key: bool = True):
        return sweep.at(section, name, key=key)

    def check_name(section: str, name: str) -> None:
        if name in fields or name in ("inputs",):
            if name == "inputs" and kind.name == "graph":
                raise SweepError("give graph inputs one by one, as inputs.NAME", where(section, name))
            return
        if kind.name == "graph" and name.startswith("inputs.") and name.count(".") == 1:
            return
        if _is_set_path(name, kind):
            if not kind.takes_sets:
                raise SweepError(
                    f"'{name}': a run of kind '{kind.name}' takes no --set overrides", where(section, name)
                )
            return
        raise SweepError(
            f"'{name}' is neither a parameter of kind '{kind.name}' nor a --set path (block.param)"
            + did_you_mean(name, fields, f" (its parameters: {', '.join(fields)})"),
            where(section, name),
        )

    for name in spec.params:
        check_name("params", name)
        if _is_set_path(name, kind) or name.startswith("inputs."):
            raise SweepError(
                f"'{name}' is a --set path or an input: give it under 'sets:'", where("params", name)
            )
    for name in spec.sets:
        if not _is_set_path(name, kind) and not name.startswith("inputs."):
            raise SweepError(
                f"'{name}' under 'sets:' is not a --set path (block.param); a parameter of kind "
                f"'{kind.name}' goes under 'params:'",
                where("sets", name),
            )
        check_name("sets", name)
    for name in spec.axes:
        check_name("axes", name)
    draws = spec.samples.draws if spec.samples else {}
    for name in draws:
        if name in spec.axes:
            raise SweepError(
                f"'{name}' is both an axis and a draw", sweep.at("samples", "draws", name, key=True)
            )
        try:
            check_name("axes", name)
        except SweepError as exc:
            raise SweepError(exc.message, sweep.at("samples", "draws", name, key=True)) from None
    for name in spec.axes:
        if name in spec.params or name in spec.sets:
            raise SweepError(f"'{name}' is swept and also fixed under params/sets", where("axes", name))
    listed = spec.runs or [{}]
    axes = [axis_values(a) for a in spec.axes.values()]
    drawn = draw_values(spec.samples) if spec.samples else {}
    first = {name: vals[0] for name, vals in zip(spec.axes, axes)} | {k: v[0] for k, v in drawn.items()}
    fixed = {k: x for k, x in first.items() if k in fields}
    for i, item in enumerate(spec.runs or []):
        for name in item:
            try:
                check_name("axes", name)
            except SweepError as exc:
                raise SweepError(exc.message, sweep.at("runs", i, name, key=True)) from None
            if name in spec.axes or name in draws:
                raise SweepError(
                    f"'{name}' is given in a listed run and is also an axis or a draw",
                    sweep.at("runs", i, name, key=True),
                )
        _params(
            kind,
            {**spec.params, **fixed, **{k: v for k, v in item.items() if k in fields}},
            sweep,
            ("runs", i),
        )

    columns = [*dict.fromkeys(k for item in listed for k in item), *spec.axes, *draws]
    n_draws = spec.samples.n if spec.samples else 1
    total = int(np.prod([len(a) for a in axes], dtype=float)) * n_draws * len(listed)
    if total > MAX_RUNS:
        raise SweepError(
            f"the sweep has {total:,} runs, more than {MAX_RUNS:,} (plan.MAX_RUNS)", sweep.at("axes")
        )

    # parameters: the fixed ones, checked once with every axis value in turn (for a located error)
    base = dict(spec.params)
    for name, vals in [*zip(spec.axes, axes), *drawn.items()]:
        if name not in fields:
            continue
        listed_axis = isinstance(spec.axes.get(name), list)
        seen: set = set()
        for i, v in enumerate(vals):
            if _hashable(v) in seen:
                continue
            seen.add(_hashable(v))
            if name in drawn:
                at: tuple = ("samples", "draws", name)
            else:
                at = ("axes", name, i) if listed_axis else ("axes", name)
            _params(kind, {**base, **fixed, name: v}, sweep, at)
    if not spec.runs:  # listed runs were checked one by one, each with its own values
        _params(kind, {**base, **fixed}, sweep, ("params",))

    metrics = _metrics(sweep, kind)
    if spec.recordings and not kind.records:
        raise SweepError(f"a run of kind '{kind.name}' keeps no recording", sweep.at("recordings"))
    record_dir = (out / "runs") if (spec.recordings and out is not None) else None

    runs: list[RunSpec] = []
    for item in listed:
        for combo in itertools.product(*axes) if axes else [()]:
            for j in range(n_draws):
                point = dict(item) | dict(zip(spec.axes, combo)) | {k: v[j] for k, v in drawn.items()}
                runs.append(_run(kind, sweep, base, point, metrics, record_dir))
    if spec.report:
        _check_report(sweep, metrics, columns)
    try:
        kind.check(runs)
    except SpecError as exc:
        raise SweepError(exc.message, _locate(sweep, exc.name)) from None
    except CpgflowError as exc:
        raise SweepError(exc.message, exc.where or sweep.at("run")) from None
    return Plan(sweep, kind, runs, columns, metrics)


def _hashable(v: Any) -> Any:
    return repr(v) if isinstance(v, (list, dict)) else v


def _params(kind: Kind, params: dict[str, Any], sweep: SweepFile, at: tuple) -> dict[str, Any]:
    try:
        return kind.Params.model_validate(params).model_dump(mode="json")
    except ValidationError as exc:
        err = exc.errors()[0]
        name = ".".join(str(p) for p in err["loc"]) or "params"
        msg = err["msg"].removeprefix("Value error, ")
        if err["type"] == "missing":
            raise SweepError(
                f"kind '{kind.name}' needs '{name}' (under params: or axes:)", sweep.at("run")
            ) from None
        path = at if at != ("params",) else ("params", err["loc"][0]) if err["loc"] else at
        raise SweepError(f"{name}: {msg} (got {err.get('input')!r})", sweep.at(*path)) from None


def _run(kind: Kind, sweep: SweepFile, base: dict, point: dict, metrics: list[str], record_dir) -> RunSpec:
    spec = sweep.spec
    fields = kind.Params.model_fields
    params = dict(base)
    sets = dict(spec.sets)
    inputs: dict[str, Any] = {}
    for k, v in point.items():
        if k in fields:
            params[k] = v
        elif k.startswith("inputs.") and kind.name == "graph":
            inputs[k.partition(".")[2]] = v
        else:
            sets[k] = v
    for k in list(sets):
        if k.startswith("inputs.") and kind.name == "graph":
            inputs[k.partition(".")[2]] = sets.pop(k)
    if inputs:
        params["inputs"] = inputs
    params = kind.resolve(kind.Params.model_validate(params).model_dump(mode="json"), sweep.base)
    set_items = tuple(sorted(sets.items()))
    key = spec_key(kind.name, params, set_items, metrics, kind.fingerprint(params))
    record = str(record_dir / key) if record_dir is not None else None
    return RunSpec(kind.name, params, set_items, point, tuple(metrics), record, key)


def _metrics(sweep: SweepFile, kind: Kind) -> list[str]:
    spec = sweep.spec
    known = kind.metrics(kind.Params.model_construct(), sweep.base)
    if spec.metrics is None:
        if not known:
            raise SweepError(f"runs of kind '{kind.name}' need 'metrics:' (PORT:REDUCER)", sweep.at("run"))
        return list(known)
    if not spec.metrics:
        raise SweepError("'metrics:' is empty: name what each row keeps", sweep.at("metrics"))
    if known:
        for i, m in enumerate(spec.metrics):
            if m not in known:
                raise SweepError(
                    f"unknown metric '{m}' of kind '{kind.name}'"
                    + did_you_mean(m, known, f" (its metrics: {', '.join(known)})"),
                    sweep.at("metrics", i),
                )
    dup = [m for m in spec.metrics if spec.metrics.count(m) > 1]
    if dup:
        raise SweepError(f"metric '{dup[0]}' is listed twice", sweep.at("metrics"))
    return list(spec.metrics)


def _check_report(sweep: SweepFile, metrics: Sequence[str], columns: Sequence[str]) -> None:
    rep = sweep.spec.report
    assert rep is not None
    if rep.rate not in metrics:
        raise SweepError(
            f"report.rate: '{rep.rate}' is not a metric the rows keep"
            + did_you_mean(rep.rate, metrics, f" (they keep: {', '.join(metrics)})"),
            sweep.at("report", "rate"),
        )
    if rep.pair is not None:
        for i, a in enumerate([rep.pair] if isinstance(rep.pair, str) else rep.pair):
            if a not in columns:
                where = ("report", "pair") if isinstance(rep.pair, str) else ("report", "pair", i)
                raise SweepError(
                    f"report.pair: '{a}' is not an axis of the sweep" + did_you_mean(a, columns),
                    sweep.at(*where),
                )
        if len(rep.by) != 1 or rep.baseline is None:
            raise SweepError(
                "report.pair needs exactly one 'by' axis and a 'baseline' value of it", sweep.at("report")
            )
    for i, b in enumerate(rep.by):
        if b not in columns:
            raise SweepError(
                f"report.by: '{b}' is not an axis of the sweep"
                + did_you_mean(b, columns, f" (its axes: {', '.join(columns) or 'none'})"),
                sweep.at("report", "by", i),
            )


def _locate(sweep: SweepFile, name: str):
    """Where the sweep file gives ``name`` (a parameter or a --set path): under params, sets,
    axes, the draws or the first listed run that has it; else its ``run:``."""
    spec = sweep.spec
    for section, keys in (("params", spec.params), ("sets", spec.sets), ("axes", spec.axes)):
        if name in keys:
            return sweep.at(section, name, key=True)
    if spec.samples and name in spec.samples.draws:
        return sweep.at("samples", "draws", name, key=True)
    for i, item in enumerate(spec.runs or []):
        if name in item:
            return sweep.at("runs", i, name, key=True)
    return sweep.at("run")
