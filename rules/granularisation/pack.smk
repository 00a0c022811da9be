rule pack:
    """Place the floes and freeze every pair of neighbours together."""
    output:
        data=f"{RESULTS}/pack/pack.data",
        floes=f"{RESULTS}/pack/floes.csv",
        bonds=f"{RESULTS}/pack/joints.csv",
        info=f"{RESULTS}/pack/pack.json",
    log:
        f"{RESULTS}/logs/pack.log",
    conda:
        ENV
    script:
        "scripts/pack.py"
