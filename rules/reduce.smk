rule reduce:
    """Contact and kinetic stress, mu, I and phi per theta step of one run group."""
    input:
        shear=SHEAR_OUTPUTS,
        fsd=rules.floes.output.fsd,
        code=stage_code("reduce"),
    params:
        **stage_config("reduce"),
    output:
        steps=f"{RESULTS}/reduced/alpha~{{alpha}}/beta~{{beta}}/p~{{p}}/version~{{version}}/steps.csv",
        profiles=f"{RESULTS}/reduced/alpha~{{alpha}}/beta~{{beta}}/p~{{p}}/version~{{version}}/profiles.csv",
    log:
        f"{RESULTS}/logs/reduce/alpha~{{alpha}}/beta~{{beta}}/p~{{p}}/version~{{version}}.log",
    conda:
        ENV
    script:
        "scripts/reduce.py"


rule collect:
    """All run groups' theta steps in one table (the output contract's rheology.csv)."""
    input:
        steps=reduced_steps(),
        profiles=reduced_profiles(),
        code=stage_code("collect"),
    output:
        rheology=f"{RESULTS}/rheology.csv",
        profiles=f"{RESULTS}/profiles.csv",
    log:
        f"{RESULTS}/logs/collect.log",
    conda:
        ENV
    script:
        "scripts/collect.py"
