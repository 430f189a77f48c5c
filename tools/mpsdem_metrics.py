"""Error metrics for validation (unit-tested in tests/python/test_metrics.py), and the classical
rigid-slide equation of motion fitted to a simulated slide.

    from mpsdem_metrics import curve_errors, first_crossing, peak, surface_rms, fit_slide_model
    from mpsdem_metrics import richardson, fit_damped_cosine, best_time_shift
"""
import numpy as np


def curve_errors(t_sim, y_sim, t_ref, y_ref, window=None, instants=(), relative=True):
    """Simulated curve against reference points, the simulation interpolated at the reference
    times. window: (t0, t1) of the compared reference points (default: those inside the simulated
    span). relative: errors divided by |y_ref| point by point (else absolute).
    Returns dict: rms, max, t_max (where the largest error is), n (points compared) and
    at = {t: signed error} for each named instant."""
    t_sim, y_sim, t_ref, y_ref = map(np.asarray, (t_sim, y_sim, t_ref, y_ref))
    lo, hi = (t_sim.min(), t_sim.max()) if window is None else window
    m = (t_ref >= lo) & (t_ref <= hi) & (t_ref >= t_sim.min()) & (t_ref <= t_sim.max())
    if relative:
        m &= y_ref != 0
    if not m.any():
        raise ValueError("no reference point inside the compared window")
    y = np.interp(t_ref[m], t_sim, y_sim)
    err = y - y_ref[m]
    if relative:
        err = err / np.abs(y_ref[m])
    k = int(np.argmax(np.abs(err)))
    at = {}
    for t in instants:
        ys, yr = np.interp(t, t_sim, y_sim), np.interp(t, t_ref, y_ref)
        at[t] = (ys - yr) / abs(yr) if relative else ys - yr
    return {"rms": float(np.sqrt(np.mean(err ** 2))), "max": float(np.abs(err[k])), "t_max": float(t_ref[m][k]),
            "n": int(m.sum()), "at": at}


def best_time_shift(t_sim, y_sim, t_ref, y_ref, window, shifts):
    """The delay d (one of shifts) that, applied to the simulated curve (y_sim taken at t - d),
    gives the smallest largest relative error over the reference points in window; for an experiment
    whose time origin is uncertain (a gate that takes time to open). Only reference points whose
    shifted time lies in the simulated span count. Returns (d, curve_errors at d)."""
    t_sim = np.asarray(t_sim, float)
    best = None
    for d in shifts:
        lo, hi = max(window[0], t_sim.min() + d), min(window[1], t_sim.max() + d)
        e = curve_errors(t_sim + d, y_sim, t_ref, y_ref, window=(lo, hi))
        if best is None or e["max"] < best[1]["max"]:
            best = (float(d), e)
    return best


def first_crossing(t, y, level, interpolate=True):
    """First time y reaches level (linear interpolation between samples, or the first sample
    strictly above it with interpolate=False, as the C++ tests do); NaN if never."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    above = np.nonzero(y >= level if interpolate else y > level)[0]
    if len(above) == 0:
        return float("nan")
    k = above[0]
    if k == 0 or not interpolate:
        return float(t[k])
    return float(t[k - 1] + (level - y[k - 1]) * (t[k] - t[k - 1]) / (y[k] - y[k - 1]))


def peak(t, y, window=None):
    """(largest value, its time) of y, optionally inside window (t0, t1)."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    m = np.ones(len(t), bool) if window is None else (t >= window[0]) & (t <= window[1])
    k = int(np.argmax(np.where(m, y, -np.inf)))
    return float(y[k]), float(t[k])


