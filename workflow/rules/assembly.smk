rule assembly:
    """One random packing per seed (dem.assembly.random_assembly), as CSV."""
    input:
        base=f"{PAPER_CFG}/base.yaml",
        code=DEM_CODE,
    output:
        f"{RES}/assemblies/seed{{seed}}.csv",
    log:
        f"{RES}/logs/assembly/seed{{seed}}.log",
    script:
        "../scripts/assembly.py"


rule assembly_figures:
    """Figs. 2 and 3: the packing with its R/4 and R/2 bonds, plus topology and VTU."""
    input:
        csv=f"{RES}/assemblies/seed{SNAP_SEED}.csv",
        fig2=f"{PAPER_CFG}/fig08.yaml",
        fig3=f"{PAPER_CFG}/fig11.yaml",
        code=DEM_CODE + PLOT_CODE,
    output:
        png2=f"{RES}/paper/figures/fig02_assembly.png",
        png3=f"{RES}/paper/figures/fig03_assembly.png",
        topology=f"{RES}/paper/topology.json",
        vtu2=f"{RES}/paper/vtu/fig02_assembly.vtu",
        vtu3=f"{RES}/paper/vtu/fig03_assembly.vtu",
    log:
        f"{RES}/logs/assembly_figures.log",
    script:
        "../scripts/assembly_figures.py"
