#!/usr/bin/python3
"""Is a particle lattice under pressure stable against shear with the MPS pair force?

Under a uniform pressure p the gradient of eq. 4, grad p_i = d/n0 sum_j (p_i + p_j) r_ij W / r^2
(the -D^T p of the consistent operator; W the kernel of eq. 3, re / (0.85 r + 0.15 re) - 1), leaves each particle a repulsive pair force from every
neighbour, 2 p d/n0 W(r) / r along the pair. A shear of the arrangement is divergence-free to first
order (the pressure equation does not see it), so this pair force alone decides whether the shear
grows: a pair sheared across its axis is pushed further apart sideways (the force tilts with it),
while the diagonal pairs, shortened on one side and lengthened on the other, push back.

For a periodic lattice the script displaces the particles by a mode and measures the force that
results, projected on the mode: sigma^2 in units of p / (rho l0^2) (particles of volume l0^d and
mass rho l0^d, as in the solver). sigma^2 > 0: the mode grows at the rate sqrt(sigma^2 p / rho) / l0;
< 0: it oscillates. docs/theory.md ("The square lattice buckles under pressure") has the numbers
and what they explain.

`zone_scan` scans the whole Brillouin zone of a Bravais lattice (in 2D square or hexagonal, in 3D
simple cubic or face-centred cubic, each of the same volume per particle): for each wave vector q the pair forces' dynamical
matrix M(q) = sum_j A(R_j) (1 - cos q.R_j), A the linearised pair force, restricted to the
displacements whose first-order divergence (eq. 5's sum, proportional to e . sum_j sin(q.R_j) R_j
W / R^2) vanishes: the ones the pressure equation does not resist. Its largest eigenvalue is the
fastest growth sigma^2, same units.

    /usr/bin/python3 tools/lattice_shear_stability.py [--radii 2.1 2.4 3.1 4.0]
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lattice_stiffness import kernel  # noqa: E402  (eq. 3, as mps/kernel.hpp)


HEXAGONAL_SPACING = np.sqrt(2.0 / np.sqrt(3.0))  # the triangular lattice's spacing at unit area per particle


def lattice(kind, n):
    """n x n particles of unit area each, periodic: positions, box, and each particle's (column, row)."""
    i, j = np.divmod(np.arange(n * n), n)
    if kind == "square":
        x = np.stack([i, j], 1).astype(float)
        box = np.array([n, n], float)
    else:  # hexagonal (rows offset by half a spacing), scaled to the same area per particle
        s = HEXAGONAL_SPACING
        x = np.stack([i + 0.5 * (j % 2), j * np.sqrt(3.0) / 2.0], 1) * s
        box = np.array([n, n * np.sqrt(3.0) / 2.0]) * s
    return x, box, i, j


def pair_acceleration(x, box, re, n0, d=2):
    """-(1/rho) grad p of eq. 4 under p = 1, rho = 1, every particle fluid."""
    r = x[None, :, :] - x[:, None, :]
    r -= box * np.round(r / box)
    d2 = (r ** 2).sum(-1)
    np.fill_diagonal(d2, np.inf)
    dist = np.sqrt(d2)
    w = kernel(dist, re)
    return -(d / n0) * 2.0 * (r * (w / d2)[:, :, None]).sum(1)


def number_density(x, box, re):
    r = x - x[0]
    r -= box * np.round(r / box)
    dist = np.sqrt((r ** 2).sum(1))[1:]
    return kernel(dist, re).sum()


def modes(x, box, col, row):
    zero = np.zeros(len(x))
    return {
        "alternate columns sliding along y": np.stack([zero, (-1.0) ** col], 1),
        "alternate rows sliding along x": np.stack([(-1.0) ** row, zero], 1),
        "shear wave, y shift ~ sin(2 pi x / box)": np.stack([zero, np.sin(2 * np.pi * x[:, 0] / box[0])], 1),
    }


