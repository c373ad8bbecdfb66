#!/usr/bin/env python3.11
"""Independent reference computation of the Chapter-3 design quantities
(dissertation "Robust adaptive sampled-data control design for MIMO systems").

Examples: F-16 lateral (3.4.1), F-16 flight-path angle (3.4.2), stiff UAV
(4.4.1, eqs (4.144), (4.146), (4.147)).

All transfer matrices are built as state-space realizations by
series/parallel/feedback interconnection (never polynomial coefficients),
reduced with minreal, and every one is verified against direct complex
evaluation of the defining formulas (numpy inverses at s = j*w).

Writes crates/design/tests/fixtures/ch3_reference.json.
Run:  python3.11 scripts/ch3_reference.py
"""
import json
import math
import os
import sys
import time

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")   # small matrices: threading only slows expm down

import numpy as np
import scipy.linalg as sla
from scipy.optimize import brentq
import control as ct

np.set_printoptions(precision=6, linewidth=160)
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT_JSON = os.path.join(ROOT, "crates", "design", "tests", "fixtures", "ch3_reference.json")

VERIFY_OMEGAS = [0.0, 0.013, 0.1, 0.7, 1.0, 3.3, 10.0, 47.0, 300.0, 2.0e3, 1.7e4, 1.5e5]
VERIFY_TOL = 1e-9
VERIFY_LOG = []


# ----------------------------------------------------------------------------
# small state-space toolkit on top of python-control
# ----------------------------------------------------------------------------
def SS(A, B, C, D):
    A = np.atleast_2d(np.asarray(A, float))
    B = np.asarray(B, float)
    C = np.asarray(C, float)
    D = np.atleast_2d(np.asarray(D, float))
    n = A.shape[0] if A.size else 0
    if B.ndim == 1:
        B = B.reshape(n, -1)
    if C.ndim == 1:
        C = C.reshape(-1, n)
    return ct.ss(A, B, C, D)


def gain(K):
    K = np.atleast_2d(np.asarray(K, float))
    return ct.ss(np.zeros((0, 0)), np.zeros((0, K.shape[1])), np.zeros((K.shape[0], 0)), K)


def mats(sys):
    return (np.asarray(sys.A, float), np.asarray(sys.B, float),
            np.asarray(sys.C, float), np.asarray(sys.D, float))


def evalss(sys, s):
    A, B, C, D = mats(sys)
    n = A.shape[0]
    if n == 0:
        return D.astype(complex)
    return C @ np.linalg.solve(s * np.eye(n) - A, B) + D


def s_times(sys, tol=1e-13):
    """s*G(s) for strictly proper G = (a,b,c,0):  c a (sI-a)^-1 b + c b."""
    a, b, c, d = mats(sys)
    scale = max(1.0, np.abs(c).max() * np.abs(b).max()) if a.size else 1.0
    if np.abs(d).max(initial=0.0) > tol * scale:
        raise ValueError("s_times: system not strictly proper, |D| = %g" % np.abs(d).max())
    return SS(a, b, c @ a, c @ b)


def mred(sys, tol=None):
    """Minimal realization (python-control/slycot minreal) then diagonal balancing."""
    A, B, C, D = mats(sys)
    if A.shape[0] == 0:
        return sys
    r = ct.minreal(sys, tol=tol, verbose=False) if tol is not None else ct.minreal(sys, verbose=False)
    return r


def balreal_sqrt(sys, hsv_rtol=1e-12):
    """Square-root balanced minimal realization of a stable system.
    States with Hankel singular value < hsv_rtol * max(HSV) are removed (minimality)."""
    A, B, C, D = mats(sys)
    Wc = sla.solve_continuous_lyapunov(A, -B @ B.T)
    Wo = sla.solve_continuous_lyapunov(A.T, -C.T @ C)
    Wc = (Wc + Wc.T) / 2
    Wo = (Wo + Wo.T) / 2
    # robust factors via eigen-decomposition (Gramians may be semidefinite)
    def psd_factor(W):
        w, V = np.linalg.eigh(W)
        w = np.clip(w, 0, None)
        return V * np.sqrt(w)
    Lc = psd_factor(Wc)
    Lo = psd_factor(Wo)
    U, sv, Vt = np.linalg.svd(Lo.T @ Lc)
    r = int(np.sum(sv > hsv_rtol * sv[0]))
    S = np.diag(sv[:r] ** -0.5)
    T = Lc @ Vt[:r].T @ S          # n x r
    Ti = S @ U[:, :r].T @ Lo.T     # r x n
    Ab, Bb, Cb = Ti @ A @ T, Ti @ B, C @ T
    return SS(Ab, Bb, Cb, D), sv


