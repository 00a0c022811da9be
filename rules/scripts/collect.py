from floerheo import stages

stages.log_to(snakemake.log[0])
stages.collect(snakemake.input.steps, snakemake.input.profiles, snakemake.output.rheology, snakemake.output.profiles)
