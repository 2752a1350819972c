"""The demix Python package against the command line (test 3 of the report + Python issue):
the arrays equal the CLI's CSV for the same analysis, bad input raises the CLI's message, and a
simulation stepped from Python equals `demix run` bit for bit."""

import math
import os
import tomllib

import numpy as np
import pytest

import demix
from demix.continuum import read_csv
from conftest import run_cli

CHUTE_Y = dict(axis="y", bins=10, range=(-0.025, 0.025))


def cli_profiles(demix_bin, tmp_path, inp, *args):
    out = tmp_path / "cli.csv"
    run_cli(demix_bin, "analyze", inp, "--out", out, "--quiet", *args)
    return read_csv(out)


def as_csv_writes(a):
    """The values as the command's CSV writes them: 10 significant digits."""
    return np.array([float(f"{v:.10g}") for v in np.asarray(a, dtype=float)])


def assert_same_table(py, cli, rounded=True):
    """Same columns in the same order; the values identical (the profiles rounded as the CSV
    rounds them; the derived analyses' tables are the command's own file)."""
    assert list(py) == list(cli)
    for name in cli:
        a, b = as_csv_writes(py[name]) if rounded else np.asarray(py[name]), cli[name]
        assert a.shape == b.shape, name
        np.testing.assert_array_equal(a, b, err_msg=name)


def test_profiles_equal_the_cli_csv(demix_bin, tiny_run, tmp_path):
    run = demix.open(tiny_run)
    py = run.profiles(**CHUTE_Y)
    cli = cli_profiles(demix_bin, tmp_path, tiny_run, "--axis", "y", "--bins", 10, "--range", -0.025, 0.025)
    assert_same_table(py, cli)
    # A physical check of what came back: the solids fraction of a 0.60 chute, nonzero everywhere.
    assert np.all(py["f_mix"][1:-1] > 0.45) and np.all(py["f_mix"] < 0.75)
    assert np.all(py["f_mix"][[0, -1]] > 0.1)  # the bins at the rough walls hold less
    assert {"sigma_c_yy", "sigma_k_yy", "phi_2mm", "phi_3mm"} <= set(py)


@pytest.mark.parametrize("extra", [
    dict(z_range=(0.005, 0.02)),
    dict(flow="z", stress="point"),
    dict(check_balance=True, gravity=(0.0, 0.0, -9.81)),
    dict(from_=0.0003, to=0.0007, include_fixed=True, density=2500.0),
])
def test_profile_options_equal_the_cli(demix_bin, tiny_run, tmp_path, extra):
    flags = []
    for key, value in extra.items():
        flag = "--" + key.rstrip("_").replace("_", "-")
        if value is True:
            flags.append(flag)
        elif isinstance(value, tuple):
            flags += [flag, *value]
        else:
            flags += [flag, value]
    py = demix.open(tiny_run).profiles(**CHUTE_Y, **extra)
    cli = cli_profiles(demix_bin, tmp_path, tiny_run, "--axis", "y", "--bins", 10, "--range", -0.025, 0.025, *flags)
    assert_same_table(py, cli)


def test_space_time_map_and_grid_equal_the_cli(demix_bin, tiny_run, tmp_path):
    run = demix.open(tiny_run)
    py = run.space_time(window=0.0003, **CHUTE_Y)
    cli = cli_profiles(demix_bin, tmp_path, tiny_run, "--axis", "y", "--bins", 10, "--range", -0.025, 0.025,
                       "--window", 0.0003)
    assert_same_table(py, cli)
    assert list(py)[0] == "t" and len(np.unique(py["t"])) >= 2
    g = run.profiles(grid="y,z", bins=5, range=(-0.025, 0.025), bins2=4, range2=(0.0, 0.025))
    cli = cli_profiles(demix_bin, tmp_path, tiny_run, "--grid", "y,z", "--bins", 5, "--range", -0.025, 0.025,
                       "--bins2", 4, "--range2", 0.0, 0.025)
    assert_same_table(g, cli)


def test_lammps_dump_equals_our_snapshots(demix_bin, tiny_run, tmp_path):
    """The run's own LAMMPS dump, read with the CLI's options, gives the CLI's table; its
    fields equal those of our snapshots (the dump holds no contacts: fields only)."""
    dumps = sorted(p for p in os.listdir(tiny_run) if p.startswith("dump"))
    assert dumps, os.listdir(tiny_run)
    dump = tiny_run / dumps[0]
    if dump.is_dir():
        dump = dump / sorted(os.listdir(dump))[0]
    run = demix.open(dump, species={1: "2mm", 2: "3mm"}, fixed_types=[3], dt=9e-6, box=(0, 0.02, -0.025, 0.025, 0,
                                                                                         0.025), periodic="x,z")
    py = run.profiles(**CHUTE_Y)
    cli = cli_profiles(demix_bin, tmp_path, dump, "--species", "1=2mm,2=3mm", "--fixed-types", 3, "--dt", 9e-6,
                       "--box", 0, 0.02, -0.025, 0.025, 0, 0.025, "--periodic", "x,z", "--axis", "y", "--bins", 10,
                       "--range", -0.025, 0.025)
    assert_same_table(py, cli)


