"""The unit table of slingstab.units against pint: same values, same refusals, same messages."""
import math

import pytest

from slingstab import units
from slingstab.errors import InputError


def pint_si(value, unit_text, kind):
    """``value unit_text`` converted to SI by pint, through the same grammar (never the table)."""
    return units._pint_value(value, units._tokens(unit_text), kind, "--x", f"{value} {unit_text}")


@pytest.mark.parametrize("key", sorted(units.TABLE))
def test_every_table_entry_is_pint_conversion(key):
    factor, kind = units.TABLE[key]
    assert kind in units.KINDS
    assert units._key(units._tokens(key)) == key  # the key is what a user's text normalizes to
    # pint's own factor (to 1e-12: the table cannot drift from pint's definitions) ...
    assert factor == pytest.approx(pint_si(1.0, key, kind), rel=1e-12, abs=0)
    # ... and a value typed with it comes out as pint converts it
    for value in (3.7, 620.0, 1e-3, 123456.789):
        assert units.parse(f"{value} {key}", kind, "--x") == pytest.approx(pint_si(value, key, kind), rel=1e-12)


@pytest.mark.parametrize("key", sorted(units.TABLE))
def test_table_kind_is_pint_dimensionality(key):
    factor, kind = units.TABLE[key]
    ureg = units.registry()
    unit = units._Parser(units._tokens(key), ureg).unit()
    assert ureg.Quantity(1.0, unit).dimensionality == ureg.get_dimensionality(units.KINDS[kind][0])


@pytest.mark.parametrize("text,key", [("64ft^2", "ft^2"), ("64 ft**2", "ft^2"), ("64 ft²", "ft^2"),
                                      ("64 ft ^ 2", "ft^2"), ("1 slug/ft³", "slug/ft^3"), ("3 m in", "m*in"),
                                      ("3 kg m", "kg*m"), ("2 (ft)^2", "(ft)^2"), ("5 m/s/s", "m/s/s")])
def test_key_normalizes_spelling_not_meaning(text, key):
    assert units._key(units._tokens(units.split(text)[1])) == key


def test_a_product_by_space_is_not_read_as_one_name():
    # "m in" is metre times inch, an area: not "min" (minutes) from the table
    with pytest.raises(InputError, match="is not a time"):
        units.parse("3 m in", "time", "--thrust-lag")
    assert units.parse("3 m in", "area", "--x") == pytest.approx(3 * 0.0254, rel=1e-12)


@pytest.mark.parametrize("text,kind,fragment", [
    ("620ft", "mass", "--x: '620ft' is not a mass (it has dimension [length])"),
    ("64ft^3", "area", "--x: '64ft^3' is not an area (it has dimension [length] ** 3)"),
    ("2kg", "time", "--x: '2kg' is not a time (it has dimension [mass])"),
    ("620foo", "mass", "--x: cannot read '620foo' as a mass: unknown unit 'foo' (give a number and a unit, e.g. 620slug)"),
    ("620", "mass", "--x: '620' needs a unit of mass, e.g. 620slug"),
    ("64ft^5", "area", "--x: cannot read '64ft^5' as an area: an exponent must be an integer from -4 to 4"),
    ("100 kt/kt", "speed", "--x: '100 kt/kt' needs a unit of speed, e.g. 100kt"),
    ("2 foo", "time", "--x: cannot read '2 foo' as a time: unknown unit 'foo' (give a number and a unit, e.g. 2s)"),
    ("2", "time", "--x: '2' needs a unit of time, e.g. 2s"),
    ("2 m/m", "time", "--x: '2 m/m' needs a unit of time, e.g. 2s"),
])
def test_refusals_are_pints_one_line_messages(text, kind, fragment):
    with pytest.raises(InputError) as err:
        units.parse(text, kind, "--x")
    assert str(err.value).startswith(fragment)
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("text,kind", [("620 slugs", "mass"), ("100 knots", "speed"), ("200 feet", "length"),
                                       ("1 nautical_mile/hour", "speed"), ("3 yd", "length")])
def test_units_outside_the_table_still_go_through_pint(text, kind):
    value, unit_text = units.split(text)
    assert units._key(units._tokens(unit_text)) not in units.TABLE
    assert units.parse(text, kind, "--x") == pint_si(value, unit_text, kind)


def test_every_kind_has_an_example_of_its_own_kind():
    """The messages' examples ("e.g. 2s") exist for every kind and are quantities of that kind."""
    assert set(units.EXAMPLES) == set(units.KINDS)
    for kind, text in units.EXAMPLES.items():
        assert math.isfinite(units.parse(text, kind, "--x")) and units.parse(text, kind, "--x") > 0
