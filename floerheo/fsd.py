"""Floe size distributions (spec section 2).

Tapered power law in radius, p(r) ~ r^-alpha exp(-r/beta) on [r_min, r_max],
sampled with the transformation (inverse-CDF) method; floes are drawn until
their total area reaches S_tot, which is then met to within the area of one
smallest floe. A narrow uniform distribution, d in [0.8, 1.2] d0, runs
classical granular cases through the same pipeline. Lengths in metres.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from scipy import integrate, special

# Definitions of the length d in the inertial number I = d gamma_dot sqrt(rho / p)
# (config ``reduce.inertial_length``), each a column of fsd.json.
INERTIAL_LENGTHS = {"truncated": "d_a_truncated_m", "sample": "d_a_sample_m", "closed_form": "d_a_closed_form_m"}


def area_weighted_mean_diameter_closed_form(alpha: float, beta_m: float) -> float:
    """d_a = 2 int r^3 p dr / int r^2 p dr = 2 beta (3 - alpha) for r in [0, inf) [m]."""
    return 2.0 * beta_m * (3.0 - alpha)


def area_weighted_mean_diameter_truncated(alpha: float, beta_m: float, r_min_m: float, r_max_m: float) -> float:
    """d_a = 2 int r^3 p dr / int r^2 p dr over [r_min, r_max], p ~ r^-alpha exp(-r/beta) [m].

    With x = r/beta, int_a^b x^(k-alpha) e^-x dx = Gamma(k+1-alpha) [Q(k+1-alpha, a) - Q(k+1-alpha, b)]
    (Q the regularised upper incomplete gamma function; k + 1 - alpha > 0 for alpha < 3)."""
    a, b = r_min_m / beta_m, r_max_m / beta_m
    def moment(k):  # int_a^b x^(k - alpha) e^-x dx, up to beta powers that cancel in the ratio
        s = k + 1.0 - alpha
        return special.gamma(s) * (special.gammaincc(s, a) - special.gammaincc(s, b))
    return float(2.0 * beta_m * moment(3) / moment(2))


def area_weighted_mean_diameter_uniform(r_min_m: float, r_max_m: float) -> float:
    """d_a of radii uniform on [r_min, r_max]: 2 (3/4) (b^4 - a^4) / (b^3 - a^3) [m]."""
    a, b = r_min_m, r_max_m
    return 1.5 * (b**4 - a**4) / (b**3 - a**3)


def inertial_length_m(info: dict, definition: str) -> tuple[float, str]:
    """The length d of the inertial number and the definition it is (one of INERTIAL_LENGTHS).

    ``info`` is a floe set's fsd.json. A set without the asked-for value (no closed form for
    uniform sets, no truncated value in a set written before it existed) falls back on the
    truncated exact value, then on the sample's, and the returned definition says so."""
    if definition not in INERTIAL_LENGTHS:
        raise ValueError(f"reduce.inertial_length = {definition!r}: one of {', '.join(INERTIAL_LENGTHS)}")
    for name in (definition, "truncated", "sample"):
        value = info.get(INERTIAL_LENGTHS[name])
        if value is not None and np.isfinite(value):
            return float(value), name
    raise ValueError("the floe set's fsd.json has no area-weighted mean diameter")


def area_weighted_mean_diameter(radii_m: np.ndarray) -> float:
    """d_a of a sample: 2 sum r^3 / sum r^2 [m]."""
    r = np.asarray(radii_m, dtype=float)
    return 2.0 * np.sum(r**3) / np.sum(r**2)


def size_span(d_min_m: float, d_max_m: float) -> float:
    """s = (1 - d_min/d_max) / (1 + d_min/d_max)."""
    ratio = d_min_m / d_max_m
    return (1.0 - ratio) / (1.0 + ratio)


class TaperedPowerLaw:
    """p(r) ~ r^-alpha exp(-r/beta) truncated to [r_min, r_max] (radii in m)."""

    def __init__(self, alpha: float, beta_m: float, r_min_m: float, r_max_m: float | None = None,
                 n_table: int = 4000):
        if alpha <= 0 or beta_m <= 0 or r_min_m <= 0:
            raise ValueError(f"need alpha > 0, beta > 0, r_min > 0; got {alpha}, {beta_m}, {r_min_m}")
        self.alpha, self.beta_m, self.r_min_m = alpha, beta_m, r_min_m
        # Without a cap the taper makes the tail beyond 40 beta (e^-40) irrelevant.
        self.r_max_m = r_max_m if r_max_m is not None else r_min_m + 40.0 * beta_m
        if self.r_max_m <= r_min_m:
            raise ValueError(f"r_max {self.r_max_m} must exceed r_min {r_min_m}")
        # CDF tabulated on a log grid, integrated with the trapezoid rule in ln r
        # (the integrand r p(r) is smooth there); inverted by interpolation.
        s = np.linspace(np.log(r_min_m), np.log(self.r_max_m), n_table)
        r = np.exp(s)
        integrand = r * self.pdf_unnormalised(r)
        cdf = integrate.cumulative_trapezoid(integrand, s, initial=0.0)
        self._r_table, self._cdf_table = r, cdf / cdf[-1]

    def pdf_unnormalised(self, r):
        return np.power(r, -self.alpha) * np.exp(-np.asarray(r) / self.beta_m)

    def inverse_cdf(self, u: np.ndarray) -> np.ndarray:
        return np.interp(u, self._cdf_table, self._r_table)

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        return self.inverse_cdf(rng.random(n))

    def mean_area_m2(self) -> float:
        r = self._r_table
        w = np.gradient(self._cdf_table)
        return float(np.sum(np.pi * r**2 * w) / np.sum(w))


