from floerheo import config, stages

stages.log_to(snakemake.log[0])
cfg = config.validate(snakemake.config)
stages.fits(cfg, snakemake.input.rheology, snakemake.wildcards.version, snakemake.output.mu, snakemake.output.phi)
