# The material speed of the paper's microstructures (study.paper.material, study.paper.column_check,
# docs/material_speed.md): square doubly periodic cells on a size ladder (relaxed moduli,
# sqrt(C22 / rho_wave)) and the static column check (clamped base, free top, body-force
# compliance). `make run` builds the small ladder of the schema's defaults (results/paper/);
# `snakemake material_full` the full one (config/material_full.yaml -> results/material_full/).
# Each cell size and each (length, width) column set is its own job.
MATERIAL = config["material"]          # filled from the schema (workflow/schemas/config.schema.yaml)
_MAT_FILES = ["study/paper/size/*.py", "study/paper/dispersion.py", "study/paper/facts.py", "study/paper/calibration.py",
              "study/tools/tables.py", "config/paper/*.yaml"]
# per rule: the cells do not rerun when only the column check's code changes, and vice versa
_MAT_CODE = {"material": layer_hash(BASEDIR, ["study/paper/material.py"] + _MAT_FILES, ()), **code("dem")}
_COL_CODE = {"column": layer_hash(BASEDIR, ["study/paper/column_check.py"] + _MAT_FILES, ()),
             "material": _MAT_CODE["material"], **code("dem")}


def _material_spec(path=None):
    """The material block (checked): this config's, or the one in the file ``path`` over it."""
    from study.paper.material import check_spec
    spec = {k: v for k, v in MATERIAL.items() if k not in ("full", "enabled")}
    if path is not None:
        import yaml

        from common.config import merge
        with open(path if os.path.isabs(path) else os.path.join(BASEDIR, path)) as fh:
            spec = merge(spec, yaml.safe_load(fh)["material"])
    spec["calibration"] = spec.get("calibration") or CALS[0]
    return check_spec(spec, "material" if path is None else f"material ({path})")


MATERIAL_SPECS = {"paper": _material_spec(),
                  "material_full": _material_spec(MATERIAL["full"])}


def _mat_params(study, keys):
    """The part of a study's material block a rule depends on (a changed key reruns only it)."""
    spec = MATERIAL_SPECS[study]
    return {k: spec[k] for k in keys if k in spec}


def _cell_params(study, mm):
    """One ladder size's settings: its side, its seeds and what the cells depend on."""
    from study.paper.material import size_seeds
    spec = MATERIAL_SPECS[study]
    k = next(i for i, S in enumerate(spec["sizes"]) if _mm(S) == mm)
    return {**_mat_params(study, ("figures", "solver", "calibration", "alpha", "density")),
            "size": spec["sizes"][k], "seeds": size_seeds(spec, k)}


def _mat_cal(spec):
    fixed = spec.get("alpha") is not None and spec.get("density") is not None
    return [] if fixed else [f"{RES}/paper/calibration.json"]


def _mm(x):
    return f"{1e3 * x:g}"


def material_cell_parts(study):
    return [f"{RES}/{study}/material/cells_S{_mm(S)}mm.json" for S in MATERIAL_SPECS[study]["sizes"]]


def material_column_parts(study):
    c = MATERIAL_SPECS[study]["column"]
    return [f"{RES}/{study}/material/column_L{_mm(L)}mm_W{w:g}.json"
            for w in c["width_factors"] for L in c["lengths"]]


def material_outputs(study="paper"):
    """The tables of a material study (none for the default target when material.enabled is false)."""
    if study == "paper" and not MATERIAL["enabled"]:
        return []
    return [f"{RES}/{study}/{name}.{ext}" for name in ("material_speed", "column_check")
            for ext in ("csv", "md")] + [f"{RES}/{study}/material_speed.nc"]


rule material_cells:
    """Relaxed moduli of the square periodic cells of one ladder size, every figure and seed."""
    input:
        cal=lambda w: _mat_cal(MATERIAL_SPECS[w.study]),
    output:
        f"{RES}/{{study}}/material/cells_S{{mm}}mm.json",
    wildcard_constraints:
        study="paper|material_full",
        mm=r"[0-9.]+",
    params:
        spec=lambda w: _cell_params(w.study, w.mm),
        code=_MAT_CODE,
        paper_configs=PAPER_CFG,
    threads: 1
    resources:
        mem_mb=3000,
        runtime=240,
    log:
        f"{RES}/logs/{{study}}/material_cells_S{{mm}}mm.log",
    script:
        "../scripts/material_cells.py"


rule material_column:
    """Static column check of one (length, width) column set, every figure and seed."""
    input:
        cal=lambda w: _mat_cal(MATERIAL_SPECS[w.study]),
    output:
        f"{RES}/{{study}}/material/column_L{{mm}}mm_W{{wf}}.json",
    wildcard_constraints:
        study="paper|material_full",
        mm=r"[0-9.]+",
        wf=r"[0-9.]+",
    params:
        spec=lambda w: _mat_params(w.study, ("figures", "column", "solver", "calibration", "alpha", "density")),
        code=_COL_CODE,
        paper_configs=PAPER_CFG,
    threads: 1
    resources:
        mem_mb=3000,
        runtime=240,
    log:
        f"{RES}/logs/{{study}}/material_column_L{{mm}}mm_W{{wf}}.log",
    script:
        "../scripts/material_column.py"


rule material_seam:
    """The seam check: S x S and S x 2S cells cut from the same deposits."""
    input:
        cal=lambda w: _mat_cal(MATERIAL_SPECS[w.study]),
    output:
        f"{RES}/{{study}}/material/seam_check.json",
    wildcard_constraints:
        study="paper|material_full",
    params:
        spec=lambda w: _mat_params(w.study, ("figures", "seam_check", "first_seed", "solver", "calibration", "alpha", "density")),
        code=_MAT_CODE,
        paper_configs=PAPER_CFG,
    threads: 1
    resources:
        mem_mb=3000,
        runtime=240,
    log:
        f"{RES}/logs/{{study}}/material_seam.log",
    script:
        "../scripts/material_seam.py"


rule material_speed:
    """The ladder collected: material_speed.{csv,md,nc} and column_check.{csv,md}."""
    input:
        cells=lambda w: material_cell_parts(w.study),
        columns=lambda w: material_column_parts(w.study),
        seam=f"{RES}/{{study}}/material/seam_check.json",
    output:
        csv=f"{RES}/{{study}}/material_speed.csv",
        md=f"{RES}/{{study}}/material_speed.md",
        nc=f"{RES}/{{study}}/material_speed.nc",
        check_csv=f"{RES}/{{study}}/column_check.csv",
        check_md=f"{RES}/{{study}}/column_check.md",
    wildcard_constraints:
        study="paper|material_full",
    params:
        spec=lambda w: MATERIAL_SPECS[w.study],
        code=_COL_CODE,
    log:
        f"{RES}/logs/{{study}}/material_speed.log",
    script:
        "../scripts/material_speed.py"


rule material_full:
    """The full ladder and column check (config/material_full.yaml) into results/material_full/."""
    input:
        material_outputs("material_full"),
