"""Load a results folder (``results/<name>/``, the README's output contract) into pandas objects.

One loader for the figures, the notebooks in ``postproc/`` and the benchmarks::

    from floerheo import results
    res = results.load("results/default")
    res.rheology                 # rheology.csv; .attrs["units"] {column: unit}, .attrs["flags"]
    res.fits                     # one row per version, relation (mu, phi) and model, with its status
    res.fit("B", "mu")           # the fit's JSON as written (what figures.mu_of_I draws)
    res.version("B")             # one version's rows, profiles and fits, as its figures take them
    res.profiles                 # profiles.csv, with units
    res.groups                   # one row per run group and shear mode, with its run folder
    run = res.run("wall", alpha=1.5, beta=10, pressure_Pa=6000, version="A")
    run.cell                     # cell.json: geometry [m], forces [N], step counts
    run.timeseries               # fix print series plus p^c, tau^c [Pa] and the window flag
    run.windows                  # one row per theta step or rate: its steady-state window [s]
    run.frames(0)                # floe frames of window 0 (floerheo.dumps.Frame), wall mode with output.floe_frames
    run.universe(0)              # the same frames as an MDAnalysis Universe

Every file is read through the checked readers of :mod:`floerheo.dumps`: a file cut short is
refused with :class:`floerheo.dumps.TruncatedOutputError` naming it, never read as a shorter run.

Units: a column's unit follows from its name (``_Pa``, ``_m``, ``_s``, ``_per_s``, ``_m_s``,
``_deg``, ...; a standard error ``X_se`` has the unit of ``X``); the names without a suffix are
listed in :data:`NAMED_UNITS` (dimensionless ones have unit ``"1"``), among them the decks' 2d
stress sums of :data:`DECK_UNITS` (wall ``S_*_Nm`` in N m, Lees-Edwards ``P_*_Nm`` in N/m). Text columns have no unit.
"""

from __future__ import annotations

import json
import warnings
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np
import pandas as pd

from . import config, dumps, reduce

# Unit of a column from the end of its name, longest first (so "_m_s" is not read as "_s").
SUFFIX_UNITS = (("_m2_s2", "m^2 s^-2"), ("_kg_m3", "kg m^-3"), ("_per_s", "s^-1"), ("_m_s", "m s^-1"),
                ("_rad_s", "rad s^-1"), ("_Pa", "Pa"), ("_deg", "deg"), ("_J", "J"),
                ("_m", "m"), ("_s", "s"))
# The decks' 2d sums end in "_Nm" for both units, so each is named here (a new "_Nm" column is
# refused until it is): shear_wall.lmp's stress/atom sums S_ab = -(1/2) sum r_a f_b [N m] and
# shear_lees_edwards.lmp's pressure tensor P_ab = sum r_a f_b / V and its kinetic part [N/m].
DECK_UNITS = {
    "wall": {f"S_{ab}_Nm": "N m" for ab in ("xx", "yy", "xy")},
    "lees_edwards": {f"{p}_{ab}_Nm": "N m^-1" for p in ("P", "Pk") for ab in ("xx", "yy", "xy")},
}
# Columns whose name carries no unit suffix.
NAMED_UNITS = {
    **DECK_UNITS["wall"], **DECK_UNITS["lees_edwards"],
    "beta": "m", "v_top_mean": "m s^-1", "v_top_var": "m^2 s^-2", "v_top_se": "m s^-1",
    **{name: "1" for name in (
        "alpha", "n_floes", "size_span", "stiffness_scale", "stiffness_number", "dt_safety", "fsd_seed",
        "theta_index", "rate_index", "phase", "step", "n_frames", "mu", "mu_t", "phi", "momentum_balance",
        "sigma_t_22_over_p", "sigma_22_over_p", "inertial_number", "inertial_number_target",
        "inertial_number_truncated", "inertial_number_sample", "inertial_number_closed_form", "inertial_number_branch",
        "inertial_number_layer_rate", "inertial_number_boundary_rate", "floes_across_layer", "strain",
        "strain_window", "spinup_strain", "window_end_mu_se", "x2_over_H", "n_samples", "v_top_n_effective", "bin_index", "window", "id", "type",
        "phi_max", "drag_share")},
}
# The rows' yes/no flags (rheology.csv); unusable_reason says why a row is not usable.
FLAGS = ("quasi_static", "steady", "pressure_held", "phi_valid", "enough_floes", "homogeneous_shear", "usable")
# Text columns: the run group and how a row was made.
TEXT_COLUMNS = ("shear_mode", "version", "unusable_reason", "steady_reason", "spinup_end_reason", "window_end_reason",
                "inertial_length_definition",
                "shear_rate_definition", "kinetic_stress_reference", "contact_stress_source", "control_volume")
