"""`snakemake --report` on the tiny study and sweep gives a self-contained HTML report that holds every
figure the study drew, and a headless browser (Debian's chromium) renders each of them."""
import base64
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


def _embedded_results(html: str) -> dict:
    """The report's result table: {path: {name, mime_type, data_uri, ...}}."""
    m = re.search(r"^\s*var results = (?=\{)", html, re.M)
    assert m, "no results table in the report"
    return json.JSONDecoder().raw_decode(html, m.end())[0]


def _png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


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


PROBE = """
<script>
window.addEventListener("load", () => setTimeout(async () => {
  const seen = {};
  for (const [path, entry] of Object.entries(results)) {
    if (!entry.mime_type.startsWith("image/")) continue;
    app.setView({content: "img", contentPath: entry.data_uri, resultPath: path});
    await new Promise(r => setTimeout(r, 300));
    const img = [...document.querySelectorAll("img")].find(i => i.src === entry.data_uri);
    seen[path] = img ? [img.naturalWidth, img.naturalHeight] : null;
  }
  const out = document.createElement("pre");
  out.id = "bondwave-probe";
  out.textContent = JSON.stringify(seen);
  document.body.appendChild(out);
}, 500));
</script>
</body>"""


@pytest.mark.skipif(CHROMIUM is None, reason="no headless browser: apt-get install chromium "
                                             "(.ci/run does so when it runs as root)")
def test_headless_browser_renders_every_figure(tiny, tmp_path):
    folder, report, figures = tiny
    # the report as a browser opens it, plus a probe that shows each image result in turn
    # (through the report's own app.setView) and records the size the browser decoded
    probe = tmp_path / "probe.html"
    html = report.read_text()
    assert html.rstrip().endswith("</html>")
    probe.write_text(html[::-1].replace("</body>"[::-1], PROBE[::-1], 1)[::-1])
    r = subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu",
                        f"--user-data-dir={tmp_path / 'profile'}", "--virtual-time-budget=30000",
                        "--dump-dom", probe.as_uri()], capture_output=True, text=True, timeout=180)
    assert r.returncode == 0, r.stderr[-2000:]
    m = re.search(r'<pre id="bondwave-probe">(.*?)</pre>', r.stdout, re.S)
    assert m, "the report did not run in the browser (no probe output)"
    seen = json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&"))
    expected = {str(f.relative_to(folder)): list(_png_size(f.read_bytes())) for f in figures}
    wrong = {k: (seen.get(k), size) for k, size in expected.items() if seen.get(k) != size}
    assert not wrong, f"figure: (size the browser showed, size of the file): {wrong}"
