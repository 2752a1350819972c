"""`demix report` (test 1 and 2 of the report + Python issue): every figure of the scenario is
written (PNG and PDF), index.html loads in headless Chromium with every image decoded and no
console error (a screenshot is kept), and what each figure plots equals the analysis output of
the command line for the same options."""

import os
import re
import shutil
import subprocess
import tomllib

import numpy as np
import pytest

import demix
from demix import report
from demix.continuum import read_csv
from conftest import run_cli

EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "quick")

#: The figures each scenario's report must hold (docs/report.md).
EVERY_RUN = ["thermo", "profiles_time", "space_time", "segregation_index", "velocity", "temperature",
             "coordination", "stress", "partition", "clusters", "continuum", "flow_map"]
FIGURES = {
    "chute": EVERY_RUN + ["kinetic"],
    "parallel_split_bottom": EVERY_RUN + ["kinetic"],
    "circular_split_bottom": EVERY_RUN + ["shear_band"],
}
RENDERS = ["render_top.png", "render_section.png"]


def short_example(name, tmp_path, duration, snapshot, settle=None):
    """An example of examples/quick cut short (duration, snapshot interval), with contacts."""
    with open(os.path.join(EXAMPLES, name), "rb") as f:
        doc = tomllib.load(f)
    doc["run"]["duration"] = duration
    doc["output"].update(snapshot_interval=snapshot, thermo_interval=snapshot / 4, contacts=True)
    if settle:
        doc["filling"].update(settle)
    path = tmp_path / name
    path.write_text(demix._toml_dumps(doc))
    return path


def browser_check(index, screenshot):
    """Loads index.html in headless Chromium (no network): the page's own check attributes, the
    console errors Chromium logs, and a screenshot."""
    chromium = shutil.which("chromium")
    assert chromium, "chromium (Debian package) is required: scripts/install-deps.sh installs it"
    common = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
              "--proxy-server=127.0.0.1:9", "--enable-logging=stderr", "--v=0", "--virtual-time-budget=10000"]
    url = "file://" + os.path.abspath(index)
    p = subprocess.run(common + ["--dump-dom", url], capture_output=True, text=True, timeout=180)
    body = re.search(r"<body([^>]*)>", p.stdout)
    assert body, p.stderr[-2000:]
    attrs = dict(re.findall(r'data-([a-z-]+)="([^"]*)"', body.group(1)))
    console = [ln for ln in p.stderr.splitlines() if "CONSOLE" in ln and ("rror" in ln or "Uncaught" in ln)]
    s = subprocess.run(common + ["--window-size=1280,3000", f"--screenshot={screenshot}", url], capture_output=True,
                       text=True, timeout=180)
    assert os.path.getsize(screenshot) > 10000, s.stderr[-2000:]
    return attrs, console


@pytest.mark.parametrize("example,duration,snapshot,settle", [
    ("chute.toml", 0.004, 0.0005, None),
    ("parallel_split_bottom.toml", 0.004, 0.0005, dict(min_time=0.01, kinetic_energy=1e-7)),
    ("parallel_split_bottom_soft.toml", 0.04, 0.005, dict(min_time=0.01, kinetic_energy=1e-7)),
    ("circular_split_bottom.toml", 0.04, 0.005, dict(min_time=0.01, kinetic_energy=1e-7)),
])
def test_report_of_each_quick_example(demix_bin, tmp_path, example, duration, snapshot, settle):
    config = short_example(example, tmp_path, duration, snapshot, settle)
    run_dir = tmp_path / "run"
    run_cli(demix_bin, "run", config, "--out", run_dir, "--quiet")
    p = run_cli(demix_bin, "report", run_dir)
    assert "demix report: [1/" in p.stderr  # progress lines
    out = run_dir / "report"
    scenario = tomllib.loads((run_dir / "config.toml").read_text())["run"]["scenario"]
    for name in FIGURES[scenario]:
        for ext in ("png", "pdf"):
            assert (out / f"{name}.{ext}").stat().st_size > 1000, f"{name}.{ext}"
    for name in RENDERS:
        assert (out / name).stat().st_size > 500, name
    page = (out / "index.html").read_text()
    for name in FIGURES[scenario]:
        assert f'src="{name}.png"' in page
    assert "http://" not in page and "https://" not in page  # offline: nothing from the network
    screenshot = tmp_path / f"report-{example.removesuffix('.toml')}.png"
    attrs, console = browser_check(out / "index.html", screenshot)
    n = len(FIGURES[scenario]) + len(RENDERS)
    assert attrs.get("images-loaded") == f"{n}/{n}", attrs
    assert attrs.get("errors") == "0", attrs
    assert not console, console
    keep = os.environ.get("DEMIX_REPORT_SCREENSHOTS")  # ctest: build-tests/report-screenshots
    if keep:
        os.makedirs(keep, exist_ok=True)
        shutil.copyfile(screenshot, os.path.join(keep, screenshot.name))
    if scenario == "circular_split_bottom":
        check_shear_band_figure(demix_bin, run_dir, tmp_path)