RUN_GROUP = ["shear_mode", "alpha", "beta", "pressure_target_Pa", "version"]
FIT_FILES = {"mu": "mu_I_fit.json", "phi": "phi_I_fit.json"}


class ResultsError(ValueError):
    """A results folder or one of its tables is not what the output contract describes."""


def unit_of(column: str, columns=()) -> str | None:
    """The unit of a table column from its name; a standard error ``X_se`` takes the unit of
    ``X`` or of the column among ``columns`` that is ``X`` plus a unit suffix (p_c_se: p_c_Pa).
    None for a name this module does not know."""
    if column in NAMED_UNITS:
        return NAMED_UNITS[column]
    if column.endswith("_se"):
        base = column.removesuffix("_se")
        if base in NAMED_UNITS:
            return NAMED_UNITS[base]
        return next((unit for suffix, unit in SUFFIX_UNITS if base + suffix in columns), None)
    return next((unit for suffix, unit in SUFFIX_UNITS if column.endswith(suffix)), None)


def units(df: pd.DataFrame) -> dict:
    """{column: unit} of the numeric columns of ``df`` (flags and text have none). A numeric
    column whose unit is unknown is refused: a unit must never be guessed."""
    out, unknown = {}, []
    for column in df.columns:
        kind = df[column].dtype
        if column in TEXT_COLUMNS or pd.api.types.is_bool_dtype(kind) or not pd.api.types.is_numeric_dtype(kind):
            continue
        unit = unit_of(column, df.columns)
        if unit is None:
            unknown.append(column)
        else:
            out[column] = unit
    if unknown:
        raise ResultsError(f"no unit known for the columns {unknown}: name them with a unit suffix "
                           f"({', '.join(s for s, _ in SUFFIX_UNITS)}) or add them to results.NAMED_UNITS")
    return out


def _with_units(df: pd.DataFrame, path: Path) -> pd.DataFrame:
    try:
        df.attrs["units"] = units(df)
    except ResultsError as exc:
        raise ResultsError(f"{path}: {exc}") from None
    df.attrs["source"] = str(path)
    return df


def read_rheology(path: str | Path) -> pd.DataFrame:
    """rheology.csv with ``attrs["units"]`` and ``attrs["flags"]`` (the boolean flag columns,
    checked to be booleans); ``unusable_reason`` is text, missing where the row is usable."""
    path = Path(path)
    df = pd.read_csv(path)
    missing = [c for c in RUN_GROUP + list(FLAGS) if c not in df.columns]
    if missing:
        raise ResultsError(f"{path}: lacks the columns {missing} of the output contract")
    not_bool = [f for f in FLAGS if df[f].dtype != bool]
    if not_bool:
        raise ResultsError(f"{path}: the flags {not_bool} are not all True/False")
    if "unusable_reason" in df:
        df["unusable_reason"] = df["unusable_reason"].astype("str").where(df["unusable_reason"].notna())
    df = _with_units(df, path)
    df.attrs["flags"] = list(FLAGS)
    return df


def read_profiles(path: str | Path) -> pd.DataFrame:
    """profiles.csv (the binned velocity profiles of every run group and step) with units."""
    return _with_units(pd.read_csv(path), Path(path))


def read_fit(path: str | Path) -> dict:
    """One fit JSON (mu_I_fit.json or phi_I_fit.json) as written by floerheo.fit."""
    path = Path(path)
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise ResultsError(f"{path}: not valid JSON ({exc})") from None


def fit_rows(version: str, relation: str, res: dict) -> list[dict]:
    """Rows of :attr:`Results.fits` from one fit JSON: one per model, its parameters and their
    standard errors as columns, ``ok`` True only for status ``ok`` (every parameter constrained)."""
    models = {"mu": res} if relation == "mu" else {k: res[k] for k in ("linear", "tanh") if k in res}
    rows = []
    for key, m in models.items():
        row = {"version": version, "relation": relation, "form": key, "model": m.get("model"),
               "status": m.get("status", "no fit"), "ok": m.get("status") == "ok",
               "n_points": m.get("n_points", 0), "reduced_chi2": m.get("reduced_chi2", np.nan)}
        lo, hi = m.get("I_range_used") or (np.nan, np.nan)
        row.update(I_min=lo, I_max=hi)
        for name in m.get("parameters", []):
            row[name], row[f"{name}_se"] = m.get(name, np.nan), m.get(f"{name}_se", np.nan)
        rows.append(row)
    return rows


