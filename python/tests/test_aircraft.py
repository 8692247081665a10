"""Aircraft files from Python: attributes, the database, trims equal to `morph study`'s, linear
models, modes, flights, and errors that raise rather than abort."""

import csv
import json
import math
import pathlib
import subprocess

import numpy as np
import pytest

import morph_dynamics as md
from conftest import data

GLIDER = data("examples/data/aircraft/swept_glider.json")


@pytest.fixture(scope="module")
def glider():
    aircraft = md.Aircraft.from_file(GLIDER)
    aircraft.database(progress=False)
    return aircraft


def test_attributes_are_the_files(glider):
    file = json.load(open(GLIDER))
    assert glider.name == file["name"]
    assert glider.parameter_names == [p["name"] for p in file["parameters"]]
    assert [s["name"] for s in glider.surfaces] == [s["name"] for s in file["surfaces"]]
    assert [m["name"] for m in glider.masses] == [m["name"] for m in file["mass"]]
    assert md.Aircraft.from_json(glider.to_json()).to_json() == glider.to_json()


def test_database_is_shaped_by_the_grid(glider):
    seen = []
    db = glider.database(progress=lambda done, total: seen.append((done, total)))
    shape = tuple(len(v) for v in db.axes.values())
    assert list(db.axes) == glider.parameter_names
    assert all(v.shape == shape for v in db.coefficients.values())
    assert sorted(seen)[-1] == (math.prod(shape), math.prod(shape))
    # The lift slope lies between zero and the thin-airfoil 2π everywhere on the grid.
    assert np.all((db["CL_alpha"] > 0) & (db["CL_alpha"] < 2 * math.pi))


def test_trim_is_morph_studys(glider, morph, tmp_path):
    subprocess.run([morph, "study", "--aircraft", GLIDER, "--out", str(tmp_path)], check=True, capture_output=True)
    rows = {r["shape"]: r for r in csv.DictReader(open(tmp_path / "trims.csv"))}
    for label in ["default", "corner0", "corner7"]:
        row = rows[label]
        shape = {name: float(row[name]) for name in glider.parameter_names}
        trim = glider.trim(morph=shape)
        controls = dict(trim.controls)
        # trims.csv prints four decimals.
        assert math.degrees(trim.alpha) == pytest.approx(float(row["alpha_deg"]), abs=6e-5)
        assert math.degrees(controls["elevator"]) == pytest.approx(float(row["elevator_deg"]), abs=6e-5)
        assert controls["throttle"] == pytest.approx(float(row["throttle"]), abs=6e-5)


def test_linear_model_and_modes_agree(glider):
    trim = glider.trim()
    A, B = model = glider.linearize(trim)
    assert A.shape == (8, 8) and B.shape == (8, 4)
    assert model.states == md.STATES and model.inputs == md.INPUTS
    modes = glider.modes(trim)
    assert {"short_period", "phugoid", "dutch_roll", "roll", "spiral"} <= {m.name for m in modes}
    ours = np.sort_complex(np.array([m.eigenvalue for m in modes]))
    np.testing.assert_allclose(ours, np.sort_complex(np.linalg.eigvals(A)), rtol=1e-6, atol=1e-9)


def test_simulation_follows_the_schedule_and_the_lqr_holds(glider):
    trim = glider.trim()
    span = glider.parameters[0]
    history = glider.simulate(20.0, {span["name"]: (span["default"], span["max"], 5.0, 10.0)})
    assert {"t_s", "u_mps", "theta_rad", "h_m", "V_mps", "elevator_rad", "throttle"} <= set(history)
    t, s = history["t_s"], history[span["name"]]
    assert s[t < 5.0] == pytest.approx(span["default"]) and s[-1] == pytest.approx(span["max"])
    import pandas

    assert len(pandas.DataFrame(history)) == len(t)
    A, B = glider.linearize(trim)
    K, _, poles = md.lqr(A, B, np.eye(8), np.eye(4))
    assert np.all(poles.real < 0)
    closed = glider.simulate(20.0, {span["name"]: (span["default"], span["max"], 5.0, 10.0)}, controller=K)
    # The LQR regulates the eight states it weighs (not the altitude, which it lets climb on the
    # longer span's lift): airspeed and pitch attitude stay nearer the trim than open loop.
    drift = lambda h, k: np.max(np.abs(h[k] - h[k][0]))
    assert drift(closed, "V_mps") < 0.5 * drift(history, "V_mps")
    assert drift(closed, "theta_rad") < 0.5 * drift(history, "theta_rad")


def test_lqr_and_place_match_their_definitions():
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.array([[0.0], [1.0]])
    K, P, poles = md.lqr(A, B, np.eye(2), np.eye(1))
    # Riccati: AᵀP + PA − PBBᵀP + Q = 0.
    np.testing.assert_allclose(A.T @ P + P @ A - P @ B @ B.T @ P + np.eye(2), 0, atol=1e-9)
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(A - B @ K)), np.sort_complex(poles), atol=1e-9)
    for method in ["bass-gura", "ackermann"]:
        K = md.place(A, B, [-2.0, -3.0], method=method)
        np.testing.assert_allclose(np.sort(np.linalg.eigvals(A - B @ K).real), [-3.0, -2.0], atol=1e-9)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda g: md.Aircraft.from_file(data("no/such/aircraft.json")), "aircraft.json"),
        (lambda g: md.Aircraft.from_json(g.to_json().replace('"cruise"', '"cruize"', 1)), "cruize"),
        (lambda g: md.Aircraft.from_json("{"), "EOF"),
        (lambda g: g.trim(float("nan")), "speed"),
        (lambda g: g.trim(-3.0), "speed"),
        (lambda g: g.trim(morph={"wingspan": 1.0}), "wingspan"),
        (lambda g: g.simulate(10.0, {"wingspan": 1.0}), "wingspan"),
        (lambda g: g.simulate(float("inf")), "duration"),
        (lambda g: g.database(method="cfd"), "vlm"),
        (lambda g: g.use_database("not a database"), "database"),
        (lambda g: md.lqr(np.eye(2), np.eye(3), np.eye(2), np.eye(3)), "."),
        (lambda g: md.place(np.zeros((2, 2)), np.zeros((2, 1)), [-1.0, -2.0]), "."),
    ],
)
def test_bad_input_raises_morph_error(glider, call, message):
    with pytest.raises(md.MorphError, match=message):
        call(glider)
