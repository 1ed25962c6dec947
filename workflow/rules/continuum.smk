# Homogenisation half: effective moduli from the DEM, the FEM twin, the comparison.
CMP_CAL = "admissible"          # the headline calibration route (study.paper.calibration)


def continuum_outputs():
    if not CONTINUUM:
        return []
    return [f"{RES}/continuum/comparison.csv", f"{RES}/continuum/comparison.md",
            f"{RES}/continuum/convergence.png"]


rule homogenise:
    """Quasi-static effective moduli of every seed's assembly of one paper case."""
    input:
        runs=runs(cal=CMP_CAL, figs=["{fig}"]),
    output:
        f"{RES}/continuum/moduli/fig{{fig}}.nc",
    params:
        code=code("dem"),
        seeds=SEEDS,
    log:
        f"{RES}/logs/continuum/moduli_fig{{fig}}.log",
    script:
        "../scripts/homogenise.py"


rule fem_run:
    """The homogeneous continuum column with the fitted moduli (scikit-fem)."""
    input:
        moduli=f"{RES}/continuum/moduli/fig{{fig}}.nc",
        runs=runs(cal=CMP_CAL, figs=["{fig}"]),
    output:
        f"{RES}/continuum/fem/fig{{fig}}.nc",
    params:
        code=code("fem", "link"),
        mesh_h=config["continuum"]["mesh_size"],
    log:
        f"{RES}/logs/continuum/fem_fig{{fig}}.log",
    script:
        "../scripts/fem_run.py"


rule compare:
    """DEM vs FEM vs Eq. 3 for one case: speeds, misfit, arrival times, overlay figure."""
    input:
        moduli=f"{RES}/continuum/moduli/fig{{fig}}.nc",
        fem=f"{RES}/continuum/fem/fig{{fig}}.nc",
        speeds=f"{RES}/speeds/{CMP_CAL}/fig{{fig}}.nc",
        runs=runs(cal=CMP_CAL, figs=["{fig}"]),
    output:
        json=f"{RES}/continuum/compare/fig{{fig}}.json",
        png=report(f"{RES}/continuum/figures/fig{{fig}}_dem_vs_fem.png", category="Continuum",
                   caption="../report/continuum_overlay.rst", labels={"result": "Fig. {fig} DEM vs FEM"}),
    params:
        code=code("compare", "estimators", "plots"),
    log:
        f"{RES}/logs/continuum/compare_fig{{fig}}.log",
    script:
        "../scripts/compare.py"


rule comparison_table:
    """comparison.csv and its Markdown twin: one row per paper case."""
    input:
        rows=expand(f"{RES}/continuum/compare/fig{{fig}}.json", fig=FIGS),
    output:
        csv=report(f"{RES}/continuum/comparison.csv", category="Continuum",
                   caption="../report/continuum_comparison.rst", labels={"result": "DEM vs FEM (CSV)"}),
        md=f"{RES}/continuum/comparison.md",
    params:
        code=code("compare", "tables"),
    log:
        f"{RES}/logs/continuum/comparison.log",
    script:
        "../scripts/comparison_table.py"


rule fem_convergence:
    """Mesh convergence of the FEM's dispersion error (expected second order)."""
    input:
    output:
        png=report(f"{RES}/continuum/convergence.png", category="Continuum",
                   caption="../report/continuum_convergence.rst", labels={"result": "FEM convergence"}),
        csv=f"{RES}/continuum/convergence.csv",
    params:
        code=code("fem", "tables", "plots"),
    log:
        f"{RES}/logs/continuum/convergence.log",
    script:
        "../scripts/fem_convergence.py"
