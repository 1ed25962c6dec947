"""`snakemake --report` on the tiny study and sweep gives a self-contained HTML report that holds every
figure the study drew and every table as an HTML page, opens on the headline tables and figures, and
reads in a 900 px window: a headless browser (Debian's chromium) renders each result as a reader
opens it (its subcategory listed in the sidebar) and the test reads back the text and sizes shown."""
import base64
import csv
import io
import json
import re
import shutil
import struct
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

pytestmark = pytest.mark.long          # two workflow runs: `make test-long`, not `make test`

ROOT = Path(__file__).resolve().parent.parent
SNAKEMAKE = Path(sys.executable).parent / "snakemake"
CHROMIUM = next((p for p in map(shutil.which, ("chromium", "chromium-browser", "google-chrome")) if p),
                None)
WINDOW = 900                           # px: a laptop's half screen, the narrow case of the issue
READABLE = 0.55                        # a figure or table shown spans at least this share of the window
needs_browser = pytest.mark.skipif(CHROMIUM is None, reason="no headless browser: apt-get install chromium "
                                                            "(.ci/run does so when it runs as root)")


def _snakemake(cwd, *args):
    r = subprocess.run([str(SNAKEMAKE), "--cores", "2", "-s", str(ROOT / "Snakefile"),
                        "--configfile=tiny.yaml", *args], cwd=cwd, capture_output=True, text=True,
                       timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """The tiny study and the tiny sweep run to the end, their report, and every PNG they drew."""
    folder = tmp_path_factory.mktemp("report")
    cfg = yaml.safe_load((ROOT / "tests" / "data" / "tiny" / "config.yaml").read_text())
    cfg["results"] = "results"
    cfg["paper_configs"] = str(ROOT / "tests" / "data" / "tiny" / "paper")   # the copy moved
    cfg["sweeps"] = [str(ROOT / "tests" / "data" / "tiny" / "sweeps" / "tiny.yaml")]
    (folder / "tiny.yaml").write_text(yaml.safe_dump(cfg))
    _snakemake(folder)
    _snakemake(folder, "--report", "report.html")
    figures = sorted((folder / "results").rglob("*.png"))
    assert figures, "the tiny study drew no figure"
    return folder, folder / "report.html", figures


def _tables(folder) -> list:
    """Every table file people read (Markdown) of the tiny study, report.md aside."""
    tables = sorted(p for p in (folder / "results").rglob("*.md") if p.name != "report.md")
    assert tables, "the tiny study wrote no table"
    return tables


def _embedded(html: str, var="results") -> dict:
    """A table of the report: results {path: {name, mime_type, data_uri, ...}} or categories
    {category: {subcategory: [path]}}."""
    m = re.search(rf"^\s*var {var} = (?=\{{)", html, re.M)
    assert m, f"no {var} table in the report"
    return json.JSONDecoder().raw_decode(html, m.end())[0]


def _embedded_results(html: str) -> dict:
    return _embedded(html, "results")


def _png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


def _cells(path: Path) -> list:
    """The non-empty cells (headers included) of every table in a Markdown or CSV file, as text
    without Markdown markup: what a reader must be able to read on the table's page."""
    text = path.read_text()
    if path.suffix == ".csv":
        rows = list(csv.reader(io.StringIO("\n".join(l for l in text.splitlines() if not l.startswith("#")))))
    else:
        rows = [[c.strip() for c in re.split(r"(?<!\\)\|", l.strip().strip("|"))]
                for l in text.splitlines() if l.strip().startswith("|")]
        rows = [r for r in rows if not all(re.fullmatch(r":?-+:?", c) for c in r)]
    clean = lambda c: " ".join(c.replace("`", "").replace("**", "").replace("\\|", "|").split())
    return [clean(c) for r in rows for c in r if clean(c)]


def _normal(text: str) -> str:
    return " ".join(text.split())


def test_report_embeds_every_figure(tiny):
    folder, report, figures = tiny
    results = _embedded_results(report.read_text())
    missing = [str(f.relative_to(folder)) for f in figures if str(f.relative_to(folder)) not in results]
    assert not missing, f"figures not in the report (mark them with report() in their rules): {missing}"
    for fig in figures:
        key = str(fig.relative_to(folder))
        entry = results[key]
        head, data = entry["data_uri"].split(",", 1)
        assert head.startswith("data:image/png;") and head.endswith(";base64"), head
        assert base64.b64decode(data) == fig.read_bytes(), f"{key}: embedded bytes differ"
        assert entry["caption"].strip(), f"{key} has no caption"


def test_report_embeds_every_table_as_a_page(tiny):
    """Each Markdown table has an HTML twin in the report, with a caption, short label and the
    table's cells (the HTML holds them; the browser test below checks that they show)."""
    folder, report, _ = tiny
    results = _embedded_results(report.read_text())
    for md in _tables(folder):
        key = str(md.relative_to(folder).with_suffix(".html"))
        assert key in results, f"{md.name}: no HTML page in the report (workflow/rules/report.smk)"
        entry = results[key]
        assert entry["mime_type"] == "text/html", (key, entry["mime_type"])
        assert entry["caption"].strip(), f"{key} has no caption"
        page = base64.b64decode(entry["data_uri"].split(",", 1)[1]).decode("ascii")
        assert "<table" in page and "<script" not in page, key
    long = {k: e["labels"] for k, e in results.items() if not e["labels"] or
            max(len(str(v)) for v in e["labels"].values()) > 32}
    assert not long, f"results named by their path or a long label (they widen the sidebar): {long}"
    for cat, subs in _embedded(report.read_text(), "categories").items():
        for sub, paths in subs.items():
            labels = [tuple(results[p]["labels"].values()) for p in paths]
            assert len(set(labels)) == len(labels), f"{cat} / {sub}: two results share a label (one hides): {labels}"


def test_report_md_holds_the_sweeps_and_a_computed_eq3(tiny):
    """results/report.md includes each sweep of config["sweeps"] (its tables' cells and figure
    links) and states Eq. 3 from the parameters, against the paper's value."""
    from continuum.elastic import eq3_speed
    from study.paper.facts import NU_EQ3, RHO_EQ3, paper_table
    folder, _, _ = tiny
    text = (folder / "results" / "report.md").read_text()
    assert "## Sweep tiny_sweep" in text
    sweep = text[text.index("## Sweep tiny_sweep"):]
    for md in sorted((folder / "results" / "tiny_sweep").glob("*.md")):
        missing = [c for c in _cells(md) if c not in _normal(sweep.replace("|", " "))]
        assert not missing, f"{md.name}: not in report.md: {missing[:5]}"
    for png in sorted((folder / "results" / "tiny_sweep" / "figures").glob("*.png")):
        assert f"]({png.relative_to(folder / 'results')})" in sweep, png.name
        assert png.exists()
    fig8 = paper_table()[8]
    c = float(eq3_speed(fig8["modulus"], NU_EQ3, RHO_EQ3))
    assert f"{c:.0f} m/s at 20 GPa (Fig. 8: {c / fig8['paper_m_s']:.2f} times the paper's 1460 m/s)" in text


PROBE = """
<script>
window.addEventListener("load", () => setTimeout(async () => {
  const sleep = ms => new Promise(r => setTimeout(r, ms));
  const box = el => { const r = el.getBoundingClientRect(); return [r.left, r.top, r.width, r.height]; };
  const seen = {viewport: [window.innerWidth, window.innerHeight], home: null, results: {}};
  // the page the report opens on
  await sleep(500);
  const home = document.getElementById("bondwave-home");
  if (home) {
    seen.home = {box: box(home), text: home.innerText,
                 images: [...home.querySelectorAll("img")].map(i => [i.naturalWidth, i.naturalHeight, ...box(i)]),
                 tables: [...home.querySelectorAll("table")].map(box)};
  }
  // every result as a reader opens it: its subcategory in the sidebar, the result beside it
  for (const [category, subs] of Object.entries(categories)) {
    for (const [subcategory, paths] of Object.entries(subs)) {
      for (const path of paths) {
        const entry = results[path];
        const image = entry.mime_type.startsWith("image/"), page = entry.mime_type === "text/html";
        if (!image && !page) continue;
        app.setView({navbarMode: "subcategory", category: category, subcategory: subcategory,
                     content: image ? "img" : "html", contentPath: entry.data_uri, resultPath: path});
        const got = {};
        if (image) {
          await sleep(300);
          const img = [...document.querySelectorAll("img")].find(i => i.src === entry.data_uri);
          if (img) Object.assign(got, {natural: [img.naturalWidth, img.naturalHeight], box: box(img)});
        } else {
          let frame, doc;
          for (let i = 0; i < 50; i++) {
            await sleep(100);
            frame = document.querySelector("iframe");
            doc = frame && frame.contentDocument;
            if (doc && doc.URL.startsWith("data:") && doc.readyState === "complete" && doc.body) break;
            doc = null;
          }
          if (doc) Object.assign(got, {box: box(frame), text: doc.body.innerText,
                                       tables: [...doc.querySelectorAll("table")].map(box)});
        }
        got.nav = box(document.querySelector("nav"));
        seen.results[path] = got;
      }
    }
  }
  const out = document.createElement("pre");
  out.id = "bondwave-probe";
  out.textContent = JSON.stringify(seen);
  document.body.appendChild(out);
}, 500));
</script>
</body>"""


@pytest.fixture(scope="module")
def rendered(tiny, tmp_path_factory):
    """What a 900 px browser window shows: the start page, then every image and HTML result."""
    folder, report, figures = tiny
    tmp = tmp_path_factory.mktemp("browser")
    probe = tmp / "probe.html"
    html = report.read_text()
    assert html.rstrip().endswith("</html>")
    probe.write_text(html[::-1].replace("</body>"[::-1], PROBE[::-1], 1)[::-1])
    # --disable-web-security: the probe reads the text inside the frames of the HTML results
    # (data: URLs, another origin); a local file and no network, nothing else is loosened
    r = subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                        "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-web-security",
                        f"--user-data-dir={tmp / 'profile'}", f"--window-size={WINDOW},{WINDOW}",
                        "--virtual-time-budget=300000", "--dump-dom", probe.as_uri()],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    m = re.search(r'<pre id="bondwave-probe">(.*?)</pre>', r.stdout, re.S)
    assert m, "the report did not run in the browser (no probe output)"
    import html as _html
    seen = json.loads(_html.unescape(m.group(1)))
    assert seen["viewport"][0] == WINDOW, seen["viewport"]
    return seen


