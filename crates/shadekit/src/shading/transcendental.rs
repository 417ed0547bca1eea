//! `pow` and `exp2` for the shading models, the same bits on every CPU and in every SIMD lane.
//!
//! libm's `powf`/`exp2f` pick an implementation at run time (glibc has FMA variants), and a
//! vector lane cannot call them at all. These are written only with IEEE-754 operations that
//! are exactly rounded everywhere — add, subtract, multiply, divide, comparisons, selects and
//! bit moves, never a fused multiply-add (Rust does not contract `a * b + c`) — and without
//! branches that depend on the value, so a loop over lanes vectorises and each lane gives the
//! scalar function's result.
//!
//! Both evaluate in f64 and round once to f32: `pow(x, y) = 2^(y·log2 x)` with log2 from a
//! polynomial fit to the `atanh` series on `s = (m − 1)/(m + 1)`, `m ∈ [√½, √2)`, and 2^t from
//! `2^round(t)` times a polynomial fit to `e^(f·ln 2)`, `|f| ≤ ½`. The f64 result is within
//! ~1e-13 (relative, for exponents up to a few hundred) of the exact value, so the f32 is the
//! correctly rounded one except when the exact value lies within that distance of a rounding
//! boundary — as for glibc's (not always correctly rounded) `powf`, whose results these match
//! on all but a tiny fraction of inputs (see the tests).

/// `e^r ≈ 1 + r·q(r)` on |r| ≤ ln2/2 ≈ 0.347, lowest degree first: `q` is a Chebyshev fit of
/// degree 8 to `(e^r − 1)/r` (computed with mpmath's `chebyfit` at 40 digits by
/// `scripts/fit-transcendental.py`, rounded to f64). Evaluated in f64, the result is within
/// 4e-14 (relative) of `e^r`, a tenth of the degree-10 Taylor polynomial's error with one
/// term fewer.
const EXP_POLY: [f64; 10] = [
    1.0,
    1.0,
    0.49999999999797934,
    0.16666666666648303,
    0.041666666890957,
    0.008333333353717156,
    0.0013888821677630362,
    0.0001984120875699232,
    2.4876164022625967e-05,
    2.7625102005388108e-06,
];

/// `ln m = s·P(s²)` with `s = (m − 1)/(m + 1)`, |s| ≤ 0.1716, lowest degree first: `P` is a
/// Chebyshev fit of degree 6 to `2·atanh(s)/s` (the series `Σ 2·s^(2k)/(2k + 1)`; same
/// script). log2 evaluated in f64 with it is within 1.2e-15 (absolute) of the exact value, as
/// with nine terms of the series.
const LN_POLY: [f64; 7] = [
    2.0000000000000004,
    0.6666666666655292,
    0.40000000061741614,
    0.2857141602110767,
    0.22223434547517906,
    0.18121934431215214,
    0.16837659970680488,
];

const LOG2_E: f64 = std::f64::consts::LOG2_E;
const LN_2: f64 = std::f64::consts::LN_2;
/// Bit pattern of √½ in f64: the lower end of the mantissa range.
const SQRT_HALF_BITS: u64 = 0x3FE6_A09E_667F_3BCD;
/// 1.5·2⁵²: adding it rounds an f64 below 2⁵¹ in magnitude to an integer, kept in the low bits.
pub(crate) const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;
/// The bits of [`ROUND_MAGIC`]: `from_bits(ROUND_MAGIC_BITS + k) − ROUND_MAGIC = k` for small integers k.
const ROUND_MAGIC_BITS: u64 = 0x4338_0000_0000_0000;

#[inline(always)]
fn select(c: bool, a: f64, b: f64) -> f64 {
    if c {
        a
    } else {
        b
    }
}