def verify(name, sys, direct_fn, omegas=None, tol=None):
    """Compare realization with direct complex evaluation; raise if > tol relative."""
    omegas = VERIFY_OMEGAS if omegas is None else omegas
    tol = VERIFY_TOL if tol is None else tol
    # error normalised by the largest |ref| over the frequency set (transfer matrices
    # such as G vanish at s = 0, where a pointwise relative error is meaningless)
    pairs = []
    for w in omegas:
        s = 1j * w
        try:
            ref = direct_fn(s)
        except np.linalg.LinAlgError:
            continue
        pairs.append((w, ref, evalss(sys, s)))
    scale = max(np.linalg.norm(r) for _, r, _ in pairs)
    worst = 0.0
    for w, ref, got in pairs:
        err = np.linalg.norm(got - ref) / scale
        if os.environ.get("VERBOSE_VERIFY"):
            print("   verify %s w=%g err=%.2e pointwise=%.2e" % (name, w, err, err * scale / max(np.linalg.norm(ref), 1e-300)))
        worst = max(worst, err)
    VERIFY_LOG.append((name, worst))
    if not (worst < tol):
        raise AssertionError("verification of %s failed: rel err %.3e" % (name, worst))
    return worst


def is_stable(sys):
    A = mats(sys)[0]
    return A.shape[0] == 0 or np.max(np.linalg.eigvals(A).real) < 0


# ----------------------------------------------------------------------------
# L1 norm (max over rows of sum_j int |h_ij| + sum_j |d_ij|)
# ----------------------------------------------------------------------------
def vanloan(A, h):
    """(e^{A h}, int_0^h e^{A s} ds) via expm of the augmented matrix (no cancellation)."""
    n = A.shape[0]
    Maug = np.zeros((2 * n, 2 * n))
    Maug[:n, :n] = A
    Maug[:n, n:] = np.eye(n)
    E = sla.expm(Maug * h)
    return E[:n, :n], E[:n, n:]


