"""Frequency responses from co-simulated sines: fit the steady sinusoid of a
response by linear least squares."""
import numpy as np


def fit_sine(t, y, w, drift=False):
    """The complex amplitude c of y(t) ≈ Im(c e^{jwt}) (+ a + b t when
    `drift`, for an integrating response), so that for an input sin(w t)
    the frequency response is c / amplitude."""
    cols = [np.sin(w * t), np.cos(w * t), np.ones_like(t)]
    if drift:
        cols.append(t - t.mean())
    coef, *_ = np.linalg.lstsq(np.column_stack(cols), y, rcond=None)
    # a sin + b cos = Im((a + j b) e^{jwt})
    return coef[0] + 1j * coef[1]


def sine_window(w, settle=8.0, periods=4):
    """(t_start_fit, t_stop): settle first, then fit whole periods."""
    period = 2 * np.pi / w
    start = settle + period
    return start, start + periods * period
