"""Shared fixtures of the Python binding tests (run by CTest: tests/CMakeLists.txt sets
PYTHONPATH to the build tree's package and SOFTPLAN_CLI / SOFTPLAN_SOURCE_DIR)."""
import os
import pathlib

import pytest

SOURCE = pathlib.Path(os.environ.get("SOFTPLAN_SOURCE_DIR", pathlib.Path(__file__).parents[2]))


@pytest.fixture
def scenes():
    return SOURCE / "scenes"


@pytest.fixture
def cli():
    path = os.environ.get("SOFTPLAN_CLI")
    if not path:
        pytest.fail("SOFTPLAN_CLI is not set (run through ctest)")
    return path