def check_shear_band_figure(demix_bin, run_dir, tmp_path):
    """The shear-band figure plots `analyze erf`'s grid ω̄/Ω(r) and its R_c(z) table."""
    plan, tables, fits = report.collect(str(run_dir), progress=False)
    fig = {f.name: f.figure for f in report.make_figures(plan, tables, fits)}["shear_band"]
    e = plan.erf
    out, grid = tmp_path / "erf.csv", tmp_path / "grid.csv"
    run_cli(demix_bin, "analyze", "erf", run_dir, "--out", out, "--grid", grid, "--quiet", "--r-bins", e["r_bins"],
            "--r-range", *e["r_range"], "--z-bins", e["z_bins"], "--z-range", *e["z_range"], "--omega", e["omega"],
            "--fill-height", e["fill_height"], "--split", e["split"])
    g, t = read_csv(grid), read_csv(out)
    lines = _lines(fig)
    for z in np.unique(g["z_center"]):
        label = f"z = {z * 1e3:.1f} mm"
        if label in lines:
            rows = g["z_center"] == z
            np.testing.assert_allclose(lines[label].get_xdata(), g["r_center"][rows] * 1e3, rtol=1e-12)
            np.testing.assert_allclose(lines[label].get_ydata(), g["omega_ratio"][rows], rtol=1e-12, equal_nan=True)
    pred = lines["prediction [2.2]"]
    np.testing.assert_allclose(pred.get_xdata(), t["R_c_pred"] * 1e3, rtol=1e-12)
    np.testing.assert_allclose(pred.get_ydata(), t["z_center"] * 1e3, rtol=1e-12)


def _lines(fig):
    return {ln.get_label(): ln for ax in fig.axes for ln in ax.get_lines()}


