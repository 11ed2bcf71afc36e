"""The client's types against openapi.yaml: every field of each answer schema is a field
of its type, and the type declares no field the schema does not have."""

from pathlib import Path

import pytest
import yaml

import graspd

SPEC = yaml.safe_load((Path(__file__).resolve().parents[3] / "openapi.yaml").read_text())
SCHEMAS = SPEC["components"]["schemas"]

PAIRS = [
    (graspd.SearchResult, "SearchResponse"),
    (graspd.Grasp, "Grasp"),
    (graspd.Pose, "Pose"),
    (graspd.Contacts, "GraspContact"),
    (graspd.EvaluateResult, "EvaluateResponse"),
    (graspd.PoseCheckResult, "PoseEvaluateResponse"),
    (graspd.Job, "Job"),
    (graspd.ProblemError, "Problem"),
]


def properties(name):
    schema = SCHEMAS[name]
    props = dict(schema.get("properties", {}))
    for part in schema.get("allOf", []):
        ref = part.get("$ref")
        props.update(SCHEMAS[ref.rsplit("/", 1)[1]].get("properties", {}) if ref else part.get("properties", {}))
    return set(props)


@pytest.mark.parametrize("cls,schema", PAIRS, ids=[p[1] for p in PAIRS])
def test_the_type_has_exactly_the_schemas_fields(cls, schema):
    want = properties(schema)
    have = set(cls.FIELDS)
    assert have - want == set(), f"{cls.__name__} invents {sorted(have - want)}"
    assert want - have == set(), f"{cls.__name__} lacks {sorted(want - have)}"
