"""Shared fixtures: where the build's tools are, and the public datasets."""
import os
import pathlib
import subprocess

import pytest

BINARY_DIR = pathlib.Path(os.environ.get("LIEGRAPH_BINARY_DIR", "build"))
DATASETS_DIR = pathlib.Path(os.environ.get("LIEGRAPH_DATASETS_DIR",
                                           "../shared/datasets"))


def tool(name):
    """The path of a built executable (liegraph_solve, ...)."""
    for folder in ("solver", "datasets", "python"):
        path = BINARY_DIR / folder / name
        if path.exists():
            return str(path)
    pytest.skip(f"{name} is not built (LIEGRAPH_BINARY_DIR={BINARY_DIR})")


def run(args, **kwargs):
    return subprocess.run(args, capture_output=True, text=True, **kwargs)


def dataset(name):
    """A public graph from ../shared/datasets, or skip with a message."""
    path = DATASETS_DIR / name
    if not path.exists():
        pytest.skip(f"{path} is not there (public datasets are not committed)")
    return str(path)
