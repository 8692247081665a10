"""md.avl_case against `morph avl`: the same keys and numbers, to the last digit."""

import json
import math
import subprocess

import pytest

import morph_dynamics as md
from conftest import data


@pytest.mark.parametrize(
    "path, alpha, beta, method",
    [
        ("examples/data/plane.avl", 3.0, -2.0, "vlm"),
        ("examples/data/wing.avl", 4.0, 0.0, "panel"),
        ("crates/panel/tests/data/avl_samples/bd.avl", 3.0, 2.0, "vlm"),
    ],
)
def test_avl_case_is_morph_avl(morph, path, alpha, beta, method):
    args = [morph, "avl", data(path), "--alpha", str(alpha), "--beta", str(beta), "--method", method]
    printed = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
    ours = md.avl_case(data(path), alpha=alpha, beta=beta, method=method)
    # The wall time is the one entry that differs between two runs.
    printed.pop("solve_ms"), ours.pop("solve_ms")
    assert list(ours) == list(printed)
    assert ours == printed


def test_avl_case_units_are_morph_avls():
    case = md.avl_case(data("examples/data/plane.avl"), alpha=3.0)
    # Per radian: a wing's lift slope is a few per radian, not a few hundredths per degree.
    assert 3.0 < case["CLa"] < 2 * math.pi
    assert case["n_vortices"] > 0


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: md.avl_case(data("no_such_file.avl")), "no_such_file.avl"),
        (lambda: md.avl_case(data("examples/data/plane.avl"), method="cfd"), "vlm"),
        (lambda: md.avl_case(data("examples/data/plane.avl"), alpha=float("nan")), "finite"),
        (lambda: md.avl_case(data("examples/data/aircraft/swept_glider.json")), "swept_glider.json"),
    ],
)
def test_bad_avl_input_raises_the_library_message(call, message):
    with pytest.raises(md.MorphError, match=message) as raised:
        call()
    assert isinstance(raised.value, ValueError)
