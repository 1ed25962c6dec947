# What the HTML report (snakemake --report) shows: every table as an HTML page with its caption
# (study.tools.htmltable, one generic rule), and the headline page the report opens on
# (workflow/report/workflow.rst includes it). Included after every other rule file: the list of
# tables depends on what they make.
import os
import re

HTML_CODE = {"html": layer_hash(BASEDIR, ["study/tools/htmltable.py", "study/paper/summary.py"], ())}
HEADLINE = "Headline"


def _caption(name):
    with open(os.path.join(BASEDIR, "workflow", "report", f"{name}.rst")) as fh:
        return fh.read()


def _table(source, category, subcategory, label, caption):
    return {"source": source, "category": category, "subcategory": subcategory, "label": label,
            "caption": caption}


def _user_sweeps():
    """The sweeps of config["sweeps"] (not the paper study's own), in the config's order."""
    paper = {os.path.normpath(str(f)) for f in config["paper_sweeps"]}
    return [n for n, s in SWEEPS.items() if os.path.normpath(s["_file"]) not in paper]


USER_SWEEPS = _user_sweeps()
SENSITIVITY_TABLE = SENSITIVITY <= set(SWEEPS)
ALPHA_SCAN_TABLE = ALPHA_SCAN <= set(SWEEPS)


def _sweep_products(name, suffix):
    """The sweep's own tables (.md) or figures (.png), as sweep_outputs() lists them."""
    return [f for f in sweep_outputs() if f.startswith(f"{RES}/{name}/") and f.endswith(suffix)]


def _sweep_caption(path):
    """The caption file of a sweep's table (sweep_<stem>_table.rst; the speed table's is sweep_table.rst)
    or figure (sweep_<stem>.rst), None if there is none."""
    stem, ext = os.path.splitext(os.path.basename(path))
    names = ([f"sweep_{stem}_table"] + (["sweep_table"] if stem == "speed_vs_coordination" else [])
             if ext == ".md" else [f"sweep_{stem}"])
    return next((n for n in names if os.path.exists(os.path.join(BASEDIR, "workflow", "report", f"{n}.rst"))), None)


def _caption_of(path):
    """The caption text of a sweep's table or figure file ('' if it has none)."""
    name = _sweep_caption(path) if path else None
    return _caption(name) if name else ""


def _headline_of(files):
    """The first file named after the speed, else the first."""
    return next((f for f in files if "speed" in os.path.basename(f)), files[0]) if files else None


def _html_tables():
    """{path below RES without suffix: where the table's page goes in the report} for every table
    this config makes (the Markdown file, the readable one; CSV where there is none)."""
    P = PAPER_CATEGORY
    t = {"paper/calibration": _table("md", P, "Calibration", "calibration table", "paper_calibration"),
         "paper/wave_speeds": _table("md", P, "Tables", "wave speeds", "paper_wave_speeds"),
         "paper/predictions": _table("md", P, "Tables", "predictions", "paper_predictions")}
    if CYCLE:
        t["paper/cycle_convention"] = _table("md", P, "Calibration", "cycle convention", "paper_cycle_convention")
    if SENSITIVITY_TABLE:
        t["paper/sensitivity"] = _table("md", P, "Sensitivity", "sensitivity", "paper_sensitivity")
    if ALPHA_SCAN_TABLE:
        t["paper/alpha_scan"] = _table("md", P, "Alpha scan", "alpha scan", "paper_alpha_scan")
    if effective_medium_outputs():
        t["paper/effective_medium"] = _table("md", DISP_CATEGORY, None, "moduli table",
                                             "effective_medium_table")
    if SIZE:
        t["paper/size_convergence"] = _table("md", P, "Size", "size table", "size_table")
    if material_outputs():
        t["paper/material_speed"] = _table("md", P, "Material", "material speed", "paper_material_speed")
        t["paper/column_check"] = _table("md", P, "Material", "column check", "paper_column_check")
    if CONTINUUM:
        t["continuum/comparison"] = _table("md", "Continuum", None, "DEM vs FEM table", "continuum_comparison")
    for name in SWEEPS:
        for md in _sweep_products(name, ".md"):
            stem = os.path.basename(md)[:-3]
            t[md[len(RES) + 1:-3]] = _table("md", SWEEP_CATEGORY, name, stem.replace("_", " ") + " table",
                                          _sweep_caption(md))
    return t


