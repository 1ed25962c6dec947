# Effective-medium context (docs/effective_medium.md): moduli and P speed of the periodic cells
# (dispersion.smk's periodic_cell) against coordination, with the affine bound and the fitted
# rigidity threshold law. One job: about 0.05 s per seed x cut-off x intact fraction.
EMT = config["effective_medium"]
EMT_SEEDS = [int(s) for s in (EMT["seeds"] if EMT["seeds"] is not None else SEEDS)]
EMT_ROUTE = EMT["calibration"] or CALS[0]


def effective_medium_outputs():
    if not EMT["enabled"]:
        return []
    return [f"{RES}/paper/effective_medium.{ext}" for ext in ("csv", "md", "png")] + \
           [f"{RES}/paper/effective_medium_fit.csv"]


rule effective_medium:
    """C22, G and c_P against coordination, relaxed and affine, with the threshold-law fit."""
    input:
        cells=expand(f"{RES}/paper/cells/seed{{seed}}.nc", seed=EMT_SEEDS),
        cal=f"{RES}/paper/calibration.json",
        config=f"{PAPER_CFG}/fig{int(EMT['figure']):02d}.yaml",
    output:
        csv=report(f"{RES}/paper/effective_medium.csv", category=DISP_CATEGORY,
                   caption="../report/effective_medium_table.rst",
                   labels={"result": "moduli table (CSV)"}),
        md=f"{RES}/paper/effective_medium.md",
        fit=f"{RES}/paper/effective_medium_fit.csv",
        png=report(f"{RES}/paper/effective_medium.png", category=DISP_CATEGORY,
                   caption="../report/effective_medium_figure.rst",
                   labels={"result": "moduli figure"}),
    params:
        code=code("dem", "emt", "dispersion", "figures"),
        figure=int(EMT["figure"]),
        cutoffs=[float(c) for c in EMT["cutoffs"]],
        intact=[float(f) for f in EMT["intact_fractions"]],
        route=EMT_ROUTE,
    threads: 1
    resources:
        mem_mb=800,
        runtime=10,
    benchmark:
        f"{RES}/paper/benchmarks/effective_medium.tsv"
    log:
        f"{RES}/logs/effective_medium.log",
    script:
        "../scripts/effective_medium.py"
