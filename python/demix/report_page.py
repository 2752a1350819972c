"""index.html of ``demix report``: the figures and the key numbers, as one offline page (images
relative, no script or style from the network). A small inline script checks on load that every
image decoded and marks the page (``data-images-loaded``, ``data-errors``), which the browser test
reads and a reader sees as a warning line when a figure is missing."""

from __future__ import annotations

import datetime as _dt
import html as _html
import math
import os

CSS = """
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1200px; color: #111; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 1.6em; border-bottom: 1px solid #999; }
table { border-collapse: collapse; font-size: 0.9em; }
td, th { border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: left; }
td.num { text-align: right; font-family: monospace; }
.bad { color: #a00; font-weight: bold; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #333; }
#check { display: none; color: #a00; font-weight: bold; }
"""

SCRIPT = """
(function () {
  var errors = [];
  window.addEventListener('error', function (e) {
    errors.push(e.message || ((e.target && e.target.src) ? 'failed to load ' + e.target.src : 'error'));
    document.body.setAttribute('data-errors', String(errors.length));
  }, true);
  window.addEventListener('load', function () {
    var imgs = document.images, ok = 0;
    for (var i = 0; i < imgs.length; i++) if (imgs[i].complete && imgs[i].naturalWidth > 0) ok++;
    document.body.setAttribute('data-images-loaded', ok + '/' + imgs.length);
    document.body.setAttribute('data-errors', String(errors.length));
    if (ok < imgs.length || errors.length) {
      var c = document.getElementById('check');
      c.textContent = (imgs.length - ok) + ' of ' + imgs.length + ' figures did not load. ' + errors.join('; ');
      c.style.display = 'block';
    }
  });
})();
"""


def _fmt(v) -> str:
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int,)) and not isinstance(v, bool):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            return "nan"
        return f"{v:.4g}"
    return _html.escape(str(v))


def _rows(rows: list[dict]) -> str:
    out = ["<table><tr><th>group</th><th>quantity</th><th>value</th><th>± error</th><th>unit</th>"
           "<th>converged</th><th>note</th></tr>"]
    for r in rows:
        conv = r["converged"]
        conv_cell = "" if conv is None else ("yes" if conv else '<span class="bad">no</span>')
        out.append(f"<tr><td>{_html.escape(r['group'])}</td><td>{_html.escape(r['name'])}</td>"
                   f"<td class=\"num\">{_fmt(r['value'])}</td><td class=\"num\">{_fmt(r['error'])}</td>"
                   f"<td>{_html.escape(r['unit'])}</td><td>{conv_cell}</td><td>{_html.escape(str(r['note']))}</td></tr>")
    out.append("</table>")
    return "\n".join(out)


def html(run_dir: str, plan, figures, renders, rows, elapsed: float) -> str:
    title = f"demix report: {os.path.basename(run_dir.rstrip('/'))}"
    parts = [f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{_html.escape(title)}</title>
<meta name="viewport" content="width=device-width, initial-scale=1">
<style>{CSS}</style><script>{SCRIPT}</script></head>
<body>
<h1>{_html.escape(title)}</h1>
<p id="check"></p>
<p>Scenario <b>{_html.escape(plan.scenario)}</b>; run directory <code>{_html.escape(run_dir)}</code>;
analysed from t = {plan.t_from:.6g} s, {plan.bins} bins along {plan.axis} over
[{plan.range[0] * 1e3:.4g}, {plan.range[1] * 1e3:.4g}] mm. Written {_dt.datetime.now().isoformat(timespec='seconds')}
in {elapsed:.1f} s. The tables behind every figure are in <a href="data/">data/</a> (CSV) and
<a href="data/fits.json">data/fits.json</a>; each figure is also a PDF.</p>
<h2>Key numbers</h2>
{_rows(rows)}
"""]
    for f in figures:
        data = ", ".join(f'<a href="data/{d}.csv">{d}.csv</a>' for d in f.data)
        parts.append(f"""<h2>{_html.escape(f.title)}</h2>
<figure><img src="{f.name}.png" alt="{_html.escape(f.title)}">
<figcaption>{_html.escape(f.caption)} <a href="{f.name}.pdf">PDF</a> · data: {data}</figcaption></figure>""")
    if renders:
        parts.append("<h2>Rendered views of the last snapshot</h2>")
        for r in renders:
            parts.append(f"""<figure><img src="{r['file']}" alt="{_html.escape(r['title'])}">
<figcaption>{_html.escape(r['title'])}; species coloured (blue: small, orange: large, grey: prescribed).
</figcaption></figure>""")
    parts.append("</body></html>\n")
    return "\n".join(parts)
