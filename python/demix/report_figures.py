"""The figures of ``demix report``: each a pure function from analysis tables (dicts of arrays,
as :mod:`demix` returns them) to a matplotlib figure. What a figure draws is exactly the arrays it
is given, so that the tests can compare the plotted data with the analysis output.

Style: labelled axes with units, a legend naming the species, line styles and markers besides
colours, and colour maps of monotone lightness (``cividis``), so that a print in grey reads.
"""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

MAP = "cividis"
STYLES = [dict(ls="-", marker="o"), dict(ls="--", marker="s"), dict(ls=":", marker="^"), dict(ls="-.", marker="D"),
          dict(ls=(0, (5, 1, 1, 1)), marker="v"), dict(ls=(0, (1, 1)), marker="x")]
COLOURS = ["#1b1b1b", "#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9"]


def style(k: int, markersize: float = 3.5) -> dict:
    s = dict(STYLES[k % len(STYLES)])
    s["color"] = COLOURS[k % len(COLOURS)]
    s["markersize"] = markersize
    return s


def _new(ncols: int = 1, width: float = 5.6, height: float = 3.6, **kw):
    fig, axes = plt.subplots(1, ncols, figsize=(width * ncols, height), squeeze=False, constrained_layout=True, **kw)
    return fig, list(axes[0])


def _mm(x) -> np.ndarray:
    return np.asarray(x) * 1e3


def thermo(t: dict):
    """Kinetic energy, mean velocity and contact count over time (thermo.csv)."""
    fig, (a, b, c) = _new(3, width=4.2)
    a.plot(t["time"], t["kinetic_energy"], label="translational", **style(0, 0))
    a.plot(t["time"], t["rotational_energy"], label="rotational", **style(1, 0))
    a.set(xlabel="t (s)", ylabel="energy (J)", yscale="log" if np.all(np.asarray(t["kinetic_energy"]) > 0) else
          "linear", title="kinetic energy")
    a.legend(fontsize=8)
    for k, comp in enumerate(("mean_vx", "mean_vy", "mean_vz")):
        b.plot(t["time"], t[comp], label=comp.replace("mean_", "mean "), **style(k, 0))
    b.set(xlabel="t (s)", ylabel="mean velocity (m/s)", title="mean velocity of the flowing particles")
    b.legend(fontsize=8)
    c.plot(t["time"], t["contacts"], **style(0, 0))
    c.set(xlabel="t (s)", ylabel="contacts", title="contacts")
    return fig


def profiles_over_time(m: dict, coord: str, coord_label: str, large: str):
    """φ of the large species and f_mix against the binned coordinate, one line per window of
    the space–time map, coloured by the window's time."""
    fig, (a, b) = _new(2)
    times = np.unique(m["t"])
    cmap = plt.get_cmap(MAP)
    for k, t in enumerate(times):
        rows = m["t"] == t
        colour = cmap(k / max(1, len(times) - 1))
        a.plot(_mm(m[coord][rows]), m[f"phi_{large}"][rows], color=colour, lw=1.2, label=f"t = {t:.3g} s")
        b.plot(_mm(m[coord][rows]), m["f_mix"][rows], color=colour, lw=1.2, label=f"t = {t:.3g} s")
    a.set(xlabel=coord_label, ylabel=f"φ of {large}", title=f"concentration of {large} [3.16]")
    b.set(xlabel=coord_label, ylabel="solids fraction f_mix", title="solids fraction [3.20]")
    a.legend(fontsize=7, ncol=2)
    return fig


def space_time(m: dict, coord: str, coord_label: str, large: str):
    """Space–time map φ_large(t, coordinate) (pcolormesh over window centres and bins)."""
    fig, (a,) = _new(1, width=6.4)
    times = np.unique(m["t"])
    centres = np.unique(m[coord])
    grid = np.full((len(centres), len(times)), np.nan)
    for k, t in enumerate(times):
        rows = m["t"] == t
        idx = np.searchsorted(centres, m[coord][rows])
        grid[idx, k] = m[f"phi_{large}"][rows]
    mesh = a.pcolormesh(times, _mm(centres), grid, cmap=MAP, shading="nearest")
    fig.colorbar(mesh, ax=a, label=f"φ of {large}")
    a.set(xlabel="t (s)", ylabel=coord_label, title=f"space–time map of φ_{large}")
    return fig


def segregation_index(index: dict, fit: dict | None):
    fig, (a,) = _new(1)
    a.plot(index["time"], index["sigma"], label="σ̄(t) measured", **style(0))
    if fit is not None and "sigma_fit" in index:
        ok = fit.get("converged", False)
        # The reason of a fit that is not a result is in the key-number table (too long for a legend).
        a.plot(index["time"], index["sigma_fit"], label="fit" if ok else "fit: not a result (see the key numbers)",
               **style(2, 0))
    a.set(xlabel="t (s)", ylabel="segregation index σ̄", title="segregation index (SPEC §3.3)")
    a.legend(fontsize=8)
    return fig


