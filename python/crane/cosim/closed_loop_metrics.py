"""Figures of merit of a closed-loop run (a master result): per reference
step the settling time to within 1 mm, the overshoot, the final error, and
the decay time of the resonance in pLe."""
import numpy as np

from crane._extras import need


def step_times(r, xr="controller.xr"):
    """Indices where the reference steps."""
    return np.nonzero(np.diff(r[xr]) != 0)[0] + 1


def step_metrics(r, k0, k1, band=1e-3, xr="controller.xr", xp="plant.xp"):
    """Metrics of the step starting at row k0 (window up to k1)."""
    t = r["time"][k0:k1]
    e = r[xp][k0:k1] - r[xr][k0:k1]
    step = r[xr][k0] - r[xp][k0]
    outside = np.nonzero(np.abs(e) > band)[0]
    settle = (t[outside[-1] + 1] - t[0]) if len(outside) and outside[-1] + 1 < len(t) else (
        np.inf if len(outside) else 0.0)
    overshoot = max(0.0, (e * np.sign(step)).max()) / abs(step)
    return dict(t=t[0], step=step, settling_time=settle, overshoot=overshoot, final_error=e[-1])


def resonance_decay_time(r, k0, k1, w0, ple="plant.pLe", fraction=0.1):
    """Time after the step at k0 until the resonant part of pLe (band-passed
    around w0, zero phase) stays below `fraction` of its peak."""
    signal = need("scipy.signal")

    h = r["time"][1] - r["time"][0]
    sos = signal.butter(2, [w0 / 2, w0 * 2], btype="bandpass", fs=2 * np.pi / h, output="sos")
    osc = np.abs(signal.sosfiltfilt(sos, r[ple][k0:k1]))
    env = np.maximum.accumulate(osc[::-1])[::-1]
    above = np.nonzero(env > fraction * env.max())[0]
    return (above[-1] + 1) * h


def design_overshoot(wa, za):
    """Overshoot of the closed position loop (58): (s/wa + 1)/(s²/wa² + 2 za s/wa + 1)."""
    control = need("control")

    g = control.tf([1 / wa, 1], [1 / wa**2, 2 * za / wa, 1])
    t = np.linspace(0, 20 / wa, 4000)
    _, y = control.step_response(g, t)
    return max(0.0, y.max() - 1.0)


def resonance_decay_rate(r, k0, k1, w0, ple="plant.pLe", floor=0.05):
    """Exponential decay rate σ (1/s) of the resonant part of pLe after the
    step at k0: a least-squares line through log(peak) of the band-passed
    pLe's successive peaks, from its largest peak down to `floor` of it."""
    signal = need("scipy.signal")

    h = r["time"][1] - r["time"][0]
    sos = signal.butter(2, [w0 / 2, w0 * 2], btype="bandpass", fs=2 * np.pi / h, output="sos")
    osc = np.abs(signal.sosfiltfilt(sos, r[ple][k0:k1]))
    peaks, _ = signal.find_peaks(osc)
    if len(peaks) < 3:
        return np.inf
    top = peaks[np.argmax(osc[peaks])]
    p = peaks[peaks >= top]
    p = p[osc[p] >= floor * osc[top]]
    if len(p) < 3:
        return np.inf
    slope = np.polyfit(p * h, np.log(osc[p]), 1)[0]
    return -slope


def free_resonance_decay_rate(r, k0, k1, w0, ple="plant.pLe", limited="controller.limited",
                              length=1.5, dec=5, order=12):
    """Decay rate σ (1/s) of the resonance in pLe once the loop is closed
    again after the step at k0: from the first row after the command's last
    limited row in [k0, k1) (while the command is limited the loop, and the
    damping feedback F3 with it, is open, and the resonance rings at the
    plant's own rate), `length` s of pLe decimated by `dec` are fitted by
    an autoregressive model of `order` (the closed loop's order: plant 8,
    controller 4); of its poles s = ln(z)/(dec h) with imaginary part in
    (w0/2, 2 w0) the least damped gives σ = -Re s. No band-pass: a filter's
    own ringing (~10 1/s for 10-40 rad/s) would mask a faster decay."""
    h = r["time"][1] - r["time"][0]
    lim = np.nonzero(r[limited][k0:k1] > 0.5)[0]
    kf = k0 + (lim[-1] + 1 if len(lim) else 0)
    y = r[ple][kf:kf + int(round(length / h)):dec]
    y = (y - y.mean()) / np.abs(y - y.mean()).max()
    n = len(y)
    X = np.column_stack([y[order - i - 1:n - i - 1] for i in range(order)])
    a = np.linalg.lstsq(X, y[order:], rcond=None)[0]
    s = np.log(np.roots(np.concatenate([[1.0], -a])).astype(complex)) / (dec * h)
    band = [x for x in s if w0 / 2 < x.imag < 2 * w0]
    return min(-x.real for x in band) if band else np.inf