def l1_norm(sys, per_octave=256, frac=0.04, decay=46.0, return_rows=False, info=None):
    """Accurate L1 norm of a stable continuous-time system.

    Grid: geometric octaves [t, 2t] each split in >= per_octave uniform steps, additionally
    dt <= frac / max|lambda| over the modes still alive (Re(lambda) t > -decay).
    On every grid interval the exact integral int h dt is obtained from the augmented
    expm (Van Loan); intervals where an entry changes sign are split at the zero
    (brentq on the closed form c e^{A tau} x_k), so sum |pieces| = int |h| exactly
    up to roundoff and up to lobes that start and end inside one interval.
    Horizon: decay/|Re lambda_slowest| (e^{-46} ~ 1e-20), tail estimated by |C A^-1 x(T)|.
    """
    A, B, C, D = mats(sys)
    p, m = D.shape
    n = A.shape[0]
    if n:
        # diagonal similarity balancing (does not change h(t)); keeps |A| small for Taylor
        _, (sc_, perm_) = sla.matrix_balance(A, permute=False, separate=True)
        A = (1.0 / sc_)[:, None] * A * sc_[None, :]
        B = (1.0 / sc_)[:, None] * B
        C = C * sc_[None, :]
    drows = np.abs(D).sum(axis=1)
    if n == 0:
        return (drows.max(), drows) if return_rows else drows.max()
    lam = np.linalg.eigvals(A)
    if lam.real.max() >= 0:
        raise ValueError("l1_norm: unstable system, max Re = %g" % lam.real.max())
    slow = np.min(-lam.real)
    T_end = decay / slow
    lmax = np.max(np.abs(lam))
    t0 = 1e-3 / lmax
    integ = np.zeros((p, m))
    # first interval [0, t0]
    segments = []
    t = 0.0
    # segment list of (t_start, h, nsteps)
    nfirst = 16
    segments.append((0.0, t0 / nfirst, nfirst))
    t = t0
    while t < T_end:
        alive = np.abs(lam[lam.real * t > -decay])
        lm = alive.max() if alive.size else slow
        L = min(t, T_end - t)
        h = min(t / per_octave, frac / lm)
        ns = max(1, int(math.ceil(L / h)))
        h = L / ns
        segments.append((t, h, ns))
        t += L
    X = B.copy()  # e^{A t} B at current t
    normA = np.linalg.norm(A, 2)
    NTAY = 50
    nroots = 0
    peak = np.abs(C @ B).max()
    for (ts, h, ns) in segments:
        E, W = vanloan(A, h)
        # powers of E in chunks
        K = min(ns, 512)
        Ep = np.empty((K, n, n))
        Ep[0] = np.eye(n)
        for k in range(1, K):
            Ep[k] = E @ Ep[k - 1]
        done = 0
        CW = C @ W
        while done < ns:
            k = min(K, ns - done)
            Xs = Ep[:k] @ X                    # (k, n, m) states at interval starts
            H0 = np.einsum('pn,knm->kpm', C, Xs)   # values at interval starts
            Xn = E @ Xs[-1]
            Hs = np.concatenate([H0, (C @ Xn)[None]], axis=0)  # k+1 values
            Ik = np.einsum('pn,knm->kpm', CW, Xs)  # exact interval integrals
            peak = max(peak, np.abs(Hs).max())
            sc = (Hs[:-1] * Hs[1:]) < 0
            absI = np.abs(Ik)
            if sc.any():
                use_taylor = normA * h <= 4.0
                for (kk, i, j) in zip(*np.nonzero(sc)):
                    x0 = Xs[kk][:, j]
                    ci = C[i]
                    fa, fb = Hs[kk, i, j], Hs[kk + 1, i, j]
                    if max(abs(fa), abs(fb)) < 1e-17 * peak:
                        continue
                    if use_taylor:
                        # h(t_k+tau) = sum_j c A^j x0 tau^j / j!  (truncation < (|A|h)^40/40!)
                        v = x0.copy()
                        coef = np.empty(NTAY)
                        fac = 1.0
                        for jj in range(NTAY):
                            coef[jj] = (ci @ v) / fac
                            v = A @ v
                            fac *= (jj + 1)
                        f = lambda tau: np.polyval(coef[::-1], tau)
                        Fint = lambda tau: tau * np.polyval((coef / np.arange(1, NTAY + 1))[::-1], tau)
                    else:
                        f = lambda tau: ci @ (sla.expm(A * tau) @ x0)
                        Fint = lambda tau: ci @ (vanloan(A, tau)[1] @ x0)
                    if f(0.0) * f(h) >= 0:   # closed form disagrees in sign with grid value
                        continue
                    tau = brentq(f, 0.0, h, xtol=1e-16 * max(h, ts), rtol=1e-15, maxiter=200)
                    nroots += 1
                    part1 = Fint(tau)
                    part2 = Ik[kk, i, j] - part1
                    absI[kk, i, j] = abs(part1) + abs(part2)
            integ += absI.sum(axis=0)
            X = Xn
            done += k
    # tail estimate
    tail = np.abs(C @ np.linalg.solve(A, X))
    rows = integ.sum(axis=1) + drows
    if info is not None:
        info.update(dict(horizon=T_end, tail_bound=float(tail.sum(axis=1).max()), nroots=nroots,
                         npoints=int(sum(s[2] for s in segments)), peak=float(peak)))
    if return_rows:
        return rows.max(), rows
    return rows.max()


def l1_checked(name, sys, store):
    """L1 norm with a convergence check (grid refined 2x) -> value, estimated rel. accuracy."""
    info = {}
    v1 = l1_norm(sys, info=info)
    v2 = l1_norm(sys, per_octave=512, frac=0.02)
    rel = abs(v1 - v2) / max(abs(v2), 1e-300)
    tail = info["tail_bound"] / max(v2, 1e-300)
    store[name] = dict(value=v2, rel_change_on_refinement=rel, rel_tail=tail,
                       horizon=info["horizon"], order=int(mats(sys)[0].shape[0]))
    return v2


