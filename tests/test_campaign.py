"""The hold validation campaign (python/crane/cosim/campaign.py): impact detection
and the hold after it on seeded random scenarios over the whole envelope
(stiffness, damping, approach by ramp or step and its height, controller
mode, the plant's load unknown to the controller, sensor noise, the
load-holding valves), run on a Dask LocalCluster once for the module.

Seeds: CHECK_SEED is the one asserted on here; TUNING_SEED is the one to
tune the hold's constants on (scripts/campaign --seed TUNING_SEED) and is
never asserted on: constants tuned on a set of cases prove nothing on that
set.

Requirements on the CHECK_SEED draw of N scenarios: detection within 30 ms
of the contact force first exceeding F_min in all, no false alarm; max
true |vp| below 1 mm/s from 0.3 s after detection in >= 95 %, from 1 s in
all; the resting contact force at most 1.5 times the static load in >= 95 %;
the force estimate within 15 % (+ 6 sigma_f under noise) in >= 95 %.
Where the present controller does not meet one, a strict xfail asserts the
requirement and beside it a floor/ceiling test asserts the measured figure
(MEASURED, from this module's run) with a margin, so a regression fails.
"""
import json

import numpy as np
import pytest

from crane.cosim import campaign, sweep
from crane.cosim.campaign import CHECK_SEED, REQUIREMENTS, TUNING_SEED  # noqa: F401 - TUNING_SEED named, never run here
from crane.cosim.impact_grid import FORCE_ERROR, H, SIGMAS

N = 48

# The CHECK_SEED draw of N as measured (the present hold): passes per
# requirement (of N), and the worst figures over the detected runs.
MEASURED = {
    "passes": {"latency": 46, "no_false_alarm": 48, "hold": 23, "hold_late": 45, "rest": 33, "force": 45},
    "worst": {
        "from_f_min": 0.037,  # s, detection from F_min: soft contacts (3.4e6, 3.8e6 N/m) on a ramp
        "v_hold": 27.5e-3,  # m/s, max |vp| from +0.3 s
        "v_hold_late": 1.30e-3,  # m/s, from +1 s
        "rest_ratio": 2.79,  # the resting contact force over the static load: the hold's second stage part way
        "force_ratio": 2.13,  # the force bound's ratio (fixed and lqg modes on ramps)
    },
}
REQUIRED = {"latency": 1.0, "no_false_alarm": 1.0, "hold": 0.95, "hold_late": 1.0, "rest": 0.95, "force": 0.95}
FLOOR_MARGIN = 2  # cases: a pass count not below the measured minus this
CEILING = 1.5  # a worst figure not above the measured times this
NOT_MET = {q for q, rate in REQUIRED.items() if MEASURED["passes"][q] < rate * N}
WORST = {"latency": "from_f_min", "hold": "v_hold", "hold_late": "v_hold_late", "rest": "rest_ratio",
         "force": "force_ratio"}


@pytest.fixture(scope="module")
def campaign_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("campaign")
    rows = campaign.run(N, CHECK_SEED, out, workers=2, progress=False)
    return rows, out


@pytest.fixture(scope="module")
def rows(campaign_run):
    return campaign_run[0]


def passes(rows, q):
    return sum(bool(r[f"pass_{q}"]) for r in rows)


def test_every_scenario_ran(rows):
    assert len(rows) == N
    assert [r["index"] for r in rows] == list(range(N))
    failed = [(r["index"], r["error"]) for r in rows if r["error"]]
    assert not failed, failed
    assert all(r["contact"] for r in rows), [r["index"] for r in rows if not r["contact"]]
    cost = np.mean([r["seconds"] for r in rows])
    print(f"{N} scenarios, {cost:.2f} s each on a worker")


@pytest.mark.parametrize("q", [pytest.param(q, marks=[pytest.mark.xfail(
    strict=True, reason=f"measured {MEASURED['passes'][q]} of {N}")] if q in NOT_MET else []) for q in REQUIRED])
def test_requirement_met(rows, q):
    """Each requirement at its rate (strict xfail where it is not met)."""
    failing = [r["index"] for r in rows if not r[f"pass_{q}"]]
    print(f"{REQUIREMENTS[q]}: {N - len(failing)} of {N}; failing {failing}")
    assert N - len(failing) >= REQUIRED[q] * N - 1e-9, failing


@pytest.mark.parametrize("q", sorted(NOT_MET))
def test_pass_count_no_lower_than_measured(rows, q):
    """Where a requirement is not met: its pass count not below the measured
    minus FLOOR_MARGIN cases."""
    assert passes(rows, q) >= MEASURED["passes"][q] - FLOOR_MARGIN, passes(rows, q)


