"""The tracker's zero-phase low-pass: a digital Butterworth filter run forward and back.

The numbers are SciPy's `signal.butter(N, Wn)` and `signal.filtfilt(b, a, x, axis=0)` (odd
padding of 3 * max(len(a), len(b)) samples, steady-state initial conditions) to the bit, step
for step (tests/unit/test_scipy_equal.py compares them): importing scipy.signal costs 1-3 s
of a command's start, the filter itself a few lines. Each pass runs in SciPy's own C loop
(`_linear_filter`, what `lfilter` calls), loaded from its extension file alone (1 ms, no
scipy.signal import), once it has given the numpy recurrence's numbers on a probe; where
SciPy has no such file, the numpy recurrence runs (the same numbers, 8 x slower: about 6 ms
of a trial's tracker, with the GIL held).
"""

from __future__ import annotations

import functools
import importlib.machinery
import importlib.util
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np

__all__ = ["butter", "filtfilt"]


def butter(order: int, wn: float) -> tuple[np.ndarray, np.ndarray]:
    """Numerator b and denominator a of the order-`order` digital low-pass with cut-off `wn`
    (a fraction of the Nyquist frequency, 0 < wn < 1): the analogue prototype's poles, the
    cut-off pre-warped, the bilinear transform."""
    if not 0.0 < wn < 1.0:
        raise ValueError(f"cut-off must be inside (0, 1) of the Nyquist frequency, got {wn!r}")
    wn_ = np.asarray(wn, dtype=np.float64)
    m = np.arange(-order + 1, order, 2, dtype=np.float64)
    poles = -np.exp(1j * np.pi * m / (2 * order))
    fs = 2.0
    warped = float(2 * fs * np.tan(np.pi * wn_ / fs))
    poles = warped * poles
    gain = 1.0 * warped**order
    fs2 = 2.0 * fs
    poles_z = (fs2 + poles) / (fs2 - poles)
    zeros_z = -np.ones(order)
    gain_z = gain * np.real(np.prod(fs2 - np.asarray([], dtype=np.float64)) / np.prod(fs2 - poles))
    b = np.multiply(np.atleast_1d(np.asarray(gain_z, dtype=np.float64)), _poly(zeros_z))
    return b, _poly(poles_z)


def _poly(roots: np.ndarray) -> np.ndarray:
    """Coefficients of the monic polynomial with these roots, highest power first; real when
    the complex roots come in conjugate pairs."""
    a = np.ones((1,), dtype=roots.dtype)
    one = np.ones_like(roots[0])
    for root in roots:
        a = np.convolve(a, np.stack((one, -root)), mode="full")
    if np.iscomplexobj(a):
        r = np.asarray(roots, dtype=np.complex128)
        if np.all(np.sort(np.imag(r)) == np.sort(np.imag(np.conj(r)))):
            a = np.asarray(np.real(a), copy=True)
    return a


def filtfilt(b: np.ndarray, a: np.ndarray, x: np.ndarray) -> np.ndarray:
    """`x` (time along axis 0) filtered forward, then backward: no phase lag. Both ends are
    padded by odd reflection of 3 * max(len(a), len(b)) samples, and each pass starts from
    the filter's steady state for its first sample."""
    x = np.asarray(x, dtype=np.float64)
    b, a = _normalised(b, a)
    edge = 3 * len(a)
    if x.shape[0] <= edge:
        raise ValueError(f"the track must be longer than the padding, {edge} samples")
    ext = np.concatenate(
        (2 * x[0:1] - x[edge:0:-1], x, 2 * x[-1:] - x[-2 : -(edge + 2) : -1]), axis=0
    )
    zi = _steady_state(b, a).reshape((-1,) + (1,) * (x.ndim - 1))
    y = _lfilter(b, a, ext, zi * ext[0:1])
    y = _lfilter(b, a, y[::-1], zi * y[-1:])[::-1]
    return y[edge:-edge]


