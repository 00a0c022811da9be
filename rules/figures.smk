rule figures:
    """The published figure set for one forcing version."""
    input:
        rheology=rules.collect.output.rheology,
        profiles=rules.collect.output.profiles,
        mu=rules.fit.output.mu,
        phi=rules.fit.output.phi,
        code=stage_code("figures"),
    output:
        mu_I=f"{RESULTS}/version~{{version}}/mu_I.png",
        phi_I=f"{RESULTS}/version~{{version}}/phi_I.png",
        tau=f"{RESULTS}/version~{{version}}/tau_vs_gamma_dot.png",
        profiles=f"{RESULTS}/version~{{version}}/velocity_profiles.png",
        fsd=f"{RESULTS}/version~{{version}}/gamma_dot_vs_fsd.png",
    log:
        f"{RESULTS}/logs/figures/version~{{version}}.log",
    conda:
        ENV
    script:
        "scripts/figures.py"
