rule floes:
    """Sample the floe size distribution and place the floes without overlap."""
    input:
        code=stage_code("floes"),
    params:
        **stage_config("floes"),
    output:
        floes=f"{RESULTS}/floes/alpha~{{alpha}}/beta~{{beta}}/floes.csv",
        fsd=f"{RESULTS}/floes/alpha~{{alpha}}/beta~{{beta}}/fsd.json",
    log:
        f"{RESULTS}/logs/floes/alpha~{{alpha}}/beta~{{beta}}.log",
    conda:
        ENV
    script:
        "scripts/floes.py"
