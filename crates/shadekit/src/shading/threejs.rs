//! The threejs model (SHADING.md part T): what three.js r187 computes, in linear light.
//!
//! Lambert: `directDiffuse = Σ NL·C_att ⊙ diffuse/π`, `indirectDiffuse = (ambient + Σ hemi) ⊙
//! diffuse/π`. Phong adds three.js's normalised Blinn-Phong with the exp2 Fresnel-Schlick:
//! `NL·C_att ⊙ F(VH) · (s/2 + 1)/π · NH^s / 4`. Lights are visited in three.js's order
//! (point, spot, directional) so the float sums round as the shader's do. The result maps to
//! [`Components`] as ambient = indirect diffuse, diffuse = direct diffuse,
//! specular = direct specular, emissive = total emissive radiance.

use super::lanes::{by_first, shade_one, shininess_powers, sum_so_far, uniform_whole_exponent, Lanes, Soa3, POW_CHUNK};
use super::lights::{with_attenuation, DirectionalLight, LightSet, PointLight, SpotLight, SurfaceMaterial};
use super::transcendental::exp2_within_160;
use super::{Components, SurfacePoint};
use crate::scene::{LightingModel, MaterialKind};
use glam::Vec3;

const RECIPROCAL_PI: f32 = std::f32::consts::FRAC_1_PI;

/// `F_Schlick(f0, f90 = 1, dotVH)` in three.js's exp2 form, for `vh` in [0, 1] or NaN (the
/// clamped cosine), where the exponent lies in [−12.6, 0] or is NaN.
#[inline(always)]
fn fresnel(f0: Vec3, vh: f32) -> Vec3 {
    let f = exp2_within_160((-5.55473 * vh - 6.98316) * vh);
    f0 * (1.0 - f) + Vec3::splat(f)
}

/// What one direct light's specular lobe needs of each lane, from [`direct_diffuse`].
///
/// A light is two passes over the lanes: the geometry and the diffuse term, then the lobe with
/// its `pow` and `exp2`. In one loop the f64 polynomials' constants did not fit in the vector
/// registers next to everything else and were reloaded each time; split, each loop keeps its
/// own. Each lane gets the same operations either way.
pub(crate) struct DirectTerms<const N: usize> {
    irradiance: Soa3<N>,
    nh: [f32; N],
    vh: [f32; N],
    on: [bool; N],
}

impl<const N: usize> DirectTerms<N> {
    pub(super) const ZERO: Self = DirectTerms { irradiance: Soa3::ZERO, nh: [0.0; N], vh: [0.0; N], on: [false; N] };

    /// Terms no lane could have left: NaN everywhere, every lane reached (for the tests that
    /// the kernel never reads what the scratch held before).
    #[cfg(test)]
    pub(super) fn poisoned() -> Self {
        let nan = [f32::NAN; N];
        DirectTerms { irradiance: Soa3 { x: nan, y: nan, z: nan }, nh: nan, vh: nan, on: [true; N] }
    }
}

/// Adds lane `i`'s diffuse share of one direct light (unit `l` toward it, `color` attenuated)
/// and keeps what its specular lobe needs in `t`. `FIRST`: the kernel's first direct light,
/// whose sum starts at +0 (see [`shade_lanes`]).
#[inline(always)]
fn direct_diffuse<const N: usize, const FIRST: bool>(
    b: &mut Lanes<N>,
    t: &mut DirectTerms<N>,
    i: usize,
    l: Vec3,
    color: Vec3,
    on: bool,
) {
    let (n, v) = (b.normal.get(i), b.view.get(i));
    let nl = n.dot(l).clamp(0.0, 1.0);
    let irradiance = nl * color;
    let h = (l + v).normalize();
    t.nh[i] = n.dot(h).clamp(0.0, 1.0);
    t.vh[i] = v.dot(h).clamp(0.0, 1.0);
    t.irradiance.set(i, irradiance);
    t.on[i] = on;
    let brdf_lambert = b.base_color.get(i) * RECIPROCAL_PI;
    // `on` masks a light that does not reach this lane (outside a spot's cone); such a lane
    // adds +0, see [`shade_lanes`].
    let share = if on { irradiance * brdf_lambert } else { Vec3::ZERO };
    b.diffuse.set(i, sum_so_far::<N, FIRST>(&b.diffuse, i) + share);
}