def local_maxima(t, y, window):
    """[(time, value)] of the samples that are the highest within +-window of their time and at
    least a window from either end (of equal values, the first): the crests of an oscillation
    without the step-to-step wiggles of a sampled run. The C++ tests' testing::local_maxima."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    out = []
    for k in range(len(t)):
        if t[k] - t[0] < window or t[-1] - t[k] < window:
            continue
        near = np.abs(t - t[k]) <= window
        before, after = near & (np.arange(len(t)) < k), near & (np.arange(len(t)) > k)
        if np.all(y[k] > y[before]) and np.all(y[k] >= y[after]):
            out.append((float(t[k]), float(y[k])))
    return out


def mean_period(maxima):
    """Mean time between successive maxima of local_maxima; NaN with fewer than two."""
    if len(maxima) < 2:
        return float("nan")
    return (maxima[-1][0] - maxima[0][0]) / (len(maxima) - 1)


def fit_damped_cosine(t, y, period_guess):
    """Least-squares fit of y(t) = exp(-s t) (A cos(w t) + B sin(w t)) + c (Gauss-Newton on all five,
    A, B, c solved linearly for the first guess, steps halved where they do not lower the cost): the
    period and decay of an oscillation from every sample, not from its peaks, whose largest samples
    ride on the noise. The C++ tests' testing::fit_damped_cosine.
    Returns dict: period, kept (exp(-s period), the amplitude kept per period), amplitude (at t = 0),
    offset, rms_residual. Raises ValueError with fewer than six samples or a fitted period not within
    a factor 2 of period_guess."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    if len(t) < 6 or len(t) != len(y):
        raise ValueError("fit_damped_cosine: need at least six samples of t and y")

    def residual(q):
        a, b, c, w, s = q
        return y - np.exp(-s * t) * (a * np.cos(w * t) + b * np.sin(w * t)) - c

    w = 2 * np.pi / period_guess
    x = np.column_stack([np.cos(w * t), np.sin(w * t), np.ones_like(t)])
    abc = np.linalg.lstsq(x, y, rcond=None)[0]
    p = np.array([abc[0], abc[1], abc[2], w, 0.0])
    cost = float(np.sum(residual(p) ** 2))
    for _ in range(100):
        a, b, c, w, s = p
        e, co, si = np.exp(-s * t), np.cos(w * t), np.sin(w * t)
        jac = np.column_stack([e * co, e * si, np.ones_like(t), e * t * (b * co - a * si), -t * e * (a * co + b * si)])
        step = np.linalg.lstsq(jac, residual(p), rcond=None)[0]
        trial = float(np.sum(residual(p + step) ** 2))
        for _ in range(30):
            if trial <= cost:
                break
            step *= 0.5
            trial = float(np.sum(residual(p + step) ** 2))
        if trial > cost:
            break
        p, cost = p + step, trial
        if abs(step[3]) < 1e-12 * abs(p[3]) and abs(step[4]) < 1e-12 * abs(p[3]):
            break
    period = 2 * np.pi / abs(p[3])
    if not 0.5 * period_guess < period < 2.0 * period_guess:
        raise ValueError("fit_damped_cosine: the fitted period is not within a factor 2 of the guess")
    return {"period": float(period), "kept": float(np.exp(-p[4] * period)), "amplitude": float(np.hypot(p[0], p[1])),
            "offset": float(p[2]), "rms_residual": float(np.sqrt(cost / len(t)))}


