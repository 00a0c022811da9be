"""Stress of a floe assembly from contacts and floe motion (spec section 6).

2d stresses are forces per unit length [N/m]; divided by the floe thickness h
they are in Pa. Signs: tension positive, so p = -(s11 + s22)/2 > 0 in compression.
"""

from __future__ import annotations

import numpy as np

from .dumps import CONTACT_COLUMNS

_C = {name: k for k, name in enumerate(CONTACT_COLUMNS)}


def contact_weights(contacts: np.ndarray, region_type: int = 2) -> np.ndarray:
    """Share of each contact in the control volume: 1 if both floes are in it, 1/2
    if one is (a contact through the boundary), 0 otherwise - the per-floe split
    of LAMMPS's compute stress/atom."""
    return 0.5 * ((contacts[:, _C["type_i"]] == region_type).astype(float)
                  + (contacts[:, _C["type_j"]] == region_type).astype(float))


def contact_stress(contacts: np.ndarray, area_m2: float, weights: np.ndarray | None = None) -> np.ndarray:
    """sigma^c_ab = (1/V) sum_n f_{n,a} l_{n,b}  (2x2, N/m, not symmetrised).

    f is the contact force (normal + tangential) on floe i and l = x_j - x_i the
    branch vector from i to j, so a compressive contact adds a negative stress.
    """
    if contacts.shape[0] == 0:
        return np.zeros((2, 2))
    w = np.ones(contacts.shape[0]) if weights is None else weights
    f = contacts[:, [_C["fn_x"], _C["fn_y"]]] + contacts[:, [_C["ft_x"], _C["ft_y"]]]
    branch = -contacts[:, [_C["dx"], _C["dy"]]]
    return np.einsum("n,na,nb->ab", w, f, branch) / area_m2


def branch_length_sums(contacts: np.ndarray, weights: np.ndarray | None = None) -> tuple[float, float]:
    """sum_n w_n |l_n| [m] and sum_n w_n over the contacts (weights as :func:`contact_weights`):
    their ratio is the mean branch length, the mean distance between the centres of touching
    floes (what compute floe/contact_sums sums in its values 9 and 10)."""
    w = np.ones(contacts.shape[0]) if weights is None else weights
    return (float(np.sum(w * np.hypot(contacts[:, _C["dx"]], contacts[:, _C["dy"]]))), float(np.sum(w)))


def kinetic_stress(mass_kg, vx_fluct, vy_fluct, area_m2: float) -> np.ndarray:
    """Translational kinetic stress -(1/V) sum m u'_a u'_b (2x2, N/m); u' is the
    fluctuation about the mean velocity profile (chosen by the caller)."""
    u = np.column_stack([vx_fluct, vy_fluct])
    return -np.einsum("n,na,nb->ab", np.asarray(mass_kg), u, u) / area_m2


def rotational_stress(inertia_kg_m2, omega_rad_s, area_m2: float) -> np.ndarray:
    """(1/(2V)) sum M Omega^2 delta_ab (2x2, N/m): tensile, no shear part."""
    return np.eye(2) * 0.5 * np.sum(np.asarray(inertia_kg_m2) * np.asarray(omega_rad_s) ** 2) / area_m2


def pressure(sigma: np.ndarray) -> float:
    """p = -(s11 + s22)/2 (compression positive)."""
    return float(-(sigma[0, 0] + sigma[1, 1]) / 2)


def shear_stress(sigma: np.ndarray) -> float:
    """tau = s12 (x1 momentum carried across x2 planes; positive when the top moves +x1)."""
    return float(sigma[0, 1])


def binned_mean_velocity(height_m, vx, vy, mass, edges_m):
    """Mass-weighted mean (u1, u2) per x2 bin; bins without floes get the nearest filled value."""
    idx = np.clip(np.digitize(height_m, edges_m) - 1, 0, len(edges_m) - 2)
    nb = len(edges_m) - 1
    m = np.bincount(idx, weights=mass, minlength=nb)
    ux, uy = profile_from_sums(m, np.bincount(idx, weights=mass * vx, minlength=nb),
                               np.bincount(idx, weights=mass * vy, minlength=nb), 0.5 * (edges_m[1:] + edges_m[:-1]))
    return ux, uy, idx


