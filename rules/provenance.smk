rule provenance:
    """How the results were made: the validated config, the floerheo commit, LAMMPS, plugin
    and package versions. It reruns whenever a result does, so it names the code that made them."""
    input:
        rheology=rules.collect.output.rheology,
        profiles=rules.collect.output.profiles,
        versions=version_outputs(),
        code=stage_code("provenance"),
    params:
        **stage_config("provenance"),
    output:
        provenance=f"{RESULTS}/provenance.json",
    log:
        f"{RESULTS}/logs/provenance.log",
    conda:
        ENV
    script:
        "scripts/provenance.py"
