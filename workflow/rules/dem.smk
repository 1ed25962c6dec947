rule dem_run:
    """The DEM runs of one paper figure and calibration, one file per seed (one process for
    all seeds, so the interpreter and compiled kernels load once)."""
    input:
        cal=f"{RES}/paper/calibration.json",
        assemblies=expand(f"{RES}/assemblies/seed{{seed}}.csv", seed=SEEDS),
        config=f"{PAPER_CFG}/fig{{fig}}.yaml",
    output:
        runs(cal="{cal}", figs=["{fig}"]),
    params:
        code=code("dem", "cases"),
        seeds=SEEDS,
    threads: 1      # reaches the engine as the config field `threads` (dem_run.py)
    resources:
        mem_mb=1000,        # the heaviest rule: the whole `make run` peaks at 370 MB RSS (BENCHMARKS.md)
    log:
        f"{RES}/logs/runs/{{cal}}_fig{{fig}}.log",
    script:
        "../scripts/dem_run.py"


rule wave_speed:
    """Every estimator on the region histories of each seed's run of one figure."""
    input:
        runs=runs(cal="{cal}", figs=["{fig}"]),
    output:
        f"{RES}/speeds/{{cal}}/fig{{fig}}.nc",
    params:
        code=code("estimators"),
        seeds=SEEDS,
    log:
        f"{RES}/logs/speeds/{{cal}}_fig{{fig}}.log",
    script:
        "../scripts/wave_speed.py"
