from floerheo import stages

stages.log_to(snakemake.log[0])
stages.fits(snakemake.input.rheology, snakemake.wildcards.version, snakemake.output.mu, snakemake.output.phi)
