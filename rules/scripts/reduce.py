from pathlib import Path

from floerheo import stages

cfg = dict(snakemake.params.items())  # the knobs this stage reads
with stages.logged(snakemake.log[0]):
    stages.reduce_group(cfg, stages.group_from_wildcards(snakemake.wildcards),
                        Path(snakemake.input.shear[0]).parent, snakemake.input.fsd, snakemake.output.steps,
                        snakemake.output.profiles)
