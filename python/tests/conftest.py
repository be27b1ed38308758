"""Shared fixtures: the built CLI, a tiny drum run made by it, CSV reading.

The module under test is the one built next to these tests (PYTHONPATH set by ctest); the CLI
is the built `flowlayer` executable (FLOWLAYER_EXE). One tiny drum run (tests/diagnose/data/
tiny_drum.toml with 0.1 s of settling and 0.15 s of rotation, one thread) takes about a second.
"""

import csv
import os
import pathlib
import subprocess

import numpy as np
import pytest

EXE = os.environ.get("FLOWLAYER_EXE", "flowlayer")
SOURCE = pathlib.Path(os.environ.get("FLOWLAYER_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
TINY_DRUM = SOURCE / "tests" / "diagnose" / "data" / "tiny_drum.toml"
DUMP = SOURCE / "tests" / "tools" / "data" / "layer.liggghts"
# The CLI options of the tiny run and the same as setup overrides.
RUN_OPTIONS = ["--settle", "0.1", "--rotate", "0.15", "--threads", "1"]
RUN_OVERRIDES = {"protocol.settle_time": 0.1, "protocol.rotation_time": 0.15}


def cli(*args, check=True):
    """Run the CLI; returns the completed process (stdout and stderr as text)."""
    p = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"flowlayer {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
    return p


def read_csv(path):
    """A CSV as columns: numbers as float arrays (an empty field is NaN), other columns as str arrays."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    cols = {}
    for k, name in enumerate(header):
        values = [r[k] for r in body]
        try:
            cols[name] = np.array([float(v) if v != "" else np.nan for v in values])
        except ValueError:
            cols[name] = np.array(values)
    return cols


def assert_columns_match(module, cli_cols, names, rtol=2e-8):
    """The module's columns equal the CLI's to the CLI's 9 printed digits (NaN where empty)."""
    for name in names:
        a, b = np.asarray(module[name], dtype=float), cli_cols[name]
        assert a.shape == b.shape, name
        np.testing.assert_allclose(a, b, rtol=rtol, atol=1e-300, equal_nan=True, err_msg=name)


@pytest.fixture(scope="session")
def workdir(tmp_path_factory):
    return tmp_path_factory.mktemp("flowlayer_python")


@pytest.fixture(scope="session")
def cli_run(workdir):
    """The tiny drum run made by `flowlayer simulate drum`."""
    out = workdir / "cli.h5"
    cli("simulate", "drum", "--setup-file", TINY_DRUM, *RUN_OPTIONS, "--out", out)
    return out
