from _common import setup_log
from elastocap.analysis.comparison import comparison_table, computed_values, to_markdown
from elastocap.analysis.options import AnalysisOptions
from elastocap.io import read_table, write_table, write_text

log = setup_log(snakemake)
inp = snakemake.input
figures = snakemake.params.figures
values = computed_values(regime_map=read_table(inp.regime_map), example_profiles=read_table(inp.example_profiles),
                         edge_exponents=read_table(inp.edge_exponents), edge=read_table(inp.edge),
                         measures=read_table(inp.measures), fig6_case=figures["fig6_case"],
                         examples=snakemake.params.examples, fig4_cases=figures["fig4_cases"],
                         contact_threshold=read_table(inp.contact_threshold),
                         conventions=read_table(inp.conventions), power_laws=read_table(inp.power_laws),
                         t_prime_fits=read_table(inp.t_prime_fits), film_thickness=read_table(inp.film_thickness),
                         analysis=AnalysisOptions.from_section(snakemake.params.analysis),
                         default_delta=snakemake.params.default_delta, touching_case=figures["fig6_touching_case"],
                         t_prime_exponent=read_table(inp.t_prime_exponent),
                         tanner_sensitivity=read_table(inp.tanner_sensitivity),
                         viscosity_collapse=read_table(inp.viscosity_collapse),
                         fold_points=read_table(inp.fold_points))
table = comparison_table(values)
write_table(table.astype({"paper": str, "computed": str}), snakemake.output.csv)
write_text(to_markdown(table), snakemake.output.md)
