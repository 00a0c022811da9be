from floerheo import stages

with stages.logged(snakemake.log[0]):
    stages.collect(snakemake.input.steps, snakemake.input.profiles, snakemake.output.rheology,
                   snakemake.output.profiles)
