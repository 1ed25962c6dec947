"""Tables as CSV and Markdown (written atomically), with numbers formatted for people, and the
mean intervals over seeds that every table and figure quotes."""
from __future__ import annotations

import csv
import math
import os

import numpy as np


def human(v) -> str:
    """A number as a person writes it: 1460, 27400, 3.49, 0.848, 0.00025; NaN -> ''.
    Three significant digits below 100; values that are zero to within rounding noise
    (|v| < 1e-12, e.g. a relative error of -2e-14) print as 0."""
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if not isinstance(v, (float, np.floating)):
        return str(v)
    if not math.isfinite(v):
        return ""
    a = abs(v)
    if a < 1e-12:
        return "0"
    if a >= 100:
        return f"{v:.0f}"
    if a < 1e-4:
        return f"{v:.3g}"
    digits = max(0, 2 - int(math.floor(math.log10(a))))        # three significant digits
    text = f"{v:.{digits}f}"
    return text.rstrip("0").rstrip(".") if "." in text else text


def percent(v) -> str:
    """A relative quantity as a signed percentage with one decimal: -0.0081 -> '-0.8 %'."""
    if not isinstance(v, (float, np.floating, int, np.integer)) or not math.isfinite(v):
        return ""
    p = round(100 * float(v), 1)
    return "0.0 %" if p == 0 else f"{p:+.1f} %"


def _comment_lines(title=None, legend=None, notes=()) -> list:
    """The self-description of a table: its title, one line per column, then notes."""
    out = [title] if title else []
    out += [f"{k}: {v}" for k, v in (legend or {}).items()]
    out += [n for n in notes if n]
    return out


def write_rows(rows, csv_path, md_path=None, columns=None, fmt=None, title=None, legend=None, notes=()):
    """Any list of flat dicts as CSV and (unless ``md_path`` is None) Markdown, atomically.
    CSV keeps 6 significant digits; Markdown uses ``fmt`` (default :func:`human`; a dict
    {column: formatter} sets some columns, the others use :func:`human`). ``title``, ``legend``
    ({column: meaning}) and ``notes`` describe the table: ``# `` comment lines at the top of the
    CSV (read it with :func:`read_rows`, or pandas ``read_csv(path, comment="#")``), and a
    heading and a list under the Markdown table."""
    columns = list(columns or rows[0])
    fmt = fmt or human
    plain = lambda v: ("" if isinstance(v, float) and math.isnan(v) else
                       f"{v:.6g}" if isinstance(v, (float, np.floating)) else str(v))
    tmp = str(csv_path) + ".tmp"
    with open(tmp, "w", newline="") as fh:
        for line in _comment_lines(title, legend, notes):
            fh.write("# " + " ".join(str(line).split()) + "\n")
        w = csv.DictWriter(fh, columns)
        w.writeheader()
        for r in rows:
            w.writerow({k: plain(r.get(k, math.nan)) for k in columns})
    os.replace(tmp, csv_path)
    if md_path is None:
        return
    tmp = str(md_path) + ".tmp"
    with open(tmp, "w") as fh:
        fh.write(markdown(rows, columns, fmt, title, legend, notes))
    os.replace(tmp, md_path)


def read_rows(path) -> list:
    """The rows of a CSV written by :func:`write_rows` (dicts of strings), skipping its ``#``
    comment lines."""
    with open(path, newline="") as fh:
        return list(csv.DictReader(line for line in fh if not line.startswith("#")))


def _describe_md(title=None, legend=None, notes=()):
    head = f"**{title}**\n\n" if title else ""
    tail = "".join(f"- `{k}`: {v}\n" for k, v in (legend or {}).items())
    tail += "".join(f"- {n}\n" for n in notes if n)
    return head, ("\n" + tail if tail else "")


