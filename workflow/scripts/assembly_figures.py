"""Snakemake: Figs. 2 and 3 (the packing and its bonds), topology report and VTU files."""
import json
import sys
from pathlib import Path

from dem import assembly, export, plots, topology
from dem.config import load_raw

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
a = assembly.read_csv(snakemake.input.csv)
out = snakemake.output
report = {}
for num, cfg_path, png, vtu in ((2, snakemake.input.fig2, out.png2, out.vtu2),
                                (3, snakemake.input.fig3, out.png3, out.vtu3)):
    cutoff = load_raw(cfg_path)["bonds"]["cutoff_gap"]
    i, j, gap = assembly.find_pairs(a, cutoff)
    rep = topology.report(len(a.radius), i, j, driven=assembly.lowest(a, 20))
    report[f"fig{num:02d}"] = {"cutoff_gap_m": cutoff, **{k: rep[k] for k in (
        "n_particles", "n_bonds", "n_components", "detached", "cluster_sizes", "coordination",
        "coordination_bonded")}}
    print(f"Fig. {num}: {topology.summary(rep)}")
    fig, _ = plots.plot_assembly(a, i, j, title=f"Fig. {num}: bonds for gaps < {cutoff * 1e3:g} mm")
    plots.save(fig, str(Path(png).with_suffix("")))
    export.assembly_vtu(vtu, a, i, j)
tmp = out.topology + ".tmp"
with open(tmp, "w") as fh:
    json.dump(report, fh, indent=2)
Path(tmp).replace(out.topology)
