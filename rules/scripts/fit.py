from floerheo import stages

cfg = dict(snakemake.params.items())  # the knobs this stage reads
with stages.logged(snakemake.log[0]):
    stages.fits(cfg, snakemake.input.rheology, snakemake.wildcards.version, snakemake.output.mu,
                snakemake.output.phi)