def test_figures_plot_the_analysis_output(demix_bin, tiny_run, tmp_path):
    """The arrays handed to matplotlib equal the CSV of `demix analyze` for the report's options."""
    plan, tables, fits = report.collect(str(tiny_run), progress=False)
    figures = {f.name: f.figure for f in report.make_figures(plan, tables, fits)}
    lo, hi = plan.range
    base = ["--axis", plan.axis, "--bins", plan.bins, "--range", lo, hi]
    out = tmp_path / "p.csv"
    run_cli(demix_bin, "analyze", tiny_run, "--out", out, "--quiet", *base, "--flow", plan.flow, "--check-balance",
            "--gravity", *plan.gravity)
    cli = read_csv(out)

    def same(line, xcol, ycol, table, scale=1e3):
        np.testing.assert_allclose(line.get_xdata(), table[xcol] * scale, rtol=1e-9, err_msg=xcol)
        np.testing.assert_allclose(line.get_ydata(), table[ycol], rtol=2e-9, equal_nan=True, err_msg=ycol)

    large, small = plan.large, plan.small
    vel = _lines(figures["velocity"])
    same(vel["mixture"], "bin_center", "w_mix", cli)
    same(vel[large], "bin_center", f"w_{large}", cli)
    same(_lines(figures["temperature"])[small], "bin_center", f"T_{small}", cli)
    same(_lines(figures["coordination"])["Z"], "bin_center", "Z", cli)
    st = _lines(figures["stress"])
    same(st["σ^c_yy (all)"], "bin_center", "sigma_c_yy", cli)
    same(st[f"pairs {small}–{large}"], "bin_center", f"sigma_c_yy_{small}_{large}", cli)
    same(st[f"σ^k_yy of {large}"], "bin_center", f"sigma_k_yy_{large}", cli)
    same(_lines(figures["partition"])[f"R^c of {large}"], "bin_center", f"R_c_{large}", cli)

    run_cli(demix_bin, "analyze", "index", tiny_run, "--out", out, "--quiet", *base, "--species", large, "--fit", "one",
            "--json", tmp_path / "fit.json")
    same(_lines(figures["segregation_index"])["σ̄(t) measured"], "time", "sigma", read_csv(out), scale=1)
    run_cli(demix_bin, "analyze", "clusters", tiny_run, "--out", out, "--quiet")
    same(figures["clusters"].axes[0].get_lines()[0], "time", "largest_fraction", read_csv(out), scale=1)
    run_cli(demix_bin, "analyze", "kinetic", tiny_run, "--out", out, "--quiet", *base, "--small", small, "--large",
            large)
    kt = _lines(figures["kinetic"])
    same(kt["kinetic theory [4.11]"], "bin_center", "v_rel_pred", read_csv(out))
    same(kt["measured v̄_s − v̄_l"], "bin_center", "v_rel_meas", read_csv(out))

    # The section map: φ_large of `analyze --grid y,z` (the mesh) and the arrows (v_mix, w_mix).
    run_cli(demix_bin, "analyze", tiny_run, "--out", out, "--quiet", "--grid", plan.grid, "--bins", plan.bins,
            "--range", lo, hi, "--bins2", plan.bins2, "--range2", *plan.range2)
    g = read_csv(out)
    ax = figures["flow_map"].axes[0]
    ys, zs = np.unique(g["y_center"]), np.unique(g["z_center"])
    mesh = np.asarray(ax.collections[0].get_array()).reshape(len(zs), len(ys))
    cells = mesh[np.searchsorted(zs, g["z_center"]), np.searchsorted(ys, g["y_center"])]
    np.testing.assert_allclose(cells, g[f"phi_{large}"], rtol=2e-9, equal_nan=True)
    arrows = [c for c in ax.collections if c.__class__.__name__ == "Quiver"][0]
    np.testing.assert_allclose(arrows.U, np.nan_to_num(g["v_mix"]), rtol=2e-9, atol=1e-15)
    np.testing.assert_allclose(arrows.V, np.nan_to_num(g["w_mix"]), rtol=2e-9, atol=1e-15)

    run_cli(demix_bin, "analyze", tiny_run, "--out", out, "--quiet", *base, "--window", plan.window)
    m = read_csv(out)
    mesh = figures["space_time"].axes[0].collections[0]
    times, centres = np.unique(m["t"]), np.unique(m["bin_center"])
    grid = np.asarray(mesh.get_array()).reshape(len(centres), len(times))
    for k, t in enumerate(times):
        rows = m["t"] == t
        np.testing.assert_allclose(grid[:, k], m[f"phi_{large}"][rows], rtol=2e-9)


def test_run_with_report_writes_it_at_the_end(demix_bin, tiny_config, tmp_path):
    """`demix run CONFIG --out DIR --report`: the run, then DIR/report/index.html with its figures."""
    out = tmp_path / "run"
    run_cli(demix_bin, "run", tiny_config, "--out", out, "--quiet", "--report")
    page = (out / "report" / "index.html").read_text()
    for name in FIGURES["chute"]:
        assert (out / "report" / f"{name}.png").is_file(), name
        assert f'src="{name}.png"' in page
    assert (out / "report" / "data" / "profiles.csv").is_file()
    # Bad input to the report: exit code 2 and the message of the package.
    p = run_cli(demix_bin, "report", tmp_path / "no-such-run", check=False)
    assert p.returncode == 2 and "demix: error:" in p.stderr and "no-such-run" in p.stderr
