"""Table 1 of the paper, its priority and the selector's thresholds are written once, in
cpgflow.blocks.selector: the shipped graph files take the blocks' defaults instead of restating
them, and a reader of a recording classifies behaviour with the selector's own rule."""

from __future__ import annotations

import inspect
import itertools
from pathlib import Path

import numpy as np
import pytest
import yaml

import cpgflow.graphs
from cpgflow.blocks.selector import DEFAULT_PERIOD, PRIORITY, STIMULI, TABLE_1, PeriodSelector, period_for
from cpgflow.runtime import Graph, resolve

GRAPHS = Path(cpgflow.graphs.__file__).parent


@pytest.mark.parametrize("file", ["gait_selection.yaml", "orienting.yaml"])
def test_graph_files_set_no_parameter_to_its_default(file):
    """A value equal to the block's default would be a second copy of it, free to drift."""
    blocks = yaml.safe_load((GRAPHS / file).read_text(encoding="utf-8"))["blocks"]
    for name, entry in blocks.items():
        params = resolve(entry["type"]).Params
        default = params()
        for key, value in (entry.get("params") or {}).items():
            assert getattr(params.model_validate({key: value}), key) != getattr(default, key), (
                f"{file}: {name}.{key} = {value!r} restates {entry['type']}'s default"
            )


def test_the_selector_and_its_graph_take_every_stimulus_of_table_1_in_its_order():
    assert STIMULI == tuple(TABLE_1) and sorted(PRIORITY) == sorted(STIMULI)
    assert tuple(p.name for p in PeriodSelector.inputs) == STIMULI
    assert tuple(inspect.signature(PeriodSelector.update).parameters)[1:-1] == STIMULI
    assert tuple(Graph.load(GRAPHS / "gait_selection.yaml").inputs) == STIMULI


def test_the_shipped_selector_runs_with_the_default_priority():
    flat = Graph.load(GRAPHS / "gait_selection.yaml").validate()
    selector = flat.blocks["selector"].block
    assert tuple(selector.priority) == PRIORITY and selector.default_period == DEFAULT_PERIOD


def test_period_for_classifies_as_the_shipped_selector_chooses():
    """Every combination of active stimuli, one a tick, into gait_selection.yaml: p on the next
    tick is period_for's answer (the current period where that answer is None: upside-down)."""
    combos = [dict(zip(STIMULI, bits)) for bits in itertools.product((False, True), repeat=len(STIMULI))]
    g = Graph.load(GRAPHS / "gait_selection.yaml")
    g.probe("selector.p")
    rec = g.build().run(len(combos), inputs={s: np.array([float(c[s]) for c in combos]) for s in STIMULI})
    p = rec["selector.p"][:, 0]
    assert period_for({}) == DEFAULT_PERIOD
    for k, active in enumerate(combos[:-1]):
        expected = period_for(active)
        assert p[k + 1] == (p[k] if expected is None else expected), active
    with pytest.raises(ValueError, match="unknown stimuli"):
        period_for({"lava": True})
