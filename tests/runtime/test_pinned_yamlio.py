"""yamlio: where an aliased value is located, and which syntax errors get PyYAML's clearer message
(small texts of at most 16 levels of flow brackets) and which keep libyaml's."""

from __future__ import annotations

import pytest

from cpgflow.runtime.errors import GraphError
from cpgflow.runtime.yamlio import load_yaml

BAD = "1 : 2 }"  # a '}' where a ']' is expected


def message(text: str) -> str:
    with pytest.raises(GraphError) as err:
        load_yaml(text, "f.yaml")
    return str(err.value)


def test_an_aliased_value_is_located_at_its_alias_and_its_insides_at_the_anchor():
    data, pos = load_yaml("a: &x {k: 1}\nb: *x\nc: [*x]\n", "f.yaml")
    assert data == {"a": {"k": 1}, "b": {"k": 1}, "c": [{"k": 1}]}
    assert (pos.values[("b",)], pos.values[("c", 0)]) == ((2, 4), (3, 5))
    assert (pos.values[("b", "k")], pos.keys[("b", "k")]) == ((1, 11), (1, 8))
    assert str(pos.at(("c", 0, "k"))) == "f.yaml:1:11"


@pytest.mark.parametrize(
    "levels, expected",
    [
        (15, "f.yaml:1:25: invalid YAML: expected ',' or ']', but got '}'"),
        (16, "f.yaml:1:26: invalid YAML: expected ',' or ']', but got '}'"),
        (17, "f.yaml:1:27: invalid YAML: did not find expected ',' or ']'"),
    ],
)
def test_up_to_16_levels_of_flow_brackets_the_syntax_error_is_pyyamls(levels, expected):
    assert message("a: " + "[" * levels + BAD + "]" * levels + "\n") == expected


def test_closed_brackets_do_not_count_to_the_depth():
    flat = "a: [" + ", ".join(["[]"] * 20) + "]\n"
    assert (
        message(flat + "b: [" + BAD + "]\n") == "f.yaml:2:11: invalid YAML: expected ',' or ']', but got '}'"
    )


def test_closing_brackets_before_any_open_one_do_not_lower_the_depth():
    text = "# ]]]]\na: " + "[" * 17 + BAD + "]" * 17 + "\n"
    assert message(text) == "f.yaml:2:27: invalid YAML: did not find expected ',' or ']'"


def test_brackets_inside_quotes_count_too():
    text = 'a: "' + "[" * 17 + '"\nb: [' + BAD + "]\n"
    assert message(text) == "f.yaml:2:11: invalid YAML: did not find expected ',' or ']'"
