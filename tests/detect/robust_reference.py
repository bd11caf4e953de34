#!/usr/bin/python3
"""Independent references for the residual detectors (tests/detect/test_robust_statistics.cpp).

Makes fixed data with numpy's seeded generator, then computes with numpy/scipy what the C++ code
must reproduce: the MEWMA (Lowry et al. 1992), MCUSUM (Crosier 1988) and sliding-window T²
recursions written directly from their papers' equations, the static and innovation whitening of
a residual from its pooled moments, the run-effect model (numpy's SVD of the standardized segment
means across runs) and its causal correction of a new run in batch form, the Gumbel maximum-likelihood fit (scipy.stats.gumbel_r.fit)
and quantile (gumbel_r.isf), the Clopper-Pearson bound (scipy.stats.beta.ppf) and numpy's
percentile. Output, one item a line, matrices row-major:
  matrix <name> <rows> <cols> <values...>
  scalar <name> <value>
"""
import numpy as np
from scipy import stats

FLOOR = 1e-8 ** 2


def emit_matrix(name, a):
    a = np.atleast_2d(np.asarray(a, dtype=float))
    print("matrix", name, a.shape[0], a.shape[1], " ".join(repr(float(v)) for v in a.ravel()))


def emit_scalar(name, v):
    print("scalar", name, repr(float(v)))


def mewma(z, lam):
    out, s = [], np.zeros(z.shape[1])
    for k, row in enumerate(z, start=1):
        s = lam * row + (1 - lam) * s
        var = lam / (2 - lam) * (1 - (1 - lam) ** (2 * k))
        out.append(s @ s / var)
    return np.array(out)


def mcusum(z, ref):
    out, s = [], np.zeros(z.shape[1])
    for row in z:
        c = np.linalg.norm(s + row)
        s = np.zeros_like(s) if c <= ref else (s + row) * (1 - ref / c)
        out.append(np.linalg.norm(s))
    return np.array(out)


def window_t2(z, n):
    out = []
    for k in range(len(z)):
        w = z[max(0, k - n + 1):k + 1]
        out.append(len(w) * np.mean(w, axis=0) @ np.mean(w, axis=0))
    return np.array(out)


def whitening(runs, segment):
    """Static and innovation whitening of every sample of runs[0] by the pooled moments."""
    n_runs, n, m = runs.shape
    z_static = np.zeros((n, m))
    z_innov = np.zeros((n, m))
    for j in range(0, n, segment):
        ks = range(j, min(j + segment, n))
        pooled = np.concatenate([runs[:, k, :] for k in ks])
        mu = pooled.mean(axis=0)
        cov = np.cov(pooled, rowvar=False, ddof=1) + FLOOR * np.eye(m)
        lower = np.linalg.cholesky(cov)
        pairs = [k for k in ks if k >= 1]
        x = np.concatenate([runs[:, k - 1, :] for k in pairs])
        y = np.concatenate([runs[:, k, :] for k in pairs])
        cxx = np.cov(x, rowvar=False, ddof=1) + FLOOR * np.eye(m)
        cyy = np.cov(y, rowvar=False, ddof=1)
        cyx = (y - y.mean(0)).T @ (x - x.mean(0)) / (len(x) - 1)
        a = np.linalg.solve(cxx, cyx.T).T
        c = y.mean(0) - a @ x.mean(0)
        q = cyy - a @ cyx.T + FLOOR * np.eye(m)
        lq = np.linalg.cholesky(0.5 * (q + q.T))
        for k in ks:
            e = runs[0, k, :]
            z_static[k] = np.linalg.solve(lower, e - mu)
            z_innov[k] = z_static[k] if k == 0 else np.linalg.solve(lq, e - c - a @ runs[0, k - 1, :])
    return z_static, z_innov