def species_profiles(p: dict, coord_label: str, species: list[str], columns: list[tuple[str, str]], ylabel: str,
                     title: str, coord: str = "bin_center"):
    """Columns (name, label) against the binned coordinate."""
    fig, (a,) = _new(1)
    for k, (col, label) in enumerate(columns):
        if col in p:
            a.plot(_mm(p[coord]), p[col], label=label, **style(k))
    a.set(xlabel=coord_label, ylabel=ylabel, title=title)
    a.legend(fontsize=8)
    return fig


def stresses(p: dict, coord_label: str, species: list[str], pairs: list[str], fit: dict | None):
    """σ^c_yy with its species and pair-type split [6.23]–[6.25] (Fig 6.6a), σ^k_yy with its
    species split and the fit A exp(B|y|) (Fig 6.5)."""
    fig, (a, b) = _new(2)
    x = _mm(p["bin_center"])
    k = 0
    if "sigma_c_yy" in p:
        a.plot(x, p["sigma_c_yy"], label="σ^c_yy (all)", **style(k))
        for s in species:
            k += 1
            a.plot(x, p[f"sigma_c_yy_{s}"], label=f"σ^c_yy of {s}", **style(k))
        for q in pairs:
            k += 1
            a.plot(x, p[f"sigma_c_yy_{q}"], label=f"pairs {q.replace('_', '–')}", **style(k, 2.5))
    a.set(xlabel=coord_label, ylabel="stress (Pa)", title="contact stress σ^c_yy [6.23]–[6.25]")
    a.legend(fontsize=6.5, ncol=2)
    b.plot(x, p["sigma_k_yy"], label="σ^k_yy (all)", **style(0))
    for j, s in enumerate(species):
        b.plot(x, p[f"sigma_k_yy_{s}"], label=f"σ^k_yy of {s}", **style(j + 1))
    if fit is not None and "curve" in fit:
        c = fit["curve"]
        ok = fit.get("converged", False)
        b.plot(_mm(c["x"]), c["y_fit"], label="A exp(B|y|)" + ("" if ok else " (not a result)"), **style(4, 0))
    b.set(xlabel=coord_label, ylabel="stress (Pa)", title="kinetic stress σ^k_yy (Fig 6.5)")
    b.legend(fontsize=7)
    return fig


def partition(p: dict, coord_label: str, species: list[str]):
    """R^{c,i} and R^{k,i} (§3.2): a species' share of the stress over its share of the volume."""
    fig, (a,) = _new(1)
    k = 0
    for s in species:
        for kind in ("c", "k"):
            col = f"R_{kind}_{s}"
            if col in p:
                a.plot(_mm(p["bin_center"]), p[col], label=f"R^{kind} of {s}", **style(k))
                k += 1
    a.axhline(1.0, color="0.5", lw=0.8)
    a.set(xlabel=coord_label, ylabel="R = ψ/φ", title="stress partition coefficients R^c, R^k (§3.2)")
    a.legend(fontsize=8)
    return fig


def clusters(c: dict):
    fig, (a,) = _new(1)
    a.plot(c["time"], c["largest_fraction"], **style(0))
    a.set(xlabel="t (s)", ylabel="N_cm / N", title="largest contact cluster (SPEC §3.3)", ylim=(0, 1.05))
    return fig


def kinetic(kt: dict, coord_label: str):
    fig, (a,) = _new(1)
    a.plot(_mm(kt["bin_center"]), kt["v_rel_pred"], label="kinetic theory [4.11]", **style(0))
    a.plot(_mm(kt["bin_center"]), kt["v_rel_meas"], label="measured v̄_s − v̄_l", **style(1))
    a.axhline(0.0, color="0.6", lw=0.8)
    a.set(xlabel=coord_label, ylabel="v_s − v_l (m/s)", title="relative velocity: prediction and DEM (§3.4)")
    # The bins at the walls (a fraction of a layer, T → 0) can give predictions orders of
    # magnitude off the scale of the bulk: the axes span the inner bins, marked points beyond.
    inner = np.concatenate([np.asarray(kt["v_rel_pred"])[1:-1], np.asarray(kt["v_rel_meas"])[1:-1]])
    inner = inner[np.isfinite(inner)]
    if len(inner):
        lo, hi = float(np.min(inner)), float(np.max(inner))
        pad = 0.15 * max(hi - lo, 1e-12)
        a.set_ylim(lo - pad, hi + pad)
    a.legend(fontsize=8)
    return fig


def _map(ax, x, y, v, label, fig, vmin=None, vmax=None):
    xs, ys = np.unique(x), np.unique(y)
    grid = np.full((len(ys), len(xs)), np.nan)
    grid[np.searchsorted(ys, y), np.searchsorted(xs, x)] = v
    mesh = ax.pcolormesh(xs, ys, grid, cmap=MAP, shading="nearest", vmin=vmin, vmax=vmax)
    fig.colorbar(mesh, ax=ax, label=label)
    return xs, ys