def harmonic_heights(t, y, period, harmonics=3):
    """Least-squares fit of y(t) = c + sum_n (a_n cos(n w t) + b_n sin(n w t)), n = 1..harmonics,
    w = 2 pi / period, over the samples given (whole periods of them): the wave height of each
    harmonic, 2 sqrt(a_n^2 + b_n^2). Linear wave theory's height is the first harmonic's; the
    crest-to-trough range of the samples rides on their noise (each period's highest and lowest
    sample), the fit does not. Returns dict: heights (list, n = 1..harmonics), mean (c),
    rms_residual, fitted (the fit at t). Raises ValueError with fewer samples than 2 harmonics + 2."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    if len(t) < 2 * harmonics + 2 or len(t) != len(y):
        raise ValueError("harmonic_heights: need at least 2 harmonics + 2 samples of t and y")
    w = 2 * np.pi / period
    x = np.column_stack([np.ones_like(t)] + [f(n * w * t) for n in range(1, harmonics + 1) for f in (np.cos, np.sin)])
    c = np.linalg.lstsq(x, y, rcond=None)[0]
    heights = [float(2 * np.hypot(c[2 * n - 1], c[2 * n])) for n in range(1, harmonics + 1)]
    return {"heights": heights, "mean": float(c[0]), "rms_residual": float(np.sqrt(np.mean((y - x @ c) ** 2))),
            "fitted": x @ c}


def surface_rms(x_sim, eta_sim, x_ref, eta_ref):
    """RMS over x of the simulated free-surface elevation against a reference profile, both on
    their own x; compared where both exist (NaN gaps in the simulation are skipped)."""
    x_sim, eta_sim, x_ref, eta_ref = map(lambda a: np.asarray(a, float), (x_sim, eta_sim, x_ref, eta_ref))
    ok = np.isfinite(eta_sim)
    x_sim, eta_sim = x_sim[ok], eta_sim[ok]
    m = (x_ref >= x_sim.min()) & (x_ref <= x_sim.max())
    d = np.interp(x_ref[m], x_sim, eta_sim) - eta_ref[m]
    return float(np.sqrt(np.mean(d ** 2)))


def richardson(coarse, medium, fine, ratio=2.0, safety=1.25):
    """Observed order of convergence and Richardson extrapolation from three solutions on
    spacings h, h/ratio, h/ratio^2 (scalars, or arrays sampled at the same points; arrays are
    compared in the RMS norm). With e1 = |medium - coarse| and e2 = |fine - medium|:
        p = log(e1 / e2) / log(ratio),   extrapolated = fine + (fine - medium) / (ratio^p - 1),
        gci = safety |fine - medium| / (ratio^p - 1)   (Roache's grid convergence index of the fine
                                                       solution, in the units of the solution).
    A scalar sequence that is not monotone, or differences that do not shrink (e2 >= e1), has no
    asymptotic order: p is NaN there and so are extrapolated and gci.
    Returns dict: order, extrapolated, gci, e_coarse_medium, e_medium_fine."""
    c, m, f = (np.asarray(v, float) for v in (coarse, medium, fine))
    scalar = c.ndim == 0
    norm = (lambda v: float(abs(v))) if scalar else (lambda v: float(np.sqrt(np.mean(v ** 2))))
    e1, e2 = norm(m - c), norm(f - m)
    nan = float("nan")
    monotone = (m - c) * (f - m) > 0 if scalar else True
    if not monotone or e2 == 0.0 or e2 >= e1:
        ext = nan if scalar else np.full_like(f, nan)
        return {"order": nan, "extrapolated": ext, "gci": nan, "e_coarse_medium": e1, "e_medium_fine": e2}
    p = float(np.log(e1 / e2) / np.log(ratio))
    k = ratio ** p - 1.0
    ext = f + (f - m) / k
    return {"order": p, "extrapolated": float(ext) if scalar else ext, "gci": safety * e2 / k,
            "e_coarse_medium": e1, "e_medium_fine": e2}


def slide_model(t, cm, cd, rho_s, rho_w, theta, mu, volume, frontal, length_max=np.inf):
    """Distance along the slope s(t) of the classical rigid-slide equation (Watts 1998; Grilli &
    Watts 2005), per metre of width in 2D:
        (rho_s + cm rho_w) V s'' = (rho_s - rho_w) V g (sin theta - mu cos theta) - 1/2 rho_w cd A s'^2
    from rest, with A the frontal extent; the slide stops at length_max (the toe)."""
    g = 9.81
    t = np.asarray(t, float)
    m = (rho_s + cm * rho_w) * volume
    f = (rho_s - rho_w) * volume * g * (np.sin(theta) - mu * np.cos(theta))
    c = 0.5 * rho_w * cd * frontal
    s, v, out = 0.0, 0.0, np.zeros_like(t)
    dt = 1e-4
    clock = 0.0
    for k, tk in enumerate(t):
        while clock < tk - 1e-12:
            h = min(dt, tk - clock)
            a = (f - c * v * abs(v)) / m
            v = max(0.0, v + h * a)  # semi-implicit Euler: v first, then s
            s = min(length_max, s + h * v)
            clock += h
        out[k] = s
    return out


def fit_slide_model(t, s, rho_s, rho_w, theta, mu, volume, frontal, length_max=np.inf,
                    cm_range=(0.0, 3.0), cd_range=(0.0, 4.0)):
    """Least-squares (cm, cd) of slide_model against a simulated s(t), on a grid refined twice.
    Returns (cm, cd, rms misfit [m])."""
    t, s = np.asarray(t, float), np.asarray(s, float)
    best = None
    (c0, c1), (d0, d1) = cm_range, cd_range
    for _ in range(3):
        for cm in np.linspace(c0, c1, 13):
            for cd in np.linspace(d0, d1, 13):
                r = np.sqrt(np.mean((slide_model(t, cm, cd, rho_s, rho_w, theta, mu, volume, frontal, length_max) - s) ** 2))
                if best is None or r < best[2]:
                    best = (cm, cd, r)
        wc, wd = (c1 - c0) / 6, (d1 - d0) / 6
        c0, c1 = max(0.0, best[0] - wc), best[0] + wc
        d0, d1 = max(0.0, best[1] - wd), best[1] + wd
    return float(best[0]), float(best[1]), float(best[2])
