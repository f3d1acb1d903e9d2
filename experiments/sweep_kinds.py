"""The kinds of run cpgflow's experiments give sweeps (entry-point group ``cpgflow.sweep_kinds``):

- ``main``: the closed-loop main job on a world; the metrics of its ``summary.json``;
- ``scenario``: a Table 1 scenario; passed, and its whole verdict;
- ``untrapping``: one trial of ``experiment untrapping`` (a controller, a seed);
- ``fig2c``: one run of Fig. 2C (λ, p, an initial condition), packed many to a task;
- ``learning``, ``slope_current``: the two kinds of run of ``experiment learning``;
- ``gait_current``: one gait's joint torques and speeds for ``experiment current``.

Each run is self-contained: it opens its own pybullet world, writes any file it makes where its
parameters say, and returns its metrics. The experiments build their trials as sweeps of these
kinds, so they run on the same engine (``--scheduler``, ``--resume``).
"""

from __future__ import annotations

import functools
import hashlib
import tempfile
from collections.abc import Hashable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from cpgflow.sweep.kinds import Kind, RunSpec, SpecError


class _Params(BaseModel):
    model_config = ConfigDict(extra="forbid")


def _content(path: Path) -> bytes:
    """What a file says, without its comments and layout: a YAML file's data, a Python module's
    syntax tree (docstrings are part of it, comments are not)."""
    import ast
    import json

    import yaml

    text = path.read_text(encoding="utf-8")
    if path.suffix == ".py":
        return ast.dump(ast.parse(text, filename=str(path))).encode()
    return json.dumps(yaml.safe_load(text), sort_keys=True, default=str).encode()


@functools.lru_cache(maxsize=1)
def _shipped_files_sha() -> str:
    """The sha256 of what every shipped graph and world file says, of the code of the blocks and
    of the robot (its model, sensors, actuators) and of the robot model's parameters: a closed-loop
    run's result depends on the controller's graph files (a detector's threshold), the blocks'
    equations, the worlds and the robot (a servo's gain), so a change to any gives new row keys,
    and a rerun does not take an old row for this controller's. A comment or a layout change
    gives the same keys. (The runtime's and the experiments' code are not covered: each row
    carries the cpgflow version.)"""
    import cpgflow.blocks
    import cpgflow.robots
    from cpgflow.robots.model import HexapodParams
    from cpgflow.robots.worlds import WORLDS_DIR
    from cpgflow.runtime.plugins import graph_dirs

    h = hashlib.sha256()
    code = [Path(p) for pkg in (cpgflow.blocks, cpgflow.robots) for p in pkg.__path__]
    for folder, pattern in (
        *((d, "*.yaml") for d in graph_dirs()),
        (WORLDS_DIR, "*.yaml"),
        *((d, "*.py") for d in code),
    ):
        for f in sorted(folder.glob(pattern)):
            h.update(f.name.encode() + b"\0" + _content(f) + b"\0")
    h.update(HexapodParams().model_dump_json().encode())
    return h.hexdigest()


class _ClosedLoop(Kind):
    """A kind whose runs open pybullet worlds."""

    def fingerprint(self, params: dict[str, Any]) -> str:
        return _shipped_files_sha()

    def prepare(self) -> None:
        """Import pybullet without its build-time banner (one per worker otherwise, across the
        progress line): stdout and stderr go nowhere while it imports."""
        import os
        import sys

        if "pybullet" in sys.modules:
            return
        sys.stdout.flush()
        sys.stderr.flush()
        saved = [os.dup(1), os.dup(2)]
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 1)
            os.dup2(null.fileno(), 2)
            try:
                import pybullet  # noqa: F401
            finally:
                for fd, copy in zip((1, 2), saved):
                    os.dup2(copy, fd)
                    os.close(copy)


# ----- main ---------------------------------------------------------------------------------------
class MainParams(_Params):
    world: str = Field("parcours", description="a shipped world or a world YAML file")
    seconds: float = Field(600.0, gt=0, description="simulated seconds")
    seed: int = Field(0, ge=0, le=2**32 - 1, description="the robot's noise seed and the simulator's")


