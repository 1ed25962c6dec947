rule assembly:
    """One random packing per seed (dem.assembly.random_assembly), as CSV."""
    input:
        base=f"{PAPER_CFG}/base.yaml",
    output:
        f"{RES}/assemblies/seed{{seed}}.csv",
    params:
        code=code("dem"),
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
    output:
        png2=report(f"{RES}/paper/figures/fig02_assembly.png", category=PAPER_CATEGORY,
                    subcategory="Figures", caption="../report/paper_assembly.rst",
                    labels={"result": "Fig. 2 assembly"}),
        png3=report(f"{RES}/paper/figures/fig03_assembly.png", category=PAPER_CATEGORY,
                    subcategory="Figures", caption="../report/paper_assembly.rst",
                    labels={"result": "Fig. 3 assembly"}),
        topology=f"{RES}/paper/topology.json",
        vtu2=f"{RES}/paper/vtu/fig02_assembly.vtu",
        vtu3=f"{RES}/paper/vtu/fig03_assembly.vtu",
    params:
        code=code("dem", "plots"),
    log:
        f"{RES}/logs/assembly_figures.log",
    script:
        "../scripts/assembly_figures.py"
