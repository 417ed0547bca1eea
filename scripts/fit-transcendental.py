#!/usr/bin/env python3
"""Prints the polynomial coefficients of crates/shadekit/src/shading/transcendental.rs.

EXP_POLY: e^r = 1 + r*q(r) on |r| <= ln2/2, q a Chebyshev fit of degree 8 to (e^r - 1)/r.
LN_POLY:  ln m = s*P(s^2), s = (m - 1)/(m + 1), |s| <= (sqrt2 - 1)/(sqrt2 + 1), P a Chebyshev
          fit of degree 6 to 2*atanh(s)/s.
Both with mpmath's chebyfit at 40 significant digits, rounded to the nearest f64, lowest
degree first. Needs `pip install mpmath`; not part of the build or the tests.
"""
import mpmath as mp

mp.mp.dps = 40


def fit(f, a, b, n):
    coefficients = mp.chebyfit(f, [a, b], n)  # highest degree first
    return [float(c) for c in reversed(coefficients)]


def exp_q(r):
    return (mp.exp(r) - 1) / r if r != 0 else mp.mpf(1)


def ln_p(u):
    return 2 * mp.atanh(mp.sqrt(u)) / mp.sqrt(u) if u != 0 else mp.mpf(2)


half_ln2 = mp.log(2) / 2
s_max = (mp.sqrt(2) - 1) / (mp.sqrt(2) + 1)
print("EXP_POLY:", [1.0] + fit(exp_q, -half_ln2, half_ln2, 9))
print("LN_POLY: ", fit(ln_p, 0, s_max**2, 7))