def profile_from_sums(mass_kg, mvx, mvy, centres):
    """Mean (u1, u2) per bin from the bins' sums of m, m v1, m v2; bins without floes take the
    value interpolated between the filled ones (the nearest one beyond the last)."""
    m = np.asarray(mass_kg, dtype=float)
    filled = m > 0
    ux = np.where(filled, np.asarray(mvx) / np.where(filled, m, 1), np.nan)
    uy = np.where(filled, np.asarray(mvy) / np.where(filled, m, 1), np.nan)
    if filled.any() and not filled.all():
        ux = np.interp(centres, centres[filled], ux[filled])
        uy = np.interp(centres, centres[filled], uy[filled])
    return ux, uy


def contact_line_heights(contacts: np.ndarray, ids: np.ndarray, height_m: np.ndarray, layer_type: int = 2,
                         below_type: int = 1, above_type: int = 3) -> dict:
    """Force-weighted heights [m] of the layer's two contact lines and the forces through them [N].

    A contact through the layer's boundary (a layer floe against a floe of ``below_type`` or
    ``above_type``) sits at the midpoint of its branch vector, weighted by the x2 force it puts
    on the layer floe. With these lines, V = L_x1 (z_top - z_bottom) is the control volume for
    which the half-weighted contact stress of a layer in equilibrium is exactly sigma_22 =
    -F_top / L_x1 (virial theorem: sum over layer floes of x (x) F = 0), so -sigma^c_22 / p
    tests the balance of forces, not a guessed height. ``ids`` sorted, ``height_m`` per id.
    """
    ti, tj = contacts[:, _C["type_i"]].astype(int), contacts[:, _C["type_j"]].astype(int)
    z_i = height_m[np.searchsorted(ids, contacts[:, _C["i"]].astype(int))]
    mid = z_i - 0.5 * contacts[:, _C["dy"]]  # dy = y_i - y_j
    f2 = contacts[:, _C["fn_y"]] + contacts[:, _C["ft_y"]]  # on floe i
    out = {}
    for name, other in (("bottom", below_type), ("top", above_type)):
        on_layer = np.where(ti == layer_type, f2, -f2)  # x2 force on the layer floe
        sel = ((ti == layer_type) & (tj == other)) | ((tj == layer_type) & (ti == other))
        total = on_layer[sel].sum()
        out[f"z_{name}_m"] = float(np.sum(on_layer[sel] * mid[sel]) / total) if sel.any() and total != 0 else np.nan
        out[f"force_{name}_N"] = float(abs(total))
    return out


def disc_area_below(radius_m, t_m):
    """Area of a disc below a line at signed distance t above its centre [m^2]:
    r^2 (pi/2 + asin(t/r)) + t sqrt(r^2 - t^2), t clipped to [-r, r]."""
    r = np.asarray(radius_m, dtype=float)
    t = np.clip(t_m, -r, r)
    return r**2 * (0.5 * np.pi + np.arcsin(t / r)) + t * np.sqrt(r**2 - t**2)


def disc_strip_area(y_centre_m, radius_m, y_low_m: float, y_high_m: float):
    """Area of each disc inside the strip y_low <= y <= y_high [m^2] (closed form)."""
    y = np.asarray(y_centre_m, dtype=float)
    return disc_area_below(radius_m, y_high_m - y) - disc_area_below(radius_m, y_low_m - y)


def velocity_gradient(height_m, vx, mass) -> float:
    """Mass-weighted least-squares slope du1/dx2 of the floes' u1 against height [1/s]."""
    z, u, m = (np.asarray(a, dtype=float) for a in (height_m, vx, mass))
    return float(slope_from_sums(m.sum(), np.sum(m * z), np.sum(m * z * z), np.sum(m * u), np.sum(m * z * u)))


def slope_from_sums(m, mz, mzz, mu, mzu):
    """Mass-weighted least-squares slope du/dz from the sums of m, m z, m z^2, m u, m z u
    (arrays: one slope each)."""
    m, mz, mzz, mu, mzu = (np.asarray(a, dtype=float) for a in (m, mz, mzz, mu, mzu))
    return (mzu - mz * mu / m) / (mzz - mz * mz / m)


def drag_force(radius_m, vx, vy, rho_w: float, cdw: float, ocean_m_s=(0.0, 0.0)):
    """Ice-ocean drag on each floe, F = -pi r^2 rho_w C_dw |u - u_w| (u - u_w) [N] (fix floe/drag)."""
    ux, uy = np.asarray(vx) - ocean_m_s[0], np.asarray(vy) - ocean_m_s[1]
    k = -np.pi * np.asarray(radius_m) ** 2 * rho_w * cdw * np.hypot(ux, uy)
    return k * ux, k * uy
