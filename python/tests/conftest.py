"""Shared paths: the repository's data files and the `morph` binary (``$MORPH``, else the release
build in the repository's target folder)."""

import os
import pathlib
import shutil

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def data(path: str) -> str:
    return str(ROOT / path)


@pytest.fixture(scope="session")
def morph() -> str:
    found = os.environ.get("MORPH") or shutil.which("morph") or str(ROOT / "target" / "release" / "morph")
    if not os.path.exists(found):
        pytest.fail(f"no morph binary at {found}: build it (cargo build --release -p morph-dynamics-cli) or set $MORPH")
    return found
