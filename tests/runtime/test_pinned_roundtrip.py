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


# a variant with its own name, block and probe; its base gives dt, an input, an output, block a and probe a.y
V = (
    "extends: base.yaml  # the base\nname: v\nblocks:\n  b: {type: Gain, params: {k: 2.0}}  # mine\n"
    "probes: [b.y]\n"
)
VM = {
    "name": "v",
    "dt": 0.01,
    "inputs": {"u": None},
    "outputs": {"y": "a.y"},
    "blocks": {"a": {"type": "Constant"}, "b": {"type": "Gain", "params": {"k": 2.0}}},
    "probes": ["a.y", "b.y"],
}
HEAD = "extends: base.yaml  # the base\nname: v\n"
B = "  b: {type: Gain, params: {k: 2.0}}  # mine\n"


def v_edit(edit: Callable[[dict[str, Any]], None], extends: str | None = None) -> str:
    origin = Origin(V, VM, extends="base.yaml", base_blocks=frozenset({"a"}), base_probes=("a.y",))
    new = copy.deepcopy(VM)
    edit(new)
    return edited_text(origin, new, extends)


def put(*path: str, value: Any) -> Callable[[dict[str, Any]], None]:
    def edit(d: dict[str, Any]) -> None:
        for key in path[:-1]:
            d = d[key]
        d[path[-1]] = value

    return edit


@pytest.mark.parametrize(
    "edit, expected",
    [
        (put("dt", value=0.02), HEAD + "dt: 0.02\nblocks:\n" + B + "probes: [b.y]\n"),
        (
            put("name", value="w"),
            "extends: base.yaml  # the base\nname: w\nblocks:\n" + B + "probes: [b.y]\n",
        ),
        (put("outputs", "z", value="b.y"), HEAD + "outputs:\n  z: b.y\nblocks:\n" + B + "probes: [b.y]\n"),
        (lambda d: d["blocks"].pop("a"), HEAD + "remove: [a]\nblocks:\n" + B + "probes: [b.y]\n"),
        (lambda d: d["blocks"].pop("b"), HEAD + "blocks: {}\nprobes: [b.y]\n"),
        (
            put("blocks", "b", "params", "k", value=3.0),
            HEAD + "blocks:\n  b: {type: Gain, params: {k: 3.0}}  # mine\nprobes: [b.y]\n",
        ),
        (
            put("blocks", "a", "params", value={"value": 1.0}),
            HEAD + "blocks:\n  a: {type: Constant, params: {value: 1.0}}\n" + B + "probes: [b.y]\n",
        ),
        (put("probes", value=["a.y"]), HEAD + "blocks:\n" + B),
        (put("probes", value=["a.y", "b.y", "a.y"]), HEAD + "blocks:\n" + B + "probes: [b.y, a.y]\n"),
        (put("probes", value=["a.y", "b.x"]), HEAD + "blocks:\n" + B + "probes: [b.x]\n"),
    ],
)
def test_an_edit_of_a_variant_is_written_into_the_variant(edit, expected):
    assert v_edit(edit) == expected


def test_a_moved_variant_names_its_base_anew_and_an_unmoved_one_is_unchanged():
    assert v_edit(lambda d: None, "../base.yaml") == V.replace("base.yaml  #", "../base.yaml #")
    assert v_edit(lambda d: None, "base.yaml") == V


@pytest.mark.parametrize(
    "edit, expected",
    [
        (lambda d: d.pop("name"), "a variant cannot remove the 'name' of its base"),
        (lambda d: d["inputs"].pop("u"), "a variant cannot remove input 'u' of its base"),
        (lambda d: d["outputs"].pop("y"), "a variant cannot remove output 'y' of its base"),
        (put("probes", value=["b.y", "a.y"]), "a variant cannot remove or reorder the probes of its base"),
    ],
)
def test_what_a_variant_cannot_say_is_refused(edit, expected):
    with pytest.raises(CannotKeepComments) as err:
        v_edit(edit)
    assert str(err.value) == expected


# ----- values as cpgflow's loader reads them back ---------------------------------------------------
@pytest.mark.parametrize(
    "value, written",
    [
        (float("nan"), ".nan"),
        (float("inf"), ".inf"),
        (float("-inf"), "-.inf"),
        (1e-300, "1.0e-300"),  # YAML 1.1 reads 1e-300 as a string
        (1e20, "1.0e+20"),
        (0.1, "0.1"),
        (1.0, "1.0"),  # not 1: the type changed
        (True, "true"),
        ("on", '"on"'),  # YAML 1.1 booleans, numbers and times are quoted
        ("1_000", '"1_000"'),
        ("12:30", '"12:30"'),
        ("null", '"null"'),
        ("", '""'),
        ("hello", "hello"),
        ([1, 2], "[1, 2]"),
        ({"p": 1}, "{p: 1}"),
    ],
)
def test_a_new_value_is_written_so_that_it_reads_back_the_same(value, written):
    text = "a: 1  # one\nb: x\n"
    out = edited(text, lambda d: d.__setitem__("a", value))
    assert out == f"a: {written} # one\nb: x\n"
    back = yaml.safe_load(out)["a"]
    assert type(back) is type(value) and (back == value or value != value)


