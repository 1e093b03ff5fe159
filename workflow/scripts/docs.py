import shutil

import pandas as pd

from _common import setup_log
from elastocap.analysis.comparison import markdown_table
from elastocap.io import read_table, write_text

log = setup_log(snakemake)
for src, dst in zip(snakemake.input.figures, snakemake.output.figures):
    shutil.copyfile(src, dst)
shutil.copyfile(snakemake.input.comparison, snakemake.output.comparison)
measures = read_table(snakemake.input.measures)
columns = ["case", "E", "B", "k", "contact", "delta", "run_status", "final_regime", "zm_end", "zm_equilibrium",
           "zm_film_static", "static_regimes", "h_tip_min", "T_h_tip_min", "t_contact", "t_star", "t_star_s",
           "tau_wait"]
summary = measures[[c for c in columns if c in measures]]
threshold = read_table(snakemake.input.threshold)
text = ["### Dynamic runs of the default configuration", "", markdown_table(summary), "",
        "### Contact threshold at fixed B", "", markdown_table(threshold), ""]
film = read_table(snakemake.input.film)
if len(film):
    text += ["### Film thickness towards the sharp limit", "", markdown_table(film), "",
             markdown_table(read_table(snakemake.input.film_fits)), ""]
text += ["### Dynamic regime map", "", markdown_table(read_table(snakemake.input.map_summary)), ""]
write_text("\n".join(text), snakemake.output.dynamics)
