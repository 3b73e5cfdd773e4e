"""Shared fixtures of the rheodem Python tests (run: PYTHONPATH=<build>/python /usr/bin/python3 -m pytest tests/python)."""
import os
import pathlib

import pytest


@pytest.fixture(scope="session")
def examples_dir():
    """The example programs' directory from RHEODEM_EXAMPLES_DIR (ctest sets it to <build>/examples).

    Unset: the comparison tests are skipped (a plain pytest run without a build of the examples).
    Set: a missing program fails the test, it is never skipped.
    """
    d = os.environ.get("RHEODEM_EXAMPLES_DIR")
    if not d:
        pytest.skip("RHEODEM_EXAMPLES_DIR is not set (ctest sets it to <build>/examples)")
    return pathlib.Path(d)


def example(examples_dir, name):
    path = examples_dir / name
    assert path.is_file() and os.access(path, os.X_OK), f"example program {path} is missing (build the examples)"
    return path