def test_a_multiline_string_is_a_literal_block():
    out = edited("a: 1\nb: x\n", lambda d: d.__setitem__("a", "l1\nl2"))
    assert out == "a: |-\n  l1\n  l2\nb: x\n"


@pytest.mark.parametrize("value, written", [([1.0, 2], "[1.0, 2]"), ([True, 2], "[true, 2]")])
def test_an_item_that_only_changes_its_type_is_written(value, written):
    assert edited("l: [1, 2]\n", lambda d: d.__setitem__("l", value)) == f"l: {written}\n"


# ----- lines ruamel lays out differently, next to an edit -------------------------------------------
WRAPPED = "k: {a: 1,\n  b: 2}\nz: 0\n"


def test_a_key_added_after_or_before_a_wrapped_mapping_leaves_its_lines_as_they_were():
    assert edited(WRAPPED, lambda d: d.update({"k": d.pop("k"), "w": 1, "z": d.pop("z")})) == (
        "k: {a: 1,\n  b: 2}\nw: 1\nz: 0\n"
    )
    assert edited(WRAPPED, lambda d: d.update({"w": 1, "k": d.pop("k"), "z": d.pop("z")})) == (
        "w: 1\nk: {a: 1,\n  b: 2}\nz: 0\n"
    )


@pytest.mark.parametrize(
    "text, edit, expected",
    [
        (  # a shorter first line keeps its comment at the same column
            "k: {a: 1,      # one\n  b: 2}  # two\n",
            lambda d: d["k"].__setitem__("a", 7),
            "k: {a: 7,      # one\n  b: 2}  # two\n",
        ),
        (  # more lines than the file had: the new ones without comments
            "k: {a: 1,      # one\n  b: 2}  # two\n",
            lambda d: d["k"].update(c=333333, d=4444444, e=5),
            "k: {a: 1,      # one\n  b: 2,  # two\n  c: 333333,\n  d: 4444444,\n  e: 5}\n",
        ),
        (  # a line longer than its comment's column: one space before the comment
            "k: {alpha: 1, beta: 2,\n  c: 3}  # x\n",
            lambda d: d["k"].__setitem__("alpha", 100000),
            "k: {alpha: 100000,\n  beta: 2, c: 3} # x\n",
        ),
        (  # no comma within the width: the first one; none at all: the rest whole
            "k: {a: 1,\n  b: 2}\n",
            lambda d: d["k"].update(a=123456789, b=123456789),
            "k: {a: 123456789,\n  b: 123456789}\n",
        ),
        (  # commas inside quotes are no place to break
            "k: {a: 'long, long, string', b: 2,\n  c: 3}\n",
            lambda d: d["k"].__setitem__("c", 4),
            "k: {a: 'long, long, string', b: 2,\n  c: 4}\n",
        ),
        ("k: [1, 2,  # a\n  3]  # b\n", lambda d: d["k"].append(4), "k: [1, 2,  # a\n  3, 4] # b\n"),
    ],
)
def test_an_edited_flow_collection_is_wrapped_as_the_file_wrapped_it(text, edit, expected):
    assert edited(text, edit) == expected


# ----- line ends and byte-order mark ---------------------------------------------------------------
@pytest.mark.parametrize(
    "text, key, expected",
    [
        ("a: 1  # x\r\nb: 2  # y\r\n", "b", "a: 1  # x\r\nb: 3  # y\r\n"),
        ("a: 1  # x\r\nb: 2\r\n", "a", "a: 3  # x\r\nb: 2\r\n"),
        ("\ufeffa: 1\nb: 2\n", "a", "\ufeffa: 3\nb: 2\n"),
        ("a: 1\nb: 2", "b", "a: 1\nb: 3\n"),
    ],
)
def test_crlf_line_ends_and_a_byte_order_mark_are_kept(text, key, expected):
    assert edited(text, lambda d: d.__setitem__(key, 3)) == expected


@pytest.mark.parametrize(
    "text, key, expected",
    [
        ("a: 1\nb: [1,\n  2]  # c\n", "a", "a: 3\nb: [1,\n  2]  # c\n"),
        ("b: [1,\n  2]\na: 1\n", "a", "b: [1,\n  2]\na: 3\n"),
        ("a: 1\r\nb: [1,\r\n  2]  # c\r\n", "a", "a: 3\r\nb: [1,\r\n  2]  # c\r\n"),
    ],
)
def test_an_edit_next_to_a_wrapped_collection_leaves_it_as_the_file_wrapped_it(text, key, expected):
    assert edited(text, lambda d: d.__setitem__(key, 3)) == expected
