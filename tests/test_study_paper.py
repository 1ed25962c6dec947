"""Paper facts have one source: config/paper_results.csv and config/paper/figNN.yaml agree."""
import pytest

from dem.config import load_raw
from study.paper.facts import PAPER_CONFIGS, paper_table

TABLE = paper_table()


@pytest.mark.parametrize("fig", sorted(TABLE))
def test_figure_config_matches_the_paper_table(fig):
    row = TABLE[fig]
    cfg = load_raw(PAPER_CONFIGS / f"fig{fig:02d}.yaml")
    assert cfg["bonds"]["modulus"] == pytest.approx(row["modulus"], rel=1e-12)
    assert cfg["bonds"]["cutoff_gap"] == pytest.approx(row["cutoff_gap"], rel=1e-12)
    assert cfg["bonds"]["intact_fraction"] == pytest.approx(row["intact_fraction"], rel=1e-12)
    assert (cfg.get("damping", {}).get("type", "none") != "none") == row["damped"]


def test_every_figure_config_is_in_the_table():
    figs = sorted(int(p.stem[3:]) for p in PAPER_CONFIGS.glob("fig*.yaml"))
    assert figs == sorted(TABLE)
