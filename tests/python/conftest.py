import os
import pathlib

import pytest


@pytest.fixture
def program():
    """The command-line program of the same build (ctest sets TRES_PROGRAM)."""
    return os.environ["TRES_PROGRAM"]


@pytest.fixture
def run_dir(tmp_path):
    """A fresh path for a run directory."""
    def make(name):
        return str(tmp_path / name)
    return make
