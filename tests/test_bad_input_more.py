"""More bad input: an output that names one of the run's own input files, and the study
config's errors as Snakemake shows them.

``--force`` replaces an earlier *output*; it must never replace the config file or the
assembly CSV the run reads (``-o cfg.yaml --force`` used to overwrite the config with the
netCDF). The study config is checked by ``common.config.validate`` in the Snakefile, so a
typo gets one named error rather than a dump of the whole schema.
"""
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from tests.test_bad_input import CSV_OK as CSV, FEM, HEX     # the corpus's small cases

ROOT = Path(__file__).resolve().parent.parent


def _refused(capsys, status, words):
    err = capsys.readouterr().err
    assert status == 2, err
    for w in words:
        assert w in err, (w, err)
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err


@pytest.mark.parametrize("command", ["run", "homogenise"])
def test_dem_output_is_the_config_file(tmp_path, capsys, command):
    from dem.cli import main
    cfg = tmp_path / "cfg.yaml"
    cfg.write_text(yaml.safe_dump(HEX))
    before = cfg.read_bytes()
    # also through another spelling of the same path
    status = main([command, str(cfg), "-o", str(tmp_path / "." / "cfg.yaml"), "--force"])
    _refused(capsys, status, ["cfg.yaml", "is the input file", "also with --force"])
    assert cfg.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cfg.yaml"]


def test_dem_output_is_the_assembly_csv(tmp_path, capsys):
    from dem.cli import main
    (tmp_path / "a.csv").write_text(CSV)
    cfg = dict(HEX, assembly={"source": "csv", "csv": {"path": "a.csv", "width": 0.01}},
               drive=[{"select": {"lowest": 1}}], bonds={"cutoff_gap": 6e-4})
    (tmp_path / "cfg.yaml").write_text(yaml.safe_dump(cfg))
    status = main(["run", str(tmp_path / "cfg.yaml"), "-o", str(tmp_path / "a.csv"), "--force"])
    _refused(capsys, status, ["a.csv", "is the input file"])
    assert (tmp_path / "a.csv").read_text() == CSV


def test_fem_output_is_the_config_file(tmp_path, capsys):
    from continuum.cli import main
    cfg = tmp_path / "fem.yaml"
    cfg.write_text(yaml.safe_dump(FEM))
    before = cfg.read_bytes()
    status = main(["run", str(cfg), "-o", str(cfg), "--force", "-q"])
    _refused(capsys, status, ["fem.yaml", "is the input file"])
    assert cfg.read_bytes() == before


def test_fem_config_error_comes_before_the_target_check(tmp_path, capsys):
    """A bad config and an existing output without --force: the config's error is shown."""
    from continuum.cli import main
    bad = dict(FEM, mesh={"h": -1.0})
    (tmp_path / "fem.yaml").write_text(yaml.safe_dump(bad))
    (tmp_path / "fem.nc").write_bytes(b"old")
    status = main(["run", str(tmp_path / "fem.yaml"), "-o", str(tmp_path / "fem.nc"), "-q"])
    _refused(capsys, status, ["mesh.h = -1.0"])
    assert (tmp_path / "fem.nc").read_bytes() == b"old"


def test_study_config_typo_is_one_named_error(tmp_path):
    """Snakemake's own validation printed the whole schema for an unknown key."""
    snakemake = Path(sys.executable).parent / "snakemake"
    r = subprocess.run([str(snakemake), "-s", str(ROOT / "Snakefile"), "-n", "--cores", "1",
                        "--config", "seed=[0]", f"results={tmp_path / 'results'}"],
                       cwd=tmp_path, capture_output=True, text=True, timeout=300)
    text = r.stdout + r.stderr
    assert r.returncode != 0
    assert "seed = ['0']: must be absent: unknown field; allowed fields here are" in text, text[-3000:]
    assert "'seeds'" in text and "Failed validating" not in text
    assert not (tmp_path / "results").exists()
