"""Statistics-driven spin-ups and windows (floerheo/windows.py): the rules on series with known
answers, windows.txt and its resume, and real runs of the wall cell through the mpi4py driver
(1 and 2 ranks) whose recorded decisions are recomputed from their own time series."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from numpy.testing import assert_allclose

from floerheo import config, dumps, lammps_run, reduce, shear, windows
from floerheo.config import ConfigError

REPO = Path(__file__).resolve().parent.parent
RULES = windows.Rules(mu_se_target=0.01, spinup_strain=0.5, window_strain_min=1.0, window_strain_max=10.0,
                      min_frames=10, spinup_s=100.0, window_s=400.0)


def _rows(n: int, v_top: float, L_x2: float = 100.0, dt: float = 1.0, mu=None, seed: int = 1) -> dict:
    """A time series of n rows: constant V_top, and S_xy / S_yy giving ``mu`` (white noise of
    se 0.1 / sqrt(n) about 0.4 when None)."""
    rng = np.random.default_rng(seed)
    mu = 0.4 + 0.1 * rng.standard_normal(n) if mu is None else np.asarray(mu, float)
    S_yy = np.full(n, -1.0e6)
    _, p = windows.mu_series(np.full(n, -1.0e6), S_yy, np.zeros(n))
    # tau^c is linear in S_xy: find the S_xy that gives tau = mu p.
    unit = windows.mu_series(np.full(1, -1.0e6), np.full(1, -1.0e6), np.ones(1))[0][0]
    return {"step": np.arange(n, dtype=float), "time_s": dt * np.arange(n), "theta_index": np.zeros(n),
            "phase": np.zeros(n), "v_top_m_s": np.full(n, v_top), "L_x2_m": np.full(n, L_x2),
            "S_xx_Nm": np.full(n, -1.0e6), "S_yy_Nm": S_yy, "S_xy_Nm": mu * p / unit}


def test_boundary_strain_of_a_constant_speed_is_v_t_over_L():
    r = _rows(101, v_top=0.05, L_x2=100.0, dt=2.0)
    assert_allclose(windows.boundary_strain(r["time_s"], r["v_top_m_s"], r["L_x2_m"]), 0.05 * 200.0 / 100.0, rtol=1e-12)


def test_mu_of_the_synthetic_rows_is_the_one_asked_for():
    r = _rows(5, 0.1, mu=[0.1, 0.2, 0.3, 0.4, 0.5])
    tau, p = windows.mu_series(r["S_xx_Nm"], r["S_yy_Nm"], r["S_xy_Nm"])
    assert_allclose(tau / p, [0.1, 0.2, 0.3, 0.4, 0.5], rtol=1e-12)


def test_mu_of_the_rule_is_the_reduction_s_contact_stress_ratio():
    """windows.mu_series (inside the run, importing no reduction module) keeps the sign convention
    of reduce.stress_from_layer_sums: the same tau^c / p^c for any area and thickness."""
    rng = np.random.default_rng(5)
    S_xx, S_yy, S_xy = -1e6 * rng.uniform(0.5, 1.5, (3, 50))
    S_xy = S_xy * rng.choice([-1, 1], 50) * 0.3
    tau, p = windows.mu_series(S_xx, S_yy, S_xy)
    ref = reduce.stress_from_layer_sums(S_xx, S_yy, S_xy, 400.0 * 80.0, 1.0)
    assert_allclose(tau / p, ref.tau_c_Pa / ref.p_c_Pa, rtol=1e-14)
    assert (p > 0).all()


def test_the_shear_run_s_code_holds_no_reduction_module(test_cfg):
    """The decisions run inside the shear stage: a change of the reduction (reduce, dumps) must
    rerun no simulation (floerheo/dependencies.py)."""
    from floerheo import dependencies
    names = {Path(f).name for f in dependencies.code_files(test_cfg, "shear")}
    assert {"windows.py", "blocking.py", "theta_steps_stats.lmp", "stats_phase_reset.lmp"} <= names
    assert not {"reduce.py", "dumps.py"} & names


def test_a_spinup_ends_drift_free_once_it_has_sheared_its_strain():
    # 0.01 /s for 100 s: strain 0.99 > 0.5, stationary mu.
    assert windows.spinup_decision(_rows(100, v_top=1.0), 99.0, RULES)[0] == 1
    # the same flow before it has sheared 0.5 (0.3 so far) goes on
    assert windows.spinup_decision(_rows(31, v_top=1.0), 30.0, RULES)[0] == windows.CONTINUE


def test_a_spinup_whose_mu_still_drifts_goes_on():
    drifting = np.linspace(0.2, 0.6, 100) + 0.005 * np.random.default_rng(2).standard_normal(100)
    assert windows.spinup_decision(_rows(100, v_top=1.0, mu=drifting), 99.0, RULES)[0] == windows.CONTINUE


def test_no_flow_is_a_rate_that_would_not_shear_the_spinup_strain_in_the_whole_budget():
    # After a quarter of spinup_s (25 s): strain rate x 500 s against 0.5, i.e. 1e-3 /s at the limit.
    slow, fast = _rows(26, v_top=0.099, dt=1.0), _rows(26, v_top=0.101, dt=1.0)  # 0.99e-3 and 1.01e-3 /s
    assert windows.spinup_decision(slow, 25.0, RULES)[0] == 3
    assert windows.spinup_decision(fast, 25.0, RULES)[0] == windows.CONTINUE
    assert windows.spinup_decision(slow, 24.9, RULES)[0] == windows.CONTINUE  # before the test starts
    assert windows.no_flow(0.0099, 10.0, RULES) is False and windows.no_flow(0.0099, 25.0, RULES) is True


def test_window_ends_on_its_standard_error_only_after_its_least_strain_and_frames():
    rows = _rows(4000, v_top=1.0, dt=0.1)  # one row per frame of 400: se ~ 0.1 / sqrt(400) = 0.005; strain 4
    reason, strain, se = windows.window_decision(rows, frames=400, elapsed_s=400.0, spinup_reason=1, rules=RULES)
    assert reason == 1 and se <= 0.01 and strain >= 1.0
    assert_allclose(se, 0.1 / np.sqrt(400), rtol=0.15)  # white noise: the plain standard error of 400
    # The same rows in 40 frames: se of 40 samples, 0.016 > 0.01: the window goes on.
    reason, _, se40 = windows.window_decision(rows, frames=40, elapsed_s=400.0, spinup_reason=1, rules=RULES)
    assert reason == windows.CONTINUE
    assert_allclose(se40, 0.1 / np.sqrt(40), rtol=0.25)
    assert windows.window_decision(rows, frames=9, elapsed_s=400.0, spinup_reason=1, rules=RULES)[0] == windows.CONTINUE
    short = _rows(4000, v_top=0.2, dt=0.1)  # strain 0.8 < window_strain_min
    assert windows.window_decision(short, frames=400, elapsed_s=400.0, spinup_reason=1, rules=RULES)[0] == windows.CONTINUE
    noise = 0.4 + 0.3 * np.random.default_rng(3).standard_normal(100)
    noisy = _rows(100, v_top=20.0, dt=0.1, mu=noise)  # strain 2, se ~ 0.03 > 0.01: on to the strain cap
    assert windows.window_decision(noisy, frames=40, elapsed_s=10.0, spinup_reason=1, rules=RULES)[0] == windows.CONTINUE
    capped = _rows(100, v_top=120.0, dt=0.1, mu=noise)  # strain 11.9 >= 10
    assert windows.window_decision(capped, frames=40, elapsed_s=10.0, spinup_reason=1, rules=RULES)[0] == 2
    # After a spin-up without flow: the window stops at its least length if it still does not
    # flow (1e-4 /s x 500 s < 0.5), and goes on as any window if a flow started late (0.2 /s).
    still = _rows(100, v_top=0.01, dt=1.0, mu=noise)
    assert windows.window_decision(still, frames=10, elapsed_s=100.0, spinup_reason=3, rules=RULES)[0] == 4
    assert windows.window_decision(noisy, frames=10, elapsed_s=10.0, spinup_reason=3, rules=RULES)[0] == windows.CONTINUE


def test_one_row_per_frame_is_the_last_of_each_frame_interval():
    rows = {"step": np.arange(1, 41) * 10.0, "x": np.arange(40.0)}  # ten rows per frame of 100 steps
    thinned = windows.one_per_frame(rows, frames=4)
    assert thinned["step"].tolist() == [100.0, 200.0, 300.0, 400.0] and thinned["x"].tolist() == [9, 19, 29, 39]
    assert len(windows.one_per_frame(rows, frames=80)["step"]) == 40  # never more rows than there are


def test_time_series_tail_reads_on_and_counts_a_repeated_step_once(tmp_path):
    path = tmp_path / "timeseries.txt"
    names = "# step time_s theta_index phase theta_deg v_top_m_s v_top_y_m_s L_x2_m ke_middle_J S_xx_Nm S_yy_Nm S_xy_Nm\n"
    row = "{s} {t} {k} {ph} 0 0.1 0 100 1 -1 -1 {xy}\n"
    path.write_text(names + "".join(row.format(s=s, t=s / 10, k=0, ph=0, xy=0.1) for s in range(0, 50, 10)))
    tail = windows.TimeSeriesTail(path)
    assert tail.phase_rows(0, 0, -1)["step"].tolist() == [0, 10, 20, 30, 40]
    with open(path, "a") as f:  # the window starts at 40: its set-up row repeats step 40, then 50 twice
        f.write(row.format(s=40, t=4, k=0, ph=1, xy=0.2) + row.format(s=50, t=5, k=0, ph=1, xy=0.3)
                + row.format(s=50, t=5, k=0, ph=1, xy=-9.0) + "60 6 0 1")  # a line still being written
    window = tail.phase_rows(0, 1, 40)
    assert window["step"].tolist() == [50] and window["S_xy_Nm"].tolist() == [0.3]


def test_windows_file_is_read_trimmed_at_a_restart_and_tells_where_to_resume(tmp_path):
    path = tmp_path / windows.WINDOWS_FILE
    path.write_text("# theta_index phase start_step end_step reason strain mu_se\n"
                    "0 0 0 300 3 0.001 -1\n0 1 300 600 4 0.002 0.05\n1 0 600 900 1 0.6 -1\n")
    rows = windows.read_windows(path)
    assert [r["reason"] for r in rows] == ["no_flow", "no_flow", "drift_free"] and np.isnan(rows[0]["mu_se"])
    assert windows.window_columns(rows, 0) == {"spinup_end_reason": "no_flow", "spinup_strain": 0.001,
                                               "window_end_reason": "no_flow", "window_end_mu_se": 0.05, "no_flow": True}
    assert windows.resume_variables(tmp_path) == {"resume_theta": 1, "resume_phase": 1, "resume_phase_start": 900,
                                                  "resume_spinup_reason": 1}
    windows.trim_windows(path, 899)  # a restart inside theta step 1's spin-up
    assert windows.resume_variables(tmp_path) == {"resume_theta": 1, "resume_phase": 0, "resume_phase_start": 600,
                                                  "resume_spinup_reason": 0}
    windows.trim_windows(path, 299)
    assert windows.resume_variables(tmp_path)["resume_phase_start"] == -1  # from the start


def test_statistics_driven_windows_need_the_mpi4py_driver_and_an_ordered_strain_range():
    raw = yaml.safe_load((REPO / ".test" / "config.yaml").read_text())
    raw["stats"] = {"mu_se_target": 0.02}
    with pytest.raises(ConfigError, match=r"stats.mu_se_target = 0.02 .* needs run.driver: mpi4py"):
        config.validate(raw)
    raw.setdefault("run", {})["driver"] = "mpi4py"
    raw["stats"].update(window_strain_min=3.0, window_strain_max=2.0)
    with pytest.raises(ConfigError, match="stats.window_strain_min = 3 must be <= stats.window_strain_max = 2"):
        config.validate(raw)
    raw["stats"] = {"mu_se_target": 0}
    with pytest.raises(ConfigError, match="stats.mu_se_target"):
        config.validate(raw)


# --- edges of each rule (each limit exactly at its value) and the callback without LAMMPS ------

def test_boundary_strain_integrates_a_varying_rate_by_trapezoids():
    t = np.array([0, 1, 3, 6])  # integers: the strain is the same
    v = np.array([0.0, 2.0, 4.0, 4.0])
    assert windows.boundary_strain(t, v, np.full(4, 2.0)) == (1.0 + 6.0 + 12.0) / 2.0  # trapezoids of v / L
    assert windows.boundary_strain([5.0], [1.0], [1.0]) == 0.0  # one row: no interval
    assert windows.boundary_strain([0.0, 2.0], [1.0, 3.0], [1.0, 1.0]) == 4.0  # two rows: one interval


def test_standard_error_needs_eight_rows():
    r = _rows(8, 1.0)
    assert np.isfinite(windows.mu_standard_error(r["S_xx_Nm"], r["S_yy_Nm"], r["S_xy_Nm"]))
    assert windows.mu_standard_error(r["S_xx_Nm"][:7], r["S_yy_Nm"][:7], r["S_xy_Nm"][:7]) == np.inf


def test_one_frame_keeps_the_last_row_only():
    rows = {"step": np.arange(1.0, 11.0)}
    assert windows.one_per_frame(rows, frames=1)["step"].tolist() == [10.0]
    assert windows.one_per_frame(rows, frames=0)["step"].tolist() == [10.0]  # before the first frame


def test_each_rule_ends_a_phase_exactly_at_its_limit():
    rows = _rows(64, v_top=1.0, dt=1.0)
    strain = windows.boundary_strain(rows["time_s"], rows["v_top_m_s"], rows["L_x2_m"])
    at = windows.Rules(mu_se_target=1.0, spinup_strain=strain, window_strain_min=strain, window_strain_max=strain,
                       min_frames=10, spinup_s=1e6, window_s=1e6)
    assert windows.spinup_decision(rows, 10.0, at)[0] == 1  # strain == spinup_strain is enough
    assert windows.window_decision(rows, 64, 64.0, 1, at)[0] == 2  # strain == window_strain_max ends it
    se = windows.window_decision(rows, 64, 64.0, 1, RULES)[2]
    on_target = windows.Rules(**{**at.__dict__, "mu_se_target": se, "window_strain_max": 1e9})
    assert windows.window_decision(rows, 64, 64.0, 1, on_target)[0] == 1  # se == target is enough
    # The no-flow test at its limit: 0.0625 / 16 s x (64 + 64) s = 0.5 exactly is a flow.
    powers = windows.Rules(0.01, 0.5, 1.0, 10.0, 10, spinup_s=64.0, window_s=64.0)
    assert not windows.no_flow(0.0625, 16.0, powers) and windows.no_flow(0.0624, 16.0, powers)
    # No spin-up at all (shear.spinup_s = 0): never "no flow" before any time has passed.
    assert windows.no_flow(0.0, 0.0, windows.Rules(0.01, 0.5, 1.0, 10.0, 10, spinup_s=0.0, window_s=64.0)) is False


def test_a_spinup_of_eight_rows_can_end_and_the_no_flow_test_starts_at_a_quarter_of_spinup_s():
    mu = [0.5, 0.3, 0.6, 0.2, 0.40, 0.39, 0.39, 0.40]  # second half: no drift (blocking.drift_free's edge test)
    assert windows.spinup_decision(_rows(8, v_top=100.0, mu=mu), 7.0, RULES)[0] == 1
    short = windows.Rules(0.01, 0.5, 1.0, 10.0, 10, spinup_s=2.0, window_s=2.0)
    assert windows.no_flow(0.0, 0.5, short) and not windows.no_flow(0.0, 0.49, short)


def test_the_drift_test_is_on_mu_not_on_the_stresses():
    """p and tau^c rising together (mu constant): no drift of mu, so the spin-up ends."""
    n = 64
    rows = _rows(n, v_top=1.0, mu=np.full(n, 0.4) + 0.01 * np.random.default_rng(4).standard_normal(n))
    ramp = np.linspace(1.0, 3.0, n)
    rows = {**rows, **{k: rows[k] * ramp for k in ("S_xx_Nm", "S_yy_Nm", "S_xy_Nm")}}
    assert windows.spinup_decision(rows, 50.0, RULES)[0] == 1


def test_rules_from_the_config_and_through_the_deck_are_the_same(test_cfg):
    cfg = config.validate({**yaml.safe_load((REPO / ".test" / "config.yaml").read_text()),
                           "run": {"driver": "mpi4py"},
                           "stats": {"mu_se_target": 0.03, "spinup_strain": 0.4, "window_strain_min": 0.7,
                                     "window_strain_max": 7.0, "min_frames": 9}})
    rules = windows.Rules.from_config(cfg)
    assert rules == windows.Rules(0.03, 0.4, 0.7, 7.0, 9, cfg["shear"]["spinup_s"], cfg["shear"]["window_s"])
    deck = {**{k: str(v) for k, v in rules.deck_variables().items()},
            "spinup_time": str(cfg["shear"]["spinup_s"]), "window_time": str(cfg["shear"]["window_s"])}
    assert rules.deck_variables()["stats_driven"] == 1
    assert windows.Rules.from_deck(deck.__getitem__) == rules
    assert set(rules.deck_variables()) <= set(shear.shear_variables(cfg, config.RunGroup(1.5, 10.0, 6000.0, "A"),
                                                                     np.array([5.0, 6.0])))


def test_the_longest_spinup_is_n_spinup_rounded_up_to_whole_frames():
    assert [windows.longest_spinup_steps({"n_spinup": n, "n_frame": 20}) for n in (1, 20, 21, 40)] == [20, 20, 40, 40]


class _Lammps:
    """What WindowStats asks of LAMMPS: deck variables, and internal variables it sets."""

    def __init__(self, **variables):
        self.variables, self.set = variables, {}

    def extract_variable(self, name):
        return self.variables[name]

    def set_internal_variable(self, name, value):
        self.set[name] = value


class _Comm:
    def __init__(self, rank=0, decision=None):
        self.rank, self.decision, self.sent = rank, decision, []

    def Get_rank(self):
        return self.rank

    def bcast(self, value, root=0):
        self.sent.append(value)
        return value if self.rank == root else self.decision


def _write_timeseries(path: Path, rows: dict, theta_index: int, phase: int) -> None:
    names = "step time_s theta_index phase theta_deg v_top_m_s v_top_y_m_s L_x2_m ke_middle_J S_xx_Nm S_yy_Nm S_xy_Nm"
    lines = [f"{int(s)} {t:.17g} {theta_index} {phase} 30 {v:.17g} 0 {L:.17g} 1 {xx:.17g} {yy:.17g} {xy:.17g}"
             for s, t, v, L, xx, yy, xy in
             zip(rows["step"], rows["time_s"], rows["v_top_m_s"], rows["L_x2_m"], rows["S_xx_Nm"], rows["S_yy_Nm"],
                 rows["S_xy_Nm"])]
    path.write_text("# " + names + "\n" + "\n".join(lines) + "\n")


def test_the_callback_decides_on_rank_0_and_sets_the_same_variables_on_every_rank(tmp_path):
    rows = _rows(400, v_top=5.0, dt=0.1)  # strain 2
    rows["step"] = 10.0 * np.arange(1, 401)  # 400 rows after the window's start at step 0
    _write_timeseries(tmp_path / "timeseries.txt", rows, theta_index=2, phase=1)
    deck = dict(theta_index=2.0, phase=1.0, phase_start=0.0, spinup_reason=1.0, n_frame=100.0, dt=0.01)
    rules = windows.Rules(**{**RULES.__dict__, "mu_se_target": 0.05})  # 40 frames of noise 0.1: se ~0.016
    lmp, comm = _Lammps(**deck), _Comm()
    stats = windows.WindowStats(lmp, comm, tmp_path, rules)
    f = np.ones((3, 3))
    stats(None, 4000, 3, None, None, f)
    assert (f == 0).all()  # nothing added to any force
    reason, strain, se = comm.sent[0]
    sampled = windows.one_per_frame(rows, 40)
    assert reason == 1 and strain == windows.boundary_strain(rows["time_s"], rows["v_top_m_s"], rows["L_x2_m"])
    assert se == windows.mu_standard_error(sampled["S_xx_Nm"], sampled["S_yy_Nm"], sampled["S_xy_Nm"])
    assert lmp.set == {"phase_strain": strain, "phase_mu_se": se, "end_reason": 1.0, "phase_done": 1.0}
    state = json.loads((tmp_path / windows.STATE_FILE).read_text())
    assert state == {"step": 4000, "theta_index": 2, "phase": 1, "strain": strain, "mu_se": se,
                     "mu_se_target": rules.mu_se_target}
    stats(None, 4000, 3, None, None, f)  # the next run's set-up on the same step: not decided again
    assert len(comm.sent) == 1
    # Another rank reads nothing and takes rank 0's decision.
    other, lmp_other = _Comm(rank=1, decision=(1, strain, se)), _Lammps(**deck)
    follower = windows.WindowStats(lmp_other, other, tmp_path / "elsewhere", rules)
    assert follower.tail is None
    follower(None, 4000, 3, None, None, np.ones((1, 3)))
    assert other.sent == [None] and lmp_other.set == lmp.set
    # Going on: only the strain and se are set; a spin-up has no se (-1).
    lmp_on = _Lammps(**{**deck, "phase": 0.0})
    _write_timeseries(tmp_path / "timeseries.txt", _rows(20, v_top=0.0001, dt=0.1) | {"step": 10.0 * np.arange(1, 21)},
                      theta_index=2, phase=0)
    windows.WindowStats(lmp_on, _Comm(), tmp_path, RULES)(None, 200, 3, None, None, np.ones((1, 3)))
    assert set(lmp_on.set) == {"phase_strain", "phase_mu_se"} and lmp_on.set["phase_mu_se"] == -1.0
    assert json.loads((tmp_path / windows.STATE_FILE).read_text())["mu_se"] is None


def test_the_callback_counts_time_and_frames_from_the_phase_s_start(tmp_path):
    """A spin-up from step 10 000 is 2 s old at step 10 200 (dt 0.01 s), not 202 s: too early for the
    no-flow test (a quarter of 100 s); a window from step 10 000 after a spin-up without flow, still
    not flowing, ends once it holds stats.min_frames frames of 100 steps, at step 11 000, not before."""
    slow = _rows(20, v_top=1e-6, dt=0.1) | {"step": 10000 + 10.0 * np.arange(1, 21)}
    _write_timeseries(tmp_path / "timeseries.txt", slow, theta_index=0, phase=0)
    deck = dict(theta_index=0.0, phase=0.0, phase_start=10000.0, spinup_reason=0.0, n_frame=100.0, dt=0.01)
    lmp = _Lammps(**deck)
    windows.WindowStats(lmp, _Comm(), tmp_path, RULES)(None, 10200, 1, None, None, np.ones((1, 3)))
    assert "phase_done" not in lmp.set
    for step, done in ((10900, False), (11000, True)):
        rows = _rows(100, v_top=1e-6, dt=0.1) | {"step": 10000 + 10.0 * np.arange(1, 101)}
        _write_timeseries(tmp_path / "timeseries.txt", rows, theta_index=0, phase=1)
        lmp = _Lammps(**{**deck, "phase": 1.0, "spinup_reason": 3.0, "dt": 0.1})  # 100 s at 10 frames
        windows.WindowStats(lmp, _Comm(), tmp_path, RULES)(None, step, 1, None, None, np.ones((1, 3)))
        assert ("phase_done" in lmp.set) is done and (lmp.set.get("end_reason") == 4.0) is done


def test_the_tail_reader_goes_on_where_it_stopped_and_reads_the_header_once(tmp_path):
    path = tmp_path / "timeseries.txt"
    _write_timeseries(path, {**_rows(3, 1.0), "step": np.array([10.0, 20.0, 30.0])}, 0, 0)
    tail = windows.TimeSeriesTail(path)
    tail.read()
    first = tail.pos
    assert first == path.stat().st_size and tail.names[:2] == ["step", "time_s"] and len(tail.rows) == 3
    with open(path, "a") as f:
        f.write("# step time_s theta_index phase theta_deg v_top_m_s v_top_y_m_s L_x2_m ke_middle_J S_xx_Nm S_yy_Nm S_xy_Nm\n"
                "40 0.4 0 0 30 1 0 100 1 -1 -1 0.5\n")
    tail.read()
    assert len(tail.rows) == 4 and tail.pos == path.stat().st_size and tail.names[0] == "step"
    assert tail.phase_rows(0, 0, 15)["step"].dtype == float
    assert tail.phase_rows(5, 1, 0)["step"].size == 0  # a phase without rows yet (its first check)


def test_windows_file_edges(tmp_path):
    assert windows.resume_variables(tmp_path) == {"resume_theta": 0, "resume_phase": 0, "resume_phase_start": -1,
                                                  "resume_spinup_reason": 0}  # no windows.txt yet
    path = tmp_path / windows.WINDOWS_FILE
    path.write_text("# header\n0 0 0 300 1 0.6 -1\n0 1 300 600 1 2.0 0\n1 0 600 900 2 0.1 -1\n1 1 900 1200 3 0.5 0.02\n")
    rows = windows.read_windows(path)
    assert rows[1]["mu_se"] == 0.0 and rows[1]["start_step"] == 300  # an se of exactly 0 is a value
    assert windows.window_columns(rows, 1)["spinup_end_reason"] == "time_max"  # theta step 1's own spin-up
    windows.trim_windows(path, 900)  # a restart at the end of theta step 1's spin-up keeps it
    assert len(windows.read_windows(path)) == 3


# --- real runs -----------------------------------------------------------------------------------

def _stats_config(target: float) -> dict:
    """The test config on a flowing cell (theta 30 and 40 deg) with statistics-driven windows."""
    raw = yaml.safe_load((REPO / ".test" / "config.yaml").read_text())
    raw.setdefault("run", {})["driver"] = "mpi4py"
    raw["stats"] = {"mu_se_target": target, "spinup_strain": 0.2, "window_strain_min": 0.3}
    raw["shear"].update(theta_start_deg=30, theta_stop_deg=40, theta_step_deg=10, spinup_s=40, window_s=200)
    raw["output"].update(frames_per_window=40, timeseries_per_window=160)
    return config.validate(raw)


@pytest.fixture(scope="module")
def stats_runs(tmp_path_factory, prepared_pack):
    """The same statistics-driven run on 1 and on 2 ranks, and the fixed-window run of its config."""
    cfg = _stats_config(0.04)
    group = config.RunGroup(1.5, 10.0, 6000.0, "A")
    out = {}
    for name, ranks, c in (("one", 1, cfg), ("two", 2, cfg),
                           ("fixed", 1, config.validate({**yaml.safe_load((REPO / ".test" / "config.yaml").read_text()),
                                                          "shear": cfg["shear"], "output": cfg["output"]}))):
        d = tmp_path_factory.mktemp(f"stats_{name}")
        shear.run_shear(c, group, prepared_pack / "floes.csv", prepared_pack / "prepared.data", d, d / "log.lammps",
                        mpi_tasks=ranks)
        out[name] = d
    return cfg, out


@pytest.mark.lammps
def test_each_recorded_decision_follows_from_the_run_s_own_time_series(stats_runs, prepared_pack):
    cfg, runs = stats_runs
    rules = windows.Rules.from_config(cfg)
    cell = dumps.read_cell(runs["one"] / "cell.json")
    ts = dumps.read_timeseries(runs["one"] / "timeseries.txt", dumps.wall_counts(cell).window_samples)
    phases = cell["windows"]
    assert [(w["theta_index"], w["phase"]) for w in phases] == [(0, 0), (0, 1), (1, 0), (1, 1)]
    # The longest spin-up the deck ran with is the one derived from cell.json.
    assert f"spin-up of at most {windows.longest_spinup_steps(cell)} steps" in (runs["one"] / "log.lammps").read_text()
    n_frame = cell["n_frame"]
    for w in phases:
        assert w["start_step"] % n_frame == 0 and w["end_step"] % n_frame == 0  # phases on frame steps
        longest = windows.longest_spinup_steps(cell) if w["phase"] == 0 else cell["n_window"]
        assert 0 < w["end_step"] - w["start_step"] <= longest
        sel = ts[(ts.theta_index == w["theta_index"]) & (ts.phase == w["phase"]) & (ts.step > w["start_step"])
                 & (ts.step <= w["end_step"])]
        # The rows the callback saw at its last check: those written before the end step.
        seen = sel[sel.step < w["end_step"]]
        rows = {c: seen[c].to_numpy() for c in windows._COLUMNS}
        strain = windows.boundary_strain(rows["time_s"], rows["v_top_m_s"], rows["L_x2_m"])
        assert_allclose(w["strain"], strain, rtol=1e-6)
        if w["phase"] == 1:
            sampled = windows.one_per_frame(rows, (w["end_step"] - w["start_step"]) // n_frame)
            se = windows.mu_standard_error(sampled["S_xx_Nm"], sampled["S_yy_Nm"], sampled["S_xy_Nm"])
            assert_allclose(w["mu_se"], se, rtol=1e-6)
            if w["reason"] == "se_target":
                assert se <= rules.mu_se_target and strain >= rules.window_strain_min
                assert w["end_step"] - w["start_step"] < cell["n_window"]  # it ended early
    # At least one window ended on its standard error before its longest (this cell flows).
    assert any(w["reason"] == "se_target" for w in phases)
    steps, _ = reduce.reduce_run(runs["one"], json.loads((prepared_pack / "fsd.json").read_text()), cfg, "A")
    assert steps.window_end_reason.tolist() == [w["reason"] for w in phases if w["phase"] == 1]
    assert steps.spinup_end_reason.tolist() == [w["reason"] for w in phases if w["phase"] == 0]
    assert_allclose(steps.spinup_s, [(w["end_step"] - w["start_step"]) * cell["dt_s"] for w in phases
                                     if w["phase"] == 0], rtol=1e-12)
    assert dumps.check_run_dir(runs["one"]).frames == [
        dumps.outputs_in_run(w["start_step"], w["end_step"] - w["start_step"], n_frame) for w in phases if w["phase"]]


@pytest.mark.lammps
def test_statistics_driven_run_is_shorter_than_fixed_windows_and_agrees_with_them(stats_runs, prepared_pack):
    cfg, runs = stats_runs
    info = json.loads((prepared_pack / "fsd.json").read_text())
    stats, _ = reduce.reduce_run(runs["one"], info, cfg, "A")
    fixed, _ = reduce.reduce_run(runs["fixed"], info, config.validate(
        {**yaml.safe_load((REPO / ".test" / "config.yaml").read_text()), "shear": cfg["shear"], "output": cfg["output"]}),
        "A")
    steps_stats = sum(w["end_step"] - w["start_step"] for w in dumps.read_cell(runs["one"] / "cell.json")["windows"])
    steps_fixed = dumps.read_cell(runs["fixed"] / "cell.json")
    assert steps_stats < 2 * (steps_fixed["n_spinup"] + steps_fixed["n_window"])
    assert fixed.window_end_reason.tolist() == ["fixed", "fixed"]
    # The same theta steps, the same law: mu within 3 combined standard errors.
    z = (stats.mu - fixed.mu) / np.hypot(stats.mu_se, fixed.mu_se)
    assert (np.abs(z) < 3).all(), z.tolist()


@pytest.mark.lammps
@pytest.mark.mpi
def test_two_ranks_take_the_same_decisions_and_give_the_same_statistics(stats_runs, prepared_pack):
    """Every rank sets the same phase_done from rank 0's broadcast decision: a rank deciding
    otherwise would leave the other waiting in its run (the run would not finish). The ranks'
    trajectories part (the flow is chaotic), so the statistics agree within their errors."""
    cfg, runs = stats_runs
    info = json.loads((prepared_pack / "fsd.json").read_text())
    one, _ = reduce.reduce_run(runs["one"], info, cfg, "A")
    two, _ = reduce.reduce_run(runs["two"], info, cfg, "A")
    assert "MPI tasks" in (runs["two"] / "log.lammps").read_text() and \
        "with 2 MPI tasks" in (runs["two"] / "log.lammps").read_text()
    z = (one.mu - two.mu) / np.hypot(one.mu_se, two.mu_se)
    assert (np.abs(z) < 3).all(), z.tolist()
    # theta step 0's spin-up ends on its time cap on both (it has not sheared 0.2 in 40 s)
    assert one.spinup_end_reason[0] == two.spinup_end_reason[0]


@pytest.mark.lammps
def test_lmp_by_hand_with_statistics_driven_windows_says_what_runs_next(tmp_path, prepared_pack):
    """`lmp -in shear_wall.lmp` with stats_driven 1 stops after the set-up and names the file the
    mpi4py driver runs: by hand, the deck runs fixed windows (stats_driven 0)."""
    cfg = _stats_config(0.04)
    radii = __import__("pandas").read_csv(prepared_pack / "floes.csv").r_m.to_numpy()
    variables = {**shear.shear_variables(cfg, config.RunGroup(1.5, 10.0, 6000.0, "A"), radii),
                 "data_in": str(prepared_pack / "prepared.data"), "inputs": str(lammps_run.INPUTS_DIR)}
    cmd = lammps_run.command(lammps_run.INPUTS_DIR / "shear_wall.lmp", variables)
    subprocess.run(cmd, cwd=tmp_path, check=True, timeout=120)
    log = (tmp_path / "log.lammps").read_text()
    assert "statistics-driven windows: the mpi4py driver runs" in log and "theta_steps_stats.lmp next" in log
    assert "theta step 0" not in log.split("statistics-driven windows: the mpi4py")[1]


_DRIVER = """
import sys
from pathlib import Path
from floerheo import config, shear
cfg = config.validate(config.read_yaml(sys.argv[1]))
pack, out = Path(sys.argv[2]), Path(sys.argv[3])
shear.run_shear(cfg, config.RunGroup(1.5, 10.0, 6000.0, "A"), pack / "floes.csv", pack / "prepared.data",
                out, out / "log.lammps", checkpoint_s=0)
