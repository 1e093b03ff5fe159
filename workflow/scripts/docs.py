import shutil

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
film_table = read_table(snakemake.input.film)
if len(film_table):
    text += ["### Film thickness towards the sharp limit", "", markdown_table(film_table), "",
             markdown_table(read_table(snakemake.input.film_fits)), ""]
text += ["### Dynamic regime map", "", markdown_table(read_table(snakemake.input.map_summary)), ""]
write_text("\n".join(text), snakemake.output.dynamics)

laws = read_table(snakemake.input.power_laws)
laws = laws[laws["case"].isin(snakemake.params.power_law_cases)]
conventions = read_table(snakemake.input.conventions)
convention_columns = ["convention", "E_I_upper", "E_II_lower", "coexist_E_min", "coexist_E_max", "example_regimes",
                      "example_II_tip_force", "I_for_E_below_10", "I_II_coexist_10_to_30", "II_at_12_1p9",
                      "all_three"]
text = ["### Power laws from the local exponent n(T) (the Fig. 4 and Fig. 6 cases)", "", markdown_table(laws), "",
        "### Effective film thickness delta_eff (t*/tau_ve = 1)", "",
        markdown_table(read_table(snakemake.input.film_thickness)), "",
        "### Fig. 2 admissibility conventions (B = 2 row and the example (12, 1.9))", "",
        markdown_table(conventions[[c for c in convention_columns if c in conventions]]), ""]
write_text("\n".join(text), snakemake.output.analysis)