def additive_stable_part(sys, name, rtol=1e-8):
    """If numerically-cancelled unstable modes survive minreal, split G = Gs + Gu by a
    block-diagonalizing similarity (ordered Schur + Sylvester) and drop Gu, after
    checking that Gu is negligible (|Cu|*|Bu| < rtol*(|C||B|+|D|))."""
    A, B, C, D = mats(sys)
    if A.shape[0] == 0 or np.max(np.linalg.eigvals(A).real) < 0:
        return sys, 0.0
    T, Z, sdim = sla.schur(A, output='real', sort='lhp')
    n = A.shape[0]
    k = sdim
    A11, A12, A22 = T[:k, :k], T[:k, k:], T[k:, k:]
    X = sla.solve_sylvester(A11, -A22, -A12)
    # [I X; 0 I]^{-1} T [I X;0 I] = blockdiag(A11, A22)
    Tm = np.eye(n); Tm[:k, k:] = X
    Tmi = np.eye(n); Tmi[:k, k:] = -X
    Bt = Tmi @ Z.T @ B
    Ct = C @ Z @ Tm
    Bu, Cu = Bt[k:], Ct[:, k:]
    size = np.linalg.norm(Cu) * np.linalg.norm(Bu)
    ref = np.linalg.norm(C) * np.linalg.norm(B) + np.linalg.norm(D)
    if size > rtol * ref:
        raise AssertionError("%s: unstable part not negligible (%g vs %g)" % (name, size, ref))
    return SS(A11, Bt[:k], Ct[:, :k], D), size / ref


def minv_parts(Am, Bm, Cm):
    """M^{-1}(s) = K1 s + K0 + Cw (sI-Aw)^{-1} Bw   for M = (Am,Bm,Cm,0) with CmBm nonsingular.
    Derivation: y = Mu, ydot = Cm Am x + CmBm u  =>  u = (CB)^-1 (ydot - Cm Am x),
    xdot = Abar x + Bm (CB)^-1 ydot, Abar = Am - Bm (CB)^-1 Cm Am.  Since Cm Abar = 0,
    range(Abar) lies in null(Cm) = range(V) (orthonormal V), and the q modes at 0 are
    unobservable; restricting to zeta = V' Abar x gives the (n_m-q)-state zero dynamics
    Aw = V' Abar V, Bw = V' Abar Bm (CB)^-1, Cw = -(CB)^-1 Cm Am V,
    K1 = (CB)^-1, K0 = -(CB)^-1 Cm Am Bm (CB)^-1."""
    CB = Cm @ Bm
    CBi = np.linalg.inv(CB)
    Abar = Am - Bm @ CBi @ Cm @ Am
    V = sla.null_space(Cm)
    Aw = V.T @ Abar @ V
    Bw = V.T @ Abar @ Bm @ CBi
    Cw = -CBi @ Cm @ Am @ V
    K1 = CBi
    K0 = -CBi @ Cm @ Am @ Bm @ CBi
    return K1, SS(Aw, Bw, Cw, K0)


def lnorm_inf(M):
    return float(np.abs(M).sum(axis=1).max())


