"""Damping and frequency of generalized-coordinate histories.

- log_decrement: the seed's amplification factor, the ratio of successive positive
  peaks, and the damping ratio zeta = delta / sqrt(4 pi^2 + delta^2), delta = ln(x_i/x_{i+1});
  for a single dominant mode.
- matrix_pencil: a least-squares fit of a sum of damped sinusoids (Hua & Sarkar 1990):
  the signal's Hankel matrix, truncated by SVD to 2 x modes singular values, gives the poles
  exp(lambda dt); amplitudes follow by linear least squares. Handles several modes and
  noise.
"""
import math

import numpy as np


def log_decrement(t, x, skip=0.0):
    """Mean amplification factor of successive positive peaks after time `skip`, the
    damping ratio and the frequency (rad/s) from the peak spacing."""
    t, x = np.asarray(t, float), np.asarray(x, float)
    keep = t >= skip
    t, x = t[keep], x[keep] - np.mean(x[keep])
    # One peak per cycle: the largest sample between successive upward crossings, with a
    # hysteresis band so that noise near zero does not split a cycle.
    band = 0.05 * np.max(np.abs(x))
    ups, armed = [], False
    for i in range(1, len(x)):
        if x[i] < -band:
            armed = True
        elif armed and x[i] > band:
            ups.append(i)
            armed = False
    peaks = []
    for a, b in zip(ups[:-1], ups[1:]):
        i = a + int(np.argmax(x[a:b]))
        if 0 < i < len(x) - 1:
            peaks.append(i)
    if len(peaks) < 3:
        raise ValueError("fewer than three cycles: run longer or check the signal")
    # Each peak refined by a least-squares parabola over a tenth of a period around it,
    # which also averages out noise.
    half = max(2, int(0.05 * (ups[-1] - ups[0]) / (len(ups) - 1)))
    tp, xp = [], []
    for i in peaks:
        lo, hi = max(0, i - half), min(len(x), i + half + 1)
        c2, c1, c0 = np.polyfit(t[lo:hi] - t[i], x[lo:hi], 2)
        s_peak = -c1 / (2 * c2) if c2 < 0 else 0.0
        tp.append(t[i] + s_peak)
        xp.append(c0 + c1 * s_peak + c2 * s_peak * s_peak)
    ratios = np.array(xp[1:]) / np.array(xp[:-1])
    factor = float(np.exp(np.mean(np.log(ratios))))
    delta = -math.log(factor)
    zeta = delta / math.sqrt(4 * math.pi ** 2 + delta ** 2)
    period = (tp[-1] - tp[0]) / (len(tp) - 1)
    return {"amplification": factor, "damping": zeta, "frequency": 2 * math.pi / period}


def matrix_pencil(t, x, modes, skip=0.0, pencil=None):
    """Poles of the `modes` damped sinusoids that best fit x(t) (uniform sampling).
    Returns a list of dicts (damping ratio, frequency rad/s, amplitude), by amplitude."""
    t, x = np.asarray(t, float), np.asarray(x, float)
    keep = t >= skip
    t, x = t[keep], x[keep]
    dt = t[1] - t[0]
    n = len(x)
    L = pencil or n // 3
    Y = np.array([x[i:i + L + 1] for i in range(n - L)])
    order = 2 * modes + 1  # the pairs, and a constant offset
    _, _, Vh = np.linalg.svd(Y, full_matrices=False)
    V = Vh[:order].T
    V1, V2 = V[:-1], V[1:]
    z = np.linalg.eigvals(np.linalg.pinv(V1) @ V2)
    lam = np.log(z.astype(complex)) / dt
    # Amplitudes by linear least squares on all poles.
    basis = np.exp(np.outer(t - t[0], lam))
    coeff = np.linalg.lstsq(basis, x.astype(complex), rcond=None)[0]
    out = []
    for l, c in zip(lam, coeff):
        if l.imag > 1e-9:
            w = abs(l)
            out.append({"damping": -l.real / w, "frequency": l.imag, "amplitude": 2 * abs(c), "growth": l.real})
    return sorted(out, key=lambda d: -d["amplitude"])
