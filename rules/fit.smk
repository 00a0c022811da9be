rule fit:
    """mu(I) and phi(I) fits with standard errors and covariance, per forcing version."""
    input:
        rheology=rules.collect.output.rheology,
        code=stage_code("fit"),
    params:
        **stage_config("fit"),
    output:
        mu=f"{RESULTS}/version~{{version}}/mu_I_fit.json",
        phi=f"{RESULTS}/version~{{version}}/phi_I_fit.json",
    log:
        f"{RESULTS}/logs/fit/version~{{version}}.log",
    conda:
        ENV
    script:
        "scripts/fit.py"
