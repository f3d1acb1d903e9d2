"""The cpgflow command line: validate, draw, run, schema, blocks, scenario, experiment.

Bad input (a graph file, a parameter, an input file) prints ``file:line:col: message`` and
exits with 2, without a traceback.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from .errors import CpgflowError, RunError
from .graph import Graph
from .sets import apply_sets, parse_set

EXIT_BAD_INPUT = 2


def load_graph(path: str, sets: Sequence[str] = ()) -> Graph:
    return apply_sets(Graph.load(path), parse_set(sets))


# ----- subcommands ------------------------------------------------------------------------------
def cmd_validate(args) -> int:
    for path in args.graphs:
        flat = load_graph(path, args.set).validate()
        from .scheduler import block_order
        block_order(flat)  # algebraic loops are errors of the graph too
        n_edges = sum(1 for fb in flat.blocks.values() for s in fb.inputs.values() if s.kind == "block")
        print(f"{path}: ok ({len(flat.blocks)} blocks, {n_edges} connections, "
              f"{len(flat.clusters) - 1} subgraphs, {len(flat.inputs)} inputs, {len(flat.outputs)} outputs)")
    return 0


def cmd_draw(args) -> int:
    graph = load_graph(args.graph, args.set)
    out = graph.draw(args.output)
    print(f"wrote {out}")
    return 0


def _load_inputs(path: str | None) -> dict[str, np.ndarray]:
    if path is None:
        return {}
    try:
        with np.load(path) as z:
            return {k: z[k] for k in z.files if k not in ("t", "time", "dt")}
    except (OSError, ValueError) as exc:
        raise RunError(f"{path}: cannot read inputs: {exc}") from None


def cmd_run(args) -> int:
    if args.graph is None:
        return main_job(args)
    graph = load_graph(args.graph, args.set)
    sim = graph.build(batch=args.batch, seed=args.seed, probes=args.probe or None)
    if not sim.probe_sources and args.record:
        # nothing probed: record the graph's exposed outputs
        sim = graph.build(batch=args.batch, seed=args.seed,
                          probes=[str(s) for s in graph.validate().outputs.values()])
    inputs = _load_inputs(args.input)
    start = time.perf_counter()
    try:
        rec = sim.run(args.ticks, inputs=inputs, progress=False if args.quiet else "run")
    except BaseException:
        if args.record and sim.partial is not None and sim.partial.ticks:
            path = sim.partial.save(args.record)
            print(f"run stopped at tick {sim.t}; kept the {sim.partial.ticks} ticks recorded "
                  f"so far in {path}", file=sys.stderr)
        raise
    elapsed = time.perf_counter() - start
    per_tick = elapsed / max(args.ticks, 1) * 1e6
    print(f"ran {args.ticks} ticks x {args.batch} instance(s) of '{graph.label}' in {elapsed:.3f} s "
          f"({per_tick:.2f} us/tick)")
    if args.record:
        path = rec.save(args.record)
        print(f"recorded {', '.join(rec) or 'nothing'} -> {path}")
    return 0


def main_job(args) -> int:
    """`cpgflow run` without a graph: the project's main job, the closed-loop AMOS-WD06 walking
    its world headless into a run folder (``cpgflow.experiments.closed_loop``)."""
    from cpgflow.experiments import closed_loop
    return closed_loop.main_job(args, sets=parse_set(args.set))


def cmd_schema(args) -> int:
    from .model import json_schema
    print(json_schema())
    return 0


def cmd_blocks(args) -> int:
    from .registry import registered
    rows = []
    for name, cls in registered().items():
        try:
            info = cls().describe()
        except CpgflowError:
            info = {"type": name, "doc": (cls.__doc__ or "").strip().splitlines()[0],
                    "inputs": [], "outputs": [], "states": [], "feedthrough": [],
                    "note": "ports depend on required parameters"}
        info["params"] = {k: {"type": _type_name(f.annotation),
                              **({"default": f.get_default(call_default_factory=True)}
                                 if not f.is_required() else {"required": True}),
                              **({"doc": f.description} if f.description else {})}
                          for k, f in cls.Params.model_fields.items()}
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
            ports = ", ".join(f"{p['name']}: {p['type']}" + (f" [{p['unit']}]" if p.get("unit") else "")
                              for p in info[key]) or "-"
            print(f"  {label:8s} {ports}")
        params = ", ".join(f"{k}: {v['type']}" + (f" = {v['default']!r}" if "default" in v else "")
                           for k, v in info["params"].items()) or "-"
        print(f"  {'params':8s} {params}")
        if info.get("states"):
            print(f"  {'states':8s} {', '.join(info['states'])}")
        if info.get("feedthrough"):
            print(f"  {'feedthrough':8s} {', '.join(info['feedthrough'])}")
    return 0


def _type_name(annotation: Any) -> str:
    name = getattr(annotation, "__name__", None)
    return name if name and not str(annotation).startswith("typing") else str(annotation).replace("typing.", "")


def cmd_experiment(args) -> int:
    exp = args.experiment_obj
    start = time.perf_counter()
    if getattr(args, "out", None):
        Path(args.out).mkdir(parents=True, exist_ok=True)   # before the work: a bad --out fails at once
    code = exp.run(args)
    if not args.quiet:
        print(f"{exp.name}: done in {time.perf_counter() - start:.1f} s, results in {args.out}")
    return code


# ----- parser -----------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="cpgflow", description=__doc__.splitlines()[0])
    from importlib.metadata import PackageNotFoundError, version
    try:
        p.add_argument("--version", action="version", version=f"cpgflow {version('cpgflow')}")
    except PackageNotFoundError:  # running from a source tree that is not installed
        pass
    sub = p.add_subparsers(dest="command", required=True)

    def common(sp, sets=True):
        if sets:
            sp.add_argument("--set", action="append", default=[], metavar="BLOCK.PARAM=VALUE",
                            help="override a parameter (repeatable); VALUE is read as YAML")
        sp.add_argument("--quiet", "-q", action="store_true", help="no progress bar")

    sp = sub.add_parser("validate", help="check graph files completely (exit 2 on the first bad one)")
    sp.add_argument("graphs", nargs="+")
    common(sp)
    sp.set_defaults(func=cmd_validate)

    sp = sub.add_parser("draw", help="write the wiring diagram (.svg .png .dot .mmd)")
    sp.add_argument("graph")
    sp.add_argument("-o", "--output", required=True, help="output file; the suffix picks the format")
    common(sp)
    sp.set_defaults(func=cmd_draw)

    sp = sub.add_parser("run", help="run a graph for N ticks (no graph: the main job, the closed-loop "
                                    "robot in the parcours)")
    sp.add_argument("graph", nargs="?")
    sp.add_argument("--ticks", type=int, default=1000)
    sp.add_argument("--record", help="save the probed ports to this .npz")
    sp.add_argument("--probe", action="append", default=[], metavar="BLOCK.PORT",
                    help="record this port too (repeatable)")
    sp.add_argument("--input", help=".npz with one array per graph input, shape (ticks, [batch,] ...)")
    sp.add_argument("--batch", type=int, default=1, help="independent instances to run at once")
    sp.add_argument("--seed", type=int, default=0)
    sp.add_argument("--out", help="main job only: output folder (default runs/main)")
    sp.add_argument("--world", help="main job only: a shipped world or a world YAML file (default parcours)")
    sp.add_argument("--seconds", type=float, help="main job only: simulated seconds (default 600)")
    sp.add_argument("--gui", action="store_true", help="main job only: show the pybullet window")
    common(sp)
    sp.set_defaults(func=cmd_run)

    sp = sub.add_parser("schema", help="print the JSON Schema of the graph file format")
    sp.set_defaults(func=cmd_schema)

    sp = sub.add_parser("blocks", help="list every registered block type with ports and parameters")
    sp.add_argument("names", nargs="*", help="only these types")
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=cmd_blocks)

    sp = sub.add_parser("experiment", help="reproduce a result of the paper")
    esub = sp.add_subparsers(dest="experiment", required=True)
    from cpgflow.experiments import load_all
    for name, exp in load_all().items():
        ep = esub.add_parser(name, help=exp.help)
        ep.add_argument("--out", type=Path, default=Path("runs") / name, help="output folder")
        ep.add_argument("--quiet", "-q", action="store_true", help="no progress bar")
        exp.add_arguments(ep)
        ep.set_defaults(func=cmd_experiment, experiment_obj=exp)

    sp = sub.add_parser("scenario", help="run a Table 1 scenario in the closed loop and print its verdict "
                                         "as JSON (--list: every scenario)")
    from cpgflow.experiments import scenarios
    scenarios.add_arguments(sp)
    sp.set_defaults(func=scenarios.main)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except CpgflowError as exc:
        text = str(exc)
        print(text if exc.where or ":" in text.split(" ", 1)[0] else f"error: {text}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
    except OSError as exc:               # an output folder that cannot be made or written, ...
        where = f" '{exc.filename}'" if exc.filename else ""
        print(f"error: cannot write{where}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
