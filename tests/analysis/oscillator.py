"""x(t) of a noise-driven damped oscillator, x'' + g x' + w0^2 x = white noise, sampled exactly
every dt: the one-step transition and noise covariance of the linear SDE from Van Loan's matrix
exponential. The process repose_mode.py models z(t) by (test_mode.sh, test_history.sh)."""
import numpy as np
from scipy.linalg import expm


def oscillator(g, w0, dt, n, rng, noise=0.3):
    """n samples after 300 steps of burn-in (the start forgotten), plus white noise of `noise`
    times their standard deviation (single contacts' rattling)."""
    a = np.array([[0.0, 1.0], [-w0 * w0, -g]])
    q = np.array([[0.0, 0.0], [0.0, 1.0]])
    f = expm(np.block([[-a, q], [np.zeros((2, 2)), a.T]]) * dt)
    step = f[2:, 2:].T
    chol = np.linalg.cholesky(step @ f[:2, 2:])
    x, out = np.zeros(2), np.empty(n)
    for k in range(-300, n):
        x = step @ x + chol @ rng.standard_normal(2)
        if k >= 0:
            out[k] = x[0]
    return out + noise * out.std() * rng.standard_normal(n)
