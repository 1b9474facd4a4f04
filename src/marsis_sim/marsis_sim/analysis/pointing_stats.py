"""The statistical interpretations of ECSS-E-ST-60-10C that turn an error index into a number.

A pointing requirement reads "RPE over 1 s below 2 arcsec, 99.7 % temporal, 95 % confidence":
the index's magnitude must stay below the bound with probability ``p`` in a stated sense, and
the claim must hold at confidence ``C`` given the finite samples it was measured from.

* **temporal**: for one run (one instance), the fraction of its time;
* **ensemble**: over the instances (a campaign's cases), the fraction of cases, at the worst
  time (the level is the largest over the times);
* **mixed**: over all times of all instances together.

The level reported is a distribution-free upper confidence bound of the ``p``-quantile: the
order statistic ``x_(r)`` with the smallest ``r`` such that the binomial probability of at
most ``r - 1`` of ``n`` independent samples below the true quantile is at least ``C``
(``P(q_p <= x_(r)) >= C``). Samples along one run are correlated, so ``n`` is then their
effective number (:func:`effective_samples`: the run's length over its integrated
autocorrelation time) and ``r`` maps to the same fraction of the whole sample. When even the
largest sample cannot be a bound at ``C`` (too few independent samples: ``p^n > 1 - C``), the
level is not evaluable (``None``), and a requirement on it fails. ``confidence=None`` gives
the plain empirical quantile (a deterministic signal's fraction of time).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

INTERPRETATIONS = ("temporal", "ensemble", "mixed")


@dataclass(frozen=True)
class Statistic:
    """An index's level at probability ``probability`` (and ``confidence``), or None."""
    level: float | None
    probability: float
    confidence: float | None
    interpretation: str
    samples: int                  # the values it was read from
    independent: float            # their effective number
    detail: str = ""

    @property
    def evaluable(self) -> bool:
        return self.level is not None


def check_probability(p: float, name: str = "probability") -> float:
    """``p`` in (0, 1), or one line naming it."""
    if not isinstance(p, (int, float)) or isinstance(p, bool) or not 0.0 < float(p) < 1.0:
        raise ValueError(f"{name} = {p!r}: allowed a fraction in (0, 1), e.g. 0.997")
    return float(p)


def effective_samples(x: np.ndarray) -> float:
    """The number of independent samples ``x`` (one run's values, in time order) is worth:
    ``n / tau`` with ``tau = 1 + 2 sum(rho_k)`` its integrated autocorrelation time, summed by
    Geyer's initial positive sequence (pairs of lags while their sum is positive). Between 1
    and ``n``."""
    x = np.asarray(x, dtype=float)
    n = x.size
    if n < 3:
        return float(n)
    d = x - x.mean()
    var = float(d @ d) / n
    if var <= 0.0:
        return float(n)              # a constant: every sample says the same, and exactly
    nfft = 1 << (2 * n - 1).bit_length()             # >= 2n - 1: the linear autocorrelation, a fast size
    f = np.fft.rfft(d, nfft)
    rho = np.fft.irfft(f * np.conj(f), nfft)[:n] / (var * n)
    m = n - n % 2
    pairs = rho[0:m:2] + rho[1:m:2]                   # lags (0, 1), (2, 3), ...
    stop = np.flatnonzero(pairs <= 0.0)
    tau = -1.0 + 2.0 * float(pairs[:stop[0] if stop.size else pairs.size].sum())
    return float(min(n, max(1.0, n / max(tau, 1e-12))))


def samples_needed(probability: float, confidence: float) -> int:
    """The fewest independent samples whose largest can bound the ``probability``-quantile at
    ``confidence``: ``p^n <= 1 - C`` (998 for 99.7 % at 95 %: 0.997^997 is 0.05002)."""
    return int(math.ceil(math.log(1.0 - confidence) / math.log(probability) - 1e-12))


def quantile_bound(x: np.ndarray, probability: float, confidence: float | None,
                   independent: float | None = None) -> tuple[float | None, str]:
    """The upper ``confidence`` bound of the ``probability``-quantile of ``x`` (module text),
    ``x``'s values worth ``independent`` samples (default: all of them); (None, why) when the
    samples cannot support it."""
    p = check_probability(probability)
    x = np.sort(np.asarray(x, dtype=float).ravel())
    n = x.size
    if n == 0:
        return None, "no samples"
    if not np.all(np.isfinite(x)):
        return None, "non-finite samples"
    if confidence is None:
        return float(np.quantile(x, p, method="inverted_cdf")), ""
    c = check_probability(confidence, "confidence")
    from scipy.stats import binom
    ne = int(math.floor(independent if independent is not None else n))
    ne = max(1, min(ne, n))
    r = int(binom.ppf(c, ne, p)) + 1                   # smallest r: P(Bin(ne, p) <= r - 1) >= C
    if r > ne or binom.cdf(r - 1, ne, p) < c:
        need = samples_needed(p, c)
        return None, (f"{ne} independent samples cannot bound the {100 * p:g} % level at {100 * c:g} % "
                      f"confidence (at least {need} needed)")
    i = min(n, int(math.ceil(r / ne * n))) - 1
    return float(x[i]), f"order statistic {r} of {ne} independent"


def temporal(x: np.ndarray, probability: float, confidence: float | None = 0.95) -> Statistic:
    """One run's values (time order; an index's magnitude, :func:`.pointing.magnitude`, as
    for every interpretation here): the level they stay below for ``probability`` of its
    time, at ``confidence``."""
    x = np.asarray(x, dtype=float).ravel()
    ne = effective_samples(x)
    level, why = quantile_bound(x, probability, confidence, ne)
    return Statistic(level, probability, confidence, "temporal", x.size, ne, why)


