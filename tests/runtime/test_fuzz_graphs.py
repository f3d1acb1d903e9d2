"""Structural mutations of the shipped graphs: whatever is wrong with a graph file after parsing,
checking it either succeeds or raises a :class:`CpgflowError`, never another exception.

Each example takes a shipped graph (and the tests' valid graphs) as data, applies one to three
mutations (delete a block, rewire an input to a random reference, set a parameter to a random value
of a random type, change a block's type to another registered type, add a rate, set an input's
default, add a probe or an output), writes it back as YAML and runs what ``cpgflow validate`` runs:
load, flatten, compile. The suite runs a few hundred examples; ``pytest -m fuzz`` (or
``benchmarks/fuzz_graphs.py``) runs 10,000.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cpgflow.runtime.compiler import compile_plan
from cpgflow.runtime.errors import CpgflowError
from cpgflow.runtime.graph import Graph
from cpgflow.runtime.registry import registered

ROOT = Path(__file__).parents[2]
SOURCES = sorted((ROOT / "graphs").glob("*.yaml")) + sorted(
    (ROOT / "tests" / "graphs" / "valid").glob("*.yaml")
)
DATA = {p: yaml.safe_load(p.read_text()) for p in SOURCES}
TYPES = sorted(registered())

# values of random types: bools, nan and infinities, huge ints, strings, lists, mappings, null
scalars = st.one_of(
    st.booleans(),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.sampled_from([0, 1, -1, 2, 5, 10**9, 2**63, 0.5, -0.0]),
    st.text(max_size=6),
    st.none(),
)
values = st.recursive(
    scalars,
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=4), inner, max_size=3),
    max_leaves=8,
)
names = st.text(alphabet="abcdefghijklmnopqrstuvwxyz_.0123456789*", min_size=1, max_size=12)


def _blocks(data: dict) -> dict:
    blocks = data.get("blocks")
    return blocks if isinstance(blocks, dict) else {}


def _refs(data: dict) -> list[str]:
    """References that might exist: every written source, plus 'inputs.X' of the graph."""
    refs = [
        r for b in _blocks(data).values() if isinstance(b, dict) for r in (b.get("inputs") or {}).values()
    ]
    refs += [f"inputs.{n}" for n in data.get("inputs") or {}]
    refs += [f"{n}.y" for n in _blocks(data)]
    return refs or ["inputs.x"]


def mutate(draw: Any, data: dict) -> str:
    """Apply one random mutation to ``data`` in place; return what it did (for the failure text)."""
    blocks = _blocks(data)
    kind = draw(
        st.sampled_from(
            ["delete", "rewire", "param", "type", "rate", "default", "probe", "output", "override"]
        )
    )
    if not blocks:
        kind = "default"
    name = draw(st.sampled_from(sorted(blocks))) if blocks else None
    entry = blocks.get(name) if name else None
    if not isinstance(entry, dict):
        entry = None
    if kind == "delete" and name:
        del blocks[name]
        return f"delete {name}"
    if kind == "rewire" and entry is not None:
        inputs = entry.setdefault("inputs", {})
        ports = sorted(inputs) or ["u", "x", "in0", "*"]
        port = draw(st.sampled_from(ports) | names)
        ref = draw(st.sampled_from(_refs(data)) | names | st.builds(lambda b, p: f"{b}.{p}", names, names))
        inputs[port] = ref
        return f"rewire {name}.{port} <- {ref!r}"
    if kind in ("param", "override") and entry is not None:
        params = entry.setdefault("params", {})
        if not isinstance(params, dict):
            entry["params"] = params = {}
        keys = sorted(params) + ["shape", "n", "k", "value", "size", "window", "tau", "force", "data"]
        key = draw(st.sampled_from(keys) | names)
        value = draw(values)
        params[key] = value
        return f"param {name}.{key} = {value!r}"
    if kind == "type" and entry is not None and "type" in entry:
        entry["type"] = draw(st.sampled_from(TYPES))
        return f"type {name} -> {entry['type']}"
    if kind == "rate" and entry is not None:
        entry["rate"] = draw(st.integers(min_value=1, max_value=7) | scalars)
        return f"rate {name} = {entry['rate']!r}"
    if kind == "probe":
        ref = draw(st.sampled_from(_refs(data)) | names)
        data.setdefault("probes", []).append(ref) if isinstance(data.get("probes", []), list) else None
        return f"probe {ref!r}"
    if kind == "output":
        ref = draw(st.sampled_from(_refs(data)) | names)
        if isinstance(data.get("outputs", {}), dict):
            data.setdefault("outputs", {})["fuzzed"] = ref
        return f"output {ref!r}"
    inputs = data.setdefault("inputs", {})
    if not isinstance(inputs, dict):
        return "nothing"
    iname = draw(st.sampled_from(sorted(inputs)) if inputs else st.just("fuzzed"))
    spec = inputs.get(iname) or {}
    spec["default"] = draw(values)
    if draw(st.booleans()):
        spec["dtype"] = draw(st.sampled_from(["float64", "int64", "bool"]))
    inputs[iname] = spec
    return f"input {iname} default {spec['default']!r}"


def check_mutated(source: Path, data: dict, done: list[str], tmp: Path) -> None:
    """Write ``data`` next to a copy of nothing else (subgraphs are found among the shipped
    graphs by name), then load, flatten and compile it."""
    path = tmp / source.name
    path.write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    try:
        flat = Graph.load(path).validate()
        compile_plan(flat)
    except CpgflowError as exc:
        assert str(exc), done  # a user error says something
    except Exception as exc:  # noqa: BLE001 - the property under test
        raise AssertionError(f"{source.name} after {done}: {type(exc).__name__}: {exc}") from exc


@st.composite
def mutated(draw: Any) -> tuple[Path, dict, list[str]]:
    source = draw(st.sampled_from(SOURCES))
    data = copy.deepcopy(DATA[source])
    done = [mutate(draw, data) for _ in range(draw(st.integers(min_value=1, max_value=3)))]
    return source, data, done


def _property(examples: int):
    @settings(
        max_examples=examples,
        deadline=None,
        suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
        database=None,
    )
    @given(case=mutated())
    def run(case, tmp_path):
        source, data, done = case
        check_mutated(source, data, done, tmp_path)

    return run


test_mutated_shipped_graphs_fail_only_with_cpgflow_errors = _property(300)
test_mutated_shipped_graphs_long_hunt = pytest.mark.fuzz(_property(10_000))


def test_the_fuzzer_reaches_the_checks(tmp_path):
    """The harness itself: a mutation it makes is caught as a located CpgflowError, not passed."""
    data = copy.deepcopy(DATA[ROOT / "tests" / "graphs" / "valid" / "loop.yaml"])
    name = sorted(_blocks(data))[0]
    _blocks(data)[name].setdefault("params", {})["bogus"] = float("nan")
    path = tmp_path / "loop.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    with pytest.raises(CpgflowError, match=f"block '{name}': .* has no parameter 'bogus'") as err:
        Graph.load(path).validate()
    assert str(err.value).startswith(f"{path}:")