class MainKind(_ClosedLoop):
    """The closed-loop main job (``cpgflow run --world W --seconds S --seed N --set ...``)."""

    name = "main"
    doc = "the closed-loop main job on a world (cpgflow run); the metrics of its summary.json"
    Params = MainParams
    records = True
    METRICS = {
        "distance_m": "straight-line distance from start to end",
        "path_length_m": "length of the base's path",
        "forward_x_m": "progress along x",
        "mean_speed_m_s": "distance / time",
        "mean_current_A": "mean of the motor current sensor",
        "period_changes": "how often the period changed",
        "falls": "ticks turned over",
        "time_in_period_s": "seconds in each period (a mapping)",
    }

    def check(self, runs: Sequence[RunSpec]) -> None:
        _check_closed_loop(runs, lambda s: {"world": s.params["world"], "seed": s.params["seed"]})

    def run(self, spec: RunSpec) -> dict[str, Any]:
        import argparse
        import time

        from .closed_loop.graph import closed_loop_graph, simulate
        from .closed_loop.main_job import write_run
        from .closed_loop.metrics import summary

        p = spec.params
        start = time.perf_counter()
        g = closed_loop_graph(world=p["world"], seed=p["seed"], sets=list(spec.sets))
        rec = simulate(g, p["seconds"], p["seed"])
        if spec.record:  # the run folder of `cpgflow run` with the same options
            from .closed_loop.graph import world_of

            given = [f"{k}={v}" for k, v in spec.sets]
            argv = [
                "cpgflow",
                "run",
                "--world",
                p["world"],
                "--seconds",
                str(p["seconds"]),
                "--seed",
                str(p["seed"]),
            ]
            args = argparse.Namespace(
                seed=p["seed"],
                world=p["world"],
                seconds=p["seconds"],
                set=given,
                argv=argv + [a for s in given for a in ("--set", s)],
            )
            write_run(Path(spec.record), rec, world_of(g), args, "done", time.perf_counter() - start)
        return summary(rec)


def _check_closed_loop(runs: Sequence[RunSpec], args) -> None:
    """Every distinct set of overrides applies to the closed-loop graph (checked on one graph
    load per distinct set, up to 64 of them evenly spread)."""
    from cpgflow.sweep.kinds import check_sets

    from .closed_loop.graph import closed_loop_graph

    distinct = list(dict.fromkeys(s.sets for s in runs))
    if len(distinct) > 64:
        distinct = [distinct[int(i)] for i in np.linspace(0, len(distinct) - 1, 64)]
    for sets in distinct:
        g = closed_loop_graph()
        check_sets(g, sets)
        g.validate()


# ----- scenario -----------------------------------------------------------------------------------
class ScenarioParams(_Params):
    name: str = Field(description="a Table 1 scenario (cpgflow scenario --list)")
    seed: int = Field(0, ge=0, le=2**32 - 1, description="the sensor-noise seed")
    figure: str = Field("", description="a PNG file to draw the run's figure into ('' for none)")


class ScenarioKind(_ClosedLoop):
    """One Table 1 scenario (``cpgflow scenario NAME --seed S``)."""

    name = "scenario"
    doc = "a Table 1 scenario in the closed loop (cpgflow scenario); passed, and its verdict"
    Params = ScenarioParams
    METRICS = {
        "passed": "every check of the scenario's judge passed",
        "verdict": "the whole verdict: every check with its value and threshold, time per period",
        "simulated_s": "simulated seconds",
    }

    def check(self, runs: Sequence[RunSpec]) -> None:
        from .scenarios import SCENARIOS

        for s in runs:
            if s.params["name"] not in SCENARIOS:
                from cpgflow.runtime.errors import did_you_mean

                n = s.params["name"]
                raise SpecError("name", f"unknown scenario '{n}'" + did_you_mean(n, SCENARIOS))
        _check_closed_loop(runs, None)

    def run(self, spec: RunSpec) -> dict[str, Any]:
        from .scenarios import plot_run, run_scenario, verdict

        p = spec.params
        run = run_scenario(p["name"], p["seed"], sets=list(spec.sets))
        v = verdict(run)
        if p["figure"]:
            plot_run(run, Path(p["figure"]), v)
        return {"passed": v["passed"], "verdict": v, "simulated_s": v["simulated_s"]}


# ----- untrapping ---------------------------------------------------------------------------------
class UntrappingParams(_Params):
    condition: str = Field(
        "chaos", description="chaos (the shipped controller), K (period K forced), lcK (losing contact → K)"
    )
    seed: int = Field(1, ge=0, le=2**32 - 1, description="sensor noise and the start-pose offset")
    seconds: float = Field(45.0, gt=0, description="simulated seconds")
    world: str = Field(
        "trap", description="a trap world (trap, trap_slot, trap_trench): its first terrain hole is the hole"
    )


