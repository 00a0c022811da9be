from floerheo import stages

with stages.logged(snakemake.log[0]):
    stages.plot(snakemake.input.rheology, snakemake.input.profiles, snakemake.input.mu, snakemake.input.phi,
                snakemake.wildcards.version, dict(snakemake.output.items()))
