"""A small TOML writer for run files given as dicts (Python 3.11 reads TOML, it does not write it).

Tables of scalars (bool, int, float, str), arrays of scalars and nested tables: what run files
and continuum configurations contain.
"""

from __future__ import annotations

import math


def _scalar(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_scalar(x) for x in v) + "]"
    if hasattr(v, "tolist"):  # numpy scalars and arrays
        return _scalar(v.tolist())
    raise TypeError(f"cannot write {type(v).__name__} {v!r} to TOML")


def _key(k: str) -> str:
    return k if k and all(c.isalnum() or c in "-_" for c in k) else _scalar(str(k))


def dumps(doc: dict) -> str:
    """TOML text of a dict of tables."""
    lines: list[str] = []

    def table(prefix: list[str], t: dict) -> None:
        scalars = [(k, v) for k, v in t.items() if not isinstance(v, dict)]
        tables = [(k, v) for k, v in t.items() if isinstance(v, dict)]
        if prefix and (scalars or not tables):
            lines.append("[" + ".".join(_key(p) for p in prefix) + "]")
        for k, v in scalars:
            lines.append(f"{_key(k)} = {_scalar(v)}")
        if scalars:
            lines.append("")
        for k, v in tables:
            table(prefix + [str(k)], v)

    table([], doc)
    return "\n".join(lines) + "\n"
