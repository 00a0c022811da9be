rule reduce:
    """Crack angles, aggregates, failure modes and anisotropy of one wind run."""
    input:
        breaks=rules.wind.output.breaks,
        series=rules.wind.output.series,
        floes=rules.pack.output.floes,
        bonds=rules.pack.output.bonds,
        info=rules.pack.output.info,
    output:
        cracks=f"{RESULTS}/reduced/wind~{{tau}}/cracks.csv",
        aggregates=f"{RESULTS}/reduced/wind~{{tau}}/aggregates.csv",
        outlines=f"{RESULTS}/reduced/wind~{{tau}}/outlines.csv",
        modes=f"{RESULTS}/reduced/wind~{{tau}}/modes.csv",
        anisotropy=f"{RESULTS}/reduced/wind~{{tau}}/anisotropy.csv",
        summary=f"{RESULTS}/reduced/wind~{{tau}}/summary.json",
    log:
        f"{RESULTS}/logs/reduce/wind~{{tau}}.log",
    conda:
        ENV
    script:
        "scripts/reduce.py"


rule collect:
    """One row per wind stress, and the figures of the sweep."""
    input:
        summaries=expand(f"{RESULTS}/reduced/{{wind}}/summary.json", wind=WINDS),
    output:
        table=f"{RESULTS}/granularisation.csv",
        figures=[f"{RESULTS}/{name}" for name in FIGURES],
    log:
        f"{RESULTS}/logs/collect.log",
    conda:
        ENV
    script:
        "scripts/collect.py"