/// Lanes [`add_specular`] skips at a time when none of them gets a lobe (those whose powers
/// [`shininess_powers`] computes at a time).
const SKIP_CHUNK: usize = POW_CHUNK;

/// Whether a material's lobe factor other than `NH^s` — the Fresnel term times the
/// normalisation, `F · (s/2 + 1)/(4π)` — is certainly finite: |F| ≤ max(|f0|, 1) ≤ 1e6, and
/// (s/2 + 1)/(4π) ≤ 4e28 for s ≤ 1e30 (times NH^s ≤ 1 for NH in [0, 1]), so their product
/// stays finite ([`Lanes::lobe_bounded`]).
pub(crate) fn lobe_is_bounded(shininess: f32, f0: Vec3) -> bool {
    (shininess <= 1e30) & (f0.x.abs() <= 1e6) & (f0.y.abs() <= 1e6) & (f0.z.abs() <= 1e6)
}

/// Whether lane `i`'s specular sum stays exactly as it is for the light `t` was filled for:
/// the light does not reach it, or its material has no lobe, or its irradiance is ±0 (it faces
/// away) while the lobe's other factor is certainly finite (a finite NH and VH, and
/// [`lobe_is_bounded`]), so that the lobe is ±0 — and a sum that starts at +0 and only adds
/// such terms is never −0, so adding ±0 leaves its bits.
#[inline(always)]
fn adds_nothing<const N: usize>(b: &Lanes<N>, t: &DirectTerms<N>, i: usize) -> bool {
    let irradiance = t.irradiance.get(i);
    let finite_factor = t.nh[i].is_finite() & t.vh[i].is_finite() & b.lobe_bounded[i];
    let dark = (irradiance.x == 0.0) & (irradiance.y == 0.0) & (irradiance.z == 0.0);
    !t.on[i] | !b.has_specular[i] | (dark & finite_factor)
}

/// Adds every lane's specular lobe of the light `t` was filled for: three.js's normalised
/// Blinn-Phong `F(VH) · (s/2 + 1)/π · NH^s / 4` times the irradiance. A chunk of lanes that
/// all face away from the light is skipped ([`adds_nothing`]): the `pow` and `exp2` are most
/// of the kernel, and a surface's back to a light comes in whole patches (where the light is
/// the first, `FIRST`, the chunk's sums are set to +0 instead). `uniform`: the lanes' one
/// whole exponent, when they share one ([`uniform_whole_exponent`]).
#[inline(always)]
fn add_specular<const N: usize, const FIRST: bool>(b: &mut Lanes<N>, t: &DirectTerms<N>, uniform: Option<u32>) {
    for start in (0..N).step_by(SKIP_CHUNK) {
        let lanes = start..(start + SKIP_CHUNK).min(N);
        if lanes.clone().fold(true, |all, i| all & adds_nothing(b, t, i)) {
            if FIRST {
                b.specular.fill(lanes, Vec3::ZERO);
            }
            continue;
        }
        let powers = shininess_powers(b, &t.nh, lanes.clone(), uniform);
        for i in lanes {
            let shininess = b.shininess[i];
            let g = 0.25;
            let d = RECIPROCAL_PI * (shininess * 0.5 + 1.0) * powers[i - start];
            let lobe = t.irradiance.get(i) * (fresnel(b.specular_color.get(i), t.vh[i]) * (g * d));
            let specular = if b.has_specular[i] & t.on[i] { lobe } else { Vec3::ZERO };
            b.specular.set(i, sum_so_far::<N, FIRST>(&b.specular, i) + specular);
        }
    }
}

