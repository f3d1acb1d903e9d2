"""The block library's documented interface, pinned: every block type of ``cpgflow.blocks`` as
``cpgflow blocks --json`` describes it (ports with dtype, shape, unit, range and doc; states
with type, initial value and doc; direct feedthrough), with its default parameters or, where a
parameter is required, the example below. The reference is ``tests/reference/blocks.json``;
a change of a port, a state or a doc fails here until the reference is written again, on
purpose, with ``python tests/blocks/test_block_reference.py``, so the change shows in review.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from cpgflow.runtime.registry import registered

REFERENCE = Path(__file__).parents[1] / "reference" / "blocks.json"

#: parameters for the types that have required ones (the shipped graphs' kind of use)
EXAMPLES = {
    "Concat": {"sizes": [2, None, 3]},
    "CurrentError": {"I_d": 1.5},
    "LearningNeuron": {"sensors": ["IM", "GR"], "eligibility": 3},
    "Norm": {"size": 5, "indices": [1, 3]},
    "Pick": {"size": 4, "index": 2},
    "Replay": {"data": [[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]]},
}


def described() -> dict[str, dict]:
    """type -> its describe(), for every block type of cpgflow.blocks."""
    out = {}
    for name, cls in sorted(registered().items()):
        if cls.__module__.startswith("cpgflow.blocks."):
            out[name] = cls(**EXAMPLES.get(name, {})).describe()
    return out


def test_every_block_is_described_as_its_reference_says():
    want = json.loads(REFERENCE.read_text(encoding="utf-8"))
    got = json.loads(json.dumps(described()))  # tuples as lists, as the file has them
    assert sorted(got) == sorted(want), "block types added or removed: write the reference again"
    changed = [name for name in got if got[name] != want[name]]
    assert not changed, f"the documented interface of {changed} changed: write the reference again"


def test_the_reference_covers_every_port_state_and_doc():
    # a reference that lost its content would pass the comparison above after a rewrite
    ref = json.loads(REFERENCE.read_text(encoding="utf-8"))
    assert len(ref) >= 30
    for name, info in ref.items():
        assert info["doc"], name
        assert info["outputs"], name
        for port in info["inputs"] + info["outputs"]:
            assert port["doc"], f"{name}.{port['name']} has no doc"
        for state in info["states"]:
            assert {"name", "type", "initial"} <= set(state), f"{name} state {state}"


if __name__ == "__main__":
    REFERENCE.write_text(json.dumps(described(), indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    print(f"wrote {REFERENCE}", file=sys.stderr)
