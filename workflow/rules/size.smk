# Size convergence: columns of 32..256 mm at 1x/2x the paper's width against periodic cells
# (study.paper.size, docs/size_convergence.md). `make run` builds a small version (results/paper/);
# `make size` the full study (config/size_full.yaml) into results/size_full/. Each (length,
# width) column set and each (height, width) cell set is its own job (parallel, resumable),
# collected by size_convergence / size_convergence_full. alpha and rho come from the calibration
# route size_convergence.calibration unless the block fixes both.
from study.pipeline.codehash import layer_hash

SIZE = config["size_convergence"]
_SIZE_CODE = {"size": layer_hash(BASEDIR, ["study/paper/size/*.py", "study/pipeline/size.py", "study/tools/stats.py",
                                           "study/tools/tables.py", "study/tools/modal.py", "study/paper/cases.py",
                                           "study/paper/dispersion.py", "study/paper/facts.py", "study/paper/calibration.py",
                                           "study/tools/estimators/*.py", "config/paper/*.yaml"], ()),
              **code("dem")}


def _size_spec(path=None):
    """The size_convergence block: this config's, or the one in the file ``path``."""
    if path is None:
        spec = {k: v for k, v in SIZE.items() if k != "full"}
    else:
        import yaml

        from common.config import merge
        with open(path if os.path.isabs(path) else os.path.join(BASEDIR, path)) as fh:
            block = yaml.safe_load(fh)["size_convergence"]
        spec = merge(_size_spec(), block)    # the file's values over this config's (and defaults)
    spec["calibration"] = spec.get("calibration") or CALS[0]
    return spec


SIZE_SPECS = {"paper": _size_spec(), "size_full": _size_spec(SIZE["full"])}


def _tag(x):
    return f"{x:g}"


def _size_cal(spec):
    fixed = spec.get("alpha") is not None and spec.get("density") is not None
    return [] if fixed else [f"{RES}/paper/calibration.json"]


def size_parts(folder):
    """The per-(length, width) column and per-(height, width) cell jobs' files of one study."""
    spec = SIZE_SPECS[folder]
    cols = [f"{RES}/{folder}/size/column_L{_tag(1e3 * L)}mm_W{_tag(w)}.json"
            for w in spec["width_factors"] for L in spec["lengths"]]
    cells = [f"{RES}/{folder}/size/cell_H{_tag(1e3 * H)}mm_W{_tag(w)}.json"
             for w in spec["cells"]["width_factors"] for H in spec["cells"]["heights"]]
    return cols + cells


def size_outputs(folder):
    return {"csv": f"{folder}/size_convergence.csv", "md": f"{folder}/size_convergence.md",
            "nc": f"{folder}/size_convergence.nc",
            "speed": f"{folder}/figures/size_speed_vs_length.png",
            "spread": f"{folder}/figures/size_seed_spread.png"}


_SMALL = size_outputs(f"{RES}/paper")
_FULL = size_outputs(f"{RES}/size_full")


rule size_part:
    """One column set (kind column: L in mm) or cell set (kind cell: H in mm) of a size study."""
    input:
        cal=lambda w: _size_cal(SIZE_SPECS[w.study]),
    output:
        f"{RES}/{{study}}/size/{{kind}}_{{dim}}{{mm}}mm_W{{wf}}.json",
    wildcard_constraints:
        study="paper|size_full",
        kind="column|cell",
        dim="L|H",
        mm=r"[0-9.]+",
        wf=r"[0-9.]+",
    params:
        spec=lambda w: SIZE_SPECS[w.study],
        code=_SIZE_CODE,
        paper_configs=PAPER_CFG,
    threads: 1
    resources:
        mem_mb=1500,
        runtime=120,
    log:
        f"{RES}/logs/{{study}}/size_{{kind}}_{{dim}}{{mm}}mm_W{{wf}}.log",
    script:
        "../scripts/size_part.py"


rule size_convergence:
    """Size convergence (small version for make run): speeds vs L, seed spread, c_inf of cells."""
    input:
        parts=size_parts("paper"),
        cal=_size_cal(SIZE_SPECS["paper"]),
    output:
        csv=report(_SMALL["csv"], category=PAPER_CATEGORY, subcategory="Size",
                   caption="../report/size_table.rst", labels={"result": "size table (CSV)"}),
        md=_SMALL["md"],
        nc=_SMALL["nc"],
        speed=report(_SMALL["speed"], category=PAPER_CATEGORY, subcategory="Size",
                     caption="../report/size_speed.rst", labels={"result": "speed vs length"}),
        spread=report(_SMALL["spread"], category=PAPER_CATEGORY, subcategory="Size",
                      caption="../report/size_spread.rst", labels={"result": "seed spread"}),
    params:
        spec=SIZE_SPECS["paper"],
        code=_SIZE_CODE,
    log:
        f"{RES}/logs/size_convergence.log",
    script:
        "../scripts/size_convergence.py"


rule size_convergence_full:
    """The full size-convergence study (make size): every L x width, seeds until +-3 %."""
    input:
        parts=size_parts("size_full"),
        cal=_size_cal(SIZE_SPECS["size_full"]),
    output:
        csv=report(_FULL["csv"], category="Size (full)", caption="../report/size_table.rst",
                   labels={"result": "size table (CSV)"}),
        md=_FULL["md"],
        nc=_FULL["nc"],
        speed=report(_FULL["speed"], category="Size (full)",
                     caption="../report/size_speed.rst", labels={"result": "speed vs length"}),
        spread=report(_FULL["spread"], category="Size (full)",
                      caption="../report/size_spread.rst", labels={"result": "seed spread"}),
    params:
        spec=SIZE_SPECS["size_full"],
        code=_SIZE_CODE,
    log:
        f"{RES}/logs/size_convergence_full.log",
    script:
        "../scripts/size_convergence.py"


rule size_mechanisms:
    """Diagnostics of the size effect (make size): clamp vs roller, affine speed, base energy, dispersion."""
    input:
        cal=_size_cal(SIZE_SPECS["size_full"]),
    output:
        nc=f"{RES}/size_full/size_mechanisms.nc",
        md=report(f"{RES}/size_full/size_mechanisms.md", category="Size (full)",
                  caption="../report/size_mechanisms.rst", labels={"result": "size mechanisms (Markdown)"}),
    params:
        spec=SIZE_SPECS["size_full"],
        code=_SIZE_CODE,
        paper_configs=PAPER_CFG,
    log:
        f"{RES}/logs/size_mechanisms.log",
    script:
        "../scripts/size_mechanisms.py"