def test_derived_analyses_equal_the_cli(demix_bin, tiny_run, tmp_path):
    run = demix.open(tiny_run)
    out = tmp_path / "c.csv"
    run_cli(demix_bin, "analyze", "clusters", tiny_run, "--out", out, "--quiet")
    assert_same_table(run.clusters(), read_csv(out), rounded=False)
    run_cli(demix_bin, "analyze", "index", tiny_run, "--out", out, "--quiet", "--bins", 10, "--range", -0.025, 0.025,
            "--species", "3mm")
    assert_same_table(run.index(bins=10, range=(-0.025, 0.025), species="3mm"), read_csv(out), rounded=False)
    run_cli(demix_bin, "analyze", "kinetic", tiny_run, "--out", out, "--quiet", "--bins", 10, "--range", -0.025,
            0.025)
    assert_same_table(run.kinetic(bins=10, range=(-0.025, 0.025)), read_csv(out), rounded=False)
    run_cli(demix_bin, "analyze", "regions", tiny_run, "--out", out, "--quiet", "--region", "left=-0.025,0",
            "--region", "right=0,0.025", "--difference", "left-right")
    py = run.regions({"left": (-0.025, 0.0), "right": (0.0, 0.025)}, differences=["left-right"])
    assert_same_table(py, read_csv(out), rounded=False)


def test_bad_input_raises_the_cli_message(demix_bin, tiny_run, tmp_path):
    with pytest.raises(demix.InputError) as e:
        demix.open(tmp_path / "nothing-here")
    cli = run_cli(demix_bin, "analyze", tmp_path / "nothing-here", "--out", tmp_path / "x.csv", "--bins", 3,
                  "--range", 0, 1, check=False)
    assert cli.returncode == 2
    assert f"demix: error: {e.value}" in cli.stderr
    run = demix.open(tiny_run)
    with pytest.raises(demix.InputError, match=r"--bins 0: must be >= 1"):
        run.profiles(axis="y", bins=0, range=(0, 1))
    with pytest.raises(demix.InputError, match=r"LO < HI"):
        run.profiles(axis="y", bins=3, range=(1, 0))
    with pytest.raises(TypeError, match=r"unknown option 'binz'"):
        run.profiles(axis="y", binz=3, range=(0, 1))
    with pytest.raises(ValueError):  # InputError is a ValueError
        run.profiles(axis="q", bins=3, range=(0, 1))
    with pytest.raises(demix.InputError, match=r"duration"):
        demix.Simulation({"run": {"scenario": "chute"}})


def test_simulation_stepped_from_python_equals_demix_run(tiny_run, tiny_config):
    """Same config, same number of steps: every position, velocity and spin bit for bit."""
    sim = demix.Simulation(tiny_config)
    assert sim.phase == "shearing" and sim.step_count == 0
    sim.step(40)
    sim.run_to_end()
    assert sim.step_count == 90
    last = demix.open(tiny_run).frame(-1)
    assert last["step"] == 90
    mine = sim.particles()
    order = np.argsort(last["id"])
    np.testing.assert_array_equal(mine["id"], last["id"][order])
    for key in ("pos", "vel", "omega", "radius"):
        assert np.array_equal(mine[key], last[key][order]), key  # exact, not close
    assert math.isclose(sim.time, last["time"], rel_tol=0, abs_tol=0)
    e = sim.energies()
    assert e["kinetic"] > 0 and e["elastic"] > 0


def test_simulation_from_a_dict_equals_the_file(tiny_config):
    with open(tiny_config, "rb") as f:
        doc = tomllib.load(f)
    a, b = demix.Simulation(tiny_config), demix.Simulation(doc)
    a.step(25)
    b.step(25)
    pa, pb = a.particles(), b.particles()
    for key in ("pos", "vel", "omega"):
        assert np.array_equal(pa[key], pb[key]), key
    assert tomllib.loads(b.resolved_config)["run"]["scenario"] == "chute"


def test_continuum_solve_and_fit_equal_the_cli(demix_bin, tmp_path):
    """The 1-D model of [7.1]-[7.3] through demix.continuum equals `demix continuum solve`, and
    the fit recovers the q and D the map was made with."""
    opts = dict(sigma_k_exp=(1.0, 150.0), rho=1500.0, q=0.002, D=1e-6, width=0.05, cells=40, t_end=2.0, t_out=0.2,
                phi0=0.5)
    py = demix.continuum.solve(**opts)
    out = tmp_path / "solve.csv"
    run_cli(demix_bin, "continuum", "solve", "--sigma-k-exp", 1.0, 150.0, "--rho", 1500.0, "--q", 0.002, "--D",
            1e-6, "--width", 0.05, "--cells", 40, "--t-end", 2.0, "--t-out", 0.2, "--phi0", 0.5, "--out", out)
    assert_same_table(py, read_csv(out), rounded=False)
    fit = demix.continuum.fit(map=out, sigma_k_exp=(1.0, 150.0), rho=1500.0, width=0.05, q0=0.004, D0=3e-6,
                              bootstrap=0)
    assert fit["converged"] is True
    assert fit["q"] == pytest.approx(0.002, rel=1e-3)
    assert fit["D"] == pytest.approx(1e-6, rel=1e-3)


def test_command_runs_in_process_and_raises(tmp_path):
    with pytest.raises(demix.InputError, match="no-such.toml"):
        demix.command(["run", str(tmp_path / "no-such.toml"), "--out", str(tmp_path / "r")])
    with pytest.raises(demix.InputError):
        demix.command(["analyze", "--no-such-flag"])


def test_version_is_the_build_of_the_command(demix_bin):
    """demix.__version__ and demix.build_info() are those of `demix --version` of the same build."""
    cli = run_cli(demix_bin, "--version").stdout.strip()
    assert demix.build_info() == cli
    assert cli.splitlines()[0] == f"demix {demix.__version__}"