/// `log2 x` for finite `x > 0` (other values give garbage that the callers mask).
#[inline(always)]
fn log2_positive(x: f64) -> f64 {
    let bits = x.to_bits();
    // x = 2^e · m with m ∈ [√½, √2). The bits of a positive f64 grow with its value and
    // scaling by 2^e adds e to the exponent field, so `bits − bits(√½)` lies in
    // [e·2⁵², (e + 1)·2⁵²): e is its top bits (offset by 2048 so the shift is logical).
    let shifted = bits.wrapping_sub(SQRT_HALF_BITS).wrapping_add(2048 << 52);
    let e = (shifted >> 52).wrapping_sub(2048);
    // m = x / 2^e, by subtracting e from the exponent field.
    let m = f64::from_bits(bits.wrapping_sub(e << 52));
    // e (a small signed integer in two's complement) as f64, without an int → float conversion.
    let ef = f64::from_bits(ROUND_MAGIC_BITS.wrapping_add(e)) - ROUND_MAGIC;
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let mut poly = LN_POLY[6];
    for &c in LN_POLY[..6].iter().rev() {
        poly = poly * s2 + c;
    }
    ef + s * poly * LOG2_E
}

/// `2^t` in f64 for `t ∈ [−1022, 1023]` (the callers clamp first).
#[inline(always)]
fn exp2_in_range(t: f64) -> f64 {
    let rounded = t + ROUND_MAGIC;
    let n = rounded - ROUND_MAGIC; // round(t), ties to even
    let f = t - n; // exact, |f| ≤ ½
    let r = f * LN_2;
    // e^r = 1 + r·q(r), q of degree 8 by Estrin's scheme: pairs of coefficients, then pairs
    // of pairs, with r², r⁴ and r⁸ made alongside — a dependency chain half as long as
    // Horner's nine multiply-adds — and the 1 added last, so that no rounding near 1 drops
    // r's low bits. The f32 results are Horner's for every f32 input (the test
    // `exp2_of_every_f32_is_horners`).
    let c = &EXP_POLY;
    let r2 = r * r;
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let q01 = c[1] + c[2] * r;
    let q23 = c[3] + c[4] * r;
    let q45 = c[5] + c[6] * r;
    let q67 = c[7] + c[8] * r;
    let q03 = q01 + q23 * r2;
    let q47 = q45 + q67 * r2;
    let q = (q03 + q47 * r4) + c[9] * r8;
    let poly = c[0] + r * q;
    // 2^n from its exponent field: the low bits of `rounded` hold n (two's complement).
    let scale = f64::from_bits(rounded.to_bits().wrapping_add(1023) << 52);
    poly * scale
}

/// `2^t`, rounded to f32; +∞ above the f32 range, 0 below it, NaN for NaN.
#[inline(always)]
pub fn exp2(t: f32) -> f32 {
    // Outside ±160 the f32 result is 0 or ∞ anyway; a NaN stays NaN.
    let clamped = t.clamp(-160.0, 160.0);
    exp2_within_160(clamped)
}

/// [`exp2`] for `t` in [−160, 160] or NaN (the Fresnel term's `t`, which lies in [−12.6, 0]):
/// the same bits there, without the clamp to that range.
#[inline(always)]
pub fn exp2_within_160(t: f32) -> f32 {
    let r = exp2_in_range(t as f64) as f32;
    if t.is_nan() {
        f32::NAN
    } else {
        r
    }
}

/// `x^y` for `x ≥ 0` (what the shading models raise: clamped cosines and distances), with
/// C's special values there: `x^0 = 1` (also for NaN x), `1^y = 1`, `0^y` = 0 / ∞ for y > 0 /
/// y < 0, `∞^y` = ∞ / 0, NaN for NaN; negative x gives NaN.
#[inline(always)]
pub fn pow(x: f32, y: f32) -> f32 {
    let (x64, y64) = (x as f64, y as f64);
    let finite_positive = x > 0.0 && x < f32::INFINITY;
    // Any finite positive stand-in keeps the arithmetic tame in masked-out lanes.
    let l = log2_positive(select(finite_positive, x64, 1.0));
    let t = y64 * l;
    let clamped = select(t < -160.0, -160.0, select(t > 160.0, 160.0, t));
    let r = exp2_in_range(clamped) as f32;
    let r = if finite_positive { r } else { f32::NAN };
    // Special values, as selects so the lanes stay branch-free.
    let zero_or_inf = |grows: bool| if grows { f32::INFINITY } else { 0.0 };
    let r = if x == 0.0 { zero_or_inf(y < 0.0) } else { r };
    let r = if x == f32::INFINITY { zero_or_inf(y > 0.0) } else { r };
    let r = if y.is_nan() { f32::NAN } else { r };
    if y == 0.0 || x == 1.0 {
        1.0
    } else {
        r
    }
}

