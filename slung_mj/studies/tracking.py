"""Following modes along a sweep, and saying how each one moves.

**Tracking.** Each mode of one sweep point is joined to a mode of the next by an optimal assignment
(``scipy.optimize.linear_sum_assignment``) on ``1 - MAC``, the modal assurance criterion
``MAC = |a^H b|^2 / ((a^H a)(b^H b))`` between the right eigenvectors, plus the relative change of the
eigenvalue; so a name stays on one physical mode along the locus even where two modes pass close in
frequency.  A branch is named by the name its modes carry most often where they oscillate; a branch that
is a real root wherever it exists is never called a pendulum.

**Movement.** For each branch present at both ends of the sweep: the change of its real part, damping ratio
and frequency, each with its sign, and the sentence :func:`describe_move` allows (a pole "moves" only when
its real part changes by more than ``MOVE_THRESHOLD`` or changes sign).
"""
from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment

#: a pole "moves" only when its real part changes by more than this [1/s], or changes sign
MOVE_THRESHOLD = 0.01
#: modes left out of the tracking: the neutral heading and position roots
SKIP = ("heading", "position")


def describe_move(re0: float, re1: float, threshold: float = MOVE_THRESHOLD) -> str:
    """The movement of a pole's real part from ``re0`` to ``re1`` [1/s], stated only as far as it is true.

    ``crosses into / out of the right half-plane`` when the sign changes; when |dRe| > ``threshold``, ``moves
    towards / away from the right half-plane`` for a stable pole and ``moves further into the right half-plane``
    / ``moves left and stays unstable`` for an unstable one (a pole in the right half-plane that moves left is
    not moving "away from" it); otherwise ``stays`` (stable or unstable) with the bound.
    """
    d = re1 - re0
    nums = f"Re {re0:+.4f} -> {re1:+.4f} 1/s"
    if re0 < 0 <= re1:
        return f"crosses into the right half-plane (unstable): {nums}"
    if re1 < 0 <= re0:
        return f"crosses out of the right half-plane (stable): {nums}"
    if abs(d) <= threshold:
        side = "unstable, in the right half-plane" if re0 >= 0 else "stable"
        return f"stays {side}: {nums} (|dRe| = {abs(d):.4f} <= {threshold:g} 1/s)"
    if re0 >= 0:  # unstable at both ends: it moves, but never leaves the right half-plane
        if d > 0:
            return f"moves further into the right half-plane (stays unstable): {nums}"
        return f"moves left and stays unstable, in the right half-plane: {nums}"
    return f"moves {'towards' if d > 0 else 'away from'} the right half-plane (stays stable): {nums}"


def moves_right(re0: float, re1: float, threshold: float = MOVE_THRESHOLD) -> bool:
    """True when the pole crosses into the right half-plane or its real part grows by more than ``threshold``."""
    return (re0 < 0 <= re1) or (re1 - re0 > threshold)


def mac(a: np.ndarray, b: np.ndarray) -> float:
    """The modal assurance criterion of two (complex) mode shapes, in [0, 1]."""
    num = abs(np.vdot(a, b)) ** 2
    den = float(np.real(np.vdot(a, a)) * np.real(np.vdot(b, b)))
    return float(num / den) if den > 0 else 0.0


@dataclass
class Branch:
    """One mode followed along a sweep: its name and, per sweep point, the mode (None where it is absent)."""

    name: str
    modes: list = field(default_factory=list)

    @property
    def complete(self) -> bool:
        return all(m is not None for m in self.modes)


def _oscillatory(m) -> bool:
    return abs(m.eigenvalue.imag) > 1e-6


#: the cost of a pairing that cannot be compared (eigenvectors missing or of different lengths); a pairing
#: costing this much or more is no join
_NO_MATCH = 10.0
_MAX_JOIN_COST = 5.0


def _join_cost(prev, m) -> float:
    """The cost of continuing a branch from mode ``prev`` with mode ``m`` of the next sweep point: ``1 - MAC``
    of their eigenvectors plus half the change of the eigenvalue relative to ``|lambda_prev|`` (at least
    0.05 1/s, so that near-zero roots are not made all distinct); :data:`_NO_MATCH` for shapes that cannot
    be compared."""
    if prev.vector is None or m.vector is None or len(prev.vector) != len(m.vector):
        return _NO_MATCH
    dl = abs(m.eigenvalue - prev.eigenvalue) / max(abs(prev.eigenvalue), 0.05)
    return (1.0 - mac(prev.vector, m.vector)) + 0.5 * dl


