# The paper study: calibration on the calibration seeds, mode-based speeds of every route on
# both seed sets, DEM runs of the headline route, tables with bootstrap intervals, the checks
# that could have failed (predictions), the cycle convention, figures and the report.
from study.paper.calibration import HEADLINE_ROUTE, check_seed_split

CAL_SEEDS, VAL_SEEDS = check_seed_split(config["calibration_seeds"], config["validation_seeds"], SEEDS)
ALL_SEEDS = CAL_SEEDS + VAL_SEEDS
HEAD = HEADLINE_ROUTE
if HEAD not in CALS:
    raise ValueError(f"config field calibrations = {CALS}: must contain the headline route {HEAD!r}")
MODE_FIGS = [f for f in FIGS if f in ("08", "10", "11", "12")]
if not {"08", "11", "12"} <= set(MODE_FIGS):
    raise ValueError(f"config field figures = {config['figures']}: the calibration needs figures 8, 11 and 12")
BOOT = config["calibration"]
CYCLE = {"04", "06", "08"} <= set(FIGS)      # the cycle-convention study needs Figs. 4, 6 and 8


def paper_outputs():
    out = [f"{RES}/paper/paper.nc", f"{RES}/paper/wave_speeds.csv", f"{RES}/paper/wave_speeds.md",
           f"{RES}/paper/predictions.csv", f"{RES}/paper/predictions.md",
           f"{RES}/paper/figures/fig02_assembly.png"]
    if CYCLE:
        out += [f"{RES}/paper/cycle_convention.csv", f"{RES}/paper/cycle_convention.md"]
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


SENSITIVITY = {"sensitivity_pulse", "sensitivity_regions", "sensitivity_damping04", "sensitivity_damping06",
               "sensitivity_contacts"}


def modes(cals=None, figs=None):
    """Mode-based speed files, route x figure."""
    return expand(f"{RES}/paper/modes/{{cal}}/fig{{fig}}.nc", cal=cals or CALS, fig=figs or MODE_FIGS)


rule calibrate:
    """alpha and rho of every route from the calibration seeds (docs/calibration.md)."""
    input:
        assemblies=expand(f"{RES}/assemblies/seed{{seed}}.csv", seed=CAL_SEEDS),
        configs=expand(f"{PAPER_CFG}/fig{{fig}}.yaml", fig=["08", "11", "12"]),
    output:
        report(f"{RES}/paper/calibration.json", category=PAPER_CATEGORY, subcategory="Calibration",
               caption="../report/paper_calibration.rst", labels={"result": "calibration (JSON)"}),
    params:
        code=code("dem", "cases", "calibration"),
        seeds=CAL_SEEDS,
        routes=CALS,
        estimator=config["estimator"],
        bounds=config["calibration"]["alpha_bounds"],
        folder=PAPER_CFG,
    threads: 2                   # seeds in parallel (study.paper.calibration.parallel); the result does not depend on it
    resources:
        mem_mb=1500,        # two seeds at once; the whole `make run` peaks at 370 MB RSS (BENCHMARKS.md)
    log:
        f"{RES}/logs/calibrate.log",
    script:
        "../scripts/calibrate.py"


rule mode_speeds:
    """Mode-based speeds (no time integration) of one route and figure on every calibration and
    validation seed, with dc/dalpha and the cement admissibility."""
    input:
        cal=f"{RES}/paper/calibration.json",
        assemblies=expand(f"{RES}/assemblies/seed{{seed}}.csv", seed=ALL_SEEDS),
        config=f"{PAPER_CFG}/fig{{fig}}.yaml",
    output:
        f"{RES}/paper/modes/{{cal}}/fig{{fig}}.nc",
    params:
        code=code("dem", "cases", "calibration"),
        cal_seeds=CAL_SEEDS,
        val_seeds=VAL_SEEDS,
        estimator=config["estimator"],
    log:
        f"{RES}/logs/modes/{{cal}}_fig{{fig}}.log",
    script:
        "../scripts/mode_speeds.py"


rule predictions:
    """The checks that could have failed, each with its interval, target and outcome."""
    input:
        cal=f"{RES}/paper/calibration.json",
        modes=modes(cals=[HEAD]),
        runs=runs(cal=HEAD, figs=[f for f in ("04", "06", "08") if f in FIGS]),
        cycle=[f"{RES}/paper/cycle_convention.csv"] if CYCLE else [],
    output:
        csv=report(f"{RES}/paper/predictions.csv", category=PAPER_CATEGORY, subcategory="Tables",
                   caption="../report/paper_predictions.rst", labels={"result": "predictions (CSV)"}),
        md=f"{RES}/paper/predictions.md",
    params:
        code=code("calibration", "cases", "tables"),
        figs=MODE_FIGS,
        run_figs=[f for f in ("04", "06", "08") if f in FIGS],
        seeds=SEEDS,
        cal_seeds=CAL_SEEDS,
        estimator=config["estimator"],
        n_boot=BOOT["bootstrap"],
        boot_seed=BOOT["bootstrap_seed"],
    log:
        f"{RES}/logs/predictions.log",
    script:
        "../scripts/predictions.py"


