#!/usr/bin/python3
"""rotor_peer.py: the peer of `hddyn bench rotor`: a straightforward numpy/scipy solution of the
same quadratic eigenproblem, written independently of hddyn's C code.

At each speed Omega: K = K0 + Kb(Omega), D = Omega G + Cb(Omega) on the free DOFs (the bearings'
2x2 blocks on their node's x, y), the first-order form A = [0 I; -M^-1 K, -M^-1 D] and a dense
scipy.linalg.eig of it with its eigenvectors (a Campbell diagram needs them for the whirl
direction); the modes are the roots hddyn's rule accepts (docs/theory.md 11.4: Im s >
sqrt(1 - 0.999^2) |s| and Im s > 1e-7 (sqrt(|K| / |M|) + |D| / |M|), infinity norms), the lowest
`modes` of them by Im s, and each mode's whirl: forward (+1) or backward (-1) when every node with at least 1e-3
of the largest orbit turns that way (|U + iV| against |U - iV|), else mixed (0). Inputs written by the benchmark: SPEC.json (sizes, speeds,
bearing nodes, fixed DOFs) and MATS.bin (float64: M, G, K0 full, column-major, then the bearing
coefficients kxx kxy kyx kyy cxx cxy cyx cyy per speed and bearing). Output: S_OUT.bin
(float64, per speed and mode: Re s, Im s, whirl; NaN where fewer modes) and RESULT.json with the CPU
seconds of the loop over speeds.

usage: rotor_peer.py SPEC.json MATS.bin S_OUT.bin RESULT.json
"""
import json
import sys
import time

import numpy as np
import scipy.linalg


def main():
    spec = json.load(open(sys.argv[1]))
    nf, ns, nb, nm = spec["ndof"], len(spec["speeds"]), len(spec["bearing_nodes"]), spec["modes"]
    raw = np.fromfile(sys.argv[2], dtype=np.float64)
    M, G, K0 = (raw[i * nf * nf:(i + 1) * nf * nf].reshape((nf, nf), order="F") for i in range(3))
    coef = raw[3 * nf * nf:].reshape((ns, nb, 8))
    free = np.array([i for i in range(nf) if not spec["fixed"][i]])
    red = -np.ones(nf, dtype=int)
    red[free] = np.arange(len(free))
    M, G, K0 = (X[np.ix_(free, free)] for X in (M, G, K0))
    n = len(free)
    out = np.full((ns, nm, 3), np.nan)
    t0 = time.process_time()
    Minv = np.linalg.inv(M)
    Mnorm = np.abs(M).sum(axis=1).max()
    for k, w in enumerate(spec["speeds"]):
        K = K0.copy()
        D = w * G
        for b, node in enumerate(spec["bearing_nodes"]):
            r = red[4 * node:4 * node + 2]
            kb = coef[k, b, :4].reshape(2, 2)
            cb = coef[k, b, 4:].reshape(2, 2)
            for i in range(2):
                for j in range(2):
                    if r[i] >= 0 and r[j] >= 0:
                        K[r[i], r[j]] += kb[i, j]
                        D[r[i], r[j]] += cb[i, j]
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:, :n] = -Minv @ K
        A[n:, n:] = -Minv @ D
        s, Z = scipy.linalg.eig(A)
        floor = np.sqrt(np.abs(K).sum(axis=1).max() / Mnorm) + np.abs(D).sum(axis=1).max() / Mnorm
        keep = (s.imag > np.sqrt(1 - 0.999**2) * np.abs(s)) & (s.imag > 1e-7 * floor)
        s, Z = s[keep], Z[:, keep]
        order = np.argsort(s.imag)[:nm]
        s, Z = s[order], Z[:n, order]
        x = np.zeros((nf, len(s)), dtype=complex)
        x[free, :] = Z
        U, V = x[0::4, :], x[1::4, :]
        af, ab = np.abs(U + 1j * V), np.abs(U - 1j * V)
        big = np.hypot(np.abs(U), np.abs(V))
        for j in range(len(s)):
            sig = big[:, j] > 1e-3 * big[:, j].max()
            tol = 1e-9 * (af[sig, j] + ab[sig, j])
            fw = np.any(af[sig, j] - ab[sig, j] > tol)
            bw = np.any(ab[sig, j] - af[sig, j] > tol)
            out[k, j, 2] = 1 if fw and not bw else (-1 if bw and not fw else 0)
        out[k, :len(s), 0] = s.real
        out[k, :len(s), 1] = s.imag
    cpu = time.process_time() - t0
    out.tofile(sys.argv[3])
    json.dump({"cpu_s": cpu, "free_dofs": n}, open(sys.argv[4], "w"))


if __name__ == "__main__":
    main()
