"""The continuum segregation models of ``demix continuum`` (SPEC §4, docs/continuum.md).

Each function runs the command in this process with the keywords as its options
(``sigma_k_exp=(A, B)`` → ``--sigma-k-exp A B``, ``steady=True`` → ``--steady``, ``D0`` → ``--D0``)
and returns what it writes: tables as dicts of numpy arrays keyed by the CSV column names, fits
as the dict of their JSON (with ``converged`` and ``reason``).
"""

from __future__ import annotations

import json as _json
import os as _os
import tempfile as _tempfile

from . import _core
from ._toml import dumps as _toml_dumps

__all__ = ["solve", "fit", "solve2d", "fit2d", "read_csv"]


def read_csv(path) -> dict:
    """A CSV of demix ('#' comments skipped) as {column: float64 array}."""
    import numpy as np

    with open(path) as f:
        rows = [line.strip() for line in f if line.strip() and not line.startswith("#")]
    head = rows[0].split(",")
    data = np.array([[float(v) for v in r.split(",")] for r in rows[1:]], dtype=float).reshape(-1, len(head))
    return {name: data[:, k].copy() for k, name in enumerate(head)}


def _args(options: dict) -> list[str]:
    out: list[str] = []
    for key, value in options.items():
        if value is None or value is False:
            continue
        flag = "--" + key.replace("_", "-")
        if value is True:
            out.append(flag)
        elif isinstance(value, (list, tuple)):
            out += [flag] + [repr(float(v)) if isinstance(v, float) else str(v) for v in value]
        else:
            out += [flag, repr(value) if isinstance(value, float) else _os.fspath(value) if hasattr(
                value, "__fspath__") else str(value)]
    return out


def _run(subcommand: str, options: dict) -> None:
    _core.command(["continuum", subcommand] + _args(options))


def solve(**options) -> dict:
    """``continuum solve``: φ(y, t) of the 1-D model [7.1]–[7.3] (t, y, phi_l, phi_s; steady: y, phi_l, phi_s)."""
    with _tempfile.TemporaryDirectory(prefix="demix-py-") as d:
        out = options.pop("out", None) or _os.path.join(d, "solution.csv")
        _run("solve", dict(options, out=out))
        return read_csv(out)


def _fit(subcommand: str, options: dict) -> dict:
    with _tempfile.TemporaryDirectory(prefix="demix-py-") as d:
        path = _os.path.join(d, "fit.json")
        residuals = options.pop("residuals", None)
        want_residuals = residuals is True
        if want_residuals:
            residuals = _os.path.join(d, "residuals.csv")
        _run(subcommand, dict(options, json=path, residuals=residuals))
        with open(path) as f:
            result = _json.load(f)
        if want_residuals:
            result["residuals"] = read_csv(residuals)
        return result


def fit(**options) -> dict:
    """``continuum fit``: least-squares q and D (with bootstrap errors) to a concentration map.

    ``residuals=True`` adds the residual map as ``result["residuals"]``.
    """
    return _fit("fit", options)


def fit2d(**options) -> dict:
    """``continuum fit2d``: q, D (and s_g) of the 2-D model fitted to an ``analyze --grid`` map."""
    return _fit("fit2d", options)


def solve2d(config, out=None, mobility=None) -> dict:
    """``continuum solve2d --config``: the 2-D model; ``config`` a TOML path or a dict of its tables."""
    with _tempfile.TemporaryDirectory(prefix="demix-py-") as d:
        if isinstance(config, dict):
            path = _os.path.join(d, "solve2d.toml")
            with open(path, "w") as f:
                f.write(_toml_dumps(config))
            config = path
        out = out or _os.path.join(d, "solution.csv")
        args = ["continuum", "solve2d", "--config", _os.fspath(config), "--out", _os.fspath(out)]
        if mobility:
            args += ["--mobility", mobility]
        _core.command(args)
        return read_csv(out)