@pytest.mark.parametrize("q", sorted(NOT_MET & set(WORST)))
def test_worst_figure_no_higher_than_measured(rows, q):
    """Where a requirement is not met: its worst figure over the detected
    runs not above the measured times CEILING."""
    key = WORST[q]
    worst = max(r[key] for r in rows if r["detected"] and np.isfinite(r[key]))
    assert worst < CEILING * MEASURED["worst"][key], worst


def test_outputs_written(campaign_run):
    rows, out = campaign_run
    csv_lines = (out / "results.csv").read_text().splitlines()
    assert len(csv_lines) == N + 1 and csv_lines[0].startswith("index,seed,k,zeta")
    summary = (out / "summary.md").read_text()
    for name in campaign.FACTORS:
        assert f"| {name} |" in summary, name
    assert f"| all | | {N} |" in summary
    for png in ("pass_rate.png", "worst.png"):
        assert (out / png).stat().st_size > 10_000, png


# ----- the draw ------------------------------------------------------------------

LARGE = 4000


@pytest.fixture(scope="module")
def large():
    return campaign.draw(LARGE, 12345)


def test_draw_reproducible_by_seed():
    assert campaign.draw(20, 5) == campaign.draw(20, 5)
    assert campaign.draw(5, 5) == campaign.draw(20, 5)[:5]  # a longer draw starts with the shorter
    assert campaign.draw(5, 5) != campaign.draw(5, 6)
    assert all(s["seed"] == 5 for s in campaign.draw(5, 5))


def test_draw_is_plain_data():
    s = campaign.draw(10, 3)
    assert json.loads(json.dumps(s)) == s


def _covers(values, lo, hi, log=False):
    """Within [lo, hi], and reaching both ends to 1 % of the range."""
    v = np.log10(values) if log else np.asarray(values)
    lo, hi = (np.log10(lo), np.log10(hi)) if log else (lo, hi)
    tol = 0.01 * (hi - lo)
    return lo <= v.min() < lo + tol and hi - tol < v.max() <= hi


def test_draw_ranges_respected_and_covered(large):
    assert _covers([s["k"] for s in large], *campaign.K_RANGE, log=True)
    assert _covers([s["zeta"] for s in large], *campaign.ZETA_RANGE)
    assert _covers([s["height"] for s in large], *campaign.HEIGHTS)
    assert _covers([s["m2_factor"] for s in large], *campaign.M2_FACTORS)
    ramps = [s for s in large if s["approach"] == "ramp"]
    assert _covers([s["v_ramp"] for s in ramps], *campaign.RAMP_SPEEDS)
    assert all(s["v_ramp"] is None for s in large if s["approach"] == "step")
    for key, levels in (("approach", campaign.APPROACHES), ("mode", campaign.MODES),
                        ("noise", (False, True)), ("load_holding", (False, True))):
        counts = {v: sum(s[key] == v for s in large) for v in levels}
        assert set(s[key] for s in large) == set(levels), key
        assert min(counts.values()) > 0.8 * LARGE / len(levels), (key, counts)
    assert all((s["noise_seed"] is not None) == s["noise"] for s in large)
    p_by = {v: sum(s["controller_mode"] == v for s in large if s["mode"] == "proportional") for v in campaign.P_BY}
    assert min(p_by.values()) > 0.8 * LARGE / len(campaign.MODES) / len(campaign.P_BY), p_by
    assert all(s["controller_mode"] == s["mode"] for s in large if s["mode"] != "proportional")


def test_constants_are_the_fmus_defaults():
    """The prior, static load and spring the campaign builds on are the
    closed-loop FMU's own start values."""
    v = sweep.closed_loop_variables()
    assert campaign.PRIOR == float(v["controller.M2"].start)
    assert campaign.STATIC_LOAD == float(v["plant.F0"].start)
    assert campaign.DEFLECTION == pytest.approx(float(v["plant.F0"].start) / float(v["plant.K"].start))


# ----- one run and its metrics ---------------------------------------------------

