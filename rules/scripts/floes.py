from floerheo import config, stages

stages.log_to(snakemake.log[0])
cfg = config.validate(snakemake.config)
stages.floes(cfg, snakemake.wildcards.alpha, snakemake.wildcards.beta, snakemake.output.floes, snakemake.output.fsd)
