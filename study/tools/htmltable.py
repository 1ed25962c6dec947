"""Tables as small self-contained HTML pages, for the Snakemake report (which embeds an
``.html`` result in a frame, where a CSV or Markdown file is only a download link).

One converter for every table of the study: :func:`to_html` turns a Markdown file (headings,
paragraphs, bullet lists and pipe tables, as ``study.tools.tables`` writes them) or a CSV file (its
leading ``#`` lines are its title and legend) into an HTML fragment; :func:`page` wraps a
fragment, with its caption, into a page that needs nothing else (inline style, no script,
ASCII only, so the frame's character set does not matter). The converter knows nothing about
any particular table: columns, titles and legends are whatever the file holds.
"""
from __future__ import annotations

import base64
import csv
import html
import io
import os
import re
from pathlib import Path

BODY_STYLE = """
body { margin: 0; padding: 12px 16px; background: #fff; }
"""
STYLE = """
.bw { font: 14px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif; color: #1e293b; }
.bw h1 { font-size: 1.3em; margin: 0.2em 0 0.4em; }
.bw h2 { font-size: 1.12em; margin: 1.1em 0 0.4em; }
.bw h3, .bw h4 { font-size: 1em; margin: 1em 0 0.3em; }
.bw p, .bw ul { margin: 0.35em 0 0.7em; max-width: 75em; }
.bw code { font-size: 0.92em; background: #f1f5f9; padding: 0 0.2em; border-radius: 3px; }
.bw .caption { color: #334155; border-left: 3px solid #94a3b8; padding-left: 0.7em; margin-bottom: 1em; }
.bw .caption p { margin: 0.2em 0 0.5em; }
.bw .scroll { overflow-x: auto; margin: 0.4em 0 1em; }
.bw table.data { border-collapse: collapse; width: 100%; font-size: 13px; }
.bw table.data th, .bw table.data td { border: 1px solid #cbd5e1; padding: 3px 7px; vertical-align: top; }
.bw table.data th { background: #e2e8f0; text-align: left; font-weight: 600; position: sticky; top: 0; }
.bw table.data td { white-space: nowrap; }
.bw table.data td.text { white-space: normal; min-width: 8em; }
.bw table.data td.num { text-align: right; font-variant-numeric: tabular-nums; }
.bw table.data tbody tr:nth-child(even) td { background: #f8fafc; }
.bw img.figure { display: block; max-width: 100%; max-height: 80vh; width: auto; height: auto; margin: 0.4em 0 1em; }
"""

_NUMBER = re.compile(r"^[-+\u2212]?(\d[\d,]*\.?\d*|\.\d+)([eE][-+]?\d+)?\s*%?(\s*\(n?\s*\d+\))?$"
                     r"|^[-+]?\d[\d.]*\s*\[[^\]]*\]$|^[-+\d.]+\.\.[-+\d.]+$")


def esc(text) -> str:
    return html.escape(str(text), quote=True)


def inline(text: str) -> str:
    """Markdown inline markup of the study's tables: `code`, **strong**, *emphasis*, [a](b);
    everything else escaped. Underscores are left alone (column names use them)."""
    parts = re.split(r"(`[^`]*`)", text)
    out = []
    for p in parts:
        if len(p) >= 2 and p.startswith("`") and p.endswith("`"):
            out.append(f"<code>{esc(p[1:-1])}</code>")
            continue
        s = esc(p)
        s = re.sub(r"\*\*(\S(?:.*?\S)?)\*\*", r"<strong>\1</strong>", s)
        s = re.sub(r"(?<![\w*])\*(\S(?:[^*]*?\S)?)\*(?![\w*])", r"<em>\1</em>", s)
        s = re.sub(r"\[([^\]]+)\]\(([^)\s]+)\)", r'<a href="\2">\1</a>', s)
        out.append(s)
    return "".join(out)