def test_runner_equals_the_sweeps():
    """campaign.simulate (xr set every step, in chunks) gives sweep.simulate's
    rows (xr set where it changes) bit for bit."""
    s = {**campaign.draw(1, 0)[0], "approach": "ramp", "v_ramp": 0.1, "mode": "fixed", "noise": True,
         "noise_seed": 4}
    t = np.arange(int(round(1.5 / H)) + 1) * H
    xr = campaign.reference(s, t)
    starts = campaign.start_values(s)
    ours, _ = campaign.simulate(starts, xr, lambda rows: False)
    theirs = sweep.simulate(sweep.closed_loop_path().read_bytes(), starts, xr, H, campaign.OUTPUTS)
    np.testing.assert_array_equal(ours[:, :-1], theirs)


def test_a_failed_run_is_a_row():
    s = {**campaign.draw(1, 0)[0], "m2_factor": 0.0}  # a load the plant refuses
    row = campaign.run_scenario(s)
    assert "plant.M2" in row["error"] and not any(row[f"pass_{q}"] for q in REQUIREMENTS), row


def synthetic(t_contact=3.0, t_detect=3.031, f_hat_of=lambda fc, t: 1.1 * fc, stop=6.0):
    """A hand-made run: the load at 50 mm/s onto a contact from t_contact
    on whose force grows by 1 kN per sample to 60 kN, F_min 10.5 kN (passed
    11 samples after t_contact), the impact latched at t_detect; |vp|
    2 mm/s until t_detect + 0.5 s, then 0.5 mm/s."""
    k = np.arange(int(round(stop / H)) + 1)
    t = k * H
    fc = np.clip(1e3 * (k - round(t_contact / H)), 0.0, 6e4)
    impact = (k >= round(t_detect / H)).astype(float)
    return {"time": t, "plant.f_contact": fc, "plant.vL": np.full(len(t), -0.05),
            "plant.vp": np.where(t < t_detect + 0.5, 2e-3, 5e-4), "controller.impact": impact,
            "controller.impact_cause": 2 * impact, "controller.f_impact_hat": f_hat_of(fc, t),
            "controller.f_impact_min": np.full(len(t), 10.5e3), "controller.M2_hat": np.full(len(t), 6e4),
            "controller.M2_hat_std": np.full(len(t), 1e3)}


def test_metrics_of_a_synthetic_run():
    m = campaign.metrics(synthetic(), t_approach=2.0, noisy=False)
    assert m["contact"] and m["detected"] and not m["false_alarm"] and m["cause"] == 2
    assert m["from_f_min"] == pytest.approx(0.020, abs=1e-9)
    assert m["v_contact"] == pytest.approx(0.05)
    assert m["v_hold"] == pytest.approx(2e-3) and m["v_hold_late"] == pytest.approx(5e-4)
    assert m["rest_ratio"] == pytest.approx(6e4 / campaign.STATIC_LOAD)
    assert m["force_ratio"] == pytest.approx(0.1 / FORCE_ERROR)  # 10 % of 15 %
    assert m["pass_latency"] and m["pass_no_false_alarm"] and m["pass_hold_late"] and m["pass_rest"]
    assert m["pass_force"] and not m["pass_hold"]


def test_metrics_of_a_late_detection_and_a_false_alarm():
    late = campaign.metrics(synthetic(t_detect=3.045), t_approach=2.0, noisy=False)
    assert late["from_f_min"] == pytest.approx(0.034, abs=1e-9) and not late["pass_latency"]
    early = campaign.metrics(synthetic(t_detect=2.5), t_approach=2.0, noisy=False)
    assert early["false_alarm"] and not early["pass_no_false_alarm"]
    assert not early["pass_latency"] and not early["pass_hold"]


def test_noisy_force_bound_of_a_synthetic_run():
    """sigma_f from the second at rest before the approach (values ±500 N:
    500 N exactly); the error after detection 0.15 f_c + 3 sigma_f, so the
    ratio to 0.15 f_c + 6 sigma_f at the final 60 kN is 10.5/12."""
    sigma = 500.0

    def f_hat(fc, t):
        rest = (t >= 1.0) & (t < 2.0)  # the stretch force_noise takes
        noise = np.where(np.arange(len(t)) % 2 == 0, sigma, -sigma) * rest
        return noise + np.where(fc > 0, fc + FORCE_ERROR * fc + 0.5 * SIGMAS * sigma, 0.0)

    m = campaign.metrics(synthetic(f_hat_of=f_hat), t_approach=2.0, noisy=True)
    assert m["sigma_f"] == pytest.approx(sigma)
    assert m["force_ratio"] == pytest.approx(10.5 / 12.0)
    assert m["pass_force"]


def test_cli_refuses_an_empty_draw():
    with pytest.raises(SystemExit):
        campaign.main(["--n", "0", "--seed", str(CHECK_SEED)])