/// The largest whole exponent [`pow_whole`] takes: 2¹⁰ − 1, so that its ten rounded squarings
/// keep it within ~1e-13 of the exact power (each squaring doubles the relative error carried
/// in, plus one rounding: at most (2¹⁰ − 1)·2⁻⁵³ in all).
pub const WHOLE_MAX: u32 = (1 << WHOLE_BITS) - 1;
const WHOLE_BITS: u32 = 10;

/// `y` as the whole exponent [`pow_whole`] takes, or 0 when it is not one (fractional,
/// below 1, above [`WHOLE_MAX`], NaN).
#[inline(always)]
pub fn whole_exponent(y: f32) -> u32 {
    let n = y as u32; // saturating; NaN → 0
    if n as f32 == y && n <= WHOLE_MAX {
        n
    } else {
        0
    }
}

/// `x^n` for a whole `n` in 1..=[`WHOLE_MAX`] with `n < 2^bits`, by binary powering in f64
/// and one rounding to f32: the same special values as [`pow`] (0 for ±0, NaN for negative
/// or NaN x, ∞ for ∞) and like it within ~1e-13 of the exact power, so the f32 is the
/// correctly rounded one but where the exact value lies that close to a rounding boundary.
/// A dozen multiplies instead of `pow`'s division and two polynomials.
///
/// `bits` only sets how many of `n`'s bits the loop visits (one count for a whole chunk of
/// lanes, so it stays branch-free): beyond `n`'s highest bit the loop only squares a base it
/// no longer uses, so the result does not depend on it.
#[inline(always)]
pub fn pow_whole(x: f32, n: u32, bits: u32) -> f32 {
    pow_whole_lanes([x], [n], bits)[0]
}

/// [`pow_whole`] of `K` lanes at once, the bits outside and the lanes inside, so that the
/// lane loop vectorises (a loop inside it would not).
#[inline(always)]
pub fn pow_whole_lanes<const K: usize>(x: [f32; K], n: [u32; K], bits: u32) -> [f32; K] {
    let mut base = x.map(powering_base);
    let mut r = [1.0f64; K];
    for bit in 0..bits {
        for k in 0..K {
            r[k] = select((n[k] >> bit) & 1 != 0, r[k] * base[k], r[k]);
            base[k] *= base[k];
        }
    }
    r.map(|r| r as f32)
}

/// What binary powering starts from: |x| in f64, which turns −0 into +0 (−0 to an odd power
/// would be −0); a negative x is NaN, as in [`pow`].
#[inline(always)]
fn powering_base(x: f32) -> f64 {
    if x < 0.0 {
        f64::NAN
    } else {
        x.abs() as f64
    }
}

