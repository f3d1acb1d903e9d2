"""The loader under attack (hypothesis): random YAML documents, random bytes, and the shipped graph
files mutated line by line and byte by byte. Loading and validating either succeeds or raises a
:class:`CpgflowError` — never another exception, never a hang.

The suite runs a few hundred examples; ``benchmarks/fuzz_loader.py`` runs the same properties
with 10,000 each (``FUZZ_EXAMPLES``).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cpgflow.runtime import Graph
from cpgflow.runtime.errors import CpgflowError
from cpgflow.runtime.plugins import graph_dirs
from cpgflow.runtime.registry import registered

EXAMPLES = int(os.environ.get("FUZZ_EXAMPLES", "60"))
FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=3000,  # ms per example: a hang or a blow-up fails the property
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    derandomize=os.environ.get("FUZZ_RANDOM") is None,
)
SHIPPED = sorted(f for d in graph_dirs() for f in d.glob("*.yaml"))
TEXTS = {f.name: f.read_text(encoding="utf-8") for f in SHIPPED}
TYPES = sorted(registered())
# words a graph file is made of, so random documents reach past the schema check
WORDS = [
    "blocks", "type", "graph", "params", "inputs", "outputs", "probes", "rate", "dt", "extends",
    "remove", "name", "doc", "default", "shape", "dtype", "*", "y", "u", "x", "n", "k", "value",
    "a", "b", "in0", "in1", "float64", "int64", "bool", "cpg.yaml", "reflex.yaml",
]  # fmt: skip


def load_and_validate(text: str | bytes, name: str = "fuzz.yaml") -> None:
    """The property: success or a CpgflowError; anything else propagates and fails the test."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / name
        path.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8", "surrogatepass"))
        try:
            Graph.load(path).validate()
        except CpgflowError:
            pass
    if isinstance(text, str):
        try:
            Graph.from_yaml(text, name, base=Path(tempfile.gettempdir())).validate()
        except CpgflowError:
            pass


scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**6), 10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(WORDS + TYPES),
    st.text(max_size=12),
)
documents = st.recursive(
    scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=5),
        st.dictionaries(st.sampled_from(WORDS) | st.text(max_size=6), inner, max_size=5),
    ),
    max_leaves=40,
)
refs = st.builds(
    lambda a, b: f"{a}.{b}",
    st.sampled_from(["a", "b", "c", "inputs", "a.b"]),
    st.sampled_from(["y", "u", "x", "in0", "in1", "FC1", "out"]),
)
block_entries = st.fixed_dictionaries(
    {"type": st.sampled_from(TYPES)},
    optional={
        "params": st.dictionaries(
            st.sampled_from(["n", "k", "value", "a", "w", "shape", "lam"]), scalars, max_size=3
        ),
        "inputs": st.dictionaries(
            st.sampled_from(["u", "x", "in0", "in1", "*"]), refs | st.sampled_from(["a", "b"])
        ),
        "rate": st.integers(-2, 5) | st.booleans(),
    },
)
graphs = st.fixed_dictionaries(
    {"blocks": st.dictionaries(st.sampled_from(["a", "b", "c"]), block_entries, min_size=1, max_size=3)},
    optional={
        "probes": st.lists(refs, max_size=3),
        "outputs": st.dictionaries(st.sampled_from(["o", "p"]), refs, max_size=2),
        "dt": scalars,
        "inputs": st.dictionaries(
            st.sampled_from(["x", "y"]),
            st.none()
            | st.fixed_dictionaries(
                {}, optional={"default": scalars, "shape": st.lists(scalars, max_size=2)}
            ),
            max_size=2,
        ),
    },
)


@FUZZ
@given(documents)
def test_a_random_yaml_document_loads_or_is_a_cpgflow_error(doc):
    load_and_validate(yaml.safe_dump(doc))


@FUZZ
@given(graphs)
def test_a_random_graph_of_real_block_types_loads_or_is_a_cpgflow_error(doc):
    load_and_validate(yaml.safe_dump(doc))


@FUZZ
@given(st.binary(max_size=300))
def test_random_bytes_load_or_are_a_cpgflow_error(data):
    load_and_validate(data)


@FUZZ
@given(st.text(alphabet=st.sampled_from(list("{}[]:,-&*!|>'\"#<? \n\tab1.")), max_size=80))
def test_random_yaml_punctuation_loads_or_is_a_cpgflow_error(text):
    load_and_validate(text)


def _mutate(text: str, data: st.DataObject) -> str:
    lines = text.splitlines(keepends=True) or [""]
    for _ in range(data.draw(st.integers(1, 3), label="mutations")):
        i = data.draw(st.integers(0, len(lines) - 1), label="line")
        j = data.draw(st.integers(0, len(lines) - 1), label="other line")
        how = data.draw(st.sampled_from(["delete", "duplicate", "swap", "indent", "dedent", "flip", "cut"]))
        if how == "delete" and len(lines) > 1:
            del lines[i]
        elif how == "duplicate":
            lines.insert(j, lines[i])
        elif how == "swap":
            lines[i], lines[j] = lines[j], lines[i]
        elif how == "indent":
            lines[i] = "  " + lines[i]
        elif how == "dedent":
            lines[i] = lines[i][2:] if lines[i].startswith("  ") else lines[i].lstrip()
        elif how == "flip" and lines[i]:
            k = data.draw(st.integers(0, len(lines[i]) - 1), label="column")
            c = data.draw(st.sampled_from(list(":{}[],-#&*. 0x\t'\"")), label="char")
            lines[i] = lines[i][:k] + c + lines[i][k + 1 :]
        elif how == "cut" and lines[i]:
            lines[i] = lines[i][: data.draw(st.integers(0, len(lines[i]) - 1), label="cut at")] + "\n"
    return "".join(lines)


@FUZZ
@given(st.sampled_from(sorted(TEXTS)), st.data())
def test_a_mutated_shipped_graph_loads_or_is_a_cpgflow_error(name, data):
    load_and_validate(_mutate(TEXTS[name], data), name)


@settings(FUZZ, max_examples=max(EXAMPLES // 2, 10))
@given(st.sampled_from(sorted(TEXTS)), st.data())
def test_a_shipped_graph_with_flipped_bytes_loads_or_is_a_cpgflow_error(name, data):
    raw = bytearray(TEXTS[name].encode())
    for _ in range(data.draw(st.integers(1, 4), label="flips")):
        i = data.draw(st.integers(0, len(raw) - 1), label="byte")
        raw[i] = data.draw(st.integers(0, 255), label="value")
    load_and_validate(bytes(raw), name)
