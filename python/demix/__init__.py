"""demix: simulate and analyse segregation in dense granular mixtures, from Python.

The package is the C++ library of the ``demix`` command (the extension ``demix._core``) with a
thin Python layer; every number it returns is computed by the same code as the command line.

    import demix
    run = demix.open("runs/quick-chute")            # our run, snapshots.h5 or a LAMMPS dump
    p = run.profiles(axis="y", bins=20, range=(-0.01, 0.01))
    p["bin_center"], p["phi_3mm"]                     # the CSV columns of `demix analyze`

    sim = demix.Simulation("examples/quick/chute.toml")
    sim.step(1000)                                    # the engine of `demix run`, bit for bit

Errors of the input raise :class:`InputError` (a ``ValueError``) with the command's message.
See docs/python.md.
"""

from __future__ import annotations

import os as _os
import tempfile as _tempfile

from . import _core
from ._core import InputError, SimulationError, build_info, command
from ._toml import dumps as _toml_dumps

__all__ = ["open", "Run", "Simulation", "InputError", "SimulationError", "command", "run", "profile_fit",
           "continuum", "build_info"]
__version__ = _core.__version__


def _type_names(species):
    """{1: "small", 2: "large"} or [(1, "small"), ...] or "1=small,2=large" → "1=small,2=large"."""
    if species is None or isinstance(species, str):
        return species
    items = species.items() if isinstance(species, dict) else species
    return ",".join(f"{int(t)}={name}" for t, name in items)


def _list(value):
    """[3, 4] or "3,4" → "3,4" (the command line's comma lists)."""
    if value is None or isinstance(value, str):
        return value
    return ",".join(str(v) for v in value)


class Run:
    """The particles of one run, read once, and every analysis of ``demix analyze`` on them.

    Each analysis takes the command's options as keywords (``--z-range`` → ``z_range``,
    ``--from`` → ``from_``) and returns a dict of numpy arrays keyed by the CSV's column names.
    """

    def __init__(self, core: _core.Run):
        self._core = core

    # -- the data -------------------------------------------------------------------------
    @property
    def source(self) -> str:
        """The file read (a run directory stands for its snapshots.h5)."""
        return self._core.source

    @property
    def species(self) -> list[str]:
        return self._core.species

    @property
    def times(self):
        """Frame times, s."""
        return self._core.times

    @property
    def box(self) -> dict:
        """lo, hi (m), periodic (x, y, z), sector_angle (rad, 0: none), known."""
        return self._core.box

    @property
    def default_from(self) -> float:
        """Start of the default time window: a run's shear start (phases.json), else -inf."""
        return self._core.default_from

    def __len__(self) -> int:
        return self._core.frame_count

    def frame(self, k: int) -> dict:
        """Frame k (negative from the end): time, step, id, species, motion, radius, pos, vel, omega."""
        return self._core.frame(k)

    # -- analyses -------------------------------------------------------------------------
    def profiles(self, axis: str | None = None, bins: int = 0, range=None, **options) -> dict:
        """``demix analyze INPUT --axis A --bins N --range LO HI [options]``: the profile columns.

        ``axis`` defaults to y, or to the first axis of ``grid="A1,A2"``."""
        return self._core.profiles(axis=axis, bins=bins, range=range, **options)

    def space_time(self, window: float, axis: str | None = None, bins: int = 0, range=None, **options) -> dict:
        """``--window DT``: one row per (window, bin), with the window centre in column ``t``."""
        return self._core.profiles(axis=axis, bins=bins, range=range, window=window, **options)

    def clusters(self, sizes: bool = False, **options):
        """``analyze clusters``: the per-frame table, and the size distribution when ``sizes``."""
        table, dist = self._core.clusters(sizes=sizes, **options)
        return (table, dist) if sizes else table

    def index(self, **options):
        """``analyze index``: σ̄(t); with ``fit="one"|"two"`` also the fit (a dict, as its JSON)."""
        table, fit = self._core.index(**options)
        return (table, fit) if fit is not None else table

    def erf(self, **options):
        """``analyze erf``: (per-height fits table, fits JSON as a dict, the ω(r, z) grid)."""
        return self._core.erf(**options)

    def kinetic(self, **options) -> dict:
        """``analyze kinetic``: the kinetic-theory v_s − v_l [4.1]–[4.14] beside the measured one."""
        return self._core.kinetic(**options)

    def regions(self, regions, differences=(), **options) -> dict:
        """``analyze regions``: regions as {name: (lo, hi)} or ["NAME=LO,HI"], differences ["A-B"]."""
        if isinstance(regions, dict):
            regions = [f"{name}={lo!r},{hi!r}" for name, (lo, hi) in regions.items()]
        return self._core.regions(regions=list(regions), differences=list(differences), **options)


