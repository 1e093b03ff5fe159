from _common import setup_log
from elastocap.io import write_json

log = setup_log(snakemake)
write_json({"case": snakemake.wildcards.case, **snakemake.params.run}, snakemake.output[0])
