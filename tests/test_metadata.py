"""The published dependency metadata: floors without caps, and the floors CI run installs exactly them."""
import re
from importlib.metadata import metadata, requires

from packaging.version import Version  # matplotlib's dependency

from conftest import ROOT

#: The Python versions CI tests (.ci/run: the floors on 3.10, the pinned versions on 3.11; numpy 1.24,
#: scipy 1.10, matplotlib 3.7 have no 3.12 wheels).
TESTED_PYTHONS = {"3.10", "3.11"}


def _canonical(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def core_bounds() -> dict:
    """Each core dependency's ``>=`` bound, from the installed package's metadata."""
    bounds = {}
    for req in requires("slingstab"):
        if "extra ==" in req:
            continue
        name, spec = re.fullmatch(r"([A-Za-z0-9_.-]+)\s*(.*)", req).groups()
        assert re.fullmatch(r">=\s*[0-9][\w.]*", spec), f"{req}: a floor only, no cap or pin"
        bounds[_canonical(name)] = spec.lstrip(">= ")
    return bounds


def floor_pins() -> list:
    """(name, version) of every pin of ci/constraints-floor.txt, in order."""
    lines = (ROOT / "ci" / "constraints-floor.txt").read_text().splitlines()
    pins = [ln.split("#")[0].strip() for ln in lines]
    return [(_canonical(p.split("==")[0]), p.split("==")[1]) for p in pins if p]


def test_dependencies_have_floors_and_no_upper_caps():
    bounds = core_bounds()
    assert {"numpy", "scipy", "matplotlib", "typer", "pydantic", "pyyaml", "pint"} <= set(bounds)
    for req in requires("slingstab"):
        assert "<" not in req.split(";")[0], req


def test_floors_file_equals_the_declared_bounds():
    bounds = core_bounds()
    pins = dict(floor_pins())
    assert len(pins) == len(floor_pins()), "a package pinned twice"
    assert set(bounds) <= set(pins)
    assert {name: Version(pins[name]) for name in bounds} == {name: Version(v) for name, v in bounds.items()}


def test_floors_pin_the_transitive_dependencies_that_decide_behaviour():
    pins = dict(floor_pins())
    assert {"click", "pyparsing", "pillow", "rich", "contourpy"} <= set(pins)


def test_classifiers_list_the_tested_pythons_only():
    meta = metadata("slingstab")
    listed = {c.rsplit(" :: ", 1)[1] for c in meta.get_all("Classifier")
              if re.fullmatch(r"Programming Language :: Python :: 3\.\d+", c)}
    assert listed == TESTED_PYTHONS
    assert meta["Requires-Python"] == ">=3.10"
    assert not any("Production/Stable" in c for c in meta.get_all("Classifier"))
