from floerheo import stages

cfg = dict(snakemake.params.items())  # the knobs this stage reads
with stages.logged(snakemake.log[0]):
    stages.prepare_pack(cfg, snakemake.input.floes, snakemake.input.fsd, snakemake.output.data,
                        snakemake.output.lammps_log, snakemake.resources.tasks, snakemake.resources.get("mpi", "mpiexec"))
