"""md.section_polar against `morph polar`: the same numbers, and bad input raised."""

import csv
import subprocess

import numpy as np
import pytest

import morph_dynamics as md


def test_section_polar_is_morph_polars(morph, tmp_path):
    out = tmp_path / "polar.csv"
    subprocess.run([morph, "polar", "--naca", "2412", "--re", "1e6", "--alpha-from", "-2", "--alpha-to", "6",
                    "--out", str(out)], check=True)
    rows = list(csv.DictReader(open(out)))
    ours = md.section_polar("2412", re=1e6, alpha_deg=range(-2, 7))
    assert list(ours) == list(rows[0])
    for k, row in enumerate(rows):
        # The CSV prints six decimals.
        for name in ["cl", "cd", "cm"]:
            assert ours[name][k] == pytest.approx(float(row[name]), abs=6e-7)
        assert str(bool(ours["valid"][k])).lower() == row["valid"]
    assert np.all(ours["valid"]) and np.all(np.diff(ours["cl"]) > 0)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(naca="24x2"), "24x2"),
        (dict(naca="2412", re=float("nan")), "Reynolds"),
        (dict(naca="2412", alpha_deg=[float("inf")]), "angle"),
        (dict(afile="no/such/section.dat"), "section.dat"),
        (dict(), "naca"),
    ],
)
def test_bad_polar_input_raises(kwargs, message):
    with pytest.raises(md.MorphError, match=message):
        md.section_polar(**kwargs)
