"""`cpgflow schema` is a JSON Schema an editor can use: a valid 2020-12 schema that every shipped
and test graph file satisfies, and that refuses what the loader refuses by shape (an unknown
top-level key, a type that is no name, a list where a mapping belongs)."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest

from cpgflow.runtime.fileformat import json_schema
from cpgflow.runtime.yamlio import load_yaml_file

ROOT = Path(__file__).parents[2]
GRAPH_FILES = sorted((ROOT / "graphs").glob("*.yaml")) + sorted((ROOT / "tests/graphs/valid").glob("*.yaml"))


@pytest.fixture(scope="module")
def validator():
    schema = json.loads(json_schema())
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def test_the_schema_names_its_dialect_and_its_identity():
    schema = json.loads(json_schema())
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert schema["$id"].startswith("https://") and schema["$id"].endswith("/graph.json")


@pytest.mark.parametrize("path", GRAPH_FILES, ids=[p.name for p in GRAPH_FILES])
def test_every_graph_file_satisfies_the_schema(path, validator):
    data, _ = load_yaml_file(path)
    errors = [f"{list(e.absolute_path)}: {e.message}" for e in validator.iter_errors(data)]
    assert not errors, errors


@pytest.mark.parametrize(
    "doc",
    [
        {"blocks": {"a": {"type": "Constant"}}, "wires": []},  # no such top-level key
        {"blocks": {"a": {"type": 3}}},  # a type is a name
        {"blocks": [{"type": "Constant"}]},  # blocks is a mapping of names
        {"blocks": {"a": {"type": "Constant", "rate": "fast"}}},  # a rate is a number
    ],
    ids=["unknown-key", "type-number", "blocks-list", "rate-string"],
)
def test_the_schema_refuses_a_misshapen_graph(doc, validator):
    assert list(validator.iter_errors(doc))