HTML_TABLES = _html_tables()


def _sweep_config_place(name):
    """(category, subcategory) of a sweep's copied config: beside the paper table it feeds, or the
    sweep's own subcategory."""
    if name in SENSITIVITY and SENSITIVITY_TABLE:
        return PAPER_CATEGORY, "Sensitivity"
    if name in ALPHA_SCAN and ALPHA_SCAN_TABLE:
        return PAPER_CATEGORY, "Alpha scan"
    return SWEEP_CATEGORY, name


def _headline_parts():
    """The headline page's sections: each sweep of config["sweeps"] with a table and figures,
    then the paper study's checks and its Fig. 8 (else first) velocity histories."""
    parts = []
    for name in USER_SWEEPS:
        table, fig = _headline_of(_sweep_products(name, ".md")), _headline_of(_sweep_products(name, ".png"))
        if table or fig:
            parts.append({"title": f"Sweep {name}", "table": table, "table_caption": _caption_of(table),
                          "figure": fig, "figure_caption": _caption_of(fig)})
    if material_outputs():
        parts.append({"title": "Paper study: the material speed of each microstructure",
                      "table": f"{RES}/paper/material_speed.md",
                      "table_caption": _caption("paper_material_speed"), "figure": None,
                      "figure_caption": ""})
    fig = "08" if "08" in FIGS else FIGS[0]
    parts.append({"title": "Paper study: the checks that could have failed",
                  "table": f"{RES}/paper/predictions.md", "table_caption": _caption("paper_predictions"),
                  "figure": f"{RES}/paper/figures/fig{fig}_histories.png",
                  "figure_caption": _caption("paper_histories")})
    return parts


HEADLINE_PARTS = _headline_parts()


def report_sweeps():
    """{sweep: {tables: [.md], figures: [.png]}} of the sweeps in config["sweeps"] (results/report.md)."""
    return {n: {"tables": _sweep_products(n, ".md"), "figures": _sweep_products(n, ".png")} for n in USER_SWEEPS}


def report_outputs():
    """The HTML pages of the report (rule all)."""
    return [f"{RES}/{k}.html" for k in HTML_TABLES] + [f"{RES}/report_home.html"]


rule calibration_table:
    """calibration.json as a Markdown table (the admissibility bound, alpha and rho of every route)."""
    input:
        f"{RES}/paper/calibration.json",
    output:
        f"{RES}/paper/calibration.md",
    params:
        code=HTML_CODE,
    localrule: True
    log:
        f"{RES}/logs/calibration_table.log",
    script:
        "../scripts/calibration_table.py"


rule html_table:
    """One table (Markdown or CSV) as a self-contained HTML page with its caption, for the report."""
    input:
        lambda w: f"{RES}/{w.table}.{HTML_TABLES[w.table]['source']}",
    output:
        report(f"{RES}/{{table}}.html", caption="../report/html_table.rst",
               category=lambda w: HTML_TABLES[w.table]["category"],
               subcategory=lambda w: HTML_TABLES[w.table]["subcategory"],
               labels=lambda w: {"result": HTML_TABLES[w.table]["label"]}),
    wildcard_constraints:
        table="|".join(re.escape(k) for k in HTML_TABLES) or "no-table",
    params:
        caption=lambda w: _caption(HTML_TABLES[w.table]["caption"]) if HTML_TABLES[w.table]["caption"] else "",
        title=lambda w: HTML_TABLES[w.table]["label"],
        code=HTML_CODE,
    localrule: True
    log:
        f"{RES}/logs/html/{{table}}.log",
    script:
        "../scripts/html_table.py"


rule report_home:
    """The page the HTML report opens on: the headline tables and figures (workflow/report/workflow.rst)."""
    input:
        [p[k] for p in HEADLINE_PARTS for k in ("table", "figure") if p[k]],
    output:
        report(f"{RES}/report_home.html", caption="../report/report_home.rst", category=HEADLINE,
               labels={"result": "headline"}),
    params:
        parts=HEADLINE_PARTS,
        code=HTML_CODE,
    localrule: True
    log:
        f"{RES}/logs/html/report_home.log",
    script:
        "../scripts/report_home.py"