def _normalised(b: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """b and a divided by a[0] and padded with zeros to one length (at least 2), as SciPy's
    `lfilter_zi` and `lfilter` each take them (dividing by 1 changes no number)."""
    b, a = np.atleast_1d(np.asarray(b, float)), np.atleast_1d(np.asarray(a, float))
    n = max(len(a), len(b))
    if n < 2:
        raise ValueError("a filter needs at least 2 coefficients in b or a")
    return (np.concatenate((b, np.zeros(n - len(b)))) / a[0],
            np.concatenate((a, np.zeros(n - len(a)))) / a[0])


def _steady_state(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """The (normalised) filter's delay state for a step input of 1, held since forever."""
    n = len(a)
    companion = np.zeros((n - 1, n - 1))
    companion[0, :] = -a[1:] / (1.0 * a[0:1])
    companion[np.arange(1, n - 1), np.arange(0, n - 2)] = 1
    return np.linalg.solve(np.eye(n - 1) - companion.T, b[1:] - a[1:] * b[0])


def _lfilter(b: np.ndarray, a: np.ndarray, x: np.ndarray, zi: np.ndarray) -> np.ndarray:
    """Direct form II transposed along axis 0 from delay state `zi` (b, a normalised), in
    SciPy's C loop when it loaded, else `_recurrence`."""
    loop = c_loop()
    if loop is None:
        return _recurrence(b, a, x, zi)
    return loop(b, a, x, 0, zi)[0]


@functools.cache
def c_loop() -> Callable | None:
    """SciPy's `_linear_filter(b, a, x, axis, zi) -> (y, zf)` from its extension file, or None
    when it is absent, does not load, or differs from `_recurrence` on a probe."""
    loop = getattr(sys.modules.get("scipy.signal._sigtools"), "_linear_filter", None)
    if loop is None:
        loop = _load_loop()
    if loop is None:
        return None
    rng = np.random.default_rng(0)
    b, a = _normalised(*butter(2, 0.2))
    x, zi = rng.normal(size=(64, 3)), rng.normal(size=(2, 3))
    try:
        same = np.array_equal(loop(b, a, x, 0, zi)[0], _recurrence(b, a, x, zi)) and \
            np.array_equal(loop(b, a, x[::-1], 0, zi)[0], _recurrence(b, a, x[::-1], zi))
    except (TypeError, ValueError):
        return None
    return loop if same else None


def _load_loop() -> Callable | None:
    name = "scipy.signal._sigtools"
    try:
        spec = importlib.util.find_spec("scipy")  # finds the package without importing it
    except (ImportError, ValueError):
        spec = None
    folders = spec.submodule_search_locations if spec is not None else None
    for folder in folders or []:
        for suffix in importlib.machinery.EXTENSION_SUFFIXES:
            path = Path(folder) / "signal" / f"_sigtools{suffix}"
            if not path.is_file():
                continue
            loader = importlib.machinery.ExtensionFileLoader(name, str(path))
            try:
                module = importlib.util.module_from_spec(
                    importlib.util.spec_from_file_location(name, path, loader=loader))
                loader.exec_module(module)
            except ImportError:
                return None
            finally:  # not left registered: a later `import scipy.signal` imports it as usual
                sys.modules.pop(name, None)
            return getattr(module, "_linear_filter", None)
    return None


def _recurrence(b: np.ndarray, a: np.ndarray, x: np.ndarray, zi: np.ndarray) -> np.ndarray:
    """Direct form II transposed along axis 0 from delay state `zi`, as SciPy's C loop runs
    it (b, a normalised): per sample y = z[0] + b[0] x, z[j - 1] = (z[j] + x b[j]) - y a[j],
    z[-1] = x b[-1] - y a[-1], each operation rounded in that order. The products of x are
    taken for all samples at once, and a sample's sums and differences each in one numpy
    call (the same numbers: three calls a sample)."""
    n, shape = len(a), x.shape
    # work[k, j] = x[k] b[j]; adding the delays makes row 0 the output y[k] and rows
    # 1 .. n - 2 the sums z[j] + x b[j]; row n - 1 stays x b[n - 1].
    work = x.reshape(shape[0], 1, -1) * b[:, None]
    a_col = a[1:, None]
    z = np.array(zi, dtype=np.float64).reshape(n - 1, -1)
    ya = np.empty_like(z)
    for row in work:
        head = row[:-1]
        np.add(z, head, out=head)
        np.multiply(a_col, row[0], out=ya)
        np.subtract(row[1:], ya, out=z)
    return work[:, 0].reshape(shape)