/// One point light's diffuse terms, lane by lane, and what its lobe needs.
#[inline(always)]
fn point_terms<const N: usize, const FIRST: bool>(
    b: &mut Lanes<N>,
    t: &mut DirectTerms<N>,
    pt: &PointLight,
    attenuation: impl Fn(f32) -> f32,
) {
    for i in 0..N {
        let lv = pt.position - b.position.get(i);
        let d = lv.length();
        direct_diffuse::<N, FIRST>(b, t, i, lv.normalize(), pt.color * attenuation(d), true);
    }
}

/// One spot light's diffuse terms, lane by lane, and what its lobe needs.
#[inline(always)]
fn spot_terms<const N: usize, const FIRST: bool>(
    b: &mut Lanes<N>,
    t: &mut DirectTerms<N>,
    s: &SpotLight,
    attenuation: impl Fn(f32) -> f32,
) {
    for i in 0..N {
        let lv = s.position - b.position.get(i);
        let d = lv.length();
        let l = lv.normalize();
        let cone = super::spot_factor(s.cone_cos, s.penumbra_cos, l.dot(s.direction));
        direct_diffuse::<N, FIRST>(b, t, i, l, s.color * cone * attenuation(d), cone > 0.0);
    }
}

/// One directional light's diffuse terms, lane by lane, and what its lobe needs.
#[inline(always)]
fn directional_terms<const N: usize, const FIRST: bool>(
    b: &mut Lanes<N>,
    t: &mut DirectTerms<N>,
    dl: &DirectionalLight,
) {
    for i in 0..N {
        direct_diffuse::<N, FIRST>(b, t, i, dl.direction, dl.color, true);
    }
}

/// The kernel: lights outside (in three.js's order: point, spot, directional), lanes inside.
///
/// The direct sums start at +0: the first direct light adds its terms to +0 (`FIRST`) instead
/// of to sums cleared beforehand (the same bits, without the pass that clears them). A light
/// that adds nothing to a lane adds +0 to its sums, which keeps their bits: a round-to-nearest
/// sum of which one operand is not −0 is never −0. (Storing back a choice between the old and
/// the new sum instead is compiled to masked stores, which are slow on AMD's Zen.)
///
/// `t` is scratch ([`super::lanes::LightTerms`]): each light's terms overwrite it, lane by lane,
/// before its lobe pass reads them.
#[inline(always)]
pub(crate) fn shade_lanes<const N: usize>(lights: &LightSet, b: &mut Lanes<N>, t: &mut DirectTerms<N>) {
    let uniform = uniform_whole_exponent(b);
    let mut first = true;
    for pt in &lights.points {
        with_attenuation!(pt.falloff, |attenuation| by_first!(first, point_terms(b, t, pt, attenuation)));
        by_first!(first, add_specular(b, t, uniform));
        first = false;
    }
    for s in &lights.spots {
        with_attenuation!(s.falloff, |attenuation| by_first!(first, spot_terms(b, t, s, attenuation)));
        by_first!(first, add_specular(b, t, uniform));
        first = false;
    }
    for dl in &lights.directionals {
        by_first!(first, directional_terms(b, t, dl));
        by_first!(first, add_specular(b, t, uniform));
        first = false;
    }
    if first {
        // No direct light.
        b.diffuse = Soa3::ZERO;
        b.specular = Soa3::ZERO;
    }
    // Indirect diffuse: the ambient sum plus each hemisphere, then times the Lambert BRDF.
    for i in 0..N {
        b.ambient.set(i, lights.ambient);
    }
    for h in &lights.hemispheres {
        for i in 0..N {
            let w = 0.5 * b.normal.get(i).dot(h.direction) + 0.5;
            b.ambient.set(i, b.ambient.get(i) + h.ground.lerp(h.sky, w));
        }
    }
    for i in 0..N {
        b.ambient.set(i, b.ambient.get(i) * (b.base_color.get(i) * RECIPROCAL_PI));
    }
}

