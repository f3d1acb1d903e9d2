"""The framework's own sub-commands: validate, draw, run, schema, blocks.

A sub-command is a :class:`Command`: a name, a one-line help, a function adding its options to an
argparse parser and a function running it. Packages add theirs under the entry-point group
``cpgflow.commands`` (:mod:`cpgflow.runtime.plugins`); ``cpgflow run`` without a graph runs the
job declared under ``cpgflow.main``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .errors import CpgflowError, RunError
from .graph import Graph
from .sets import apply_sets, parse_set


@dataclass(frozen=True)
class Command:
    """One ``cpgflow`` sub-command."""

    name: str
    help: str
    add_arguments: Callable[[Any], None]  # an argparse parser or argument group
    run: Callable[[argparse.Namespace], int]


def add_set(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="BLOCK.PARAM=VALUE",
        help="override a parameter (repeatable); VALUE is read as YAML",
    )


def add_quiet(p: argparse.ArgumentParser) -> None:
    p.add_argument("--quiet", "-q", action="store_true", help="no progress bar")


def load_graph(path: str, sets: Sequence[str] = ()) -> Graph:
    """A graph file with ``--set`` overrides applied."""
    return apply_sets(Graph.load(path), parse_set(sets))


# ----- validate ---------------------------------------------------------------------------------
def _args_validate(p: argparse.ArgumentParser) -> None:
    p.add_argument("graphs", nargs="+")
    p.add_argument(
        "--plan",
        action="store_true",
        help="also print the compiled plan (the generated code of one tick, named after "
        "the blocks and ports)",
    )
    add_set(p)
    add_quiet(p)


def _validate(args: argparse.Namespace) -> int:
    from .compiler import compile_plan

    for path in args.graphs:
        flat = load_graph(path, args.set).validate()
        plan = compile_plan(flat)  # algebraic loops and bad block code are errors of the graph too
        n_edges = sum(1 for fb in flat.blocks.values() for s in fb.inputs.values() if s.kind == "block")
        print(
            f"{path}: ok ({len(flat.blocks)} blocks, {n_edges} connections, "
            f"{len(flat.clusters) - 1} subgraphs, {len(flat.inputs)} inputs, {len(flat.outputs)} outputs)"
        )
        if args.plan:
            print(plan.source)
    return 0


VALIDATE = Command(
    "validate", "check graph files completely (exit 2 on the first bad one)", _args_validate, _validate
)


# ----- draw ---------------------------------------------------------------------------------------
def _args_draw(p: argparse.ArgumentParser) -> None:
    p.add_argument("graph")
    p.add_argument("-o", "--output", required=True, help="output file; the suffix picks the format")
    add_set(p)
    add_quiet(p)


def _draw(args: argparse.Namespace) -> int:
    out = load_graph(args.graph, args.set).draw(args.output)
    print(f"wrote {out}")
    return 0


DRAW = Command("draw", "write the wiring diagram (.svg .png .dot .mmd)", _args_draw, _draw)


# ----- run ----------------------------------------------------------------------------------------
def main_job() -> Command | None:
    """The job ``cpgflow run`` runs without a graph (entry-point group ``cpgflow.main``)."""
    from .plugins import MAIN, declared

    eps = list(declared(MAIN).values())
    return eps[0].load() if eps else None


def _args_run(p: argparse.ArgumentParser) -> None:
    job = main_job()
    p.add_argument("graph", nargs="?", help="graph file" + (f"; without one: {job.help}" if job else ""))
    p.add_argument("--ticks", type=int, default=1000)
    p.add_argument("--record", help="save the probed ports to this .npz")
    p.add_argument(
        "--probe", action="append", default=[], metavar="BLOCK.PORT", help="record this port too (repeatable)"
    )
    p.add_argument("--input", help=".npz with one array per graph input, shape (ticks, [batch,] ...)")
    p.add_argument("--batch", type=int, default=1, help="independent instances to run at once")
    p.add_argument("--seed", type=int, default=0)
    add_set(p)
    add_quiet(p)
    if job is not None:
        group = p.add_argument_group(f"without a graph ({job.name})")
        job.add_arguments(group)


def _load_inputs(path: str | None) -> dict[str, np.ndarray]:
    if path is None:
        return {}
    try:
        with np.load(path) as z:
            return {k: z[k] for k in z.files if k not in ("t", "time", "dt")}
    except (OSError, ValueError) as exc:
        raise RunError(f"{path}: cannot read inputs: {exc}") from None


def _run(args: argparse.Namespace) -> int:
    if args.graph is None:
        job = main_job()
        if job is None:
            raise CpgflowError(
                "no graph given, and no main job is installed (entry point group 'cpgflow.main')"
            )
        return job.run(args)
    graph = load_graph(args.graph, args.set)
    probes = args.probe or None
    if not graph.probes and not probes and args.record:
        probes = [str(s) for s in graph.validate().outputs.values()]  # nothing probed: the outputs
    inputs = _load_inputs(args.input)
    with graph.build(batch=args.batch, seed=args.seed, probes=probes) as sim:
        start = time.perf_counter()
        try:
            rec = sim.run(args.ticks, inputs=inputs, progress=False if args.quiet else "run")
        except BaseException:
            if args.record and sim.partial is not None and sim.partial.ticks:
                path = sim.partial.save(args.record)
                print(
                    f"run stopped at tick {sim.t}; kept the {sim.partial.ticks} ticks recorded "
                    f"so far in {path}",
                    file=sys.stderr,
                )
            raise
    elapsed = time.perf_counter() - start
    per_tick = elapsed / max(args.ticks, 1) * 1e6
    print(
        f"ran {args.ticks} ticks x {args.batch} instance(s) of '{graph.label}' in {elapsed:.3f} s "
        f"({per_tick:.2f} us/tick)"
    )
    if args.record:
        path = rec.save(args.record)
        print(f"recorded {', '.join(rec) or 'nothing'} -> {path}")
    return 0


RUN = Command("run", "run a graph for N ticks (no graph: the main job)", _args_run, _run)


# ----- schema -------------------------------------------------------------------------------------
def _schema(args: argparse.Namespace) -> int:
    from .fileformat import json_schema

    print(json_schema())
    return 0


SCHEMA = Command("schema", "print the JSON Schema of the graph file format", lambda p: None, _schema)


# ----- blocks -------------------------------------------------------------------------------------
def _args_blocks(p: argparse.ArgumentParser) -> None:
    p.add_argument("names", nargs="*", help="only these types")
    p.add_argument("--json", action="store_true")


def _blocks(args: argparse.Namespace) -> int:
    from .registry import registered

    rows = []
    for name, cls in registered().items():
        try:
            info = cls().describe()
        except CpgflowError:
            info = {
                "type": name,
                "doc": (cls.__doc__ or "").strip().splitlines()[0],
                "inputs": [],
                "outputs": [],
                "states": [],
                "feedthrough": [],
                "note": "ports depend on required parameters",
            }
        info["module"] = cls.__module__
        info["params"] = {
            k: {
                "type": _type_name(f.annotation),
                **(
                    {"default": f.get_default(call_default_factory=True)}
                    if not f.is_required()
                    else {"required": True}
                ),
                **({"doc": f.description} if f.description else {}),
            }
            for k, f in cls.Params.model_fields.items()
        }
        rows.append(info)
    if args.json:
        print(json.dumps(rows, indent=2, default=str))
        return 0
    for info in rows:
        if args.names and info["type"] not in args.names:
            continue
        print(f"{info['type']}: {info['doc']}")
        if info.get("note"):
            print(f"  ({info['note']})")
        for label, key in (("inputs", "inputs"), ("outputs", "outputs")):
            ports = (
                ", ".join(
                    f"{p['name']}: {p['type']}" + (f" [{p['unit']}]" if p.get("unit") else "")
                    for p in info[key]
                )
                or "-"
            )
            print(f"  {label:8s} {ports}")
        params = (
            ", ".join(
                f"{k}: {v['type']}" + (f" = {v['default']!r}" if "default" in v else "")
                for k, v in info["params"].items()
            )
            or "-"
        )
        print(f"  {'params':8s} {params}")
        if info.get("states"):
            print(f"  {'states':8s} {', '.join(info['states'])}")
        if info.get("feedthrough"):
            print(f"  {'feedthrough':8s} {', '.join(info['feedthrough'])}")
        print(f"  {'from':8s} {info['module']}")
    return 0


def _type_name(annotation: Any) -> str:
    name = getattr(annotation, "__name__", None)
    return (
        name if name and not str(annotation).startswith("typing") else str(annotation).replace("typing.", "")
    )


BLOCKS = Command(
    "blocks", "list every registered block type with ports and parameters", _args_blocks, _blocks
)
