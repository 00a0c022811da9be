from floerheo import config, stages

stages.log_to(snakemake.log[0])
cfg = config.validate(snakemake.config)
stages.prepare_pack(cfg, snakemake.input.floes, snakemake.input.fsd, snakemake.output.data,
                    snakemake.output.lammps_log, snakemake.resources.tasks, snakemake.resources.get("mpi", "mpiexec"))