class UntrappingKind(_ClosedLoop):
    """One trial of ``cpgflow experiment untrapping``."""

    name = "untrapping"
    doc = "one self-untrapping trial (experiment untrapping): a hole shape, a controller, a seed"
    Params = UntrappingParams
    METRICS = {
        "escaped": "the leg freed, then the base farther than AWAY_M from the hole's footprint",
        "t_escape_s": "when it escaped (empty if it did not)",
        "t_leg_freed_s": "when the caught leg left the hole's footprint for good",
        "chaos_s": "seconds with control off (p = 0)",
        "fell": "the robot tilted beyond 60° or turned upside down",
        "max_distance_m": "the base's largest distance from the hole's footprint",
    }

    def check(self, runs: Sequence[RunSpec]) -> None:
        from .untrapping import condition_error, world_error

        for s in runs:
            err = condition_error(s.params["condition"])
            if err:
                raise SpecError("condition", err)
        for w in dict.fromkeys(s.params["world"] for s in runs):
            err = world_error(w)
            if err:
                raise SpecError("world", err)
        _check_closed_loop(runs, None)

    def run(self, spec: RunSpec) -> dict[str, Any]:
        from .untrapping import run_trial, trap_world

        p = spec.params
        with tempfile.TemporaryDirectory(prefix="cpgflow-trap-") as tmp:
            world = str(trap_world(p["seed"], Path(tmp), p["world"]))
            row = run_trial((p["condition"], p["seed"], p["seconds"], world, tuple(spec.sets)))
        return {k: row[k] for k in self.METRICS}


# ----- Fig. 2C ------------------------------------------------------------------------------------
class Fig2cParams(_Params):
    neg_log10_lambda: float = Field(description="−log10 of the adaptation rate λ")
    period: int = Field(ge=1, le=20, description="the target period p (1-20)")
    initial_condition: int = Field(0, ge=0, description="which of the seeded random initial states")
    ic_seed: int = Field(0, ge=0, description="the seed of the initial states (experiment fig2c --seed)")
    ticks: int = Field(2500, ge=1, description="ticks per run")
    window: int = Field(500, ge=1, description="the check covers the last this many ticks")
    tol: float = Field(1e-3, gt=0, description="periodicity tolerance on ‖x(t) − x(t−p)‖₂")


class Fig2cKind(Kind):
    """One run of Fig. 2C: the chaotic CPG from one initial state under one (λ, p), classified
    at its end. Runs of the same ticks/window/tol/seed are packed into one batched simulator."""

    name = "fig2c"
    doc = "one Fig. 2C run (λ, p, initial state), classified; packed many to a task"
    Params = Fig2cParams
    takes_sets = False
    METRICS = {
        "controlled": "the run ends on the orbit of period exactly p (see experiment fig2c)",
        "outcome": "what the run's end is: controlled, or why not",
    }
    PACK_INSTANCE_TICKS = 12_500_000
    PACK_MIN = 2048

    def check(self, runs: Sequence[RunSpec]) -> None:
        for s in runs:
            p = s.params
            from .fig2 import OTHER_PERIODS_REACH

            need = p["window"] + OTHER_PERIODS_REACH * (MAX_PERIOD + 1)
            if p["ticks"] < need:
                raise SpecError(
                    "ticks", f"{p['ticks']} is less than window + {OTHER_PERIODS_REACH} × 21 ({need})"
                )

    def pack_key(self, spec: RunSpec) -> Hashable | None:
        p = spec.params
        return (p["ticks"], p["window"], p["tol"], p["ic_seed"])

    def run(self, spec: RunSpec) -> dict[str, Any]:
        return self.run_packed([spec])[0]

    def run_packed(self, specs: Sequence[RunSpec]) -> list[dict[str, Any]]:
        from cpgflow.runtime.progress import Progress

        from .fig2 import OTHER_PERIODS_REACH, OUTCOMES, X_PROBES, classify, cpg_graph, run_cpg

        first = specs[0].params
        ticks, window = first["ticks"], first["window"]
        lam = np.array([10.0 ** -s.params["neg_log10_lambda"] for s in specs])
        p = np.array([s.params["period"] for s in specs], dtype=np.int64)
        need = max(s.params["initial_condition"] for s in specs) + 1
        x0 = initial_states(need, first["ic_seed"])[[s.params["initial_condition"] for s in specs]]
        # the window of every run as long as experiment fig2c's over all 20 periods, whatever
        # the periods packed with it: a run's outcome does not depend on its pack
        record_from = max(0, ticks - window - OTHER_PERIODS_REACH * (MAX_PERIOD + 1))
        rec = run_cpg(
            cpg_graph(lam=lam, x0=x0),
            p,
            ticks,
            record_from,
            [*X_PROBES, "cpg.mu"],
            Progress(ticks, enabled=False),
        )
        codes = classify(rec["cpg.x1"], rec["cpg.x2"], rec["cpg.mu"][-1], p, window=window, tol=first["tol"])
        return [{"controlled": OUTCOMES[c] == "controlled", "outcome": OUTCOMES[c]} for c in codes]


#: the largest target period of a fig2c run (experiment fig2c's default periods are 1-20)
MAX_PERIOD = 20


def initial_states(n: int, seed: int) -> np.ndarray:
    """The first ``n`` of experiment fig2c's initial states (``fig2c_grid``: uniform in [0, 1]²,
    seeded): the same states, in the same order, for any ``n``."""
    return np.random.default_rng(seed).uniform(0.0, 1.0, size=(n, 2))


