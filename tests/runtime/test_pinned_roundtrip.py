"""edited_text case by case: the saved text of an edit written out in full (what it keeps, what it
changes), for sequences, wrapped flow mappings, removed entries and variants."""

from __future__ import annotations

import copy
from collections.abc import Callable
from typing import Any

import pytest
import yaml

from cpgflow.runtime.roundtrip import CannotKeepComments, Origin, edited_text


def edited(text: str, edit: Callable[[dict[str, Any]], None]) -> str:
    data = yaml.safe_load(text)
    new = copy.deepcopy(data)
    edit(new)
    return edited_text(Origin(text, data), new)


# ----- sequences -----------------------------------------------------------------------------------
def test_an_item_of_a_block_sequence_is_edited_in_place_keeping_the_comments():
    text = "xs:\n- [1, 2]  # first\n- [3, 4]  # second\n"
    assert (
        edited(text, lambda d: d["xs"][1].__setitem__(1, 5)) == "xs:\n- [1, 2]  # first\n- [3, 5]  # second\n"
    )


def test_a_block_sequence_indented_under_its_key_keeps_its_indentation():
    text = "xs:\n  - {a: 1}  # first\n  - {a: 2}  # second\n"
    assert edited(text, lambda d: d["xs"][1].__setitem__("a", 5)) == (
        "xs:\n  - {a: 1}  # first\n  - {a: 5}  # second\n"
    )


def test_items_appended_to_a_flow_sequence_stay_on_its_line():
    text = "xs: [1, 2]  # n\ny: 1\n"
    assert edited(text, lambda d: d["xs"].append(3)) == "xs: [1, 2, 3] # n\ny: 1\n"


def test_a_shortened_sequence_is_rewritten():
    text = "xs: [1, 2]  # n\ny: 1\n"
    assert edited(text, lambda d: d.__setitem__("xs", [2])) == "xs: [2]     # n\ny: 1\n"


# ----- a flow mapping wrapped over lines -----------------------------------------------------------
def test_a_shorter_wrapped_mapping_keeps_every_comment_the_last_ones_on_its_last_line():
    text = "k: {a: 1, b: 2,  # one\n  c: 3, d: 4,  # two\n  e: 5, f: 6,  # three\n  g: 7}  # four\nz: 0\n"
    assert edited(text, lambda d: d["k"].pop("g")) == (
        "k: {a: 1, b: 2,  # one\n  c: 3, d: 4,  # two\n  e: 5, f: 6}  # three # four\nz: 0\n"
    )


def test_a_quoted_comma_or_hash_neither_breaks_nor_starts_a_comment():
    text = "k: {a: 'x, # y', b: 2,  # one\n  c: 3, d: 4,  # two\n  e: 5}  # three\n"
    assert edited(text, lambda d: d["k"].__setitem__("e", 6)) == (
        "k: {a: 'x, # y', b: 2,  # one\n  c: 3, d: 4, e: 6} # two # three\n"
    )


# ----- removing an entry ---------------------------------------------------------------------------
def test_a_removed_entry_leaves_the_full_line_comments_and_blank_lines_around_it():
    text = (
        "blocks:\n  a: {type: Gain}\n  # about b\n  b: {type: Gain}\n  # trailing note\n\n"
        "  c: {type: Gain}\nz: 1\n"
    )
    assert edited(text, lambda d: d["blocks"].pop("b")) == (
        "blocks:\n  a: {type: Gain}\n  # about b\n  # trailing note\n\n  c: {type: Gain}\nz: 1\n"
    )


# ----- variants ------------------------------------------------------------------------------------
VARIANT = "extends: base.yaml  # the base\nblocks:\n  b: {type: Gain}\n"
MERGED = {"name": "base", "blocks": {"a": {"type": "Constant"}, "b": {"type": "Gain"}}, "probes": ["a.y"]}


def variant_edit(edit: Callable[[dict[str, Any]], None]) -> str:
    origin = Origin(VARIANT, MERGED, extends="base.yaml", base_blocks=frozenset({"a"}), base_probes=("a.y",))
    new = copy.deepcopy(MERGED)
    edit(new)
    return edited_text(origin, new)


def test_a_block_added_to_a_variant_takes_the_style_of_its_blocks_and_a_probe_its_own_section():
    def edit(d):
        d["blocks"]["c"] = {"type": "Gain", "params": {"k": 2.0}}
        d["probes"].append("c.y")

    assert variant_edit(edit) == (
        "extends: base.yaml  # the base\nblocks:\n  b: {type: Gain}\n  c: {type: Gain, params: {k: 2.0}}\n"
        "probes: [c.y]\n"
    )


def test_a_variant_cannot_drop_the_probes_of_its_base():
    with pytest.raises(CannotKeepComments) as err:
        variant_edit(lambda d: d.__setitem__("probes", []))
    assert str(err.value) == "a variant cannot remove or reorder the probes of its base"