def _cells(line: str) -> list[str]:
    """The cells of a Markdown pipe-table row (``\\|`` is a literal bar)."""
    s = line.strip()
    if s.startswith("|"):
        s = s[1:]
    if s.endswith("|") and not s.endswith("\\|"):
        s = s[:-1]
    return [c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", s)]


def _is_rule(line: str) -> bool:
    cells = _cells(line)
    return bool(cells) and all(re.fullmatch(r":?-{1,}:?", c.replace(" ", "")) for c in cells)


def table(header: list[str], rows: list[list[str]], markup=inline) -> str:
    """An HTML table: numeric columns right-aligned, long text columns allowed to wrap."""
    width = max([len(header)] + [len(r) for r in rows]) if (header or rows) else 0
    header = list(header) + [""] * (width - len(header))
    rows = [list(r) + [""] * (width - len(r)) for r in rows]
    kind = []
    for j in range(width):
        col = [r[j] for r in rows if r[j].strip()]
        if col and all(_NUMBER.match(c.strip()) for c in col):
            kind.append("num")
        elif col and max(len(c) for c in col) > 24:      # long cells may wrap
            kind.append("text")
        else:
            kind.append("")
    cls = lambda j: f' class="{kind[j]}"' if kind[j] else ""
    head = "".join(f"<th>{markup(h)}</th>" for h in header)
    body = "\n".join("<tr>" + "".join(f"<td{cls(j)}>{markup(c)}</td>" for j, c in enumerate(r)) + "</tr>"
                     for r in rows)
    return (f'<div class="scroll"><table class="data">\n<thead><tr>{head}</tr></thead>\n'
            f"<tbody>\n{body}\n</tbody></table></div>")


def markdown_to_html(text: str, shift: int = 0) -> str:
    """Markdown (headings, paragraphs, bullet lists, pipe tables) as an HTML fragment; headings
    ``shift`` levels down (a table's title under a page's own)."""
    lines = text.splitlines()
    out, para, items = [], [], []

    def flush():
        if para:
            out.append("<p>" + inline(" ".join(para)) + "</p>")
            para.clear()
        if items:
            out.append("<ul>" + "".join(f"<li>{inline(i)}</li>" for i in items) + "</ul>")
            items.clear()

    i = 0
    while i < len(lines):
        line = lines[i]
        s = line.strip()
        if s.startswith("|") and i + 1 < len(lines) and _is_rule(lines[i + 1]):
            flush()
            header = _cells(s)
            rows = []
            i += 2
            while i < len(lines) and lines[i].strip().startswith("|"):
                rows.append(_cells(lines[i]))
                i += 1
            out.append(table(header, rows))
            continue
        m = re.match(r"^(#{1,6})\s+(.*?)\s*#*\s*$", s)
        if m:
            flush()
            level = min(len(m.group(1)) + shift, 6)
            out.append(f"<h{level}>{inline(m.group(2))}</h{level}>")
        elif re.match(r"^[-*]\s+", s):
            if para:
                flush()
            items.append(re.sub(r"^[-*]\s+", "", s))
        elif not s:
            flush()
        elif items and line.startswith((" ", "\t")):
            items[-1] += " " + s
        else:
            if items:
                flush()
            para.append(s)
        i += 1
    flush()
    return "\n".join(out)


def csv_to_html(text: str, shift: int = 0) -> str:
    """A CSV table as an HTML fragment: its leading ``#`` lines (title, legend), read as Markdown,
    above the table."""
    lines = text.splitlines()
    notes = []
    while lines and lines[0].startswith("#"):
        notes.append(lines.pop(0)[1:].strip())
    data = list(csv.reader(io.StringIO("\n".join(lines))))
    data = [r for r in data if r]
    out = []
    if notes:
        out.append(markdown_to_html("\n".join(notes), shift))
    if data:
        out.append(table(data[0], data[1:], markup=esc))
    return "\n".join(out)


def to_html(path, shift: int = 0) -> str:
    """The HTML fragment of a table file (``.md`` or ``.csv``), headings ``shift`` levels down."""
    path = Path(path)
    convert = {".csv": csv_to_html, ".md": markdown_to_html, ".markdown": markdown_to_html}.get(path.suffix.lower())
    if convert is None:
        raise ValueError(f"{path}: a table must be .md or .csv, not {path.suffix!r}")
    return convert(path.read_text(encoding="utf-8"), shift)


def rst_to_html(rst: str) -> str:
    """A caption (reStructuredText, as in workflow/report/*.rst) as an HTML fragment."""
    from docutils.core import publish_parts
    from docutils.writers.html5_polyglot import Writer
    return publish_parts(rst, writer=Writer(),
                         settings_overrides={"report_level": 5, "halt_level": 5,
                                             "raw_enabled": False, "file_insertion_enabled": False})["body"]


def data_uri(path, mime="image/png") -> str:
    return f"data:{mime};base64," + base64.b64encode(Path(path).read_bytes()).decode("ascii")


def figure(path, alt="") -> str:
    """An image embedded in the page (no external file)."""
    return f'<img class="figure" alt="{esc(alt)}" src="{data_uri(path)}">'


def page(body: str, title: str = "", caption_html: str = "") -> str:
    """A self-contained HTML page (ASCII: every other character as a reference)."""
    cap = f'<div class="caption">{caption_html}</div>' if caption_html.strip() else ""
    doc = ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
           "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
           f"<title>{esc(title)}</title><style>{BODY_STYLE}{STYLE}</style></head>\n"
           f'<body><main class="bw">\n{cap}\n{body}\n</main></body></html>\n')
    return doc.encode("ascii", "xmlcharrefreplace").decode("ascii")