def ensemble(x: np.ndarray, probability: float, confidence: float | None = 0.95) -> Statistic:
    """Values ``(cases, times)``, every case sampled at the same times: at each time the level
    ``probability`` of the cases stay below (the cases independent), the worst over time."""
    x = np.asarray(x, dtype=float)
    if x.ndim != 2:
        raise ValueError("ensemble: values (cases, times)")
    levels = []
    for j in range(x.shape[1]):
        level, why = quantile_bound(x[:, j], probability, confidence)
        if level is None:
            return Statistic(None, probability, confidence, "ensemble", x.size, float(x.shape[0]), why)
        levels.append(level)
    if not levels:
        return Statistic(None, probability, confidence, "ensemble", 0, 0.0, "no samples")
    j = int(np.argmax(levels))
    return Statistic(levels[j], probability, confidence, "ensemble", x.size, float(x.shape[0]),
                     f"worst at sample {j}")


def mixed(runs: list[np.ndarray], probability: float, confidence: float | None = 0.95) -> Statistic:
    """Every run's values together (runs may differ in length): the level ``probability`` of all
    times of all runs stay below; independent samples the sum of each run's."""
    runs = [np.asarray(r, dtype=float).ravel() for r in runs]
    allx = np.concatenate(runs) if runs else np.zeros(0)
    ne = float(sum(effective_samples(r) for r in runs))
    level, why = quantile_bound(allx, probability, confidence, ne)
    return Statistic(level, probability, confidence, "mixed", allx.size, ne, why)


#: The fixed bins a run's index magnitudes are counted in [arcsec] for the campaign's mixed
#: interpretation: 40 a decade (a factor 1.059 a bin) from 1e-4 to 1e5 arcsec, below and above
#: which the first and the last bin count (each run's largest value is kept beside them).
HIST_EDGES_ARCSEC = 10.0 ** (np.arange(-160, 201) / 40.0)


def histogram(mag_arcsec: np.ndarray) -> dict:
    """A run's magnitudes as counts in :data:`HIST_EDGES_ARCSEC` (``{"first": i, "counts": [...]}``:
    the bins from the first non-empty one to the last; bin ``i`` holds the values in
    ``(edge[i - 1], edge[i]]``, the first bin everything below ``edge[0]``, the last everything above)."""
    x = np.asarray(mag_arcsec, dtype=float).ravel()
    x = x[np.isfinite(x)]
    if not x.size:
        return {"first": 0, "counts": []}
    i = np.clip(np.searchsorted(HIST_EDGES_ARCSEC, x, side="left"), 0, HIST_EDGES_ARCSEC.size - 1)
    c = np.bincount(i, minlength=HIST_EDGES_ARCSEC.size)
    nz = np.flatnonzero(c)
    return {"first": int(nz[0]), "counts": c[nz[0]:nz[-1] + 1].astype(int).tolist()}


def ensemble_of_maxima(maxima: np.ndarray, probability: float, confidence: float | None = 0.95) -> Statistic:
    """The ensemble interpretation over a campaign's cases from each case's largest value over
    its time: the ``probability``-quantile of the cases' maxima at ``confidence`` (the cases
    independent). At every instant a case's value is at most its maximum, so this bounds the
    standard's ensemble level (the worst instant's) from above; the two agree when the cases'
    worst instants coincide (a disturbance at one time)."""
    m = np.asarray(maxima, dtype=float).ravel()
    level, why = quantile_bound(m, probability, confidence)
    return Statistic(level, probability, confidence, "ensemble", m.size, float(m.size),
                     why + (", of each case's maximum over time (an upper bound of the worst instant's)"
                            if level is not None else ""))


def mixed_from_histograms(hists: list[dict], samples: list[int], independent: list[float], largest: list[float],
                          probability: float, confidence: float | None = 0.95) -> Statistic:
    """:func:`mixed` from the runs' :func:`histogram` counts: the same order statistic of all
    times of all runs (independent samples the sum of each run's), read as the upper edge of
    the bin that holds it (or the largest value, when lower): at most a factor 1.059 above the
    exact level, never below it."""
    n = int(sum(samples))
    ne = float(sum(independent))
    if n == 0 or not hists:
        return Statistic(None, probability, confidence, "mixed", 0, 0.0, "no samples")
    counts = np.zeros(HIST_EDGES_ARCSEC.size, dtype=np.int64)
    for h in hists:
        c = np.asarray(h["counts"], dtype=np.int64)
        counts[h["first"]:h["first"] + c.size] += c
    if int(counts.sum()) != n:
        return Statistic(None, probability, confidence, "mixed", n, ne, "the runs' histograms do not hold their samples")
    p = check_probability(probability)
    if confidence is None:
        rank = int(math.ceil(p * n))
        detail = "empirical"
    else:
        from scipy.stats import binom
        c = check_probability(confidence, "confidence")
        k = max(1, min(int(math.floor(ne)), n))
        r = int(binom.ppf(c, k, p)) + 1
        if r > k or binom.cdf(r - 1, k, p) < c:
            return Statistic(None, probability, confidence, "mixed", n, ne,
                             f"{k} independent samples cannot bound the {100 * p:g} % level at {100 * c:g} % "
                             f"confidence (at least {samples_needed(p, c)} needed)")
        rank = min(n, int(math.ceil(r / k * n)))
        detail = f"order statistic {r} of {k} independent, to its bin's upper edge"
    b = int(np.searchsorted(np.cumsum(counts), rank, side="left"))
    top = float(max(largest))
    edge = top if b == counts.size - 1 else float(HIST_EDGES_ARCSEC[b])
    return Statistic(min(edge, top), probability, confidence, "mixed", n, ne, detail)