pub fn shade(m: &SurfaceMaterial, lights: &LightSet, p: &SurfacePoint) -> Components {
    if m.kind == MaterialKind::Basic {
        return Components { emissive: p.base_color, ..Components::ZERO };
    }
    shade_one(LightingModel::ThreeJs, m, lights, p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::{linear_to_srgb, quantize_u8};
    use crate::shading::lights::DirectionalLight;
    use crate::shading::transcendental::{pow, pow_whole, whole_exponent};

    fn head_on(kind: MaterialKind) -> Components {
        let m = SurfaceMaterial {
            kind,
            color: Vec3::ONE,
            emissive: Vec3::ZERO,
            specular: Vec3::splat(crate::color::srgb_to_linear(17.0 / 255.0)),
            shininess: 30.0,
            ka: 1.0,
            kd: 1.0,
            ks: 1.0,
        };
        let lights = LightSet {
            directionals: vec![DirectionalLight { color: Vec3::ONE, direction: Vec3::Z }],
            ..Default::default()
        };
        let p =
            SurfacePoint { position: Vec3::new(0.0, 0.0, -5.0), normal: Vec3::Z, view: Vec3::Z, base_color: Vec3::ONE };
        shade(&m, &lights, &p)
    }

    #[test]
    #[allow(clippy::approx_constant)] // 0.318310 is the figure SHADING.md quotes
    fn lambert_head_on_is_one_over_pi_byte_153() {
        let c = head_on(MaterialKind::Lambert);
        assert!((c.diffuse.x - 0.318310).abs() < 1e-6);
        assert_eq!(quantize_u8(linear_to_srgb(c.sum().x)), 153);
    }

    #[test]
    fn phong_worked_example_of_shading_md_t3_3() {
        // Default white Phong, N = L = V: diffuse 0.318310 + spec 0.007350 → byte 155.
        let c = head_on(MaterialKind::Phong);
        assert!((c.specular.x - 0.007350).abs() < 2e-6, "{}", c.specular.x);
        assert_eq!(quantize_u8(linear_to_srgb(c.sum().x)), 155);
    }

    /// `add_specular` against the plain loop over every lane, bit for bit.
    fn same_bits_as_the_plain_loop(b: &Lanes<64>, t: &DirectTerms<64>) -> Lanes<64> {
        let mut plain = b.clone();
        for i in 0..64 {
            let s = plain.shininess[i];
            // NH^s by the function the lane's own exponent picks, whatever its neighbours'.
            let n = whole_exponent(s);
            let power = if n != 0 { pow_whole(t.nh[i], n, u32::BITS) } else { pow(t.nh[i], s) };
            let d = RECIPROCAL_PI * (s * 0.5 + 1.0) * power;
            let lobe = t.irradiance.get(i) * (fresnel(plain.specular_color.get(i), t.vh[i]) * (0.25 * d));
            let specular = if plain.has_specular[i] { lobe } else { Vec3::ZERO };
            let ds = plain.specular.get(i);
            plain.specular.set(i, if t.on[i] { ds + specular } else { ds });
        }
        let bits = |l: &Lanes<64>| (0..64).map(|i| l.specular.get(i).to_array().map(f32::to_bits)).collect::<Vec<_>>();
        // With the lanes' shared exponent, as the kernel passes it, and without (each chunk's
        // exponents looked at).
        let mut skipped = b.clone();
        add_specular::<64, false>(&mut skipped, t, uniform_whole_exponent(b));
        assert_eq!(bits(&skipped), bits(&plain));
        let mut chunked = b.clone();
        add_specular::<64, false>(&mut chunked, t, None);
        assert_eq!(bits(&chunked), bits(&plain));
        skipped
    }

    #[test]
    fn skipping_lanes_that_face_away_keeps_the_bits_of_the_plain_loop() {
        let mut seed = 0x2545_F491u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 40) as f32 / (1u64 << 24) as f32
        };
        // Every lane faces away (±0 irradiance). Chunk 0 is skipped; chunks 1, 2 and 3 each
        // have one lane whose lobe factor is not certainly finite (a NaN vh, a huge shininess,
        // a huge f0), so they must not be.
        let mut b = Lanes::<64>::default();
        let mut t = DirectTerms::<64>::ZERO;
        for i in 0..64 {
            t.irradiance.set(i, Vec3::new(0.0, if i % 2 == 0 { -0.0 } else { 0.0 }, 0.0));
            (t.nh[i], t.vh[i], t.on[i], b.has_specular[i]) = (next(), next(), true, true);
            b.shininess[i] = 1e-4 + 100.0 * next();
            b.specular_color.set(i, Vec3::new(next(), next(), next()));
            b.specular.set(i, if i % 3 == 0 { Vec3::ZERO } else { Vec3::new(next(), next(), next()) });
        }
        // (NH = 1 so that the huge factors are not multiplied by NH^s = 0.)
        t.vh[20] = f32::NAN;
        (t.nh[37], b.shininess[37], b.specular_color.x[37]) = (1.0, 3e38, 100.0);
        (t.nh[55], b.shininess[55], b.specular_color.x[55]) = (1.0, 100.0, 3e38);
        b.whole_shininess = b.shininess.map(whole_exponent);
        b.lobe_bounded = std::array::from_fn(|i| lobe_is_bounded(b.shininess[i], b.specular_color.get(i)));
        let lit = same_bits_as_the_plain_loop(&b, &t);
        assert!((0..16).all(|i| adds_nothing(&b, &t, i)), "chunk 0 is skipped");
        for (chunk, lane) in [(1, 20), (2, 37), (3, 55)] {
            assert!(!adds_nothing(&b, &t, lane), "chunk {chunk} is not skipped");
            assert!(lit.specular.get(lane).x.is_nan(), "lane {lane}: 0 times a non-finite factor");
        }
        // Random lanes: lit, dark, unreached, without a lobe, mixed in every chunk.
        for i in 0..64 {
            let dark = next() < 0.5;
            let irradiance = if dark { Vec3::ZERO } else { Vec3::new(next(), next(), next()) };
            t.irradiance.set(i, irradiance);
            (t.nh[i], t.vh[i], t.on[i], b.has_specular[i]) = (next(), next(), next() < 0.9, next() < 0.9);
        }
        same_bits_as_the_plain_loop(&b, &t);
        // Whole exponents: chunk 0 all of them (30, 1, 1023, ...), chunk 1 every other lane,
        // chunks 2 and 3 none but one (just past WHOLE_MAX, and 0, are not whole ones).
        for i in 0..64 {
            b.shininess[i] = match i {
                0..=15 => [30.0, 1.0, 1023.0, 2.0, 50.0, 7.0, 100.0, 512.0][i % 8],
                16..=31 if i % 2 == 0 => (i * 5) as f32,
                40 => 200.0,
                41 => 1024.0,
                42 => 0.0,
                _ => 0.5 + 60.0 * next(),
            };
        }
        b.whole_shininess = b.shininess.map(whole_exponent);
        b.lobe_bounded = std::array::from_fn(|i| lobe_is_bounded(b.shininess[i], b.specular_color.get(i)));
        same_bits_as_the_plain_loop(&b, &t);
        // One whole exponent in every lane (one material): raised without looking at each
        // chunk's exponents — 1, three.js's default 30, the bench's 50, the largest.
        for n in [1.0, 30.0, 50.0, 1023.0] {
            b.shininess = [n; 64];
            b.whole_shininess = b.shininess.map(whole_exponent);
            b.lobe_bounded = std::array::from_fn(|i| lobe_is_bounded(b.shininess[i], b.specular_color.get(i)));
            assert_eq!(uniform_whole_exponent(&b), Some(n as u32));
            same_bits_as_the_plain_loop(&b, &t);
        }
    }

    #[test]
    fn basic_is_its_colour_as_emitted() {
        let c = head_on(MaterialKind::Basic);
        assert_eq!(c.emissive, Vec3::ONE);
        assert_eq!(c.diffuse + c.ambient + c.specular, Vec3::ZERO);
    }
}