@needs_browser
def test_headless_browser_renders_every_figure(tiny, rendered):
    folder, report, figures = tiny
    expected = {str(f.relative_to(folder)): list(_png_size(f.read_bytes())) for f in figures}
    seen = {k: rendered["results"].get(k, {}).get("natural") for k in expected}
    wrong = {k: (seen[k], size) for k, size in expected.items() if seen[k] != size}
    assert not wrong, f"figure: (size the browser showed, size of the file): {wrong}"


@needs_browser
def test_report_opens_on_the_headline(tiny, rendered):
    """The start page shows the sweep's table and the paper study's checks as text, and a figure
    wide enough to read, near the top of the window."""
    folder, _, _ = tiny
    home = rendered["home"]
    assert home, "the report does not open on the headline page (workflow/report/workflow.rst)"
    width, height = rendered["viewport"]
    assert home["box"][1] < 0.5 * height, f"the headline starts at {home['box'][1]:.0f} px, below the fold"
    text = _normal(home["text"])
    for md in (folder / "results" / "paper" / "predictions.md", *sorted((folder / "results" / "tiny_sweep").glob("*.md"))):
        missing = [c for c in _cells(md) if c not in text]
        assert not missing, f"{md.name}: cells not shown on the start page: {missing[:10]}"
    assert home["images"], "no figure on the start page"
    for nat_w, nat_h, left, top, w, h in home["images"]:
        assert nat_w > 0, "a start-page figure did not load"
        assert w >= READABLE * width, f"start-page figure {w:.0f} px wide in a {width} px window"
    assert max(t[2] for t in home["tables"]) >= READABLE * width


