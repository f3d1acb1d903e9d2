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


@pytest.mark.parametrize(
    "text, expected",
    [
        ("a: {[1]: 2}\n", "f.yaml:1:5: a mapping key must be a name or a number, not a mapping or a list"),
        ("a:\n  ~: 1\n", "f.yaml:2:3: a mapping key is empty (null): give it a name"),
        ("a: {yes: 1}\n", "f.yaml:1:5: key 'yes' reads as the boolean True in YAML; quote it ('yes')"),
        (
            "a: {2020-01-01: 1}\n",
            "f.yaml:1:5: a mapping key must be a name or a number, got the date '2020-01-01' (quote it)",
        ),
        ("a: 1\nb: 2\na: 3\n", "f.yaml:3:1: duplicate key 'a' (first defined at line 1)"),
        ("a: 2020-13-01\n", "f.yaml:1:4: cannot read the value '2020-13-01': month must be in 1..12"),
        (
            "a: " + "9" * 5000 + "\n",
            "f.yaml:1:4: cannot read the value '" + "9" * 37 + "...': a number of 5,000 digits is too long",
        ),
        (
            "x: &a {k: 1}\ny: {<<: [*a, 3]}\n",
            "f.yaml:2:14: a merge key '<<' takes a mapping or a list of mappings (such as *name)",
        ),
        (
            "x: &a {k: 1}\ny: {<<: 3}\n",
            "f.yaml:2:9: a merge key '<<' takes a mapping or a list of mappings (such as *name)",
        ),
        (
            "a:\n\tb: 1\n",
            "f.yaml:2:1: invalid YAML: found character '\\t' that cannot start any token"
            " (a tab: YAML indents with spaces)",
        ),
        ("a: {b: 1\n", "f.yaml:2:1: invalid YAML: expected ',' or '}', but got '<stream end>'"),
        ("a: b: c\n", "f.yaml:1:5: invalid YAML: mapping values are not allowed here"),
        (
            'a: "\\uZZZZ"\n',
            "f.yaml:1:7: invalid YAML: expected escape sequence of 4 hexadecimal numbers, but found 'Z'",
        ),
    ],
)
def test_a_document_that_is_no_graph_data_is_a_located_error(text, expected):
    assert message(text) == expected


@pytest.mark.parametrize(
    "text, data",
    [
        ("a: &k x\n*k : 1\n", {"a": "x", "x": 1}),  # an aliased key
        ("a: {true: 1, 2: 2, 1.5: 3, b: 4}\n", {"a": {True: 1, 2: 2, 1.5: 3, "b": 4}}),
        ("a: [1,\n\t2]\n", {"a": [1, 2]}),  # a tab inside flow brackets is whitespace
        ("a: !!set {x}\nb: !!omap [x: 1]\n", {"a": {"x": None}, "b": [{"x": 1}]}),
        ("\ufeffa: 1\n", {"a": 1}),
        ("- a\n- b\n", ["a", "b"]),
        ("# only a comment\n", None),
        ("", None),
    ],
)
def test_what_loads(text, data):
    assert load_yaml(text, "f.yaml")[0] == data
