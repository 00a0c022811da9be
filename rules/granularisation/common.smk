# The validated configuration (its own schema: floerheo/schemas/granularisation.schema.json)
# and the paths. A bad field stops the workflow here, naming it.
from floerheo.granularisation import config as gran_config

CFG = gran_config.validate(config)
RESULTS = f"results/{CFG['name']}"
WINDS = [gran_config.wind_folder(v) for v in CFG["wind"]["stress_Pa"]]
ENV = "../../envs/environment.yaml"
FIGURES = ["crack_angles.png", "aggregate_areas.png", "failure_modes.png", "anisotropy.png"]


wildcard_constraints:
    tau=r"[0-9.eE+-]+",


def final_outputs():
    return [f"{RESULTS}/granularisation.csv"] + [f"{RESULTS}/{name}" for name in FIGURES]
