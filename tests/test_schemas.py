"""The --json documents (dataclasses, serialized by slingstab.schemas.dump) are what pydantic would write."""
import dataclasses
import inspect
import json

import pytest

from slingstab import schemas

COMMANDS = [
    ("modes", ["modes", "--mass-ratio", "0.5", "--length", "5", "--drag-weight", "1", "--matrices"]),
    ("modes", ["modes", "--helicopter-mass", "620slug", "--load-mass", "46.6slug", "--speed", "100kt",
               "--tether", "200ft", "--load-drag-area", "64ft^2"]),
    ("modes", ["modes", "--ch54", "--tether", "200ft", "--thrust-lag", "inf"]),
    ("critical-length", ["critical-length", "--ch54"]),
    ("critical-length", ["critical-length", "--ch54", "--helicopter-drag-area", "50ft^2", "--tether", "4000ft"]),
    ("critical-length", ["critical-length", "--mass-ratio", "0.5", "--drag-weight", "1", "--length", "3"]),
    ("critical-length", ["critical-length", "--mass-ratio", "0.5", "--drag-weight", "1", "--thrust-lag", "1"]),
]


def pydantic_text(name, text):
    """The document read back and written by pydantic, as the pydantic models of slingstab < 1.1 wrote it."""
    adapter = schemas.adapter(name)
    doc = adapter.validate_json(text)  # extra keys refused, numbers coerced to the declared types
    return json.dumps(schemas._plain(adapter.dump_python(doc, mode="json")), indent=2, ensure_ascii=False)


@pytest.mark.parametrize("name,args", COMMANDS, ids=lambda a: " ".join(a) if isinstance(a, list) else a)
def test_json_documents_are_pydantic_serializations(run_cli, name, args):
    code, out, err = run_cli(*args, "--json")
    assert code == 0, err
    assert out.rstrip("\n") == pydantic_text(name, out)


def test_simulate_document_is_a_pydantic_serialization(run_cli, tmp_path):
    code, out, err = run_cli("simulate", "--ch54", "--tether", "200ft", "--perturb", "epsilon=0.01",
                             "--duration", "20", "-o", tmp_path, "--json")
    assert code == 0, err
    assert out.rstrip("\n") == pydantic_text("simulate", out)


def test_dump_writes_null_for_undefined_numbers_and_plain_numbers_for_numpy_scalars():
    np = pytest.importorskip("numpy")
    loss = schemas.LengthLoss(length=np.float64(np.inf), kind="static")
    fit = schemas.Departure(state="u", value=np.float64(np.nan), time=np.float64(2.5))
    verdict = schemas.SimulationVerdict(kind="grows", text="t", departure=fit, linear_model_stable=np.bool_(True),
                                        unstable=np.bool_(True))
    assert json.loads(schemas.dump(loss)) == {"length": None, "kind": "static"}
    assert json.loads(schemas.dump(verdict)) == {
        "kind": "grows", "text": "t", "departure": {"state": "u", "value": None, "time": 2.5},
        "linear_model_stable": True, "unstable": True}


def test_documents_start_with_the_version_fields_in_field_order():
    fields = [f.name for f in dataclasses.fields(schemas.ModesDocument)]
    assert fields[:3] == ["schema_version", "slingstab_version", "parameters"]
    assert list(json.loads(schemas.dump(schemas.LengthLoss(length=1.0, kind="static")))) == ["length", "kind"]


@pytest.mark.parametrize("name", sorted(schemas.DOCUMENTS))
def test_schema_describes_every_class_and_field_by_its_docstring_and_metadata(name):
    schema = schemas.json_schema(name)
    nodes = [(schemas.DOCUMENTS[name], schema)] + [(getattr(schemas, title), node)
                                                   for title, node in schema["$defs"].items()]
    for cls, node in nodes:
        assert node["additionalProperties"] is False
        assert set(node["required"]) == {f.name for f in dataclasses.fields(cls)}  # serialization: all present
        own = cls.__dict__["_schema_description"]
        assert node.get("description") == (None if own is None else inspect.cleandoc(own))
        for f in dataclasses.fields(cls):
            if "description" in f.metadata:
                assert node["properties"][f.name]["description"] == f.metadata["description"]
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"


def test_subsystem_modes_has_no_description_but_its_fields_do():
    defs = schemas.json_schema("modes")["$defs"]
    assert "description" not in defs["SubsystemModes"]
    assert defs["Complex"]["description"] == "A complex number; eigenvalues are always given this way."
    assert defs["SubsystemModes"]["properties"]["matrix"]["description"].startswith("the state matrix A")


def test_documents_compare_and_print_as_dataclasses_do():
    a, b = schemas.Complex(real=1.0, imag=2.0), schemas.Complex(real=1.0, imag=2.0)
    assert a == b and a != schemas.Complex(real=1.0, imag=-2.0) and a != (1.0, 2.0)
    assert repr(a) == "Complex(real=1.0, imag=2.0)"
    assert schemas.Complex.__hash__ is None  # mutable and compared by value: unhashable
    with pytest.raises(TypeError):
        schemas.Complex(real=1.0)  # every field without a default is required, by keyword