def _extend_branches(branches: list[list], cand: list, k: int, n: int) -> None:
    """Join the modes ``cand`` of sweep point ``k`` (of ``n``) to the branches alive at point ``k - 1`` by an
    optimal assignment on :func:`_join_cost`; a mode joined to none starts a branch of its own (a pair
    splitting into two real roots)."""
    live = [b for b in branches if b[k - 1] is not None]
    cost = np.ones((len(live), len(cand))) * _NO_MATCH
    for i, b in enumerate(live):
        for j, m in enumerate(cand):
            cost[i, j] = _join_cost(b[k - 1], m)
    rows, cols = linear_sum_assignment(cost)
    taken = set()
    for i, j in zip(rows, cols, strict=True):
        if cost[i, j] < _MAX_JOIN_COST:
            live[i][k] = cand[j]
            taken.add(j)
    for j, m in enumerate(cand):
        if j not in taken:  # a mode that appears (a pair splitting into two real roots)
            branches.append([None] * k + [m] + [None] * (n - k - 1))


def _branch_name(modes: list) -> str:
    """The name a branch's modes carry most often where they oscillate (all of them if none does); a branch
    that is a real root wherever it exists is a ``pendulum (real root)``, never a pendulum."""
    present = [m for m in modes if m is not None]
    osc = [m.name for m in present if _oscillatory(m)]
    names = osc or [m.name for m in present]
    name = Counter(names).most_common(1)[0][0]
    if not osc and "pendulum" in name:
        name = name.replace("pendulum", "pendulum (real root)")
    return name


def _number_repeated_names(branches: list[Branch]) -> None:
    """One name, one branch: a second branch with a name already taken is numbered, ``name (2)``, the
    complete and longest branches keeping the plain name."""
    seen = Counter()
    for br in sorted(branches, key=lambda b: (not b.complete, -sum(m is not None for m in b.modes))):
        seen[br.name] += 1
        if seen[br.name] > 1:
            br.name = f"{br.name} ({seen[br.name]})"


def track(points: list[list]) -> list[Branch]:
    """The branches of a sweep: ``points`` per sweep value the list of :class:`~slung_mj.analysis.modes.Mode`
    (with eigenvectors), in sweep order."""
    n = len(points)
    if n == 0:
        return []
    branches = [[m] + [None] * (n - 1) for m in points[0] if m.name not in SKIP]
    for k in range(1, n):
        _extend_branches(branches, [m for m in points[k] if m.name not in SKIP], k, n)
    out = [Branch(_branch_name(b), b) for b in branches]
    _number_repeated_names(out)
    return out


def movement(branches: list[Branch], threshold: float = MOVE_THRESHOLD) -> list[dict]:
    """Per complete branch: name, Re, damping ratio and frequency at both ends, their changes, whether the pole
    moves right, and the sentence that describes it; ordered by the real part at the end, largest first."""
    rows = []
    for b in branches:
        if not b.complete:
            continue
        a, z = b.modes[0], b.modes[-1]
        re0, re1 = a.eigenvalue.real, z.eigenvalue.real
        rows.append({"mode": b.name, "re": [re0, re1], "d_re": re1 - re0, "damping": [a.damping, z.damping],
                     "d_damping": z.damping - a.damping, "frequency": [a.frequency, z.frequency],
                     "d_frequency": z.frequency - a.frequency, "oscillatory": [_oscillatory(a), _oscillatory(z)],
                     "moves_right": moves_right(re0, re1, threshold), "movement": describe_move(re0, re1, threshold)})
    return sorted(rows, key=lambda r: -r["re"][1])


def table_text(rows: list[dict]) -> str:
    """The movement rows as a fixed-width table."""
    out = [f"  {'mode':30s} {'Re start':>9s} {'Re end':>9s} {'dRe':>8s} {'zeta':>13s} {'dzeta':>7s} "
           f"{'omega':>13s} {'domega':>7s}  moves right"]
    for r in rows:
        z0, z1 = r["damping"]
        w0, w1 = r["frequency"]
        out.append(f"  {r['mode'][:30]:30s} {r['re'][0]:+9.4f} {r['re'][1]:+9.4f} {r['d_re']:+8.4f} "
                   f"{z0:+6.3f}>{z1:+6.3f} {r['d_damping']:+7.3f} {w0:6.3f}>{w1:6.3f} {r['d_frequency']:+7.3f}  "
                   f"{'yes' if r['moves_right'] else 'no'}")
    return "\n".join(out)


__all__ = ["describe_move", "moves_right", "mac", "track", "movement", "table_text", "MOVE_THRESHOLD", "Branch"]