def continuum_1d(res: dict, coord_label: str, large: str, fit: dict):
    """The DEM map φ_large(t, y) beside the fitted 1-D model [7.1]–[7.3] (the fit's residual map)."""
    fig, (a, b) = _new(2, width=5.0)
    lo = float(np.nanmin([np.nanmin(res["phi_l_data"]), np.nanmin(res["phi_l_model"])]))
    hi = float(np.nanmax([np.nanmax(res["phi_l_data"]), np.nanmax(res["phi_l_model"])]))
    _map(a, res["t"], _mm(res["y"]), res["phi_l_data"], f"φ of {large}", fig, lo, hi)
    _map(b, res["t"], _mm(res["y"]), res["phi_l_model"], f"φ of {large}", fig, lo, hi)
    a.set(xlabel="t (s)", ylabel=coord_label, title="DEM")
    verdict = "" if fit.get("converged") else " — not a result"
    b.set(xlabel="t (s)", ylabel=coord_label,
          title=f"model: q = {_num(fit.get('q'))} s, D = {_num(fit.get('D'))} m²/s{verdict}")
    return fig


def continuum_2d(res: dict, xcol: str, xlabel: str, large: str, fit: dict):
    """The DEM grid map of φ_large beside the fitted 2-D model, at the last fitted time."""
    fig, (a, b) = _new(2, width=5.0)
    last = res["t"] == np.nanmax(res["t"])
    lo = float(np.nanmin(res["phi_l_data"][last]))
    hi = float(np.nanmax(res["phi_l_data"][last]))
    _map(a, _mm(res[xcol][last]), _mm(res["z"][last]), res["phi_l_data"][last], f"φ of {large}", fig, lo, hi)
    _map(b, _mm(res[xcol][last]), _mm(res["z"][last]), res["phi_l_model"][last], f"φ of {large}", fig, lo, hi)
    a.set(xlabel=xlabel, ylabel="z (mm)", title=f"DEM, t = {np.nanmax(res['t']):.3g} s")
    verdict = "" if fit.get("converged") else " — not a result"
    b.set(xlabel=xlabel, ylabel="z (mm)", title=f"2-D model: q = {_num(fit.get('q'))}, D = {_num(fit.get('D'))}"
          f"{verdict}")
    return fig


def flow_map(g: dict, xcol: str, xlabel: str, ucol: str, wcol: str, large: str):
    """φ_large over the vertical section with the in-plane mean velocity as arrows (Figs 4.5, 4.13)."""
    fig, (a,) = _new(1, width=6.4)
    x, z = _mm(g[xcol]), _mm(g["z_center"])
    _map(a, x, z, g[f"phi_{large}"], f"φ of {large}", fig)
    u, w = np.nan_to_num(g[ucol]), np.nan_to_num(g[wcol])
    longest = float(np.max(np.hypot(u, w))) if len(u) else 0.0
    if longest > 0:
        q = a.quiver(x, z, u, w, color="#d55e00", angles="xy", pivot="mid")
        a.quiverkey(q, 0.85, 1.03, longest, f"{longest:.2g} m/s", labelpos="E", fontproperties={"size": 7})
    a.set(xlabel=xlabel, ylabel="z (mm)", title=f"mean flow ({ucol}, {wcol}) over φ_{large}")
    return fig


def erf_profiles(grid: dict, table: dict):
    """ω̄/Ω(r) at the heights of the erf fit, with the fitted [2.1] ω/Ω = ½ − ½ erf((r − R_c)/W)."""
    fig, (a, b) = _new(2)
    heights = np.unique(grid["z_center"])
    picks = heights[np.linspace(0, len(heights) - 1, min(4, len(heights))).astype(int)] if len(heights) else []
    for k, z in enumerate(picks):
        rows = grid["z_center"] == z
        a.plot(_mm(grid["r_center"][rows]), grid["omega_ratio"][rows], label=f"z = {z * 1e3:.1f} mm", **style(k))
        j = np.argmin(np.abs(table["z_center"] - z))
        rc, w = table["R_c"][j], table["W"][j]
        if np.isfinite(rc) and np.isfinite(w) and w > 0:
            r = np.linspace(np.min(grid["r_center"]), np.max(grid["r_center"]), 200)
            a.plot(_mm(r), 0.5 - 0.5 * np.vectorize(math.erf)((r - rc) / w), color=style(k)["color"], lw=0.8)
    a.set(xlabel="r (mm)", ylabel="ω̄ / Ω", title="angular velocity and erf fits [2.1]")
    a.legend(fontsize=7)
    ok = table["converged"] > 0.5
    b.errorbar(_mm(table["R_c"][ok]), _mm(table["z_center"][ok]), xerr=_mm(table["R_c_err"][ok]), label="fit [2.1]",
               **style(0))
    if np.any(np.isfinite(table["R_c_pred"])):
        b.plot(_mm(table["R_c_pred"]), _mm(table["z_center"]), label="prediction [2.2]", **style(1, 0))
    b.set(xlabel="R_c (mm)", ylabel="z (mm)", title="shear-band centre R_c(z)")
    b.legend(fontsize=8)
    return fig


def _num(v) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "nan"
    return f"{v:.3g}"
