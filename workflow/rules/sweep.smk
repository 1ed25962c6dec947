# Sweeps declared in config files (config/sweeps/*.yaml, study/pipeline/sweeps.py): every file listed in
# config["sweeps"] (and paper_sweeps) is validated here, before any job starts. One job per batch of points.
import sys

from study.pipeline import sweeps as _sweeps

SWEEPS = {}
for _f in list(config["paper_sweeps"]) + list(config["sweeps"]):
    try:
        _s = _sweeps.load(_f)        # relative to its config file's folder (Snakefile)
    except _sweeps.SweepError as _exc:
        sys.exit(f"error: {_exc}")   # the named error alone, not inside a traceback (exit 1)
    if _s["name"] in SWEEPS:
        raise ValueError(f"config field sweeps: two sweep files are named {_s['name']!r}")
    SWEEPS[_s["name"]] = _s

SWEEP_FIGURES = ("speed_vs_coordination", "collapse", "dem_fem_eq3", "modulus_vs_coordination")
SWEEP_CATEGORY = "Sweeps"


def sweep_batches(name):
    s = SWEEPS[name]
    return _sweeps.batches(s["rows"], int(s["batch"]))


def sweep_outputs():
    out = []
    for name in SWEEPS:
        products = SWEEPS[name]["products"]
        out += [f"{RES}/{name}/sweep.nc", f"{RES}/{name}/points.csv", f"{RES}/{name}/sweep_config.yaml"]
        if "tables" in products:
            out += [f"{RES}/{name}/speed_vs_coordination.csv", f"{RES}/{name}/speed_vs_coordination.md"]
        if "figures" in products:
            out += expand(f"{RES}/{name}/figures/{{plot}}.png", plot=SWEEP_FIGURES)
    return out


def _sweep_assemblies(w):
    """The paper's packings of the batch's seeds, if the sweep uses them."""
    if not SWEEPS[w.sweep]["paper_assemblies"]:
        return []
    seeds = sorted({r["seed"] for r in sweep_batches(w.sweep)[int(w.batch)]})
    return expand(f"{RES}/assemblies/seed{{s}}.csv", s=seeds)


def _sweep_cal(w):
    s = SWEEPS[w.sweep]
    return [f"{RES}/paper/calibration.json"] if s["alpha_rho"]["source"] == "calibration" else []


rule sweep_points:
    """The sweep's job table (point id, seed, swept values) and a copy of its config."""
    input:
        sweep=lambda w: SWEEPS[w.sweep]["_file"],
    output:
        table=f"{RES}/{{sweep}}/points.csv",
        config=report(f"{RES}/{{sweep}}/sweep_config.yaml", caption="../report/sweep_config.rst",
                      category=lambda w: _sweep_config_place(w.sweep)[0],
                      subcategory=lambda w: _sweep_config_place(w.sweep)[1],
                      labels={"result": "sweep file {sweep}"}),
    params:
        rows=lambda w: SWEEPS[w.sweep]["rows"],
    log:
        f"{RES}/logs/{{sweep}}/points.log",
    localrule: True
    script:
        "../scripts/sweep_points.py"


rule sweep_batch:
    """One batch of sweep points: validity, DEM, estimators, moduli, FEM twin, comparison."""
    input:
        sweep=lambda w: SWEEPS[w.sweep]["_file"],
        base=lambda w: SWEEPS[w.sweep]["base"],
        cal=_sweep_cal,
        assemblies=_sweep_assemblies,
    output:
        f"{RES}/{{sweep}}/batches/b{{batch}}.nc",
    params:
        rows=lambda w: sweep_batches(w.sweep)[int(w.batch)],
        settings=lambda w: {k: SWEEPS[w.sweep][k] for k in ("alpha_rho", "fem", "validity", "estimator", "dynamics",
                                                              "modal", "moduli", "paper_assemblies")},
        code=CODE_HASH["point"],
    threads: 1
    resources:
        mem_mb=1500,        # measured (benchmarks/b*.tsv): 400-570 MB RSS, 620-820 MB virtual, 4 tiny points
        runtime=lambda w: 2 + 2 * len(sweep_batches(w.sweep)[int(w.batch)]),   # minutes
    benchmark:
        f"{RES}/{{sweep}}/benchmarks/b{{batch}}.tsv"
    log:
        f"{RES}/logs/{{sweep}}/b{{batch}}.log",
    script:
        "../scripts/sweep_batch.py"


rule sweep_collect:
    """results/<sweep>/sweep.nc: every point, swept parameters as dimensions."""
    input:
        sweep=lambda w: SWEEPS[w.sweep]["_file"],
        batches=lambda w: expand(f"{RES}/{w.sweep}/batches/b{{b}}.nc", b=range(len(sweep_batches(w.sweep)))),
        cal=_sweep_cal,                  # the (alpha, rho) pair, for the AlphaRhoMismatch warning
    output:
        f"{RES}/{{sweep}}/sweep.nc",
    params:
        code=CODE_HASH["collect"],
    resources:
        mem_mb=500,         # measured (benchmarks/collect.tsv): 111-114 MB RSS, 190 MB virtual
        runtime=5,
    benchmark:
        f"{RES}/{{sweep}}/benchmarks/collect.tsv"
    log:
        f"{RES}/logs/{{sweep}}/collect.log",
    script:
        "../scripts/sweep_collect.py"


rule sweep_table:
    """Speed against mechanical coordination, mean and 95 % interval over seeds (CSV + Markdown)."""
    input:
        f"{RES}/{{sweep}}/sweep.nc",
    output:
        csv=report(f"{RES}/{{sweep}}/speed_vs_coordination.csv", category=SWEEP_CATEGORY,
                   subcategory="{sweep}", caption="../report/sweep_table.rst",
                   labels={"result": "speed vs coordination (CSV)"}),
        md=f"{RES}/{{sweep}}/speed_vs_coordination.md",
    params:
        estimator=lambda w: SWEEPS[w.sweep]["estimator"],
        code=CODE_HASH["tables"],
    localrule: True
    log:
        f"{RES}/logs/{{sweep}}/table.log",
    script:
        "../scripts/sweep_table.py"


rule sweep_figures:
    """The sweep's figures (study/pipeline/figures.py), in one job."""
    input:
        f"{RES}/{{sweep}}/sweep.nc",
    output:
        **{plot: report(f"{RES}/{{sweep}}/figures/{plot}.png", category=SWEEP_CATEGORY,
                        subcategory="{sweep}", caption=f"../report/sweep_{plot}.rst",
                        labels={"result": plot.replace("_", " ")})
           for plot in SWEEP_FIGURES},
    params:
        estimator=lambda w: SWEEPS[w.sweep]["estimator"],
        code=CODE_HASH["figures"],
    log:
        f"{RES}/logs/{{sweep}}/figures.log",
    script:
        "../scripts/sweep_figure.py"


rule sweeps:
    """Every sweep listed in config["sweeps"] (make sweep)."""
    input:
        sweep_outputs(),
    localrule: True