def run_effects(runs, new_run, segment, modes):
    """The run-effect model of runs (n_runs x n x m) and the causal correction of new_run."""
    n_runs, n, m = runs.shape
    segments = -(-n // segment)
    means = np.stack([np.stack([r[j * segment:(j + 1) * segment].mean(axis=0)
                                for j in range(segments)]) for r in runs])
    x = means.reshape(n_runs, segments * m)
    mu = x.mean(axis=0)
    scale = np.maximum(x.std(axis=0, ddof=1), 1e-8)
    y = (x - mu) / scale
    _, sv, vt = np.linalg.svd(y, full_matrices=False)
    v = vt[:modes].T
    lam = sv[:modes] ** 2 / (n_runs - 1)
    leftover = np.maximum(1.0 - (v ** 2) @ lam, 1e-6)
    corrected = np.zeros((n, m))
    for k in range(n):
        j = k // segment
        h = np.diag(1.0 / lam)
        b = np.zeros(modes)
        for i in range(j):  # segments complete before sample k
            phi = v[i * m:(i + 1) * m]
            yi = (new_run[i * segment:(i + 1) * segment].mean(axis=0) - mu[i * m:(i + 1) * m]) \
                / scale[i * m:(i + 1) * m]
            d = leftover[i * m:(i + 1) * m]
            h += phi.T @ np.diag(1.0 / d) @ phi
            b += phi.T @ (yi / d)
        c = np.linalg.solve(h, b)
        corrected[k] = new_run[k] - scale[j * m:(j + 1) * m] * (v[j * m:(j + 1) * m] @ c)
    return lam, leftover, v @ v.T, corrected


def main():
    rng = np.random.default_rng(20261215)
    z = rng.standard_normal((60, 3)) + np.linspace(0, 1.5, 60)[:, None] * np.array([1.0, 0.0, -0.5])
    emit_matrix("z", z)
    for lam in (0.1, 0.3):
        emit_matrix("mewma_%g" % lam, mewma(z, lam))
    for ref in (0.0, 0.5):
        emit_matrix("mcusum_%g" % ref, mcusum(z, ref))
    for n in (1, 7):
        emit_matrix("window_t2_%d" % n, window_t2(z, n))

    # Residual runs: an AR(1) with a time-varying scale, three channels, one of them noise-free.
    n_runs, n, m, segment = 40, 24, 3, 8
    runs = np.zeros((n_runs, n, m))
    for r in range(n_runs):
        prev = np.zeros(m)
        for k in range(n):
            prev = 0.8 * prev + rng.standard_normal(m) * np.array([1.0, 0.01 * (1 + k), 0.0])
            runs[r, k] = prev + np.array([0.5, 0.0, 0.0])
    emit_matrix("runs", runs.reshape(n_runs * n, m))
    emit_scalar("segment", segment)
    zs, zi = whitening(runs, segment)
    emit_matrix("z_static", zs)
    emit_matrix("z_innovation", zi)

    # Runs with two run effects (a random multiple of a ramp and of a sine, drawn per run) under
    # white noise; the last run is the one corrected, the others the model's.
    n_runs, n, m, segment = 31, 40, 2, 4
    t = np.arange(n) / n
    shapes = np.stack([np.stack([t, -0.5 * t], axis=1), np.stack([np.sin(6 * t), np.cos(3 * t)], axis=1)])
    effect_runs = np.zeros((n_runs, n, m))
    for r in range(n_runs):
        c = rng.standard_normal(2) * np.array([2.0, 1.0])
        effect_runs[r] = np.tensordot(c, shapes, axes=1) + 0.3 * rng.standard_normal((n, m))
    emit_matrix("effect_runs", effect_runs.reshape(n_runs * n, m))
    emit_scalar("effect_segment", segment)
    # The leading-eigenpair solver's subspace is 2 x modes + 1 (5, 7, 25) of the 30 runs'
    # dimensions, so it restarts; with 12 modes most of those it must converge are the noise's,
    # whose eigenvalues lie close together.
    for modes in (2, 3, 12):
        lam, leftover, projection, corrected = run_effects(effect_runs[:-1], effect_runs[-1],
                                                           segment, modes)
        emit_matrix("effect_variances_%d" % modes, lam)
        emit_matrix("effect_leftover_%d" % modes, leftover)
        emit_matrix("effect_projection_%d" % modes, projection)
        emit_matrix("effect_corrected_%d" % modes, corrected)

    # Runs of nearly lower rank than the modes asked for: five distinct runs, each six times,
    # moved by 1e-9, below the Gram matrix's rounding. Centred, they span 4 dimensions to that
    # rounding; a fit asked for more modes keeps those 4, as the SVD's 4 leading.
    distinct = effect_runs[:5]
    dup_runs = np.concatenate([distinct] * 6 + [effect_runs[-1:]])
    dup_runs[:-1] += 1e-9 * np.random.default_rng(7).standard_normal(dup_runs[:-1].shape)
    emit_matrix("dup_runs", dup_runs.reshape(dup_runs.shape[0] * n, m))
    lam, _, projection, _ = run_effects(dup_runs[:-1], dup_runs[-1], segment, 4)
    emit_matrix("dup_variances", lam)
    emit_matrix("dup_projection", projection)

    maxima = stats.gumbel_r.rvs(loc=30.0, scale=4.0, size=500, random_state=7)
    emit_matrix("maxima", maxima)
    loc, scale = stats.gumbel_r.fit(maxima)
    emit_scalar("gumbel_location", loc)
    emit_scalar("gumbel_scale", scale)
    emit_scalar("gumbel_threshold_1e-4", stats.gumbel_r.isf(1e-4, loc, scale))
    for events, trials in ((0, 3000), (3, 1000), (10, 10)):
        bound = 1.0 if events == trials else stats.beta.ppf(0.95, events + 1, trials - events)
        emit_scalar("clopper_%d_%d" % (events, trials), bound)
    delays = rng.exponential(3.0, size=37)
    emit_matrix("delays", delays)
    emit_scalar("delays_median", np.median(delays))
    emit_scalar("delays_p95", np.percentile(delays, 95))


if __name__ == "__main__":
    main()