def build_ch3(Ap, Bp, Cp, F, Am, Bm, Cm, Csys, label, need_all=True):
    """All transfer matrices of (3.15), (3.16), (3.23), (3.29) as verified minimal realizations."""
    n, q = Bp.shape
    nm = Am.shape[0]
    Iq, In = np.eye(q), np.eye(n)
    Af = Ap - Bp @ F
    Cmp = np.linalg.pinv(Cm)
    Kg = -np.linalg.inv(Cm @ np.linalg.solve(Am, Bm))
    K1, W = minv_parts(Am, Bm, Cm)
    R = {}
    T = {}

    Aw, Bw, Cw, K0 = mats(W)
    nw = Aw.shape[0]

    def Minv_left_of(X):
        """M^{-1} X for strictly proper X=(a,b,c,0), compact realization (no duplicated states):
        M^{-1}X = K1 (c a (sI-a)^-1 b + c b) + W(s) c (sI-a)^-1 b;  states (x, w):
        xdot = a x + b u,  wdot = Aw w + Bw c x,  y = (K1 c a + K0 c) x + Cw w + K1 c b u."""
        a, b, c, d = mats(X)
        assert np.abs(d).max(initial=0) == 0.0
        nx = a.shape[0]
        A = np.block([[a, np.zeros((nx, nw))], [Bw @ c, Aw]])
        B = np.vstack([b, np.zeros((nw, b.shape[1]))])
        Cc = np.hstack([K1 @ c @ a + K0 @ c, Cw])
        return SS(A, B, Cc, K1 @ c @ b)

    def right_Minv(X):
        """X M^{-1} for strictly proper X=(a,b,c,0):  X M^{-1} = c (sI-a)^-1 (a b K1 + b W(s)) + c b K1;
        states (x, w): wdot = Aw w + Bw u, xdot = a x + b Cw w + (a b K1 + b K0) u, y = c x + c b K1 u."""
        a, b, c, d = mats(X)
        assert np.abs(d).max(initial=0) == 0.0
        nx = a.shape[0]
        A = np.block([[a, b @ Cw], [np.zeros((nw, nx)), Aw]])
        B = np.vstack([a @ b @ K1 + b @ K0, Bw])
        Cc = np.hstack([c, np.zeros((c.shape[0], nw))])
        return SS(A, B, Cc, c @ b @ K1)

    def red(sys, name):
        """No minreal (slycot minreal was found to cost up to 5 digits here); only numerically
        cancelled unstable modes are removed (additive decomposition, checked negligible)."""
        r = sys
        if not is_stable(r):
            r, rel = additive_stable_part(r, name)
            R.setdefault("dropped_unstable_rel", {})[name] = rel
        return r

    # direct (defining) formulas for verification ---------------------------
    def dM(s): return Cm @ np.linalg.solve(s * np.eye(nm) - Am, Bm)
    def dRes(s): return np.linalg.inv(s * In - Af)
    def dP(s): return Cp @ dRes(s) @ Bp
    def dH0(s): return dRes(s) @ Bp
    def dC(s): return evalss(Csys, s)
    def dMinv(s): return np.linalg.inv(dM(s))
    def dL(s): return dMinv(s) @ dP(s) - Iq
    def dH1(s): return np.linalg.inv(Iq + dL(s) @ dC(s))
    def dH2(s): return dH0(s) - dH0(s) @ dC(s) @ dH1(s) @ dL(s)
    def dH3(s): return dH1(s) @ dMinv(s) @ dP(s)
    def dH4(s): return dH1(s) @ dL(s)
    def dH5(s): return dH0(s) @ dC(s) @ dH1(s) @ dMinv(s)
    def dG(s): return dH0(s) - dH5(s) @ dP(s)
    def dHin(s): return Cp @ dRes(s) - Cm @ np.linalg.solve(s * np.eye(nm) - Am, Cmp @ Cp)
    def dRm(s): return np.linalg.solve(s * np.eye(nm) - Am, np.eye(nm))

    Msys = SS(Am, Bm, Cm, np.zeros((q, q)))
    # check M^{-1} realization
    Minv_chk = lambda s: K1 * s + evalss(W, s)
    worst = 0.0
    for w in VERIFY_OMEGAS:
        s = 1j * w
        ref = dMinv(s)
        worst = max(worst, np.linalg.norm(Minv_chk(s) - ref) / np.linalg.norm(ref))
    VERIFY_LOG.append((label + ":Minv", worst))
    assert worst < VERIFY_TOL, worst

    H0 = SS(Af, Bp, In, np.zeros((n, q)))
    P = SS(Af, Bp, Cp, np.zeros((q, q)))
    T["P"] = P; T["H0"] = H0
    MinvP = red(Minv_left_of(P), "MinvP"); verify(label + ":MinvP", MinvP, lambda s: dMinv(s) @ dP(s))
    L = red(MinvP - gain(Iq), "L")
    H1 = red(ct.feedback(gain(Iq), L * Csys), "H1"); verify(label + ":H1", H1, dH1)
    R["H1_poles"] = np.linalg.eigvals(mats(H1)[0])
    H2 = red(H0 - H0 * Csys * H1 * L, "H2"); verify(label + ":H2", H2, dH2)
    H3 = red(H1 * MinvP, "H3"); verify(label + ":H3", H3, dH3)
    H4 = red(H1 * L, "H4"); verify(label + ":H4", H4, dH4)
    CH1Minv = red(right_Minv(red(Csys * H1, "CH1")), "CH1Minv")
    verify(label + ":CH1Minv", CH1Minv, lambda s: dC(s) @ dH1(s) @ dMinv(s))
    H5 = red(H0 * CH1Minv, "H5"); verify(label + ":H5", H5, dH5)
    G = red(H0 - H5 * P, "G"); verify(label + ":G", G, dG)
    Hin = red(SS(Af, In, Cp, np.zeros((q, n))) - SS(Am, Cmp @ Cp, Cm, np.zeros((q, n))), "Hin")
    verify(label + ":Hin", Hin, dHin)
    T.update(H1=H1, H2=H2, H3=H3, H4=H4, H5=H5, G=G, Hin=Hin, MinvP=MinvP)
    sRes = SS(Af, In, Af, In)   # s (sI-Af)^{-1} = I + Af (sI-Af)^{-1}
    rho1_sys = red(sRes - s_times(red(H5 * Hin, "H5Hin")), "rho1sys")
    verify(label + ":s(sI-A)^-1 - sH5Hin", rho1_sys, lambda s: s * dRes(s) - s * dH5(s) @ dHin(s))
    T["rho1_sys"] = rho1_sys
    H2Kg = red(H2 * gain(Kg), "H2Kg"); verify(label + ":H2Kg", H2Kg, lambda s: dH2(s) @ Kg)
    T["H2Kg"] = H2Kg
    if need_all:
        CMinv = red(right_Minv(Csys), "CMinv"); verify(label + ":CMinv", CMinv, lambda s: dC(s) @ dMinv(s))
        H2CMinv = red(right_Minv(red(H2 * Csys, "H2C")), "H2CMinv")
        verify(label + ":H2CMinv", H2CMinv, lambda s: dH2(s) @ dC(s) @ dMinv(s))
        H4CMinv = red(right_Minv(red(H4 * Csys, "H4C")), "H4CMinv")
        verify(label + ":H4CMinv", H4CMinv, lambda s: dH4(s) @ dC(s) @ dMinv(s))
        H4Kg = red(H4 * gain(Kg), "H4Kg"); verify(label + ":H4Kg", H4Kg, lambda s: dH4(s) @ Kg)
        CH3 = red(Csys * H3, "CH3"); verify(label + ":CH3", CH3, lambda s: dC(s) @ dH3(s))
        ICH4Kg = red((gain(Iq) - Csys * H4) * gain(Kg), "ICH4Kg")
        verify(label + ":(I-CH4)Kg", ICH4Kg, lambda s: (Iq - dC(s) @ dH4(s)) @ Kg)
        MinvHin = red(Minv_left_of(Hin), "MinvHin")
        sMinvHin = s_times(MinvHin, tol=1e-9)
        sH1MinvHin = red(H1 * sMinvHin, "sH1MinvHin")
        verify(label + ":sH1MinvHin", sH1MinvHin, lambda s: s * dH1(s) @ dMinv(s) @ dHin(s))
        sCH1MinvHin = red(Csys * sH1MinvHin, "sCH1MinvHin")
        verify(label + ":sCH1MinvHin", sCH1MinvHin, lambda s: s * dC(s) @ dH1(s) @ dMinv(s) @ dHin(s))
        Rm = SS(Am, np.eye(nm), Cm, np.zeros((q, nm)))
        O_raw = red(CMinv * Rm, "O")
        O_bal, hsv = balreal_sqrt(O_raw)
        verify(label + ":O", O_bal, lambda s: dC(s) @ dMinv(s) @ Cm @ dRm(s))
        R["O_hsv"] = hsv
        Ao, Bo, Co, Do = mats(O_bal)
        assert np.abs(Do).max() < 1e-12
        resolv_o = SS(Ao, Bo, np.eye(Ao.shape[0]), np.zeros((Ao.shape[0], nm)))
        Psi_base = red(H5 * Rm, "H5Rm")
        verify(label + ":H5Cm(sI-Am)^-1", Psi_base, lambda s: dH5(s) @ Cm @ dRm(s))
        T.update(CMinv=CMinv, H2CMinv=H2CMinv, H4CMinv=H4CMinv, H4Kg=H4Kg, CH3=CH3, ICH4Kg=ICH4Kg,
                 sH1MinvHin=sH1MinvHin, sCH1MinvHin=sCH1MinvHin, O=O_bal, resolv_o=resolv_o,
                 Psi_base=Psi_base, C=Csys)
    R["Kg"] = Kg
    R["K1"] = K1
    R["Minv_proper_part"] = W
    return T, R
