# Bloch dispersion of doubly periodic cells of the paper's packings (docs/dispersion.md):
# one periodic cell per seed (shared with the effective-medium rule), one dispersion job per
# seed (all configured figures; jobs run in parallel), collected into results/paper/dispersion.nc.
DISP = config["dispersion"]
DISP_SEEDS = [int(s) for s in (DISP["seeds"] if DISP["seeds"] is not None else SEEDS)]
DISP_FIGS = [f"{int(f):02d}" for f in DISP["figures"]]
DISP_ROUTE = DISP["calibration"] or CALS[0]
DISP_CATEGORY = "Dispersion"


def dispersion_outputs():
    if not DISP["enabled"]:
        return []
    return [f"{RES}/paper/dispersion.nc"] + expand(f"{RES}/paper/figures/dispersion_fig{{fig}}.png",
                                                    fig=DISP_FIGS)


rule periodic_cell:
    """A doubly periodic cell cut from a deposit of the paper's generator (dem.bloch.deposit_cell)."""
    input:
        base=f"{PAPER_CFG}/base.yaml",
    output:
        f"{RES}/paper/cells/seed{{seed}}.nc",
    params:
        code=code("dem", "dispersion"),
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        f"{RES}/logs/cells/seed{{seed}}.log",
    script:
        "../scripts/periodic_cell.py"


rule dispersion_seed:
    """P and S branches along y and x of every configured figure on one seed's cell."""
    input:
        cell=f"{RES}/paper/cells/seed{{seed}}.nc",
        cal=f"{RES}/paper/calibration.json",
        configs=expand(f"{PAPER_CFG}/fig{{fig}}.yaml", fig=DISP_FIGS),
    output:
        f"{RES}/paper/dispersion/seed{{seed}}.nc",
    params:
        code=code("dem", "dispersion"),
        figures=[int(f) for f in DISP_FIGS],
        route=DISP_ROUTE,
        n_k=DISP["n_k"],
    threads: 1
    resources:
        mem_mb=800,
        runtime=10,
    benchmark:
        f"{RES}/paper/benchmarks/dispersion_seed{{seed}}.tsv"
    log:
        f"{RES}/logs/dispersion/seed{{seed}}.log",
    script:
        "../scripts/dispersion_seed.py"


rule dispersion_collect:
    """results/paper/dispersion.nc: figure x seed x direction x branch x k, with the k -> 0 oracle."""
    input:
        expand(f"{RES}/paper/dispersion/seed{{seed}}.nc", seed=DISP_SEEDS),
    output:
        f"{RES}/paper/dispersion.nc",
    params:
        code=code("dispersion"),
    localrule: True
    log:
        f"{RES}/logs/dispersion/collect.log",
    script:
        "../scripts/dispersion_collect.py"


rule dispersion_figure:
    """Phase speed and omega against k of one figure, with the continuum line and the fundamental."""
    input:
        f"{RES}/paper/dispersion.nc",
    output:
        report(f"{RES}/paper/figures/dispersion_fig{{fig}}.png", category=DISP_CATEGORY,
               caption="../report/dispersion_figure.rst",
               labels={"result": "Fig. {fig} dispersion"}),
    params:
        code=code("figures"),
    log:
        f"{RES}/logs/figures/dispersion_fig{{fig}}.log",
    script:
        "../scripts/dispersion_figure.py"