@dataclass(frozen=True)
class VersionResults:
    """What one forcing version's figures draw: its table rows, profiles and both fits."""

    version: str
    rheology: pd.DataFrame
    profiles: pd.DataFrame
    mu_fit: dict
    phi_fit: dict


def version_results(version: str, rheology_csv, profiles_csv, mu_json, phi_json) -> VersionResults:
    """One version's rows of rheology.csv and profiles.csv (units kept) with its fit files."""
    rheology, profiles = read_rheology(rheology_csv), read_profiles(profiles_csv)
    if version not in set(rheology.version):
        raise ResultsError(f"{rheology_csv}: no rows of version {version!r}")
    return VersionResults(version, rheology[rheology.version == version], profiles[profiles.version == version],
                          read_fit(mu_json), read_fit(phi_json))


@dataclass
class Run:
    """One shear run's folder (``shear/mode~M/alpha~A/beta~B/p~P/version~V/``): its cell, time
    series, steady-state windows and, in the wall mode, the floe frames of each window.

    ``thickness_m`` (floe thickness h) and ``density_kg_m3`` turn LAMMPS's 2d sums into
    stresses [Pa] and radii into masses [kg]."""

    path: Path
    thickness_m: float
    density_kg_m3: float

    @classmethod
    def from_dir(cls, path: str | Path, thickness_m: float, density_kg_m3: float) -> "Run":
        path = Path(path)
        if not (path / "cell.json").exists():
            raise FileNotFoundError(f"{path}: no cell.json, not a shear run folder")
        return cls(path, float(thickness_m), float(density_kg_m3))

    @cached_property
    def cell(self) -> dict:
        return dumps.read_cell(self.path / "cell.json")

    @property
    def shear_mode(self) -> str:
        return "wall" if "n_theta" in self.cell else "lees_edwards"

    @cached_property
    def counts(self) -> dumps.RunCounts:
        return dumps.run_counts(self.cell)

    @property
    def window_index(self) -> str:
        """The time series' column of the window: theta_index (wall) or rate_index."""
        return "theta_index" if self.shear_mode == "wall" else "rate_index"

    @cached_property
    def timeseries(self) -> pd.DataFrame:
        """The deck's time series (floerheo.dumps.read_timeseries, checked against cell.json)
        with the contact pressure ``p_c_Pa`` and shear stress ``tau_c_Pa`` of every sample and
        ``in_window`` (True inside a steady-state averaging window, False in a spin-up).

        Wall mode: p^c and tau^c of the sheared layer from the summed stress/atom (as the
        frame-based reduction takes them from floe frames without contact frames; the table's
        means are of the in-situ contact sums over the contact lines' control volume instead). Lees-Edwards: of the whole cell
        from the pair pressure tensor, P = sum r (x) f / V, sigma = -P / h (tau = sigma_21)."""
        ts = dumps.read_timeseries(self.path / "timeseries.txt", self.counts.window_samples)
        if self.shear_mode == "wall":
            stress = reduce.layer_stress_series(ts, self.cell, self.thickness_m)
            ts["p_c_Pa"], ts["tau_c_Pa"] = stress.p_c_Pa.to_numpy(), stress.tau_c_Pa.to_numpy()
        else:
            ts["p_c_Pa"] = (ts.P_xx_Nm + ts.P_yy_Nm) / (2 * self.thickness_m)
            ts["tau_c_Pa"] = -ts.P_xy_Nm / self.thickness_m
        ts["in_window"] = ts.phase == 1
        return _with_units(ts, self.path / "timeseries.txt")

    @cached_property
    def windows(self) -> pd.DataFrame:
        """One row per theta step (wall) or rate (Lees-Edwards): ``window`` (its index),
        ``theta_deg`` or ``gamma_dot_per_s``, the steady-state window's first and last sample
        times ``t_start_s``, ``t_end_s`` and ``n_samples``."""
        ts, idx = self.timeseries, self.window_index
        forcing = "theta_deg" if self.shear_mode == "wall" else "gamma_dot_per_s"
        rows = []
        for k, w in ts[ts.in_window].groupby(idx):
            rows.append({"window": int(k), forcing: float(w[forcing].iloc[0]), "t_start_s": float(w.time_s.iloc[0]),
                         "t_end_s": float(w.time_s.iloc[-1]), "n_samples": len(w)})
        return _with_units(pd.DataFrame(rows), self.path / "timeseries.txt")

    @property
    def has_frames(self) -> bool:
        """Whether the run kept floe frames (wall mode with output.floe_frames: true)."""
        return self.counts.frames is not None and (self.path / "frames_0.dump").is_file()

    def _frames_path(self, window: int) -> Path:
        if self.counts.frames is None:
            raise ResultsError(f"{self.path}: a {self.shear_mode} run writes no floe frames "
                               "(only the wall-driven deck dumps them)")
        if not 0 <= window < len(self.counts.frames):
            raise ResultsError(f"{self.path}: window {window} is outside 0..{len(self.counts.frames) - 1}")
        path = self.path / f"frames_{window}.dump"
        if not path.is_file():
            raise ResultsError(f"{self.path}: the run kept no floe frames (its reduction read the in-situ "
                               "records); set output.floe_frames: true and rerun it to keep them")
        return path

    def frames(self, window: int) -> list[dumps.Frame]:
        """The floe frames of one window at full precision (floerheo.dumps.read_frames)."""
        return dumps.read_frames(self._frames_path(window), self.counts.frames[window])

    def snapshot(self, window: int, frame: int = -1) -> pd.DataFrame:
        """One floe frame as a table: id, type (1 frozen, 2 sheared, 3 rigid top), radius_m,
        x_m, y_m (above the box's lower bounds), vx_m_s, vy_m_s, speed_m_s, omega_rad_s; its
        ``attrs["step"]`` and ``attrs["time_s"]``."""
        f = self.frames(window)[frame]
        df = pd.DataFrame({"id": f.ids, "type": f.types, "radius_m": f.radius_m, "x_m": f.x_m, "y_m": f.y_m,
                           "vx_m_s": f.vx_m_s, "vy_m_s": f.vy_m_s, "speed_m_s": np.hypot(f.vx_m_s, f.vy_m_s),
                           "omega_rad_s": f.omega_rad_s})
        df = _with_units(df, self._frames_path(window))
        df.attrs.update(step=int(f.step), time_s=float(f.step * self.cell["dt_s"]))
        return df

    def universe(self, window: int):
        """The floe frames of one window as an MDAnalysis Universe (MDAnalysis 2.11 reads the
        deck's `dump custom` as format LAMMPSDUMP, which must be named: it does not guess it from
        the ``.dump`` extension; it needs the id, type and x y z columns the deck writes, and reads
        vx vy vz and the extra columns radius, omegaz; the atoms sorted by id). The file is checked first (MDAnalysis would take a frame cut
        short as a shorter trajectory). What MDAnalysis makes of it: positions and velocities in
        float32, positions shifted to the box's lower bounds (x_m, y_m of :meth:`snapshot`; z
        becomes half the box depth), ``ts.data["radius"]``, ``ts.data["omegaz"]`` and
        ``ts.data["step"]`` per frame; ``ts.time`` is step x dt in seconds (MDAnalysis labels it ps).
        The atoms carry their radii (``atoms.radii`` [m]) and disc masses rho h pi r^2 [kg]."""
        import MDAnalysis as mda

        path = self._frames_path(window)
        frames = self.frames(window)  # checked against cell.json before MDAnalysis reads it
        with warnings.catch_warnings():
            # The masses it guesses (1.0) and its default dt are replaced below and by dt.
            warnings.filterwarnings("ignore", message="Guessed all Masses", category=UserWarning)
            u = mda.Universe(str(path), format="LAMMPSDUMP", topology_format="LAMMPSDUMP",
                             additional_columns=["radius", "omegaz"], dt=float(self.cell["dt_s"]))
        radius = frames[0].radius_m
        u.add_TopologyAttr("radii", radius)
        u.atoms.masses = self.density_kg_m3 * self.thickness_m * np.pi * radius**2
        return u