"""


@pytest.mark.lammps
def test_a_run_killed_in_a_window_resumes_where_windows_txt_ends(tmp_path, prepared_pack):
    """kill -9 after theta step 0 (its restart written) and rerun: the resumed run goes on from
    that restart with the phases windows.txt records; theta step 0 is kept byte for byte, theta
    step 1 is run again from the restart (its trajectory parts from the uninterrupted run's at
    round-off, tests/test_checkpoint.py) and agrees within its statistical error."""
    import os
    import signal
    import time

    from floerheo import checkpoint

    raw = yaml.safe_load((REPO / ".test" / "config.yaml").read_text())
    cfg = _stats_config(0.04)
    raw.update(run={**raw.get("run", {}), "driver": "mpi4py"}, stats=cfg["stats"], shear=cfg["shear"],
               output=cfg["output"])
    config_file = tmp_path / "stats.yaml"
    config_file.write_text(yaml.safe_dump(raw))
    env = dict(os.environ, PYTHONPATH=str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", ""))

    def start(out):
        return subprocess.Popen([sys.executable, "-c", _DRIVER, str(config_file), str(prepared_pack), str(out)],
                                env=env, start_new_session=True, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True)

    reference, out = tmp_path / "reference", tmp_path / "run"
    ref = start(reference)
    assert ref.wait(timeout=300) == 0, ref.communicate()[0][-3000:]
    proc = start(out)
    folder = checkpoint.folder_for(out)
    deadline = time.monotonic() + 120
    while not (folder.is_dir() and checkpoint.latest(folder)):
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()[0][-3000:]
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    step = checkpoint.latest(folder)[1]
    rerun = start(out)
    assert rerun.wait(timeout=300) == 0, rerun.communicate()[0][-3000:]
    assert f"read_restart checkpoint-{step}.restart" in (out / "log.lammps").read_text()
    kept, ref_rows = ((d / windows.WINDOWS_FILE).read_text().splitlines() for d in (out, reference))
    assert kept[:3] == ref_rows[:3]  # header and theta step 0's spin-up and window
    assert [r.split()[:2] for r in kept] == [r.split()[:2] for r in ref_rows]
    ts, ref_ts = (dumps.read_timeseries(d / "timeseries.txt") for d in (out, reference))
    in_0 = ts.theta_index == 0
    assert ts[in_0].to_csv() == ref_ts[ref_ts.theta_index == 0].to_csv()
    info = json.loads((prepared_pack / "fsd.json").read_text())
    resumed, uninterrupted = (reduce.reduce_run(d, info, cfg, "A")[0] for d in (out, reference))
    assert resumed.mu[0] == uninterrupted.mu[0]
    z = (resumed.mu - uninterrupted.mu) / np.hypot(resumed.mu_se, uninterrupted.mu_se)
    assert (np.abs(z) < 3).all(), z.tolist()


@pytest.mark.lammps
def test_a_theta_step_without_flow_ends_early_and_its_row_is_not_steady(tmp_path, prepared_pack):
    """The test pack at theta 0 deg does not flow: its spin-up ends ``no_flow`` after a quarter of
    shear.spinup_s (at the first frame step past it), its window after stats.min_frames frames of
    the 40 it may have, and its row says so and is left out of the fits (not steady)."""
    raw = yaml.safe_load((REPO / ".test" / "config.yaml").read_text())
    raw.setdefault("run", {})["driver"] = "mpi4py"
    raw["stats"] = {"mu_se_target": 0.01}
    raw["shear"].update(theta_start_deg=0, theta_stop_deg=0)
    raw["output"].update(frames_per_window=40, timeseries_per_window=160)
    cfg = config.validate(raw)
    shear.run_shear(cfg, config.RunGroup(1.5, 10.0, 6000.0, "A"), prepared_pack / "floes.csv",
                    prepared_pack / "prepared.data", tmp_path, tmp_path / "log.lammps")
    cell = dumps.read_cell(tmp_path / "cell.json")
    spin, win = cell["windows"]
    n_frame, quarter = cell["n_frame"], windows.NO_FLOW_TEST_FRACTION * cfg["shear"]["spinup_s"] / cell["dt_s"]
    assert spin["reason"] == "no_flow" and spin["end_step"] == -(-np.ceil(quarter) // n_frame) * n_frame
    assert win["reason"] == "no_flow" and win["end_step"] - win["start_step"] == cfg["stats"]["min_frames"] * n_frame
    steps, _ = reduce.reduce_run(tmp_path, json.loads((prepared_pack / "fsd.json").read_text()), cfg, "A")
    row = steps.iloc[0]
    assert row.no_flow and not row.steady and reduce.NO_FLOW_REASON in row.steady_reason
