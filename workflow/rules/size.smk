# Size convergence: columns of 32..256 mm at 1x/2x the paper's width against periodic cells
# (study.size, docs/size_convergence.md). `make run` builds a small version; `make size` the
# full study (config/size_full.yaml) into results/size_full/.
from study.codehash import layer_hash

SIZE = config.get("size_convergence", {})
_SIZE_CODE = {"size": layer_hash(BASEDIR, ["study/size.py", "study/modal.py", "study/cases.py",
                                           "study/dispersion.py", "study/paper.py",
                                           "study/estimators/*.py", "config/paper/*.yaml"], ()),
              **code("dem")}


def _size_spec(path=None):
    """The size_convergence block: this config's, or the one in the file ``path``."""
    if path is None:
        return {k: v for k, v in SIZE.items() if k != "full"}
    import yaml
    with open(path if os.path.isabs(path) else os.path.join(BASEDIR, path)) as fh:
        return yaml.safe_load(fh)["size_convergence"]


def size_outputs(folder):
    return {"csv": f"{folder}/size_convergence.csv", "md": f"{folder}/size_convergence.md",
            "nc": f"{folder}/size_convergence.nc",
            "speed": f"{folder}/figures/size_speed_vs_length.png",
            "spread": f"{folder}/figures/size_seed_spread.png"}


_SMALL = size_outputs(f"{RES}/paper")
_FULL = size_outputs(f"{RES}/size_full")


rule size_convergence:
    """Size convergence (small version for make run): speeds vs L, seed spread, c_inf of cells."""
    output:
        csv=report(_SMALL["csv"], category=PAPER_CATEGORY, subcategory="Size convergence",
                   caption="../report/size_table.rst"),
        md=_SMALL["md"],
        nc=_SMALL["nc"],
        speed=report(_SMALL["speed"], category=PAPER_CATEGORY, subcategory="Size convergence",
                     caption="../report/size_speed.rst"),
        spread=report(_SMALL["spread"], category=PAPER_CATEGORY, subcategory="Size convergence",
                      caption="../report/size_spread.rst"),
    params:
        spec=_size_spec(),
        code=_SIZE_CODE,
        paper_configs=PAPER_CFG,
    log:
        f"{RES}/logs/size_convergence.log",
    script:
        "../scripts/size_convergence.py"


rule size_convergence_full:
    """The full size-convergence study (make size): every L x width, seeds until +-3 %."""
    output:
        csv=report(_FULL["csv"], category="Size convergence (full)", caption="../report/size_table.rst"),
        md=_FULL["md"],
        nc=_FULL["nc"],
        speed=report(_FULL["speed"], category="Size convergence (full)",
                     caption="../report/size_speed.rst"),
        spread=report(_FULL["spread"], category="Size convergence (full)",
                      caption="../report/size_spread.rst"),
    params:
        spec=_size_spec(SIZE.get("full", "config/size_full.yaml")),
        code=_SIZE_CODE,
        paper_configs=PAPER_CFG,
    log:
        f"{RES}/logs/size_convergence_full.log",
    script:
        "../scripts/size_convergence.py"


rule size_mechanisms:
    """Diagnostics of the size effect (make size): clamp vs roller, affine speed, base energy, dispersion."""
    output:
        nc=f"{RES}/size_full/size_mechanisms.nc",
        md=report(f"{RES}/size_full/size_mechanisms.md", category="Size convergence (full)",
                  caption="../report/size_mechanisms.rst"),
    params:
        spec=_size_spec(SIZE.get("full", "config/size_full.yaml")),
        code=_SIZE_CODE,
        paper_configs=PAPER_CFG,
    log:
        f"{RES}/logs/size_mechanisms.log",
    script:
        "../scripts/size_mechanisms.py"