@needs_browser
def test_every_table_reads_as_text_at_900px(tiny, rendered):
    """Each table page, opened from its subcategory, shows every cell of its table as text in a
    frame at least READABLE of the window wide."""
    folder, _, _ = tiny
    width = rendered["viewport"][0]
    for md in _tables(folder):
        key = str(md.relative_to(folder).with_suffix(".html"))
        got = rendered["results"].get(key)
        assert got and "text" in got, f"{key}: the browser showed no page"
        text = _normal(got["text"])
        missing = [c for c in _cells(md) if c not in text]
        assert not missing, f"{key}: cells not shown as text: {missing[:10]}"
        assert got["box"][2] >= READABLE * width, f"{key}: frame {got['box'][2]:.0f} px in a {width} px window"
        assert got["tables"] and got["tables"][0][2] >= READABLE * width * 0.9, f"{key}: table {got['tables']}"


@needs_browser
def test_every_figure_is_readable_at_900px(tiny, rendered):
    """Each figure, opened from its subcategory (short labels keep the sidebar narrow), is drawn at
    least READABLE of a 900 px window wide, or at its own size if that is smaller."""
    width = rendered["viewport"][0]
    narrow = {k: (round(g["box"][2]), round(g["nav"][2])) for k, g in rendered["results"].items()
              if "natural" in g and g["box"][2] < min(g["natural"][0], READABLE * width)}
    assert not narrow, f"figures drawn too narrow (figure px, sidebar px) in a {width} px window: {narrow}"
