from floerheo import stages

cfg = dict(snakemake.params.items())  # the knobs this stage reads
with stages.logged(snakemake.log[0]):
    stages.write_provenance(cfg, snakemake.output.provenance)