@dataclass
class Results:
    """A results folder: its tables, fits and runs (load it with :func:`load`)."""

    path: Path
    rheology: pd.DataFrame
    profiles: pd.DataFrame
    provenance: dict

    @property
    def name(self) -> str:
        return self.path.name

    @property
    def config(self) -> dict:
        """The validated config the results were made with (from provenance.json)."""
        return self.provenance["config"]

    @property
    def versions(self) -> list[str]:
        return sorted(self.rheology.version.unique())

    @property
    def shear_modes(self) -> list[str]:
        return sorted(self.rheology.shear_mode.unique(), key=lambda m: m != "wall")

    def units(self, table: str = "rheology") -> dict:
        return getattr(self, table).attrs["units"]

    def fit(self, version: str, relation: str = "mu") -> dict:
        """The fit JSON of one version: relation ``mu`` (mu_I_fit.json) or ``phi`` (phi_I_fit.json)."""
        if relation not in FIT_FILES:
            raise ResultsError(f"relation = {relation!r}: one of {sorted(FIT_FILES)}")
        if version not in self.versions:
            raise ResultsError(f"version = {version!r}: the results hold versions {self.versions}")
        return read_fit(self.path / f"version~{version}" / FIT_FILES[relation])

    def version(self, version: str) -> VersionResults:
        """One version's rows, profiles and fits (what its figures draw, figures.mu_of_I etc.)."""
        folder = self.path / f"version~{version}"
        return version_results(version, self.path / "rheology.csv", self.path / "profiles.csv",
                               folder / FIT_FILES["mu"], folder / FIT_FILES["phi"])

    @cached_property
    def fits(self) -> pd.DataFrame:
        """Every fit of the folder: one row per version, relation (mu, phi) and form (mu; phi:
        linear, tanh) with its status, parameters, standard errors and I range used."""
        rows = [r for v in self.versions for rel in FIT_FILES for r in fit_rows(v, rel, self.fit(v, rel))]
        return pd.DataFrame(rows)

    @cached_property
    def groups(self) -> pd.DataFrame:
        """One row per run group and shear mode (the RUN_GROUP columns), with its number of
        table rows, its run folder ``run_dir`` and its reduced folder ``reduced_dir``."""
        g = self.rheology.groupby(RUN_GROUP, sort=True).size().rename("n_rows").reset_index()
        paths = [config.RunGroup(a, b, p, v).path for a, b, p, v in
                 zip(g.alpha, g.beta, g.pressure_target_Pa, g.version)]
        g["run_dir"] = [self.path / "shear" / f"mode~{m}" / p for m, p in zip(g.shear_mode, paths)]
        g["reduced_dir"] = [self.path / "reduced" / f"mode~{m}" / p for m, p in zip(g.shear_mode, paths)]
        return g

    def run(self, shear_mode: str, alpha: float, beta: float, pressure_Pa: float, version: str) -> Run:
        """The shear run of one run group (beta [m], pressure_Pa: the target pressure)."""
        g = self.groups
        row = g[(g.shear_mode == shear_mode) & np.isclose(g.alpha, alpha) & np.isclose(g.beta, beta)
                & np.isclose(g.pressure_target_Pa, pressure_Pa) & (g.version == version)]
        if row.empty:
            raise ResultsError(f"no run group ({shear_mode}, alpha {alpha}, beta {beta} m, p {pressure_Pa} Pa, "
                               f"version {version}) in {self.path}; it holds:\n"
                               + g[RUN_GROUP].to_string(index=False))
        floe = self.config["floe"]
        return Run.from_dir(row.run_dir.iloc[0], floe["thickness_m"], floe["density_kg_m3"])

    def rows_of(self, run_group: dict | pd.Series) -> pd.DataFrame:
        """The table rows (one per theta step or rate) of one run group (a row of :attr:`groups`)."""
        mask = np.ones(len(self.rheology), dtype=bool)
        for key in RUN_GROUP:
            mask &= (self.rheology[key] == run_group[key]).to_numpy()
        return self.rheology[mask]


def load(path: str | Path) -> Results:
    """The results folder ``path`` (results/<name>/ of a finished workflow run)."""
    path = Path(path)
    if not (path / "rheology.csv").exists():
        raise FileNotFoundError(f"{path}: no rheology.csv; is this a results folder of a finished run "
                                "(results/<name>/)?")
    provenance_json = path / "provenance.json"
    if not provenance_json.exists():
        raise FileNotFoundError(f"{provenance_json} is missing: the workflow writes it last; "
                                "rerun snakemake to finish the results")
    return Results(path, read_rheology(path / "rheology.csv"), read_profiles(path / "profiles.csv"),
                   read_fit(provenance_json))
