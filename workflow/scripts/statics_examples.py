from _common import setup_log
from elastocap.io import write_table
from elastocap.statics.grid import branch_profiles

log = setup_log(snakemake)
write_table(branch_profiles(snakemake.params.examples, allow_tensile=snakemake.params.allow_tensile),
            snakemake.output[0])
