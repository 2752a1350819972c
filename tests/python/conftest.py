"""Fixtures of the Python tests: the `demix` binary and a tiny chute run made with it.

ctest sets PYTHONPATH to build/python and DEMIX_BIN to the binary (tests/python/CMakeLists.txt).
"""

import os
import subprocess
import textwrap

import pytest

#: A 20 x 50 x 25 mm chute at <f> = 0.60 (examples/quick/chute.toml) for 90 steps, with contacts
#: and a LAMMPS dump in every frame.
TINY_CHUTE = textwrap.dedent("""\
    [run]
    scenario = "chute"
    duration = 0.00081
    dt = 9e-6
    threads = 2
    seed = 3
    expected_impact_speed = 0.8
    warn_steps_per_contact = 8

    [contact]
    preset = "glass-soft"

    [mixture]
    diameters = [0.002, 0.003]
    mass_fractions = [0.5, 0.5]
    polydispersity = 0.1

    [chute]
    depth = 0.020
    width = 0.050
    length = 0.025
    solids_fraction = 0.60

    [output]
    thermo_interval = 0.00009
    snapshot_interval = 0.00018
    contacts = true
    lammps_dump = true
    """)


@pytest.fixture(scope="session")
def demix_bin():
    path = os.environ.get("DEMIX_BIN")
    if not path or not os.access(path, os.X_OK):
        raise RuntimeError("DEMIX_BIN must name the demix binary (ctest sets it)")
    return path


def run_cli(demix_bin, *args, check=True):
    """Runs `demix ARGS`; returns the CompletedProcess (text)."""
    p = subprocess.run([demix_bin, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"demix {' '.join(map(str, args))} failed ({p.returncode}):\n{p.stderr}")
    return p


@pytest.fixture(scope="session")
def tiny_config(tmp_path_factory):
    path = tmp_path_factory.mktemp("config") / "tiny_chute.toml"
    path.write_text(TINY_CHUTE)
    return path


@pytest.fixture(scope="session")
def tiny_run(demix_bin, tiny_config, tmp_path_factory):
    """The run directory of `demix run tiny_chute.toml`."""
    out = tmp_path_factory.mktemp("runs") / "tiny-chute"
    run_cli(demix_bin, "run", tiny_config, "--out", out, "--quiet")
    return out
