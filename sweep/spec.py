"""The sweep file: what one run is, the axes it is swept over, and what to keep of each run.

::

    name: untrapping                      # the sweep's name (default: the file's stem)
    run: untrapping                       # the kind of run (`cpgflow sweep --kinds` lists them)
    params: {seconds: 90}                 # the kind's parameters, the same for every run
    sets: {controller.cpg.lam: 0.05}      # --set overrides of the run's graph, the same for every run
    runs:                                 # listed runs (optional): each a mapping of names to values
      - {condition: chaos, seed: 1}
    axes:                                 # swept: the product of every axis, the first outermost
      condition: [chaos, "5", "8", lc8]   #   a list of values
      seed: {range: [1, 200]}             #   integers from..to, both included (step: 3rd item)
      controller.cpg.lam: {logspace: [-3, -1, 5]}  # 10^-3 .. 10^-1, 5 values (linspace: the same)
    samples:                              # n seeded random draws, each combined with every point
      n: 20
      seed: 0
      draws:
        controller.pre.losing_contact.threshold: {uniform: [1.5, 3.5]}
    metrics: [escaped, t_escape_s]        # what each row keeps (default: every metric of the kind)
    report: {rate: escaped, by: [condition]}   # results.png/summary.md: rate with 95 % intervals
                                          # (pair: seed, baseline: chaos: McNemar tests too)
    recordings: false                     # true: keep each run's recording in runs/HASH/
    pack: 2000                            # runs per task for kinds that batch (default: automatic)

An axis, a draw or a ``sets`` entry names a parameter of the kind (``seed``, ``condition``, ...)
or a ``--set`` path of the run's graph (``block.param``, ``sub.block.param``); the graph kind
also takes ``inputs.NAME``, a constant value of graph input NAME. Errors are located
(``file:line:col``) like those of a graph file.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any, ClassVar

from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    ValidationError,
    field_validator,
    model_validator,
)

from cpgflow.runtime.errors import CpgflowError, Location
from cpgflow.runtime.yamlio import Positions, load_yaml_file, validation_error

#: a sweep's name: it names its default folder
SWEEP_NAME = r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$"


class SweepError(CpgflowError):
    """A sweep file or a sweep's output folder is at fault (exit 2)."""


Number = float | int


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", populate_by_name=True)


class Range(_Strict):
    range: Annotated[list[int], Field(min_length=2, max_length=3)] = Field(
        description="[from, to] or [from, to, step]: integers, both ends included"
    )

    @field_validator("range")
    @classmethod
    def _step(cls, v: list[int]) -> list[int]:
        if len(v) == 3 and v[2] <= 0:
            raise ValueError("the step (third item) must be at least 1")
        if v[1] < v[0]:
            raise ValueError(f"'to' ({v[1]}) is less than 'from' ({v[0]})")
        return v


class Linspace(_Strict):
    linspace: tuple[float, float, Annotated[int, Field(ge=1)]] = Field(
        description="[start, stop, num]: num evenly spaced values, both ends included"
    )


class Logspace(_Strict):
    logspace: tuple[float, float, Annotated[int, Field(ge=1)]] = Field(
        description="[start, stop, num]: 10**start .. 10**stop, num values evenly spaced in the exponent"
    )


def _tagger(forms: tuple[str, ...], default: str | None):
    """The discriminator of a union written as ``{form: ...}``: the form a mapping names, so
    pydantic reports the errors of that form only (not of every alternative)."""

    def tag(v: Any) -> str:
        if isinstance(v, dict):
            return next((k for k in v if k in forms), "unknown") if len(v) == 1 else "unknown"
        return default or "unknown"

    return tag


class _NoForm(_Strict):
    """A mapping of no known form (for pydantic's message only; no document matches it)."""

    model_config = ConfigDict(extra="allow")
    FORMS: ClassVar[str] = ""

    @model_validator(mode="before")
    @classmethod
    def _no(cls, v: Any) -> Any:
        raise ValueError(f"expected {cls.FORMS}")


class NotAnAxis(_NoForm):
    FORMS = "a list of values or one of {range: ...}, {linspace: ...}, {logspace: ...}"


class NotADraw(_NoForm):
    FORMS = "one of {uniform: [lo, hi]}, {loguniform: [lo, hi]}, {integers: [lo, hi]}, {choice: [...]}"


AXIS_FORMS = ("range", "linspace", "logspace")
Axis = Annotated[
    Annotated[Annotated[list[Any], Field(min_length=1)], Tag("list")]
    | Annotated[Range, Tag("range")]
    | Annotated[Linspace, Tag("linspace")]
    | Annotated[Logspace, Tag("logspace")]
    | Annotated[
        NotAnAxis,
        Tag("unknown"),
    ],
    Discriminator(_tagger(AXIS_FORMS, "list")),
]


class Uniform(_Strict):
    uniform: tuple[float, float] = Field(description="[low, high): uniform floats")


class LogUniform(_Strict):
    loguniform: tuple[Annotated[float, Field(gt=0)], Annotated[float, Field(gt=0)]] = Field(
        description="[low, high): floats uniform in the logarithm (both > 0)"
    )


class Integers(_Strict):
    integers: tuple[int, int] = Field(description="[low, high]: integers, both ends included")


class Choice(_Strict):
    choice: Annotated[list[Any], Field(min_length=1)] = Field(description="values drawn with equal chance")


