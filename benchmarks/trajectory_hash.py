"""Six-run hash: a sha256 of the numeric columns of six dynamic trajectories, to check a refactoring keeps
every number.

Three (E, B, k) points, each with the film and the sharp contact model, at 41 nodes and no profiles; prints
one line per run (its inputs, status, rows, hash) and a hash of the six. Run it before and after a change,
interpreted and with ``ELASTOCAP_CODEGEN=1`` (or ``all``): the lines must be identical.

    python benchmarks/trajectory_hash.py
    ELASTOCAP_CODEGEN=1 python benchmarks/trajectory_hash.py
"""

from __future__ import annotations

import hashlib

import numpy as np

import elastocap

POINTS = ((6.8, 1.8, 0.0106), (11.4, 2.0, 0.0126), (43.9, 2.8, 0.0023))
CONTACTS = ("film", "sharp")


def trajectory_hash(trajectory) -> str:
    """The sha256 of a trajectory's numeric columns, row-major as float64."""
    numeric = trajectory.select_dtypes(include=[np.number])
    data = np.ascontiguousarray(numeric.to_numpy(dtype=float))
    return hashlib.sha256(",".join(numeric.columns).encode() + data.tobytes()).hexdigest()


def main() -> None:
    every = hashlib.sha256()
    for E, B, k in POINTS:
        for contact in CONTACTS:
            result = elastocap.simulate(E, B, k=k, contact=contact, n_nodes=41, profile_times=[])
            digest = trajectory_hash(result.trajectory)
            every.update(digest.encode())
            print(f"E={E:<5} B={B:<4} k={k:<7} {contact:<6} {result.status!s:<14} rows={len(result.trajectory):<5} "
                  f"{digest}", flush=True)
    print(f"all six: {every.hexdigest()}")


if __name__ == "__main__":
    main()
