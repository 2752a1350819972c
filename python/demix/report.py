"""``demix report RUN_DIR [--out DIR]``: the figures of a run (PNG and PDF), the tables behind
them (CSV) and an ``index.html`` that shows them offline with a table of the key numbers.

Every number comes from the :mod:`demix` package, i.e. from the same analysis code as
``demix analyze`` (docs/report.md lists the figures and the options used). Run it as
``demix report RUN_DIR`` or ``python3 -m demix.report RUN_DIR``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import sys
import tempfile
import time
import tomllib
from dataclasses import dataclass, field

import numpy as np

import demix

from . import report_figures as figs
from . import report_page


@dataclass
class Plan:
    """What the report analyses, derived from the run's config.toml and its data."""

    scenario: str
    species: list[str]  # the flowing species, in species order
    large: str
    small: str
    axis: str  # "y" (slabs) or "r" (shells)
    range: tuple[float, float]
    bins: int
    flow: str  # the streamwise direction of the rheology columns
    velocity: str  # the streamwise velocity column prefix: u, w (slabs) or u (u_mix = u_theta, shells)
    grid: str  # "y,z" or "r,z"
    range2: tuple[float, float]
    bins2: int
    arrows: tuple[str, str]  # the in-plane velocity columns of the section map
    window: float  # s, of the space–time map
    t_from: float
    coord_label: str
    gravity: tuple[float, float, float]
    sector_deg: float = 0.0
    erf: dict | None = None
    render: list[dict] = field(default_factory=list)


@dataclass
class Figure:
    name: str
    title: str
    caption: str
    figure: object  # matplotlib Figure
    data: list[str]  # names of the tables it plots (written as data/NAME.csv)


def _log(progress, text):
    if progress:
        print(f"demix report: {text}", file=sys.stderr, flush=True)


def read_config(run_dir: str) -> dict:
    """The run's resolved config.toml (InputError when the folder is not a run directory)."""
    path = os.path.join(run_dir, "config.toml")
    if not os.path.isfile(path) or not os.path.isfile(os.path.join(run_dir, "snapshots.h5")):
        raise demix.InputError(f"'{run_dir}' is not a run directory (config.toml and snapshots.h5 of demix run "
                               "expected)")
    with open(path, "rb") as f:
        return tomllib.load(f)


def flowing_species(run: demix.Run, cfg: dict) -> tuple[list[str], str, str]:
    """The mixture's species (the first len(diameters) species of the run) and the small and
    large ones (by diameter)."""
    diameters = list(cfg.get("mixture", {}).get("diameters", []))
    names = run.species[: len(diameters)] if diameters else run.species
    if len(names) < 2:
        return names, names[0], names[0]
    order = np.argsort(diameters[: len(names)])
    return names, names[order[0]], names[order[-1]]


def bed_top(run: demix.Run) -> float:
    """The highest point of a free particle in the last frame, m."""
    f = run.frame(-1)
    free = f["motion"] < 0
    return float(np.max(f["pos"][free, 2] + f["radius"][free]))