def markdown(rows, columns=None, fmt=None, title=None, legend=None, notes=()) -> str:
    """Flat dicts as a Markdown table; ``fmt``, ``title``, ``legend``, ``notes`` as in
    :func:`write_rows`."""
    columns = list(columns or rows[0])
    fmt = fmt or human
    cell = lambda k, v: (fmt[k] if isinstance(fmt, dict) and k in fmt else
                         human if isinstance(fmt, dict) else fmt)(v)
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(cell(k, r.get(k, math.nan)) for k in columns) + " |" for r in rows]
    head, tail = _describe_md(title, legend, notes)
    return head + "\n".join(lines) + "\n" + tail


def write_markdown(rows, path, title=None, legend=None, notes=()):
    """Pre-formatted rows (strings) as a Markdown table (atomic), with an optional title, a
    legend of the columns present and notes."""
    cols = list(rows[0])
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(str(r.get(c, "")) for c in cols) + " |" for r in rows]
    head, tail = _describe_md(title, {k: v for k, v in (legend or {}).items() if k in cols}, notes)
    tmp = str(path) + ".tmp"
    with open(tmp, "w") as fh:
        fh.write(head + "\n".join(lines) + "\n" + tail)
    os.replace(tmp, path)


MIN_SEEDS = 3          # fewer finite values than this: a mean, no interval (too few to say)
INTERVALS = {
    "t": "Student-t 95 % interval of the arithmetic mean over seeds",
    "log-t": ("95 % interval of the geometric mean over seeds: Student t on the logarithms, "
              "back-transformed (positive for a positive quantity)"),
}


def mean_interval(x, level=0.95, method="t", min_n=2):
    """(mean, low, high, n) of the finite values of ``x``; the one home of the seed intervals.

    ``method="t"``: the arithmetic mean with its Student-t interval. ``method="log-t"`` (for a
    positive quantity: a speed, a modulus, a ratio of two): the geometric mean, and the Student-t
    interval of the mean of the logarithms taken back by exp, so the interval stays above zero
    and is asymmetric as the spread of a positive quantity is; a value <= 0 is an error.
    n = 0: all NaN; n < ``min_n`` (at least 2): the mean with a NaN interval (too few values to
    say anything about their spread; :data:`MIN_SEEDS` for the sweep tables)."""
    from scipy import stats
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    n = x.size
    if not 0.0 < level < 1.0:
        raise ValueError(f"mean_interval: level = {level!r}; need 0 < level < 1")
    if method not in INTERVALS:
        raise ValueError(f"mean_interval: method = {method!r}; one of {sorted(INTERVALS)}")
    if method == "log-t" and (x <= 0).any():
        raise ValueError(f"mean_interval: method 'log-t' needs positive values, got {x[x <= 0][:3]}")
    if n == 0:
        return math.nan, math.nan, math.nan, 0
    y = np.log(x) if method == "log-t" else x
    m = float(y.mean())
    back = math.exp if method == "log-t" else float
    if n < max(2, int(min_n)):
        return back(m), math.nan, math.nan, n
    h = float(stats.t.ppf(0.5 + level / 2, n - 1) * y.std(ddof=1) / math.sqrt(n))
    return back(m), back(m - h), back(m + h), n


def _decimals(v, sig=3) -> int:
    """Decimals that give ``v`` ``sig`` significant digits (none at 10^sig and above)."""
    a = abs(v)
    if not math.isfinite(a) or a == 0:
        return 0
    return max(0, sig - 1 - int(math.floor(math.log10(a))))


def interval_cell(m, lo, hi, n, sig=3) -> str:
    """A mean, its interval and its count as one Markdown cell, all to the decimals of the mean
    (three significant digits): ``1542 [1489, 1600] (n 5)``; below :data:`MIN_SEEDS` values
    ``1542 (n 2: too few for an interval)``; no value: empty."""
    if not n or not math.isfinite(m):
        return ""
    d = _decimals(m, sig)
    f = lambda v: f"{v:.{d}f}"
    if n < MIN_SEEDS or not (math.isfinite(lo) and math.isfinite(hi)):
        return f"{f(m)} (n {n}: too few for an interval)"
    return f"{f(m)} [{f(lo)}, {f(hi)}] (n {n})"
