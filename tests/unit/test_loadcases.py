"""The twelve load cases and the harmonised setup (thesis 4.1.4, table 7 columns)."""

import pytest

from pedcert.loadcase.cases import all_cases, load_setup, select_cases


def test_twelve_cases_in_table7_order():
    names = [c.name for c in all_cases()]
    assert names == [f"{v}{s}" for v in ("FCR", "MPV", "RDS", "SUV") for s in (30, 40, 50)]


def test_speed_conversion():
    """40 km/h = 11.111 m/s = 11.111 mm/ms."""
    (case,) = select_cases("fcr40")
    assert case.speed == pytest.approx(40 / 3.6)


def test_setup_values_from_thesis_4_1_4():
    s = load_setup()
    c = s["contact_pedestrian_vehicle"]
    assert (c["soft"], c["fs"], c["fd"], c["vdc_percent"]) == (2, 0.3, 0.3, 20.0)
    assert s["ground"]["friction"] == 0.3
    assert s["output"]["dt_ms"] == 0.1


def test_unknown_case_is_named():
    with pytest.raises(ValueError, match="unknown load case 'XYZ40'"):
        select_cases("FCR40,XYZ40")