def make_plan(run: demix.Run, cfg: dict) -> Plan:
    scenario = cfg["run"]["scenario"]
    species, small, large = flowing_species(run, cfg)
    d_mean = float(np.mean(cfg.get("mixture", {}).get("diameters", [0.0025])))
    box = run.box
    lo, hi = box["lo"], box["hi"]
    times = run.times
    t_from = run.default_from if math.isfinite(run.default_from) else float(times[0])
    used = times[times >= t_from - 1e-12]
    span = float(used[-1] - used[0]) if len(used) > 1 else 0.0
    # Windows of whole snapshot intervals, about eight of them, so that none is empty.
    step = float(np.median(np.diff(used))) if len(used) > 1 else 1.0
    window = step * max(1, int((len(used) - 1) // 8)) if span > 0 else 1.0
    top = bed_top(run)
    common = dict(scenario=scenario, species=species, large=large, small=small, window=window, t_from=t_from)
    if scenario in ("chute", "parallel_split_bottom"):
        width = hi[1] - lo[1]
        bins = int(min(40, max(8, round(width / d_mean))))
        z_hi = hi[2] if scenario == "chute" else top
        chute = scenario == "chute"
        g = float(cfg.get("chute", {}).get("gravity", 9.81)) if chute else 9.81
        plan = Plan(**common, axis="y", range=(lo[1], hi[1]), bins=bins, flow="z" if chute else "x",
                    velocity="w" if chute else "u", grid="y,z", range2=(lo[2] if chute else 0.0, z_hi),
                    bins2=int(min(20, max(4, round((z_hi - (lo[2] if chute else 0.0)) / d_mean)))),
                    arrows=("v_mix", "w_mix"), coord_label="y (mm)", gravity=(0.0, 0.0, -g))
        xmid = 0.5 * (lo[0] + hi[0]) * 1e3
        s = 400.0 / (width * 1e3)
        plan.render = [
            dict(name="top", title="top view (looking down z)",
                 args=["--view", "top", "--axis", xmid, 0.0, "--center", (hi[0] - lo[0]) * 1e3 * s / 2 + 10,
                       width * 1e3 * s / 2 + 10, "--px-per-mm", s, "--size", int((hi[0] - lo[0]) * 1e3 * s + 20),
                       int(width * 1e3 * s + 20)]),
            dict(name="section", title=f"section x = {xmid:.1f} mm (y to the right, z up)",
                 args=["--view", "x", "--at", xmid, "--center", width * 1e3 * s / 2 + 10,
                       z_hi * 1e3 * s + 10, "--px-per-mm",
                       s, "--size", int(width * 1e3 * s + 20), int((z_hi - (lo[2] if chute else 0.0)) * 1e3 * s + 20)]),
        ]
        return plan
    # Circular cells: shells about the axis, r–z sections.
    key = "circular_split_bottom" if scenario == "circular_split_bottom" else "experiment_cell"
    c = cfg.get(key, {})
    r_in = float(c.get("inner_radius", 0.0))
    r_out = float(c.get("outer_radius", 0.145))
    bins = int(min(40, max(8, round((r_out - r_in) / d_mean))))
    sector = float(box.get("sector_angle", 0.0))
    plan = Plan(**common, axis="r", range=(r_in, r_out), bins=bins, flow="theta", velocity="u", grid="r,z",
                range2=(0.0, top), bins2=int(min(16, max(4, round(top / d_mean)))), arrows=("v_mix", "w_mix"),
                coord_label="r (mm)", gravity=(0.0, 0.0, -9.81), sector_deg=math.degrees(sector))
    plan.erf = dict(r_bins=bins, r_range=(r_in, r_out), z_bins=min(6, max(2, int(top / (2 * d_mean)))),
                    z_range=(0.0, top), omega=float(c.get("omega", 0.15)),
                    fill_height=float(c.get("fill_height", cfg.get("filling", {}).get("height", top))),
                    split=float(c.get("split_radius", 0.121)))
    s = 900.0 / (2 * r_out * 1e3)
    theta0 = plan.sector_deg / 2 if sector > 0 else 0.0
    sec = ["--sector", plan.sector_deg] if sector > 0 else []
    ss = 8.0
    plan.render = [
        dict(name="top", title="top view (looking down z, the sector repeated about the axis)",
             args=["--view", "top", "--axis", 0.0, 0.0, "--center", r_out * 1e3 * s + 10, r_out * 1e3 * s + 10,
                   "--px-per-mm", s, "--size", int(2 * r_out * 1e3 * s + 20), int(2 * r_out * 1e3 * s + 20), *sec]),
        dict(name="section", title=f"r–z section at θ = {theta0:.2f}° (r to the right, z up)",
             args=["--view", "theta", "--at", theta0, "--axis", 0.0, 0.0, "--center", 10 - r_in * 1e3 * ss,
                   top * 1e3 * ss + 10, "--px-per-mm", ss, "--size", int((r_out - r_in) * 1e3 * ss + 20),
                   int(top * 1e3 * ss + 20), *sec]),
    ]
    return plan


def write_csv(table: dict, path: str) -> None:
    """A dict of equal-length arrays as CSV (17 significant digits, NaN as nan), atomically."""
    names = list(table)
    cols = [np.asarray(table[n], dtype=float) for n in names]
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(",".join(names) + "\n")
        for row in zip(*cols):
            f.write(",".join("nan" if math.isnan(v) else repr(float(v)) for v in row) + "\n")
    os.replace(tmp, path)


def collect(run_dir: str, progress: bool = True, run: demix.Run | None = None) -> tuple[Plan, dict, dict]:
    """Reads the run (unless given) and computes every table of the report: (plan, tables, fits)."""
    cfg = read_config(run_dir)
    run = run or demix.open(run_dir)
    plan = make_plan(run, cfg)
    bins = dict(axis=plan.axis, bins=plan.bins, range=plan.range)
    tables: dict[str, dict] = {}
    fits: dict[str, dict] = {}
    steps = ["thermo", "profiles", "space-time map", "segregation index", "clusters", "kinetic theory", "grid map",
             "continuum fit", "shear band" if plan.erf else None]
    steps = [s for s in steps if s]
    k = 0

    def step(name):
        nonlocal k
        k += 1
        _log(progress, f"[{k}/{len(steps)}] {name}")

    step("thermo")
    tables["thermo"] = demix.continuum.read_csv(os.path.join(run_dir, "thermo.csv"))
    step("profiles")
    tables["profiles"] = run.profiles(**bins, flow=plan.flow, check_balance=plan.axis != "r",
                                      **({"gravity": plan.gravity} if plan.axis != "r" else {}))
    step("space-time map")
    tables["space_time"] = run.space_time(window=plan.window, **bins)
    step("segregation index")
    try:
        tables["index"], fits["index"] = run.index(**bins, species=plan.large, fit="one")
    except demix.InputError as e:  # too few frames for a fit: the index alone
        tables["index"] = run.index(**bins, species=plan.large)
        fits["index"] = {"converged": False, "reason": str(e), "parameters": {}}
    step("clusters")
    if "Z" in tables["profiles"]:
        tables["clusters"] = run.clusters()
    step("kinetic theory")
    if plan.axis != "r":
        tables["kinetic"] = run.kinetic(bins=plan.bins, range=plan.range, axis=plan.axis, small=plan.small,
                                        large=plan.large)
    step("grid map")
    tables["grid"] = run.profiles(grid=plan.grid, bins=plan.bins, range=plan.range, bins2=plan.bins2,
                                  range2=plan.range2)
    step("continuum fit")
    with tempfile.TemporaryDirectory(prefix="demix-report-") as d:
        if plan.axis == "y" and plan.scenario == "chute":
            path = os.path.join(d, "map.csv")
            write_csv(tables["space_time"], path)
            fits["continuum"] = demix.continuum.fit(map=path, species=plan.large, q0=1e-3, D0=1e-6,
                                                    start_from_first_frame=True, bootstrap=20, residuals=True)
        else:
            gm = run.space_time(window=plan.window, grid=plan.grid, bins=plan.bins, range=plan.range, bins2=plan.bins2,
                                range2=plan.range2)
            path = os.path.join(d, "grid_map.csv")
            write_csv(gm, path)
            fits["continuum"] = demix.continuum.fit2d(map=path, species=plan.large, q0=1e-3, D0=1e-6,
                                                      start_from_first_frame=True, bootstrap=0, residuals=True)
        tables["continuum"] = fits["continuum"].pop("residuals")
        if plan.scenario == "chute" and "sigma_k_yy" in tables["profiles"]:
            path = os.path.join(d, "profiles.csv")
            write_csv(tables["profiles"], path)
            # Fig 6.5: the bulk between the wall layers (two large diameters from each wall).
            d_max = float(max(cfg.get("mixture", {}).get("diameters", [0.003])))
            inner = (plan.range[0] + 2 * d_max, plan.range[1] - 2 * d_max)
            fits["sigma_k"] = demix.profile_fit(path, y="sigma_k_yy", model="exp", center=0.0, range=inner)
            fits["sigma_k"]["curve"] = dict(fits["sigma_k"]["curve"])
    if plan.erf:
        step("shear band")
        tables["erf"], fits["erf"], tables["erf_grid"] = run.erf(**plan.erf)
    return plan, tables, fits


def _pairs(p: dict, species: list[str]) -> list[str]:
    return [f"{a}_{b}" for i, a in enumerate(species) for b in species[i:] if f"sigma_c_yy_{a}_{b}" in p]


def make_figures(plan: Plan, tables: dict, fits: dict) -> list[Figure]:
    """Every figure of the report for the scenario, from the collected tables."""
    out: list[Figure] = []
    p = tables["profiles"]
    coord = "bin_center"
    xl = plan.coord_label
    sp = plan.species
    v = plan.velocity

    def add(name, title, caption, fig, data):
        out.append(Figure(name, title, caption, fig, data))

    add("thermo", "Thermo history", "Energies, mean velocity and contact count of the flowing particles "
        "(thermo.csv).", figs.thermo(tables["thermo"]), ["thermo"])
    add("profiles_time", "Concentration and solids fraction over time",
        f"φ of {plan.large} and f_mix per window of {plan.window:.3g} s [3.16], [3.20].",
        figs.profiles_over_time(tables["space_time"], coord, xl, plan.large), ["space_time"])
    add("space_time", "Space–time map", f"φ of {plan.large} over time and {plan.axis}.",
        figs.space_time(tables["space_time"], coord, xl, plan.large), ["space_time"])
    add("segregation_index", "Segregation index", "σ̄(t) and the fit σ_F − σ_δ exp(−t/τ) (SPEC §3.3).",
        figs.segregation_index(tables["index"], fits.get("index")), ["index"])
    vel = [(f"{v}_mix", "mixture")] + [(f"{v}_{s}", s) for s in sp]
    name = "u_θ" if plan.axis == "r" else f"{v}"
    add("velocity", "Velocity profile", f"Streamwise mean velocity {name} of the mixture and of each species [3.17].",
        figs.species_profiles(p, xl, sp, vel, f"{name} (m/s)", "streamwise velocity [3.17], [3.21]"), ["profiles"])
    add("temperature", "Granular temperature", "Kinematic temperature T = ⟨u'u'⟩/3 per species [3.19].",
        figs.species_profiles(p, xl, sp, [("T_mix", "mixture")] + [(f"T_{s}", s) for s in sp], "T (m²/s²)",
                              "granular temperature [3.19]"), ["profiles"])
    if "Z" in p:
        add("coordination", "Coordination number", "Mean number of contacts per particle (SPEC §3.3).",
            figs.species_profiles(p, xl, sp, [("Z", "Z")], "Z", "coordination number"), ["profiles"])
    add("stress", "Stresses", "Contact stress with its species and pair-type split [6.23]–[6.25] (Fig 6.6a); "
        "kinetic stress with its species split (Fig 6.5).",
        figs.stresses(p, xl, sp, _pairs(p, sp), fits.get("sigma_k")), ["profiles"])
    add("partition", "Partition coefficients", "R^{c,i} and R^{k,i} (§3.2).", figs.partition(p, xl, sp),
        ["profiles"])
    if "clusters" in tables:
        add("clusters", "Largest contact cluster", "N_cm/N over time (SPEC §3.3).", figs.clusters(tables["clusters"]),
            ["clusters"])
    if "kinetic" in tables:
        add("kinetic", "Kinetic theory", "Predicted v_s − v_l [4.1]–[4.14] beside the measured one (§3.4); the "
            "axes span the inner bins (the predictions in the bins at the walls may lie beyond).",
            figs.kinetic(tables["kinetic"], xl), ["kinetic"])
    cont = fits.get("continuum", {})
    if plan.scenario == "chute":
        add("continuum", "Continuum model", "The DEM map beside the fitted 1-D model [7.1]–[7.3].",
            figs.continuum_1d(tables["continuum"], xl, plan.large, cont), ["continuum"])
    else:
        add("continuum", "Continuum model", "The DEM grid map beside the fitted 2-D model (SPEC §4).",
            figs.continuum_2d(tables["continuum"], "x", xl, plan.large, cont), ["continuum"])
    gx = "r_center" if plan.axis == "r" else "y_center"
    add("flow_map", "Section map", f"φ of {plan.large} over the {'r' if plan.axis == 'r' else 'y'}–z section with the "
        "mean flow as arrows (Figs 4.5, 4.13).",
        figs.flow_map(tables["grid"], gx, xl, *plan.arrows, plan.large), ["grid"])
    if "erf" in tables:
        add("shear_band", "Shear band", "ω̄/Ω(r) at several heights with the erf fits [2.1]; R_c(z) against [2.2].",
            figs.erf_profiles(tables["erf_grid"], tables["erf"]), ["erf", "erf_grid"])
    return out


def render_views(run_dir: str, plan: Plan, out_dir: str, frames: int) -> list[dict]:
    """Species-coloured renders of the last of the run's `frames` snapshots (`demix image render`)."""
    done = []
    n = frames
    for view in plan.render:
        with tempfile.TemporaryDirectory(prefix="demix-render-") as d:
            args = ["image", "render", run_dir, "--out", d, "--quiet", "--colours", "0072b2,e69f00,7f7f7f", "--shading",
                    "--every", str(max(1, n - 1))] + [str(a) for a in view["args"]]
            demix.command(args)
            frames = sorted(f for f in os.listdir(d) if f.startswith("frame_") and f.endswith(".png"))
            name = f"render_{view['name']}.png"
            shutil.copyfile(os.path.join(d, frames[-1]), os.path.join(out_dir, name))
            done.append(dict(file=name, title=view["title"]))
    return done


def _param(fit: dict | None, key: str):
    if not fit:
        return None, None
    par = fit.get("parameters", {})
    if isinstance(par, dict) and key in par:
        v = par[key] or {}
        return v.get("value"), v.get("error")
    return fit.get(key), fit.get(f"{key}_std_error")


def key_numbers(run: demix.Run, cfg: dict, plan: Plan, tables: dict, fits: dict) -> list[dict]:
    """The table of the page: run parameters, steady velocities, fitted constants."""
    rows = []

    def row(group, name, value, unit="", error=None, converged=None, note=""):
        rows.append(dict(group=group, name=name, value=value, error=error, unit=unit, converged=converged, note=note))

    r = cfg["run"]
    row("run", "scenario", plan.scenario)
    row("run", "duration", r.get("duration"), "s")
    row("run", "time step", r.get("dt"), "s")
    f0 = run.frame(-1)
    row("run", "flowing particles", int(np.sum(f0["motion"] < 0)))
    row("run", "species (small, large)", f"{plan.small}, {plan.large}")
    row("run", "diameters", ", ".join(f"{d * 1e3:g}" for d in cfg.get("mixture", {}).get("diameters", [])), "mm")
    row("run", "analysed from", plan.t_from, "s")
    th = tables["thermo"]
    half = th["time"] >= 0.5 * (th["time"][0] + th["time"][-1])
    for comp in ("mean_vx", "mean_vy", "mean_vz"):
        row("steady state (second half)", comp, float(np.mean(th[comp][half])), "m/s",
            error=float(np.std(th[comp][half])), note="± standard deviation over the thermo rows")
    p = tables["profiles"]
    if "mu" in p:
        row("steady state (second half)", "bulk μ = |τ|/P (median over bins)", float(np.nanmedian(p["mu"])))
    fi = fits.get("index")
    for key, unit in (("sigma_F", ""), ("sigma_delta", ""), ("tau", "s")):
        v, e = _param(fi, key)
        row("segregation index fit", key, v, unit, e, fi.get("converged") if fi else None,
            "" if not fi or fi.get("converged") else fi.get("reason", ""))
    c = fits.get("continuum", {})
    for key, unit in (("q", "s"), ("D", "m²/s"), ("s_g", "m/s")):
        if key in c:
            row("continuum fit", key, c.get(key), unit, c.get(f"{key}_std_error"), c.get("converged"),
                "" if c.get("converged") else c.get("reason", ""))
    sk = fits.get("sigma_k")
    if sk:
        for key, unit in (("A", "Pa"), ("B", "1/m")):
            v, e = _param(sk, key)
            row("σ^k_yy = A exp(B|y|) fit", key, v, unit, e, sk.get("converged"),
                "" if sk.get("converged") else sk.get("reason", ""))
    if "erf" in tables:
        t = tables["erf"]
        for j in range(len(t["z_center"])):
            ok = bool(t["converged"][j] > 0.5)
            row("shear band [2.1]", f"R_c at z = {t['z_center'][j] * 1e3:.1f} mm", t["R_c"][j], "m", t["R_c_err"][j], ok,
                f"[2.2]: {t['R_c_pred'][j]:.4g} m")
    return rows


def build(run_dir: str, out_dir: str | None = None, progress: bool = True) -> str:
    """Writes the report; returns the path of its index.html."""
    run_dir = os.path.abspath(run_dir)
    read_config(run_dir)  # a clear error before anything is written
    out_dir = os.path.abspath(out_dir or os.path.join(run_dir, "report"))
    os.makedirs(os.path.join(out_dir, "data"), exist_ok=True)
    t0 = time.time()
    run = demix.open(run_dir)
    plan, tables, fits = collect(run_dir, progress, run)
    for name, t in tables.items():
        write_csv(t, os.path.join(out_dir, "data", f"{name}.csv"))
    with open(os.path.join(out_dir, "data", "fits.json"), "w") as f:
        json.dump(fits, f, indent=2, default=lambda o: o.tolist() if hasattr(o, "tolist") else str(o))
    figures = make_figures(plan, tables, fits)
    _log(progress, f"writing {len(figures)} figures")
    import matplotlib.pyplot as plt

    for fig in figures:
        for ext in ("png", "pdf"):
            fig.figure.savefig(os.path.join(out_dir, f"{fig.name}.{ext}"), dpi=120)
        plt.close(fig.figure)
    _log(progress, "rendering the last snapshot")
    renders = render_views(run_dir, plan, out_dir, len(run)) if plan.render else []
    rows = key_numbers(run, read_config(run_dir), plan, tables, fits)
    page = report_page.html(run_dir, plan, figures, renders, rows, elapsed=time.time() - t0)
    tmp = os.path.join(out_dir, "index.html.tmp")
    with open(tmp, "w") as f:
        f.write(page)
    os.replace(tmp, os.path.join(out_dir, "index.html"))
    _log(progress, f"wrote {os.path.join(out_dir, 'index.html')} ({time.time() - t0:.1f} s)")
    return os.path.join(out_dir, "index.html")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="demix report", description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--out", default=None, help="folder of the report (default RUN_DIR/report)")
    ap.add_argument("--quiet", action="store_true", help="no progress lines")
    a = ap.parse_args(argv)
    try:
        build(a.run_dir, a.out, progress=not a.quiet)
    except demix.InputError as e:
        print(f"demix: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
