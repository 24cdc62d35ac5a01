"""The package under test is the build's (PYTHONPATH=build/python, set by ctest)."""
import os
import sys

import pytest

SOURCE_DIR = os.environ.get("COVEY_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
COVEY_BINARY = os.environ.get("COVEY_BINARY", os.path.join(SOURCE_DIR, "build", "covey"))


@pytest.fixture(scope="session")
def covey_binary():
    return COVEY_BINARY


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


def pytest_report_header(config):
    import covey
    return f"covey package: {os.path.dirname(covey.__file__)}; python {sys.executable}"
