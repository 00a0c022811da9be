"""Figures: the mu(I) figure overlays both shear modes when a table holds both."""

import numpy as np
import pandas as pd

from floerheo import figures


def _table(mode, n=6, seed=0):
    rng = np.random.default_rng(seed)
    I = np.logspace(-2, -0.5, n)
    return pd.DataFrame({"shear_mode": mode, "beta": 20.0, "inertial_number": I, "mu": 0.3 + 0.2 * I,
                         "mu_se": 0.01, "quasi_static": False, "gamma_dot_per_s": I * 0.05, "inertial_length_m": 48.0,
                         "v_fluct_rms_m_s": 0.1 + rng.random(n) * 0.01, "phi": 0.84 - 0.1 * I, "phi_se": 0.002})


def test_mu_of_I_overlays_modes(tmp_path):
    df = pd.concat([_table("wall"), _table("lees_edwards", seed=1)], ignore_index=True)
    out = tmp_path / "mu_I.png"
    figures.mu_of_I(df, {"status": "not fitted"}, out, "A")
    assert out.stat().st_size > 10_000
    fig, ax = figures.plt.subplots()
    figures._markers(ax, df, "inertial_number", "mu", yerr="mu_se")
    labels = [t.get_text() for t in ax.legend().get_texts()]
    assert "beta = 20, wall" in labels and "beta = 20, lees_edwards" in labels