def write(text: str, path) -> None:
    """Write atomically (temporary name, then rename)."""
    tmp = f"{path}.tmp"
    with open(tmp, "w", encoding="utf-8") as fh:
        fh.write(text)
    os.replace(tmp, path)


def table_page(source, caption_rst: str = "", title: str = "") -> str:
    """The page of one table file with its caption above it."""
    return page(to_html(source), title or Path(source).stem, rst_to_html(caption_rst) if caption_rst else "")


# The headline page is included in the report's front page (workflow/report/workflow.rst, a raw
# HTML block inside the report's narrow description column): these rules widen that column to the
# whole content area and put the workflow diagram below it, not beside it.
HOME_LAYOUT = """
.items-center:has(#bondwave-home) { align-items: flex-start; justify-content: flex-start; }
.items-start:has(#bondwave-home) { flex-direction: column; min-width: 0; }
.py-2:has(#bondwave-home), ul:has(#bondwave-home), .prose:has(#bondwave-home) { max-width: none; width: 100%; min-width: 0; }
#bondwave-home { max-width: 1200px; }
#bondwave-home h1, #bondwave-home h2, #bondwave-home h3 { color: #0f172a; }
#bondwave-home section { margin: 0 0 1.5em; }
#bondwave-home .scroll { max-height: 70vh; overflow: auto; }
#bondwave-home table.data { margin: 0; }
#bondwave-home img.figure { margin: 0.4em 0 0.6em; border: 0; }
#bondwave-home code::before, #bondwave-home code::after { content: none; }
#bondwave-home code { font-weight: normal; color: inherit; }
#bondwave-home details { margin: 0.2em 0 1em; }
#bondwave-home summary { cursor: pointer; color: #334155; }
"""


def home(parts) -> str:
    """The headline page: an HTML fragment (its style scoped to ``#bondwave-home``) that reads
    the same framed as a result and included in the report's description. ``parts``: a list of
    {title, table, table_caption, figure, figure_caption}, paths to a table file and a PNG (either
    may be None) and their captions (reStructuredText)."""
    out = [f'<div id="bondwave-home" class="bw"><style>{STYLE}{HOME_LAYOUT}</style>']
    for p in parts:
        out.append(f"<section><h2>{esc(p['title'])}</h2>")
        more = ""
        if p.get("table"):
            # the table (and its title) first; what follows it (legend, notes) and the caption
            # folded away, so that the figure comes next
            body = to_html(p["table"], shift=2)
            end = body.rfind("</table></div>") + len("</table></div>")
            caption = f'<div class="caption">{rst_to_html(p["table_caption"])}</div>' if p.get("table_caption") else ""
            out.append(body[:end] if end > len("</table></div>") else body)
            rest = (body[end:] if end > len("</table></div>") else "").strip() + caption
            if rest:
                more = f"<details><summary>The table's legend and caption</summary>{rest}</details>"
        if p.get("figure"):
            out.append(figure(p["figure"], Path(p["figure"]).stem))
            if p.get("figure_caption"):
                out.append(f'<div class="caption">{rst_to_html(p["figure_caption"])}</div>')
        out.append(more)
        out.append("</section>")
    out.append("</div>")
    return "\n".join(out).encode("ascii", "xmlcharrefreplace").decode("ascii") + "\n"
