rule wind:
    """Load the frozen pack with one peak wind stress until it breaks (LAMMPS)."""
    input:
        data=rules.pack.output.data,
        floes=rules.pack.output.floes,
    output:
        breaks=f"{RESULTS}/wind/wind~{{tau}}/breaks.txt",
        series=f"{RESULTS}/wind/wind~{{tau}}/series.txt",
        final=f"{RESULTS}/wind/wind~{{tau}}/final.dump",
        meta=f"{RESULTS}/wind/wind~{{tau}}/run.json",
        lammps_log=f"{RESULTS}/wind/wind~{{tau}}/log.lammps",
    log:
        f"{RESULTS}/logs/wind/wind~{{tau}}.log",
    resources:
        mpi="mpiexec",
        tasks=CFG["numerics"]["mpi_tasks"],
    conda:
        ENV
    script:
        "scripts/wind.py"