rule cycle_convention:
    """Which cycle convention (2L/c or 4L/c per cycle) fits the paper's absolute times."""
    input:
        cal=f"{RES}/paper/calibration.json",
        assemblies=expand(f"{RES}/assemblies/seed{{seed}}.csv", seed=SEEDS),
    output:
        csv=report(f"{RES}/paper/cycle_convention.csv", category=PAPER_CATEGORY, subcategory="Calibration",
                   caption="../report/paper_cycle_convention.rst", labels={"result": "cycle convention (CSV)"}),
        md=f"{RES}/paper/cycle_convention.md",
    params:
        code=code("dem", "cases", "calibration", "tables"),
        seeds=SEEDS,
        folder=PAPER_CFG,
    log:
        f"{RES}/logs/cycle_convention.log",
    script:
        "../scripts/cycle_convention.py"
ALPHA_SCAN = {"alpha_scan_fig08", "alpha_scan_fig11", "alpha_scan_fig12"}


rule collect:
    """Every run's speeds and topology in one Dataset: calibration x figure x seed x estimator."""
    input:
        speeds=speeds(cals=[HEAD]),
        cal=f"{RES}/paper/calibration.json",
    output:
        f"{RES}/paper/paper.nc",
    params:
        code=code("collect", "cases"),
        cals=[HEAD],
        figs=FIGS,
        seeds=SEEDS,
    log:
        f"{RES}/logs/collect.log",
    script:
        "../scripts/collect.py"


rule table:
    """wave_speeds.csv and its Markdown twin: the mode-based speeds of every route and the
    signal estimators of the headline runs, per role, with bootstrap 95 % intervals."""
    input:
        paper=f"{RES}/paper/paper.nc",
        cal=f"{RES}/paper/calibration.json",
        modes=modes(),
    output:
        csv=report(f"{RES}/paper/wave_speeds.csv", category=PAPER_CATEGORY, subcategory="Tables",
                   caption="../report/paper_wave_speeds.rst", labels={"result": "wave speeds (CSV)"}),
        md=f"{RES}/paper/wave_speeds.md",
    params:
        code=code("tables", "calibration", "cases"),
        cals=CALS,
        figs=MODE_FIGS,
        cal_seeds=CAL_SEEDS,
        val_seeds=VAL_SEEDS,
        estimator=config["estimator"],
        n_boot=BOOT["bootstrap"],
        boot_seed=BOOT["bootstrap_seed"],
    log:
        f"{RES}/logs/table.log",
    script:
        "../scripts/table.py"


rule history_figure:
    """Six-region velocity histories in the style of Figs. 4, 6, 8, 10, 11, 12."""
    input:
        f"{RES}/runs/{HEAD}/fig{{fig}}/seed{SNAP_SEED}.nc",
    output:
        report(f"{RES}/paper/figures/fig{{fig}}_histories.png", category=PAPER_CATEGORY,
               subcategory="Figures", caption="../report/paper_histories.rst",
               labels={"result": "Fig. {fig} histories"}),
    params:
        code=code("plots"),
    log:
        f"{RES}/logs/figures/fig{{fig}}_histories.log",
    script:
        "../scripts/history_figure.py"


rule snapshot_figure:
    """Figs. 5a-f and 7a-f: vertical velocity of every particle at six times (+ VTU series)."""
    input:
        lambda w: f"{RES}/runs/{HEAD}/fig{'04' if w.num == '05' else '06'}/seed{SNAP_SEED}.nc",
    output:
        report(f"{RES}/paper/figures/fig{{num}}_snapshots.png", category=PAPER_CATEGORY,
               subcategory="Figures", caption="../report/paper_snapshots.rst",
               labels={"result": "Fig. {num} snapshots"}),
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
        f"{RES}/runs/{HEAD}/fig08/seed{SNAP_SEED}.nc",
    output:
        report(f"{RES}/paper/figures/fig09_energy.png", category=PAPER_CATEGORY,
               subcategory="Figures", caption="../report/paper_energy.rst",
               labels={"result": "Fig. 9 energy"}),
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
        predictions=f"{RES}/paper/predictions.md",
        cycle=[f"{RES}/paper/cycle_convention.md"] if CYCLE else [],
        topology=f"{RES}/paper/topology.json",
        # the effective-medium and size tables (rules included after this file: a function input)
        extra=lambda wc: effective_medium_outputs() + ([_SMALL["md"]] if SIZE else []),
        # the tables and figures of the sweeps in config["sweeps"] (report.smk)
        sweeps=lambda wc: [f for files in report_sweeps().values() for f in files["tables"] + files["figures"]],
    output:
        f"{RES}/report.md",
    params:
        code=code("cases", "tables"),
        summary=lambda wc: HTML_CODE,      # study/paper/summary.py (report.smk)
        continuum=CONTINUUM,
        sweeps=lambda wc: report_sweeps(),
    log:
        f"{RES}/logs/report.log",
    script:
        "../scripts/report.py"


rule sensitivity:
    """Effect of the unstated choices (pulse length, probe bands, damping level), from their sweeps."""
    input:
        expand(f"{RES}/{{name}}/sweep.nc", name=sorted(SENSITIVITY)),
    output:
        csv=report(f"{RES}/paper/sensitivity.csv", category=PAPER_CATEGORY, subcategory="Sensitivity",
                   caption="../report/paper_sensitivity.rst", labels={"result": "sensitivity (CSV)"}),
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
        csv=report(f"{RES}/paper/alpha_scan.csv", category=PAPER_CATEGORY, subcategory="Alpha scan",
                   caption="../report/paper_alpha_scan.rst", labels={"result": "alpha scan (CSV)"}),
        md=f"{RES}/paper/alpha_scan.md",
    params:
        code=code("sensitivity", "tables"),
        names=sorted(ALPHA_SCAN),
    localrule: True
    log:
        f"{RES}/logs/alpha_scan.log",
    script:
        "../scripts/alpha_scan.py"