# ----- learning -----------------------------------------------------------------------------------
class LearningParams(_Params):
    example: str = Field(description="slope or escape (experiment learning --examples)")
    seed: int = Field(0, ge=0, le=2**32 - 1)
    folder: str = Field(description="where the weights and the two recordings are written")


class LearningKind(_ClosedLoop):
    """Experiment 1 and 2 of one learning example: learn, save the weights, reload them."""

    name = "learning"
    doc = "one learning example (experiment learning): learn, save the weights, run again from them"
    Params = LearningParams
    METRICS = {
        "t_converged": "when learning converged (s), empty if it did not",
        "w1": "the learned weights (sensor, gyro)",
        "w2": "the weights at the end of the reload",
        "weights_file": "the saved weight file's name",
        "recordings": "the two experiments' recordings (.npz files in folder)",
    }

    def check(self, runs: Sequence[RunSpec]) -> None:
        from .learning import TASKS

        for s in runs:
            if s.params["example"] not in TASKS:
                raise SpecError("example", f"'{s.params['example']}' is not one of {', '.join(TASKS)}")

    def run(self, spec: RunSpec) -> dict[str, Any]:
        from .learning import TASKS, learn_and_reload

        p = spec.params
        folder = Path(p["folder"])
        res = learn_and_reload((TASKS[p["example"]], folder, tuple(spec.sets), p["seed"]))
        names = []
        for k in ("rec1", "rec2"):
            path = folder / f"{p['example']}_{k}.npz"
            res[k].save(path)
            names.append(path.name)
        return {
            "t_converged": res["t_converged"],
            "w1": [float(v) for v in res["w1"]],
            "w2": [float(v) for v in res["w2"]],
            "weights_file": res["weights_file"],
            "recordings": names,
        }


class SlopeCurrentParams(_Params):
    period: int = Field(ge=1, le=12, description="the gait whose current is measured")
    seconds: float = Field(gt=0, description="simulated seconds")
    seed: int = Field(0, ge=0, le=2**32 - 1)


class SlopeCurrentKind(_ClosedLoop):
    """The mean current of one gait on the learning slope (experiment learning)."""

    name = "slope_current"
    doc = "the mean current of one gait on the learning slope (experiment learning)"
    Params = SlopeCurrentParams
    METRICS = {
        "period": "the gait",
        "gait": "its name",
        "mean_current_A": "mean current from 5 s after the gait is selected on the slope",
        "seconds_on_slope": "seconds measured",
        "pitch_deg": "median pitch while measured",
    }

    def run(self, spec: RunSpec) -> dict[str, Any]:
        from .learning import slope_current

        p = spec.params
        return slope_current((p["period"], p["seconds"], p["seed"]))


class GaitCurrentParams(_Params):
    period: int = Field(ge=1, le=12, description="the gait")
    ground: str = Field(description="level (flat, the period forced) or slope (the learning slope)")
    seconds: float = Field(gt=0, description="measured seconds (level) or the whole run (slope)")
    warmup: float = Field(8.0, ge=0, description="level floor: seconds before measuring")
    seed: int = Field(0, ge=0, le=2**32 - 1)
    folder: str = Field(description="where the per-joint torque and speed traces are written (.npz)")


class GaitCurrentKind(_ClosedLoop):
    """One gait on one ground for ``experiment current``: per-joint torque and speed traces."""

    name = "gait_current"
    doc = "one gait's per-joint torque and speed on level floor or the slope (experiment current)"
    Params = GaitCurrentParams
    METRICS = {
        "file": "the traces' file in folder",
        "seconds": "seconds measured",
        "distance_m": "distance walked while measured",
        "sensor_A": "mean of the current sensor over the measured ticks",
    }

    def check(self, runs: Sequence[RunSpec]) -> None:
        for s in runs:
            if s.params["ground"] not in ("level", "slope"):
                raise SpecError("ground", f"'{s.params['ground']}' is neither level nor slope")

    def run(self, spec: RunSpec) -> dict[str, Any]:
        from .current_model import record_gait, save_gait

        p = spec.params
        job = (p["period"], p["ground"], p["seconds"], p["warmup"], p["seed"], tuple(spec.sets))
        run = record_gait(job)
        name = save_gait(Path(p["folder"]), run, p["seed"])
        mean = float(np.mean(run["sensor_A"])) if len(run["sensor_A"]) else None
        return {"file": name, "seconds": run["seconds"], "distance_m": run["distance_m"], "sensor_A": mean}


MAIN = MainKind()
SCENARIO = ScenarioKind()
UNTRAPPING = UntrappingKind()
FIG2C = Fig2cKind()
LEARNING = LearningKind()
SLOPE_CURRENT = SlopeCurrentKind()
GAIT_CURRENT = GaitCurrentKind()