def growth(kind, re, n=12, eps=1e-6):
    """sigma^2 [p / (rho l0^2)] of each mode on the `kind` lattice with radius re [l0]."""
    x, box, col, row = lattice(kind, n)
    n0 = number_density(x, box, re)
    a0 = pair_acceleration(x, box, re, n0)
    out = {}
    for name, m in modes(x, box, col, row).items():
        da = (pair_acceleration(x + eps * m, box, re, n0) - a0) / eps
        out[name] = float((da * m).sum() / (m ** 2).sum())
    return out


def primitive_vectors(kind):
    """Rows: the primitive vectors of the Bravais lattice `kind` with one particle per unit volume
    (3D: "cubic", "fcc"; 2D: "square", "hexagonal")."""
    if kind == "cubic":
        return np.eye(3)
    if kind == "square":
        return np.eye(2)
    if kind == "hexagonal":  # triangular, scaled to unit area per particle (as `lattice`)
        return HEXAGONAL_SPACING * np.array([[1.0, 0.0], [0.5, np.sqrt(3.0) / 2.0]])
    a = 4.0 ** (1.0 / 3.0)  # fcc: the cube of side a holds four particles
    return 0.5 * a * np.array([[0.0, 1.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, 0.0]])


def zone_scan(kind, re, n=12):
    """Largest sigma^2 [p / (rho l0^2)] over divergence-free modes of the lattice `kind` (2D or
    3D), on an n^d grid of wave vectors over the primitive reciprocal cell; returns (sigma^2, q, mode)."""
    a = primitive_vectors(kind)
    d = a.shape[0]
    m = int(np.ceil(2.0 * re / np.linalg.norm(a, axis=1).min())) + 1
    k = np.stack(np.meshgrid(*[np.arange(-m, m + 1)] * d, indexing="ij"), -1).reshape(-1, d)
    r = k @ a
    dist = np.linalg.norm(r, axis=1)
    keep = (dist > 0.0) & (dist < re)
    r, dist = r[keep], dist[keep]
    w = kernel(dist, re)
    c = 2.0 * d / w.sum()  # the pair force's magnitude is c W / r (p = rho = 1)
    h = 1e-6
    f = c * w / dist
    f_prime = c * (kernel(dist + h, re) / (dist + h) - kernel(dist - h, re) / (dist - h)) / (2.0 * h)
    rr = r[:, :, None] * r[:, None, :] / dist[:, None, None] ** 2
    pair = f_prime[:, None, None] * rr + (f / dist)[:, None, None] * (np.eye(d) - rr)
    b = 2.0 * np.pi * np.linalg.inv(a).T
    best = (-np.inf, None, None)
    grid = np.arange(n) / n
    for kq in np.stack(np.meshgrid(*[grid] * d, indexing="ij"), -1).reshape(-1, d)[1:]:
        q = kq @ b
        phase = r @ q
        dyn = (pair * (1.0 - np.cos(phase))[:, None, None]).sum(0)
        div = (np.sin(phase)[:, None] * r * (w / dist ** 2)[:, None]).sum(0)
        if np.linalg.norm(div) > 1e-9:
            basis = np.linalg.svd(np.eye(d) - np.outer(div, div) / div.dot(div))[0][:, :d - 1]
            val, vec = np.linalg.eigh(basis.T @ dyn @ basis)
            vec = basis @ vec
        else:  # every direction is divergence-free (a zone-boundary point)
            val, vec = np.linalg.eigh(dyn)
        if val[-1] > best[0]:
            best = (float(val[-1]), q, vec[:, -1])
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--radii", type=float, nargs="+", default=[2.1, 2.4, 3.1, 4.0], help="re in spacings")
    args = ap.parse_args()
    for kind in ("square", "hexagonal"):
        for re in args.radii:
            g = growth(kind, re)
            print(f"{kind:9s} re = {re:.1f} l0: " + "; ".join(f"{k}: {v:+.3f}" for k, v in g.items()))
    for kind in ("square", "hexagonal", "cubic", "fcc"):
        for re in args.radii:
            s2, q, mode = zone_scan(kind, re)
            print(f"{len(q)}D {kind:9s} re = {re:.1f} l0: largest sigma^2 {s2:+.3f} at q l0 / pi = "
                  f"{np.round(q / np.pi, 3)}, mode {np.round(mode, 3)}")


if __name__ == "__main__":
    main()