DRAW_FORMS = ("uniform", "loguniform", "integers", "choice")
Draw = Annotated[
    Annotated[Uniform, Tag("uniform")]
    | Annotated[LogUniform, Tag("loguniform")]
    | Annotated[Integers, Tag("integers")]
    | Annotated[Choice, Tag("choice")]
    | Annotated[
        NotADraw,
        Tag("unknown"),
    ],
    Discriminator(_tagger(DRAW_FORMS, None)),
]


class Samples(_Strict):
    n: int = Field(ge=1, description="how many joint draws")
    seed: int = Field(0, ge=0, description="the draws' seed (numpy's default_rng)")
    draws: dict[str, Draw] = Field(min_length=1, description="name -> distribution")


class Report(_Strict):
    rate: str = Field(description="a metric that is true or false per run (e.g. escaped)")
    by: list[str] = Field(default_factory=list, description="axes whose values make the groups")
    title: str = ""
    pair: str | list[str] | None = Field(
        None,
        description="the axis pairing the runs (a seed), or several (the world and the seed: runs pair "
        "when all of them agree): McNemar tests",
    )
    baseline: Any = Field(None, description="with pair: the group of the one 'by' axis the others face")


class SweepSpec(_Strict):
    """A sweep file (``cpgflow schema --sweep``)."""

    name: str | None = Field(None, pattern=SWEEP_NAME, description="letters, digits, _ . - (a folder name)")
    doc: str = ""
    run: str = Field(description="the kind of run: graph, main, scenario, untrapping, fig2c, ...")
    params: dict[str, Any] = Field(default_factory=dict, description="the kind's parameters, every run")
    sets: dict[str, Any] = Field(default_factory=dict, description="--set overrides, every run")
    runs: list[dict[str, Any]] | None = Field(
        None,
        min_length=1,
        description="listed runs, each a mapping of names to values; the axes multiply them",
    )
    axes: dict[str, Axis] = Field(default_factory=dict)
    samples: Samples | None = None
    metrics: list[str] | None = Field(None, description="what each row keeps (default: every metric)")
    report: Report | None = None
    recordings: bool = Field(False, description="keep each run's recording in runs/HASH/")
    pack: int | None = Field(None, ge=1, description="runs per task for kinds that batch them")


#: the fields of a sweep file that decide which runs it holds
RUN_FIELDS = ("run", "params", "sets", "runs", "axes", "samples", "metrics", "pack")


class SweepFile:
    """A loaded sweep file: the validated spec, where each of its keys stands, its folder."""

    def __init__(self, spec: SweepSpec, pos: Positions, path: Path | None, data: Any):
        self.spec, self.pos, self.path, self.data = spec, pos, path, data
        self.name = spec.name or (path.stem if path else "sweep")

    @property
    def base(self) -> Path:
        """The folder relative file names in the sweep resolve against."""
        return self.path.parent if self.path else Path.cwd()

    def at(self, *path: Any, key: bool = False) -> Location:
        return self.pos.at(tuple(path), key=key)

    def text(self) -> str:
        """What makes the sweep's runs, as canonical JSON: a folder holds one sweep, compared by
        this (its name, doc, report and recordings may change between runs into one folder)."""
        runs = self.spec.model_dump(mode="json", include=set(RUN_FIELDS), warnings=False)
        return json.dumps(runs, sort_keys=True)


def from_data(data: Any, pos: Positions, path: Path | None) -> SweepFile:
    if data is None:
        raise SweepError("the sweep file is empty (it needs at least 'run:')", pos.at(()))
    if not isinstance(data, dict):
        raise SweepError("a sweep file must be a mapping with 'run:'", pos.at(()))
    if "run" not in data:
        hint = " (this is a graph file: `cpgflow run` runs it)" if "blocks" in data else ""
        raise SweepError(
            "the sweep file has no 'run:', the kind of run (`cpgflow sweep --kinds` lists them)" + hint,
            pos.at((next(iter(data)),), key=True) if data else pos.at(()),
        )
    try:
        spec = SweepSpec.model_validate(data)
    except ValidationError as exc:
        raise validation_error(exc, pos, data, root="sweep", error=SweepError) from None
    return SweepFile(spec, pos, path, data)


def load(path: str | Path) -> SweepFile:
    """Read and check a sweep file's format (the kind and names are checked by ``plan``)."""
    p = Path(path)
    data, pos = load_yaml_file(p, what="sweep file")
    return from_data(data, pos, p)


def from_dict(data: dict[str, Any], name: str = "<sweep>") -> SweepFile:
    """A sweep given as a Python mapping (errors name ``name`` as the file)."""
    return from_data(data, Positions(name), None)


def json_schema() -> str:
    """The JSON Schema of the sweep file format."""
    schema = SweepSpec.model_json_schema()
    # the catch-all forms exist only for pydantic's error messages: no document matches them
    for name in ("NotAnAxis", "NotADraw"):
        schema["$defs"].pop(name, None)
    _drop_refs(schema, {"#/$defs/NotAnAxis", "#/$defs/NotADraw"})
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "cpgflow sweep file"
    return json.dumps(schema, indent=2)


def _drop_refs(node: Any, refs: set[str]) -> None:
    if isinstance(node, dict):
        for key in ("oneOf", "anyOf"):
            if key in node:
                node[key] = [n for n in node[key] if not (isinstance(n, dict) and n.get("$ref") in refs)]
        for v in node.values():
            _drop_refs(v, refs)
    elif isinstance(node, list):
        for v in node:
            _drop_refs(v, refs)
