def paper_outputs():
    out = [f"{RES}/paper/paper.nc", f"{RES}/paper/wave_speeds.csv", f"{RES}/paper/wave_speeds.md",
           f"{RES}/paper/figures/fig02_assembly.png"]
    out += expand(f"{RES}/paper/figures/fig{{fig}}_histories.png", fig=FIGS)
    if "04" in FIGS:
        out.append(f"{RES}/paper/figures/fig05_snapshots.png")
    if "06" in FIGS:
        out.append(f"{RES}/paper/figures/fig07_snapshots.png")
    if "08" in FIGS:
        out.append(f"{RES}/paper/figures/fig09_energy.png")
    if SENSITIVITY <= set(SWEEPS):
        out.append(f"{RES}/paper/sensitivity.md")
    if ALPHA_SCAN <= set(SWEEPS):
        out.append(f"{RES}/paper/alpha_scan.md")
    return out


SENSITIVITY = {"sensitivity_pulse", "sensitivity_regions", "sensitivity_damping04", "sensitivity_damping06"}
ALPHA_SCAN = {"alpha_scan_fig08", "alpha_scan_fig11", "alpha_scan_fig12"}


rule collect:
    """Every run's speeds and topology in one Dataset: calibration x figure x seed x estimator."""
    input:
        speeds=speeds(),
        cal=f"{RES}/paper/calibration.json",
    output:
        f"{RES}/paper/paper.nc",
    params:
        code=code("collect", "cases"),
        cals=CALS,
        figs=FIGS,
        seeds=SEEDS,
    log:
        f"{RES}/logs/collect.log",
    script:
        "../scripts/collect.py"


rule table:
    """wave_speeds.csv and its Markdown twin, made from paper.nc."""
    input:
        f"{RES}/paper/paper.nc",
    output:
        csv=report(f"{RES}/paper/wave_speeds.csv", category=PAPER_CATEGORY, subcategory="Tables",
                   caption="../report/paper_wave_speeds.rst"),
        md=f"{RES}/paper/wave_speeds.md",
    params:
        code=code("tables"),
    log:
        f"{RES}/logs/table.log",
    script:
        "../scripts/table.py"


rule history_figure:
    """Six-region velocity histories in the style of Figs. 4, 6, 8, 10, 11, 12."""
    input:
        f"{RES}/runs/two_parameter/fig{{fig}}/seed{SNAP_SEED}.nc",
    output:
        report(f"{RES}/paper/figures/fig{{fig}}_histories.png", category=PAPER_CATEGORY,
               subcategory="Figures", caption="../report/paper_histories.rst"),
    params:
        code=code("plots"),
    log:
        f"{RES}/logs/figures/fig{{fig}}_histories.log",
    script:
        "../scripts/history_figure.py"


rule snapshot_figure:
    """Figs. 5a-f and 7a-f: vertical velocity of every particle at six times (+ VTU series)."""
    input:
        lambda w: f"{RES}/runs/two_parameter/fig{'04' if w.num == '05' else '06'}/seed{SNAP_SEED}.nc",
    output:
        report(f"{RES}/paper/figures/fig{{num}}_snapshots.png", category=PAPER_CATEGORY,
               subcategory="Figures", caption="../report/paper_snapshots.rst"),
    wildcard_constraints:
        num="05|07",
    params:
        code=code("plots"),
    log:
        f"{RES}/logs/figures/fig{{num}}_snapshots.log",
    script:
        "../scripts/snapshot_figure.py"


rule energy_figure:
    """Fig. 9: energy terms of the undamped 20 GPa run, with the boundary work."""
    input:
        f"{RES}/runs/two_parameter/fig08/seed{SNAP_SEED}.nc",
    output:
        report(f"{RES}/paper/figures/fig09_energy.png", category=PAPER_CATEGORY,
               subcategory="Figures", caption="../report/paper_energy.rst"),
    params:
        code=code("plots"),
    log:
        f"{RES}/logs/figures/fig09_energy.log",
    script:
        "../scripts/energy_figure.py"


rule report:
    """results/report.md: the tables, the calibration and the figures in one page."""
    input:
        paper_outputs(),
        continuum_outputs(),
        cal=f"{RES}/paper/calibration.json",
        table=f"{RES}/paper/wave_speeds.md",
        topology=f"{RES}/paper/topology.json",
    output:
        f"{RES}/report.md",
    params:
        code=code("cases", "tables"),
        continuum=CONTINUUM,
    log:
        f"{RES}/logs/report.log",
    script:
        "../scripts/report.py"


rule sensitivity:
    """Effect of the unstated choices (pulse length, probe bands, damping level), from their sweeps."""
    input:
        expand(f"{RES}/{{name}}/sweep.nc", name=sorted(SENSITIVITY)),
    output:
        csv=report(f"{RES}/paper/sensitivity.csv", category=PAPER_CATEGORY, subcategory="Tables",
                   caption="../report/paper_sensitivity.rst"),
        md=f"{RES}/paper/sensitivity.md",
    params:
        code=code("sensitivity", "tables"),
        names=sorted(SENSITIVITY),
    localrule: True
    log:
        f"{RES}/logs/sensitivity.log",
    script:
        "../scripts/sensitivity.py"


rule alpha_scan:
    """The calibration's alpha scan (c12/c11 and the Fig. 8 speed at 2400 kg/m3), from its sweeps."""
    input:
        expand(f"{RES}/{{name}}/sweep.nc", name=sorted(ALPHA_SCAN)),
    output:
        csv=report(f"{RES}/paper/alpha_scan.csv", category=PAPER_CATEGORY, subcategory="Calibration",
                   caption="../report/paper_alpha_scan.rst"),
        md=f"{RES}/paper/alpha_scan.md",
    params:
        code=code("sensitivity", "tables"),
        names=sorted(ALPHA_SCAN),
    localrule: True
    log:
        f"{RES}/logs/alpha_scan.log",
    script:
        "../scripts/alpha_scan.py"
