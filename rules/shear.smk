rule shear:
    """One shear run per run group: theta (wall) or target I (lees_edwards) stepped inside it."""
    input:
        floes=rules.floes.output.floes,
        fsd=rules.floes.output.fsd,
        data=rules.prepare.output.data,
    output:
        SHEAR_OUTPUTS,
    log:
        lammps=f"{RESULTS}/shear/alpha~{{alpha}}/beta~{{beta}}/p~{{p}}/version~{{version}}/log.lammps",
        rule=f"{RESULTS}/logs/shear/alpha~{{alpha}}/beta~{{beta}}/p~{{p}}/version~{{version}}.log",
    resources:
        mpi=mpi_launcher(CFG["run"]["mpi_tasks"]),
        tasks=CFG["run"]["mpi_tasks"],
    conda:
        ENV
    script:
        "scripts/shear.py"
