"""The report's table pages (study.tools.htmltable) and the summaries computed from the results
(study.paper.summary): any Markdown or CSV table becomes an HTML table whose cells are the file's; the
Eq. 3 sentence of results/report.md is computed from the paper's table, not typed in."""
import math
import re

import pytest

from study.tools import htmltable as ht
from study.paper.summary import assembly_markdown, calibration_markdown, eq3_sentence

MD = """# Speed against `z` <and> damage

Legend: **c** is the *mean* over seeds; `z_mech` the backbone's coordination.

- first point
- second point

| E (GPa) | z_mech | c (m/s), 95 % interval | note |
|---|---|---|---|
| 10 | 3.49 | 1914 [1800, 2000] | a \\| b |
| 20 |  | 2706 | fallen apart |

## Second table

| x | y |
|:--|--:|
| 1 | -2.5 % |
"""


def _cells(html: str) -> list:
    return [re.sub(r"<[^>]+>", "", c) for c in re.findall(r"<t[hd][^>]*>(.*?)</t[hd]>", html, re.S)]


def test_markdown_tables_keep_every_cell_in_order():
    html = ht.markdown_to_html(MD)
    assert html.count("<table") == 2
    assert _cells(html) == ["E (GPa)", "z_mech", "c (m/s), 95 % interval", "note",
                            "10", "3.49", "1914 [1800, 2000]", "a | b",
                            "20", "", "2706", "fallen apart", "x", "y", "1", "-2.5 %"]
    assert "<h1>Speed against <code>z</code> &lt;and&gt; damage</h1>" in html
    assert "<strong>c</strong>" in html and "<em>mean</em>" in html and "<code>z_mech</code>" in html
    assert "<li>first point</li><li>second point</li>" in html
    assert "<h2>Second table</h2>" in html
    # numbers right-aligned, text not
    assert '<td class="num">1914 [1800, 2000]</td>' in html and "<td>fallen apart</td>" in html


def test_csv_comments_become_the_legend_and_cells_are_escaped():
    text = "# Wave speeds\n#\n# `ci_low_m_s`: the 95 % interval's low end\nfigure,mean_m_s,note\n8,1460,\"a, <b>\"\n"
    html = ht.csv_to_html(text)
    assert "Wave speeds" in html and "<code>ci_low_m_s</code>" in html
    assert _cells(html) == ["figure", "mean_m_s", "note", "8", "1460", "a, &lt;b&gt;"]


def test_a_table_page_is_self_contained(tmp_path):
    md = tmp_path / "t.md"
    md.write_text(MD + "| 30 | 4.1 | 3000 | ρ ≈ 2400 kg/m³ |\n")
    page = ht.table_page(md, "The caption, with ``code`` and *emphasis*.", "speed table")
    page.encode("ascii")                              # any frame charset reads it
    assert page.startswith("<!DOCTYPE html>") and "<script" not in page and "http" not in page
    assert "&#961; &#8776; 2400 kg/m&#179;" in page
    assert '<div class="caption">' in page and "<em>emphasis</em>" in page
    with pytest.raises(ValueError, match="must be .md or .csv"):
        ht.to_html(tmp_path / "t.json")


def test_the_headline_page_embeds_its_figure_and_table(tmp_path):
    png = tmp_path / "f.png"
    png.write_bytes(b"\x89PNG\r\n\x1a\nnot really")
    md = tmp_path / "t.md"
    md.write_text(MD)
    page = ht.home([{"title": "Sweep s", "table": str(md), "table_caption": "Table caption.",
                     "figure": str(png), "figure_caption": "Figure caption."},
                    {"title": "Paper", "table": None, "table_caption": "", "figure": None, "figure_caption": ""}])
    assert page.startswith('<div id="bondwave-home"') and page.count("<section>") == 2
    assert "data:image/png;base64,iVBORw0KGgpub3QgcmVhbGx5" in page
    assert _cells(page)[:4] == ["E (GPa)", "z_mech", "c (m/s), 95 % interval", "note"]
    # the table, then the figure; the table's legend and caption folded away below
    assert page.index("<table") < page.index("<img") < page.index("Figure caption.") < page.index("<details>") \
        < page.index("Table caption.")
    assert "<h4>Second table</h4>" in page[:page.index("<img")]        # every table shown, titles shifted


def test_eq3_sentence_is_computed_from_the_paper_table():
    from study.paper.facts import paper_table
    s = eq3_sentence()
    table = paper_table()
    c20 = math.sqrt(20e9 * 0.82 / (1.18 * 0.64 * 2400.0))
    assert f"{c20:.0f} m/s at 20 GPa (Fig. 8: {c20 / table[8]['paper_m_s']:.2f} times the paper's " \
           f"{table[8]['paper_m_s']:.0f} m/s)" in s
    # another paper value gives another sentence: nothing is typed in
    fake = {8: dict(table[8], paper_m_s=1000.0), 4: dict(table[4])}
    assert eq3_sentence(fake).endswith(f"{c20:.0f} m/s at 20 GPa (Fig. 8: {c20 / 1000:.2f} times the paper's 1000 m/s).")
    assert "Fig. 4" not in eq3_sentence(fake)              # no paper speed for Fig. 4


def test_calibration_and_assembly_tables():
    cal = {"estimator": "modal", "calibration_seeds": [0, 1],
           "admissibility": {"alpha_bound": 0.41421, "spread": {"R/4": {"min": 0.47, "max": 0.52}}},
           "admissible": {"alpha": 0.41421, "density": 27412.3, "fitted": ["density"], "matched": True,
                          "admissible": True, "overlap_fraction": {"R/4": 0.0}}}
    md = calibration_markdown(cal)
    assert "alpha = 0.4142" in md and "| admissible | 0.4142 | 27412 | density | True | True | R/4 0 % |" in md
    assert _cells(ht.markdown_to_html(md))[7:10] == ["admissible", "0.4142", "27412"]
    topo = {"fig08": {"cutoff_gap_m": 2.5e-4, "n_bonds": 397, "coordination": 3.1, "detached": [3, 7],
                      "cluster_sizes": [2]}}
    assert "| fig08 | 0.00025 | 397 | 3.100 | 2 | [2] |" in assembly_markdown(topo)
