from floerheo import stages

cfg = dict(snakemake.params.items())  # the knobs this stage reads
with stages.logged(snakemake.log[0]):
    stages.floes(cfg, snakemake.wildcards.alpha, snakemake.wildcards.beta,
                 snakemake.output.floes, snakemake.output.fsd)
