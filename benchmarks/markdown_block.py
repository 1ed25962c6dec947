"""Generated blocks of BENCHMARKS.md: each benchmark rewrites the block between its own markers,
``<!-- bench-NAME:start -->`` ... ``<!-- bench-NAME:end -->``, and opens it with the date and the
machine's pace (CPU, cores, stream-triad bandwidth, load average), so that figures taken at
different paces are not compared as if they were one machine's."""
from __future__ import annotations

import datetime as _dt
import os
import platform
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PATH = ROOT / "BENCHMARKS.md"


def pace() -> dict:
    """The date and what the machine gives right now."""
    from benchmarks.dem import _cpu, stream_triad
    return {"date": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"), "cpu": _cpu(),
            "cores": os.cpu_count(), "python": platform.python_version(),
            "stream_triad_gb_s": stream_triad(n=10_000_000), "load": os.getloadavg()[0]}


def pace_line(p: dict, command: str) -> str:
    """The block's first line: command, date, machine and its pace; marked when other jobs ran."""
    line = (f"`{command}` — {p['date']}, {p['cpu']} ({p['cores']} cores), Python {p['python']}; "
            f"machine's pace: stream triad {p['stream_triad_gb_s']:.1f} GB/s, load average "
            f"{p['load']:.2f} at the start.")
    if p["load"] > 0.5 * (p["cores"] or 1):
        line += (f" **Taken under load** (other jobs on the {p['cores']} cores): the figures are "
                 "lower bounds.")
    return line


def replace(name: str, lines: list[str], path: Path = PATH) -> None:
    """Put ``lines`` between the markers of block ``name`` (appended at the end if absent)."""
    start, end = f"<!-- bench-{name}:start -->", f"<!-- bench-{name}:end -->"
    block = "\n".join([start, "", *lines, "", end])
    text = path.read_text() if path.exists() else "# Benchmarks\n"
    if start in text and end in text:
        text = text[:text.index(start)] + block + text[text.index(end) + len(end):]
    else:
        text = text.rstrip() + "\n\n" + block + "\n"
    path.write_text(text)
    print(f"updated {path} ({name})")