/// [`pow_whole_lanes`] where every lane has the exponent `n` (≥ 1): the same products, with the
/// choice of each bit made once for all lanes instead of a select per lane. The powering starts
/// at `n`'s lowest set bit, as `x^(2^k)` itself rather than `1 · x^(2^k)` (the same value: a
/// product by 1 is exact), and squares no further than its highest: for `n` = 50, five squarings
/// and two multiplies instead of six and three.
#[inline(always)]
pub fn pow_whole_uniform<const K: usize>(x: [f32; K], n: u32) -> [f32; K] {
    debug_assert!(n >= 1);
    let mut base = x.map(powering_base);
    let square = |base: &mut [f64; K]| {
        for b in base.iter_mut() {
            *b *= *b;
        }
    };
    let lowest = n.trailing_zeros();
    for _ in 0..lowest {
        square(&mut base);
    }
    let mut r = base;
    for bit in lowest + 1..u32::BITS - n.leading_zeros() {
        square(&mut base);
        if (n >> bit) & 1 != 0 {
            for k in 0..K {
                r[k] *= base[k];
            }
        }
    }
    r.map(|r| r as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reproducible stream of f32 values in [lo, hi).
    fn samples(n: usize, lo: f32, hi: f32, seed: u64) -> impl Iterator<Item = f32> {
        let mut s = seed;
        (0..n).map(move |_| {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let u = (s >> 40) as f32 / (1u64 << 24) as f32;
            lo + (hi - lo) * u
        })
    }

    /// Distance in f32 units in the last place between two finite non-negative values.
    fn ulps(a: f32, b: f32) -> u32 {
        a.to_bits().abs_diff(b.to_bits())
    }

    #[test]
    fn the_f64_log2_and_exp2_are_within_their_stated_errors() {
        // Against libm's f64 functions (accurate to about an f64 ulp): the polynomials' own
        // errors are 1.2e-15 (log2, absolute) and 4e-14 (exp2, relative), plus rounding.
        let mut worst = (0.0f64, 0.0f64);
        for x in samples(100_000, 1e-6, 1000.0, 11).chain(samples(20_000, 0.5, 2.0, 12)) {
            let x = x as f64;
            worst.0 = worst.0.max((log2_positive(x) - x.log2()).abs());
        }
        for t in samples(100_000, -150.0, 150.0, 13).chain(samples(20_000, -1.0, 1.0, 14)) {
            let t = t as f64;
            worst.1 = worst.1.max((exp2_in_range(t) / t.exp2() - 1.0).abs());
        }
        assert!(worst.0 < 3e-15, "log2 off by {:e}", worst.0);
        assert!(worst.1 < 6e-14, "exp2 off by {:e} (relative)", worst.1);
    }

    #[test]
    fn pow_is_correctly_rounded_against_an_f64_reference() {
        // f64 powf is accurate to ~1 f64 ulp: rounding it to f32 is the correctly rounded
        // result except in the rarest hard cases, so any difference must be ≤ 1 ulp and rare.
        let mut off = 0;
        let mut n = 0;
        for (x, y) in samples(200_000, 0.0, 1.0, 1).zip(samples(200_000, 0.5, 200.0, 2)) {
            let reference = (x as f64).powf(y as f64) as f32;
            let got = pow(x, y);
            assert!(ulps(got, reference) <= 1, "pow({x}, {y}) = {got}, reference {reference}");
            off += (got != reference) as u32;
            n += 1;
        }
        assert!(off * 10_000 < n, "{off} of {n} not correctly rounded");
    }

    #[test]
    fn pow_differs_from_libm_powf_only_where_libm_is_not_correctly_rounded() {
        // glibc's powf is off by one ulp on ~0.1 % of these inputs; ours is not.
        for (x, y) in samples(100_000, 0.0, 1.0, 3).zip(samples(100_000, 1.0, 100.0, 4)) {
            let (ours, libm) = (pow(x, y), x.powf(y));
            if ours != libm {
                assert!(ulps(ours, libm) <= 1, "pow({x}, {y}): {ours} vs libm {libm}");
                assert_eq!(ours, (x as f64).powf(y as f64) as f32, "pow({x}, {y})");
            }
        }
    }

    #[test]
    fn pow_of_distances_and_large_values() {
        for (x, y) in samples(50_000, 0.0, 1000.0, 5).zip(samples(50_000, -4.0, 4.0, 6)) {
            let reference = (x as f64).powf(y as f64) as f32;
            assert!(ulps(pow(x, y), reference) <= 1, "pow({x}, {y})");
        }
    }

    #[test]
    fn pow_is_exact_where_the_result_is_representable() {
        assert_eq!(pow(0.5, 2.0), 0.25);
        assert_eq!(pow(2.0, 10.0), 1024.0);
        assert_eq!(pow(0.8, 1.0), 0.8);
        assert_eq!(pow(9.0, 0.5), 3.0);
        assert_eq!(pow(0.25, 0.5), 0.5);
    }

    #[test]
    fn pow_special_values() {
        assert_eq!(pow(0.0, 30.0), 0.0);
        assert_eq!(pow(0.0, 0.0), 1.0);
        assert_eq!(pow(0.0, -1.0), f32::INFINITY);
        assert_eq!(pow(f32::NAN, 0.0), 1.0);
        assert_eq!(pow(1.0, f32::NAN), 1.0);
        assert!(pow(f32::NAN, 2.0).is_nan());
        assert!(pow(0.5, f32::NAN).is_nan());
        assert!(pow(-0.5, 2.0).is_nan());
        assert_eq!(pow(f32::INFINITY, 2.0), f32::INFINITY);
        assert_eq!(pow(f32::INFINITY, -2.0), 0.0);
        assert_eq!(pow(1e-30, 10.0), 0.0); // underflow
        assert_eq!(pow(1e30, 10.0), f32::INFINITY); // overflow
                                                    // Subnormal inputs and results.
        let tiny = f32::from_bits(1);
        assert_eq!(pow(tiny, 1.0), tiny);
        assert_eq!(pow(2f32.powi(-70), 2.0), f32::from_bits(1 << 9)); // 2^-140
    }

    #[test]
    fn pow_whole_is_correctly_rounded_against_an_f64_reference() {
        // Every whole exponent, on cosines in [0, 1] (the specular lobes) and on values above
        // 1; at most 1 ulp off the reference, and as rarely as `pow`.
        let (mut off, mut n) = (0, 0);
        for e in 1..=WHOLE_MAX {
            let xs = samples(150, 0.0, 1.0, e as u64).chain(samples(30, 1.0, 1.5, 7 * e as u64));
            for x in xs {
                let reference = (x as f64).powf(e as f64) as f32;
                let got = pow_whole(x, e, 10);
                assert!(ulps(got, reference) <= 1, "pow_whole({x}, {e}) = {got}, reference {reference}");
                off += (got != reference) as u32;
                n += 1;
            }
        }
        assert!(off * 10_000 < n, "{off} of {n} not correctly rounded");
    }

    #[test]
    fn pow_whole_does_not_depend_on_the_bits_it_visits_and_agrees_with_pow() {
        for (x, y) in samples(20_000, 0.0, 1.0, 21).zip(samples(20_000, 1.0, 300.0, 22)) {
            let e = y as u32;
            let bits = u32::BITS - e.leading_zeros();
            let got = pow_whole(x, e, bits);
            for more in [bits + 1, 10, 32] {
                assert_eq!(got.to_bits(), pow_whole(x, e, more).to_bits(), "pow_whole({x}, {e}, {more})");
            }
            assert!(ulps(got, pow(x, e as f32)) <= 1, "pow_whole({x}, {e}) vs pow");
        }
    }

    #[test]
    fn pow_whole_of_lanes_with_one_exponent_is_pow_whole_of_each() {
        let tiny = f32::from_bits(1);
        let specials = [0.0, -0.0, 1.0, -0.5, f32::INFINITY, f32::NAN, tiny, 1e-30, 1e30, 0.999, 1.5, 7.0];
        let mut xs = samples(16 * 2 * 400, 0.0, 1.0, 41);
        for e in (1..=WHOLE_MAX).step_by(3).chain([1, 2, 30, 50, 1023]) {
            // For each exponent, lanes of random cosines, and the special values beside some.
            let random: [f32; 16] = std::array::from_fn(|_| xs.next().unwrap_or(0.5));
            let special: [f32; 16] = std::array::from_fn(|k| specials.get(k).copied().unwrap_or(random[k]));
            for x in [random, special] {
                let got = pow_whole_uniform(x, e);
                for (k, &x) in x.iter().enumerate() {
                    assert_eq!(got[k].to_bits(), pow_whole(x, e, 10).to_bits(), "{x}^{e}");
                }
            }
        }
    }

    #[test]
    fn pow_whole_special_values_are_pows() {
        let tiny = f32::from_bits(1);
        for x in [0.0, -0.0, 1.0, -0.5, f32::INFINITY, f32::NAN, tiny, 1e-30, 1e30, 2f32.powi(-70), 0.999] {
            for e in [1, 2, 3, 30, 1023] {
                let (got, want) = (pow_whole(x, e, 10), pow(x, e as f32));
                assert!(got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()), "{x}^{e}: {got} vs {want}");
            }
        }
    }

    #[test]
    fn whole_exponents_are_whole_numbers_from_1_to_the_maximum() {
        assert_eq!(whole_exponent(30.0), 30);
        assert_eq!(whole_exponent(1.0), 1);
        assert_eq!(whole_exponent(1023.0), WHOLE_MAX);
        for not_whole in [0.0, -0.0, -3.0, 0.5, 30.5, 1024.0, 1e30, f32::INFINITY, f32::NAN, 1.0 + f32::EPSILON] {
            assert_eq!(whole_exponent(not_whole), 0, "{not_whole}");
        }
    }

    #[test]
    fn exp2_is_correctly_rounded_against_an_f64_reference() {
        let mut off = 0;
        for t in samples(200_000, -15.0, 0.0, 7).chain(samples(50_000, -150.0, 128.0, 8)) {
            let reference = (t as f64).exp2() as f32;
            let got = exp2(t);
            assert!(ulps(got, reference) <= 1, "exp2({t}) = {got}, reference {reference}");
            off += (got != reference) as u32;
        }
        assert!(off < 25, "{off} of 250000 not correctly rounded");
    }

    /// [`exp2_in_range`] with the polynomial by Horner's rule, as it was until 2026-12-21: the
    /// reference the Estrin evaluation must match, bit for bit, in f32.
    fn exp2_by_horner(t: f32) -> f32 {
        let t = t.clamp(-160.0, 160.0) as f64;
        let rounded = t + ROUND_MAGIC;
        let r = (t - (rounded - ROUND_MAGIC)) * LN_2;
        let poly = EXP_POLY[..9].iter().rev().fold(EXP_POLY[9], |p, &c| p * r + c);
        (poly * f64::from_bits(rounded.to_bits().wrapping_add(1023) << 52)) as f32
    }

    /// Whether `exp2` gives Horner's f32 at every `step`-th f32 of [−160, 160]; the count of
    /// inputs checked.
    fn exp2_is_horners_at_every(step: usize) -> usize {
        let top = 160.0f32.to_bits();
        let mut checked = 0;
        for sign in [0, 1u32 << 31] {
            for bits in (0..=top).step_by(step) {
                let t = f32::from_bits(bits | sign);
                assert_eq!(exp2(t).to_bits(), exp2_by_horner(t).to_bits(), "exp2({t:e})");
                checked += 1;
            }
        }
        checked
    }

    #[test]
    fn exp2_of_every_128th_f32_is_horners() {
        // 17 million inputs (a second); the test below checks all of them.
        assert!(exp2_is_horners_at_every(128) > 16_000_000);
    }

    /// Every f32 in [−160, 160], 2.1·10⁹ inputs (20 s on one core): by hand, with
    /// `cargo test --release -p shadekit exp2_of_every_f32 -- --ignored`. Passed 2026-12-21.
    #[test]
    #[ignore = "exhaustive: 20 s in release; run by hand after changing exp2"]
    fn exp2_of_every_f32_is_horners() {
        assert_eq!(exp2_is_horners_at_every(1), 2 * (160.0f32.to_bits() as usize + 1));
    }

    #[test]
    fn exp2_within_160_is_exp2_there() {
        for t in samples(100_000, -160.0, 160.0, 31).chain(samples(50_000, -13.0, 0.0, 32)) {
            assert_eq!(exp2_within_160(t).to_bits(), exp2(t).to_bits(), "at {t}");
        }
        for t in [-160.0, 160.0, 0.0, -0.0, -12.54] {
            assert_eq!(exp2_within_160(t).to_bits(), exp2(t).to_bits(), "at {t}");
        }
        assert_eq!(exp2_within_160(f32::NAN).to_bits(), exp2(f32::NAN).to_bits());
    }

    #[test]
    fn exp2_special_values() {
        assert_eq!(exp2(0.0), 1.0);
        assert_eq!(exp2(-1.0), 0.5);
        assert_eq!(exp2(10.0), 1024.0);
        assert_eq!(exp2(-200.0), 0.0);
        assert_eq!(exp2(200.0), f32::INFINITY);
        assert_eq!(exp2(f32::NEG_INFINITY), 0.0);
        assert_eq!(exp2(f32::INFINITY), f32::INFINITY);
        assert!(exp2(f32::NAN).is_nan());
        assert_eq!(exp2(-149.0), f32::from_bits(1));
    }
}
