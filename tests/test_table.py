"""Table 2's non-dimensional numbers follow from the inputs with the documented scales."""

import pytest

from sphstudy.cases import table


def rounded_like(value, printed):
    """Rounds `value` to as many decimals as the paper printed."""
    text = repr(float(printed))
    decimals = len(text.split(".")[1]) if "." in text and not text.endswith(".0") else 0
    return round(value, decimals)


@pytest.mark.parametrize("name", [n for n, c in table.CASES.items() if c.liquid != "L2"])
def test_l1_and_gas_cases_reproduce_table_2(name):
    c = table.case(name)
    d = table.dimensionless(c)
    assert rounded_like(d["Re_g"] / 1000, c.printed["Re_g_k"]) == c.printed["Re_g_k"]
    if c.liquid:
        assert round(d["We"]) == c.printed["We"]
        assert rounded_like(d["M"], c.printed["M"]) == c.printed["M"]
        assert d["GLR"] == pytest.approx(c.printed["GLR"])


@pytest.mark.parametrize("name", ["AL2M4", "AL2M5", "AL2M6"])
def test_l2_cases_within_half_a_percent(name):
    c = table.case(name)
    d = table.dimensionless(c)
    assert d["We"] == pytest.approx(c.printed["We"], rel=5e-3)
    assert d["M"] == pytest.approx(c.printed["M"], rel=5e-3)


def test_table_1_gas_values_miss_the_rounding():
    # With Table 1's own rho_g = 1.2 and mu_g = 1.73e-5 Re_g of PL6 is 18.2k, not the printed 18.3k:
    # the reason the module documents the values it uses.
    d = table.dimensionless(table.case("PL6"), rho_g=1.2, mu_g=1.73e-5)
    assert round(d["Re_g"] / 1000, 1) == 18.2


def test_thirteen_cases_with_modes_for_the_liquid_ones():
    assert len(table.CASES) == 13
    for c in table.CASES.values():
        assert (c.mode_experiment is None) == (c.liquid is None)


def test_unknown_case():
    with pytest.raises(ValueError, match="unknown case 'PL5'"):
        table.case("PL5")