def open(path, *, format=None, species=None, fixed_types=None, dt=None, box=None, periodic=None, contacts=None,
         contact_columns=None, from_=None, to=None) -> Run:  # noqa: A001 - the name the interface asks for
    """Reads a run: our run directory or its snapshots.h5, or a LAMMPS/LIGGGHTS ``dump custom``.

    The keywords are the options of ``demix analyze`` that say how to read the input: ``format``
    ("ours" | "lammps" | "liggghts"), ``species`` ({type: name}), ``fixed_types`` ([type, ...]),
    ``dt`` (s per timestep), ``box`` (xlo xhi ylo yhi zlo zhi), ``periodic`` ("x,z" or ["x", "z"]),
    ``contacts`` (a local contact dump), ``contact_columns``, and the default window ``from_``/``to``.
    """
    kw = dict(format=format, species=_type_names(species), fixed_types=_list(fixed_types), dt=dt, box=box,
              periodic=_list(periodic), contacts=contacts, contact_columns=contact_columns, from_=from_, to=to)
    return Run(_core.Run(_os.fspath(path), **{k: v for k, v in kw.items() if v is not None}))


class Simulation:
    """The engine of ``demix run`` for a run file, stepped from Python (no files written).

    ``config``: a path to a run file, TOML text, or a dict of its tables ({"run": {...}, ...}).
    Set up exactly as ``demix run`` sets it up, so ``step(n)`` equals n steps of the run bit for
    bit (a split-bottom fill settles with its motions held, as the run does).
    """

    def __init__(self, config):
        if isinstance(config, dict):
            self._core = _core.Simulation(_toml_dumps(config), True, "<dict>")
        elif isinstance(config, _os.PathLike) or (isinstance(config, str) and "\n" not in config
                                                  and _os.path.exists(config)):
            self._core = _core.Simulation(_os.fspath(config), False, "")
        elif isinstance(config, str) and ("=" in config or "[" in config):
            self._core = _core.Simulation(config, True, "<text>")
        else:
            raise InputError(f"Simulation({config!r}): no such run file, and not TOML text or a dict")

    def step(self, n: int = 1) -> None:
        """Advances n time steps."""
        self._core.step(n)

    def run_to_end(self) -> None:
        """Steps to the end of the configured duration (after the settling of a fill)."""
        self._core.run_to_end()

    def particles(self) -> dict:
        """The particles in id order: id, species, motion (−1 free), radius, pos, vel, omega."""
        return self._core.particles()

    def energies(self) -> dict:
        """kinetic, rotational, gravitational and elastic energy, J."""
        return self._core.energies()

    time = property(lambda self: self._core.time, doc="simulated time, s")
    step_count = property(lambda self: self._core.step_count, doc="steps taken")
    dt = property(lambda self: self._core.dt, doc="time step, s")
    phase = property(lambda self: self._core.phase, doc="'settling' (a fill) or 'shearing'")
    species = property(lambda self: self._core.species, doc="species names, by index")
    resolved_config = property(lambda self: self._core.resolved_config, doc="the run file with every default, TOML")


def run(config, out, *, stop_at_step=None, quiet=True) -> int:
    """``demix run CONFIG --out OUT``: a run directory, as the command writes it; returns its exit code.

    ``config`` may be a path or a dict (written to OUT's side as a temporary TOML file).
    """
    if isinstance(config, dict):
        with _tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False) as f:
            f.write(_toml_dumps(config))
            path = f.name
        try:
            return run(path, out, stop_at_step=stop_at_step, quiet=quiet)
        finally:
            _os.unlink(path)
    args = ["run", _os.fspath(config), "--out", _os.fspath(out)]
    if stop_at_step is not None:
        args += ["--stop-at-step", str(stop_at_step)]
    if quiet:
        args.append("--quiet")
    return command(args)


def profile_fit(csv, **options) -> dict:
    """``analyze profile-fit CSV``: the fit as its JSON (a dict), with ``curve`` (x, y, y_fit, residual)."""
    return _core.profile_fit(_os.fspath(csv), **options)


from . import continuum  # noqa: E402  (uses command, defined above)