class UniformDiameter:
    """d uniform in [0.8, 1.2] d0 (a classical, nearly monodisperse granular case)."""

    def __init__(self, d0_m: float):
        self.r_min_m, self.r_max_m = 0.4 * d0_m, 0.6 * d0_m

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        return rng.uniform(self.r_min_m, self.r_max_m, n)

    def mean_area_m2(self) -> float:
        a, b = self.r_min_m, self.r_max_m
        return float(np.pi * (b**3 - a**3) / (3 * (b - a)))


def sample_total_area(dist, total_area_m2: float, rng: np.random.Generator) -> np.ndarray:
    """Draw radii until their total area reaches ``total_area_m2``.

    The floe that overshoots is replaced by one with exactly the remaining area
    if that floe is no smaller than r_min; otherwise it is dropped. Either way
    the total is exact to within pi r_min^2. Radii sorted largest first [m].
    """
    batch = max(64, int(1.2 * total_area_m2 / dist.mean_area_m2()))
    radii = []
    area = 0.0
    while True:
        r = dist.sample(rng, batch)
        cum = area + np.cumsum(np.pi * r**2)
        k = int(np.searchsorted(cum, total_area_m2))
        if k < len(r):
            radii.append(r[:k])
            remaining = total_area_m2 - (cum[k - 1] if k > 0 else area)
            r_last = np.sqrt(remaining / np.pi)
            if r_last >= dist.r_min_m:
                radii.append([r_last])
            break
        radii.append(r)
        area = cum[-1]
    return np.sort(np.concatenate(radii))[::-1]


@dataclass
class FSDSummary:
    """What the spec asks to report for a floe set."""

    kind: str
    alpha: float | None
    beta_m: float | None
    n_floes: int
    total_area_m2: float
    total_area_target_m2: float
    d_min_m: float
    d_max_m: float
    size_span: float
    d_a_sample_m: float
    d_a_closed_form_m: float | None
    d_a_truncated_m: float      # exact, over the [r_min, r_max] the sample was drawn from
    largest_floe_area_fraction: float

    def as_dict(self) -> dict:
        return asdict(self)


def summarise(radii_m, kind, alpha, beta_m, total_area_target_m2, dist) -> FSDSummary:
    """Summary of a sample ``radii_m`` drawn from ``dist`` (TaperedPowerLaw or UniformDiameter)."""
    r = np.asarray(radii_m)
    if kind == "tapered_power_law":
        d_a_truncated = area_weighted_mean_diameter_truncated(alpha, beta_m, dist.r_min_m, dist.r_max_m)
    else:
        d_a_truncated = area_weighted_mean_diameter_uniform(dist.r_min_m, dist.r_max_m)
    d_min, d_max = 2 * r.min(), 2 * r.max()
    area = float(np.sum(np.pi * r**2))
    return FSDSummary(
        kind=kind,
        alpha=alpha,
        beta_m=beta_m,
        n_floes=int(r.size),
        total_area_m2=area,
        total_area_target_m2=float(total_area_target_m2),
        d_min_m=float(d_min),
        d_max_m=float(d_max),
        size_span=float(size_span(d_min, d_max)),
        d_a_sample_m=float(area_weighted_mean_diameter(r)),
        d_a_closed_form_m=(area_weighted_mean_diameter_closed_form(alpha, beta_m) if kind == "tapered_power_law" else None),
        d_a_truncated_m=d_a_truncated,
        largest_floe_area_fraction=float(np.pi * r.max() ** 2 / area),
    )


def diameter_cap_m(cfg: dict) -> float:
    """Largest diameter allowed [m]: fsd.d_max_box_fraction of the final box side
    sqrt(S_tot / c_final), or fsd.d_max_m where that is smaller."""
    fsd = cfg["fsd"]
    box_side = np.sqrt(fsd["total_area_m2"] / cfg["preparation"]["concentration_final"])
    d_cap = fsd["d_max_box_fraction"] * box_side
    return d_cap if fsd["d_max_m"] is None else min(d_cap, fsd["d_max_m"])


def floe_set_distribution(cfg: dict, alpha: float, beta_m: float):
    """The size distribution the floe set (alpha, beta) is drawn from."""
    fsd = cfg["fsd"]
    if fsd["kind"] == "uniform":
        return UniformDiameter(fsd["uniform_d0_m"])
    return TaperedPowerLaw(alpha, beta_m, fsd["d_min_m"] / 2, diameter_cap_m(cfg) / 2)


def floe_set_radii(cfg: dict, alpha: float, beta_m: float) -> tuple[np.ndarray, FSDSummary]:
    """Radii [m] of the floe set (alpha, beta) under config ``cfg`` and its summary."""
    fsd = cfg["fsd"]
    s_tot = fsd["total_area_m2"]
    # A seed per floe set, so every set is reproducible on its own.
    rng = np.random.default_rng([fsd["seed"], int(round(alpha * 1000)), int(round(beta_m * 1000))])
    dist = floe_set_distribution(cfg, alpha, beta_m)
    radii = sample_total_area(dist, s_tot, rng)
    if fsd["kind"] == "uniform":
        return radii, summarise(radii, "uniform", None, None, s_tot, dist)
    return radii, summarise(radii, "tapered_power_law", alpha, beta_m, s_tot, dist)
