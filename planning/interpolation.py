"""What a drive runs between the points of its table: on each segment the Hermite polynomial
fixed by the values at the segment's two ends (linear: positions; cubic: positions and
velocities; quintic: positions, velocities and accelerations), and how far that is from the
planned profile."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hoistcable.planning.profile import PiecewiseProfile

__all__ = ["DriveInterpolant", "InterpolationError", "hermite_interpolant", "interpolation_error"]

ORDERS = (1, 3, 5)


@dataclass(frozen=True)
class DriveInterpolant:
    """Piecewise polynomial position (counts) between ``time_s[i]`` and ``time_s[i + 1]``;
    ``coefficients[i]`` are ascending powers of t − time_s[i] (six, zero-padded)."""

    time_s: np.ndarray
    coefficients: np.ndarray

    def samples(self, per_segment: int = 16) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Times, positions (counts) and velocities (counts/s) at ``per_segment + 1`` equally
        spaced points of every segment, its ends included."""
        h = np.diff(self.time_s)
        u = np.linspace(0.0, 1.0, per_segment + 1)
        tau = h[:, None] * u[None, :]
        c = self.coefficients
        position = np.zeros_like(tau)
        velocity = np.zeros_like(tau)
        for k in range(c.shape[1] - 1, -1, -1):
            position = position * tau + c[:, k, None]
            if k:
                velocity = velocity * tau + k * c[:, k, None]
        return (self.time_s[:-1, None] + tau).ravel(), position.ravel(), velocity.ravel()


def hermite_interpolant(
    order: int | np.ndarray,
    time_s: np.ndarray,
    position: np.ndarray,
    velocity: np.ndarray | None = None,
    acceleration: np.ndarray | None = None,
) -> DriveInterpolant:
    """The piecewise Hermite polynomial of ``order`` (1, 3 or 5; one a segment or one for all)
    through the values at the points ``time_s``."""
    t = np.asarray(time_s, dtype=float)
    p = np.asarray(position, dtype=float)
    v = np.zeros_like(p) if velocity is None else np.asarray(velocity, dtype=float)
    a = np.zeros_like(p) if acceleration is None else np.asarray(acceleration, dtype=float)
    n = t.size - 1
    orders = np.broadcast_to(np.asarray(order), (n,))
    if not np.all(np.isin(orders, ORDERS)):
        raise ValueError(f"Hermite orders must be 1, 3 or 5, got {sorted(set(orders.tolist()))}")
    h = np.diff(t)
    d = np.diff(p)
    c = np.zeros((n, 6))
    c[:, 0] = p[:-1]
    lin = orders == 1
    c[lin, 1] = d[lin] / h[lin]
    cub = orders == 3
    hc, dc, v0, v1 = h[cub], d[cub], v[:-1][cub], v[1:][cub]
    c[cub, 1] = v0
    c[cub, 2] = (3 * dc / hc - 2 * v0 - v1) / hc
    c[cub, 3] = (-2 * dc / hc + v0 + v1) / hc**2
    qui = orders == 5
    hq, dq = h[qui], d[qui]
    v0, v1, a0, a1 = v[:-1][qui], v[1:][qui], a[:-1][qui], a[1:][qui]
    c[qui, 1] = v0
    c[qui, 2] = a0 / 2
    c[qui, 3] = (20 * dq - (8 * v1 + 12 * v0) * hq - (3 * a0 - a1) * hq**2) / (2 * hq**3)
    c[qui, 4] = (-30 * dq + (14 * v1 + 16 * v0) * hq + (3 * a0 - 2 * a1) * hq**2) / (2 * hq**4)
    c[qui, 5] = (12 * dq - 6 * (v1 + v0) * hq + (a1 - a0) * hq**2) / (2 * hq**5)
    return DriveInterpolant(t, c)


@dataclass(frozen=True)
class InterpolationError:
    """Largest distance between what the drive runs and the profile: position in counts (with
    the table's rounding), velocity in m/s of the car; where (time) the position error is."""

    position_counts: float
    velocity_m_s: float
    at_time_s: float


def interpolation_error(
    interpolant: DriveInterpolant,
    profile: PiecewiseProfile,
    counts_per_m: float,
    *,
    per_segment: int = 16,
    chunk: int = 20000,
) -> InterpolationError:
    """Compare the drive's interpolation with the profile at ``per_segment + 1`` points of
    every segment. The exact counts are p(t) x ``counts_per_m``, not rounded (1 for an
    interpolant in metres, whose error then is in metres)."""
    worst = InterpolationError(0.0, 0.0, profile.start_time_s)
    n = interpolant.time_s.size - 1
    for start in range(0, n, chunk):
        stop = min(start + chunk, n)
        part = DriveInterpolant(
            interpolant.time_s[start : stop + 1], interpolant.coefficients[start:stop]
        )
        t, p_counts, v_counts = part.samples(per_segment)
        dp = np.abs(p_counts - profile.position(t) * counts_per_m)
        dv = float(np.max(np.abs(v_counts / counts_per_m - profile.velocity(t))))
        k = int(np.argmax(dp))
        worst = InterpolationError(
            max(worst.position_counts, float(dp[k])),
            max(worst.velocity_m_s, dv),
            float(t[k]) if dp[k] > worst.position_counts else worst.at_time_s,
        )
    return worst
