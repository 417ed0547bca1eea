//! Many surface points shaded at once: the models' inputs and outputs as structure-of-arrays.
//!
//! The per-pixel cost of a frame is the lighting maths, and it is the same arithmetic for
//! every point. [`Lanes`] holds `N` points column by column; the models' kernels loop over the
//! lights outside and the points inside, with no branch that depends on a point, so the inner
//! loops compile to SIMD instructions. Each lane runs exactly the scalar operations, in the
//! same order, and only correctly rounded IEEE operations are used (no fused multiply-add, no
//! approximate reciprocal, `pow`/`exp2` from [`super::transcendental`]), so a point's result
//! does not depend on its lane, on the batch it is in, or on the CPU — the one-point `shade`
//! functions are the same kernels with `N = 1`.
//!
//! [`shade_lanes`] picks the widest instruction set the CPU has at run time (AVX-512, AVX2,
//! SSE4.2 or NEON, else the target's baseline; see `simd_dispatch`); the results are the same
//! bits with each.

use super::lights::{LightSet, SurfaceMaterial};
use super::transcendental::{pow, pow_whole_lanes, pow_whole_uniform, whole_exponent};
use super::{textbook, threejs, Components, SurfacePoint};
use crate::scene::{LightingModel, MaterialKind};
use glam::Vec3;
use std::ops::Range;

/// Points per batch of the renderer. 128 rather than 64: a batch's fixed costs (lighting and
/// encoding calls, the runs' copies into the image) spread over twice the pixels, 3–4 % of a
/// Gouraud bunny frame on Zen 3; 256 gave nothing more (bench/NOTES.md).
pub const BATCH: usize = 128;

/// `N` vectors as three columns.
#[derive(Clone, Copy, Debug)]
pub struct Soa3<const N: usize> {
    pub x: [f32; N],
    pub y: [f32; N],
    pub z: [f32; N],
}

impl<const N: usize> Soa3<N> {
    pub const ZERO: Self = Soa3 { x: [0.0; N], y: [0.0; N], z: [0.0; N] };

    #[inline(always)]
    pub fn get(&self, i: usize) -> Vec3 {
        Vec3::new(self.x[i], self.y[i], self.z[i])
    }

    /// Sets lanes `r` to `v`.
    #[inline]
    pub fn fill(&mut self, r: std::ops::Range<usize>, v: Vec3) {
        self.x[r.clone()].fill(v.x);
        self.y[r.clone()].fill(v.y);
        self.z[r].fill(v.z);
    }

    #[inline(always)]
    pub fn set(&mut self, i: usize, v: Vec3) {
        self.x[i] = v.x;
        self.y[i] = v.y;
        self.z[i] = v.z;
    }
}

/// `N` surface points with their materials (inputs) and the lit terms (outputs).
///
/// Lanes `len..N` hold stale values; the kernels compute them too (it keeps the loops
/// branch-free) and the caller ignores them.
#[derive(Clone, Debug)]
pub struct Lanes<const N: usize> {
    pub len: usize,
    /// [`SurfacePoint`]'s fields.
    pub position: Soa3<N>,
    pub normal: Soa3<N>,
    pub view: Soa3<N>,
    pub base_color: Soa3<N>,
    /// The material's specular colour, exponent and whether it has a specular lobe (Phong).
    pub specular_color: Soa3<N>,
    pub shininess: [f32; N],
    /// `whole_exponent(shininess)`: the exponent as a whole number, or 0 when it is not one
    /// (kept beside it so that the kernels need not convert it per light).
    pub whole_shininess: [u32; N],
    pub has_specular: [bool; N],
    /// Whether the material's lobe factor other than `NH^s` is certainly finite (shininess ≤
    /// 1e30, |f0| ≤ 1e6: `threejs::lobe_is_bounded`), kept beside it so that the threejs
    /// kernel need not test the material per light and lane.
    pub lobe_bounded: [bool; N],
    /// The textbook model's coefficients.
    pub ka: [f32; N],
    pub kd: [f32; N],
    pub ks: [f32; N],
    /// Outputs: the lit terms (the emitted term is the material's, not computed here).
    pub ambient: Soa3<N>,
    pub diffuse: Soa3<N>,
    pub specular: Soa3<N>,
}

impl<const N: usize> Default for Lanes<N> {
    fn default() -> Self {
        Lanes {
            len: 0,
            position: Soa3::ZERO,
            normal: Soa3::ZERO,
            view: Soa3::ZERO,
            base_color: Soa3::ZERO,
            specular_color: Soa3::ZERO,
            shininess: [0.0; N],
            whole_shininess: [0; N],
            has_specular: [false; N],
            lobe_bounded: [false; N],
            ka: [0.0; N],
            kd: [0.0; N],
            ks: [0.0; N],
            ambient: Soa3::ZERO,
            diffuse: Soa3::ZERO,
            specular: Soa3::ZERO,
        }
    }
}

impl<const N: usize> Lanes<N> {
    pub fn is_full(&self) -> bool {
        self.len == N
    }

    /// Appends a point lit by a Lambert, Phong or Standard material; returns its lane.
    #[inline]
    pub fn push(&mut self, m: &SurfaceMaterial, p: &SurfacePoint) -> usize {
        let i = self.len;
        self.position.set(i, p.position);
        self.normal.set(i, p.normal);
        self.view.set(i, p.view);
        self.base_color.set(i, p.base_color);
        self.specular_color.set(i, m.specular);
        self.shininess[i] = m.shininess;
        self.whole_shininess[i] = whole_exponent(m.shininess);
        self.has_specular[i] = m.kind == MaterialKind::Phong;
        self.lobe_bounded[i] = threejs::lobe_is_bounded(m.shininess, m.specular);
        self.ka[i] = m.ka;
        self.kd[i] = m.kd;
        self.ks[i] = m.ks;
        self.len += 1;
        i
    }

    /// The material's fields of lanes `r` (what [`Self::push`] sets besides the point), for
    /// lanes whose points are set apart from it.
    pub fn fill_material(&mut self, r: Range<usize>, m: &SurfaceMaterial) {
        self.specular_color.fill(r.clone(), m.specular);
        self.shininess[r.clone()].fill(m.shininess);
        self.whole_shininess[r.clone()].fill(whole_exponent(m.shininess));
        self.has_specular[r.clone()].fill(m.kind == MaterialKind::Phong);
        self.lobe_bounded[r.clone()].fill(threejs::lobe_is_bounded(m.shininess, m.specular));
        self.ka[r.clone()].fill(m.ka);
        self.kd[r.clone()].fill(m.kd);
        self.ks[r].fill(m.ks);
    }

    /// Lane `i`'s result, with `emissive` as the emitted term.
    #[inline]
    pub fn components(&self, i: usize, emissive: Vec3) -> Components {
        Components {
            ambient: self.ambient.get(i),
            diffuse: self.diffuse.get(i),
            specular: self.specular.get(i),
            emissive,
        }
    }
}

/// What a kernel keeps of each lane between its passes over one light (the light's colour
/// there, its angles, whether it reaches the lane): scratch the caller keeps from batch to
/// batch. Each kernel writes every lane's entries for a light before it reads any, so what
/// they held before never reaches a result and they are not cleared (zeroing them per batch,
/// 2.7 KB for 128 lanes, had been 1.5 % of a lit bunny frame).
pub struct LightTerms<const N: usize> {
    pub(super) threejs: threejs::DirectTerms<N>,
    pub(super) textbook: textbook::Incident<N>,
}

impl<const N: usize> Default for LightTerms<N> {
    fn default() -> Self {
        LightTerms { threejs: threejs::DirectTerms::ZERO, textbook: textbook::Incident::ZERO }
    }
}

/// Lanes `shininess_powers` raises at a time (16: 8 or 32 are far slower, bench/NOTES.md).
pub const POW_CHUNK: usize = 16;

/// `x[i]^shininess[i]` of lanes `lanes` (at most [`POW_CHUNK`] of them; entry `i − start`):
/// by [`pow_whole`](super::transcendental::pow_whole) where the exponent is a whole number up
/// to [`WHOLE_MAX`](super::transcendental::WHOLE_MAX) (three.js's default 30 and most scenes'),
/// else by [`pow`]. Each lane gets the function its own exponent picks; a chunk whose lanes
/// all pick one computes only that one. The binary powering runs over the lanes as arrays
/// (bits outside, lanes inside), so it vectorises. `uniform`: every lane's whole exponent, when
/// the kernel has found that they share one ([`uniform_whole_exponent`]); the chunk is then
/// raised by it straight away, without looking at the lanes' exponents.
#[inline(always)]
pub(crate) fn shininess_powers<const N: usize>(
    b: &Lanes<N>,
    x: &[f32; N],
    lanes: Range<usize>,
    uniform: Option<u32>,
) -> [f32; POW_CHUNK] {
    let start = lanes.start;
    assert!(lanes.len() <= POW_CHUNK);
    if let Some(n) = uniform {
        let mut base = [0.0f32; POW_CHUNK];
        base[..lanes.len()].copy_from_slice(&x[lanes]);
        return pow_whole_uniform(base, n);
    }
    let mut whole = [0u32; POW_CHUNK];
    let mut base = [0.0f32; POW_CHUNK];
    let (mut all, mut any, mut widest) = (true, false, 0u32);
    let (first, mut uniform) = (b.whole_shininess[start], true);
    for i in lanes.clone() {
        let n = b.whole_shininess[i];
        (whole[i - start], base[i - start]) = (n, x[i]);
        (all, any, widest) = (all & (n != 0), any | (n != 0), widest | n);
        uniform &= n == first;
    }
    let mut powers = [0.0f32; POW_CHUNK];
    if !any {
        general_powers(b, x, lanes, &mut powers);
    } else if uniform {
        // One whole exponent (one material, most often): no per-lane choices.
        powers = pow_whole_uniform(base, first);
    } else {
        powers = pow_whole_lanes(base, whole, u32::BITS - widest.leading_zeros());
        if !all {
            let mut fractional = [0.0f32; POW_CHUNK];
            general_powers(b, x, lanes, &mut fractional);
            for k in 0..POW_CHUNK {
                powers[k] = if whole[k] != 0 { powers[k] } else { fractional[k] };
            }
        }
    }
    powers
}

/// The whole exponent every lane of `b` has (stale lanes included), if they have one: a batch of
/// one material, most often. The kernels find it once per batch and pass it to
/// [`shininess_powers`], which then skips its look at each chunk's exponents for each light (3 %
/// of a bunny frame); a lane's power is the same bits either way.
#[inline(always)]
pub(crate) fn uniform_whole_exponent<const N: usize>(b: &Lanes<N>) -> Option<u32> {
    let n = b.whole_shininess[0];
    let uniform = b.whole_shininess.iter().fold(true, |all, &m| all & (m == n));
    (uniform & (n != 0)).then_some(n)
}

/// `pow(x[i], shininess[i])` of lanes `lanes` into `powers` (entry `i − start`). A function,
/// not a closure in [`shininess_powers`]: the kernels' dispatched copies inline functions but
/// call closures compiled for the baseline (a textbook frame with a fractional shininess took
/// half as long again that way).
#[inline(always)]
fn general_powers<const N: usize>(b: &Lanes<N>, x: &[f32; N], lanes: Range<usize>, powers: &mut [f32; POW_CHUNK]) {
    let start = lanes.start;
    for i in lanes {
        powers[i - start] = pow(x[i], b.shininess[i]);
    }
}

/// Lane `i`'s sum of the lights before this one, +0 for the kernel's first direct light
/// (`FIRST`): the kernels' direct sums start at +0 without a pass clearing them.
#[inline(always)]
pub(crate) fn sum_so_far<const N: usize, const FIRST: bool>(sums: &Soa3<N>, i: usize) -> Vec3 {
    if FIRST {
        Vec3::ZERO
    } else {
        sums.get(i)
    }
}

/// `$f::<N, true>(args)` for the kernel's first direct light (`$first`), else
/// `$f::<N, false>(args)`: the kernels' passes over the lanes, compiled for both.
macro_rules! by_first {
    ($first:expr, $f:ident($($arg:expr),*)) => {
        if $first {
            $f::<N, true>($($arg),*)
        } else {
            $f::<N, false>($($arg),*)
        }
    };
}
pub(crate) use by_first;

/// Compiles the function it wraps once per instruction set the renderer uses — AVX-512, AVX2,
/// SSE4.2 (x86-64), NEON (aarch64), and the target's baseline — and picks the best one the CPU
/// has at run time (the `multiversion` crate). Everything the function inlines is compiled for
/// that set too, so the lane loops inside become that width of SIMD. The target list lives
/// here only.
macro_rules! simd_dispatch {
    ($(#[$attr:meta])* $vis:vis fn $($rest:tt)*) => {
        $(#[$attr])*
        #[multiversion::multiversion(targets(
            "x86_64+avx512f+avx512vl+avx512dq+avx512bw+avx2+fma+bmi1+bmi2+lzcnt+popcnt+sse4.2",
            "x86_64+avx2+fma+bmi1+bmi2+lzcnt+popcnt+sse4.2",
            "x86_64+sse4.2",
            "aarch64+neon",
        ))]
        $vis fn $($rest)*
    };
}
pub(crate) use simd_dispatch;

/// Shades every lane with `model` (the kernel compiled for the best instruction set here).
/// `terms` is the kernel's scratch ([`LightTerms`]), kept by the caller.
pub fn shade_lanes(model: LightingModel, lights: &LightSet, lanes: &mut Lanes<BATCH>, terms: &mut LightTerms<BATCH>) {
    match model {
        LightingModel::Textbook => textbook_lanes(lights, lanes, terms),
        LightingModel::ThreeJs => threejs_lanes(lights, lanes, terms),
    }
}

simd_dispatch! {
    fn threejs_lanes(lights: &LightSet, lanes: &mut Lanes<BATCH>, terms: &mut LightTerms<BATCH>) {
        threejs::shade_lanes(lights, lanes, &mut terms.threejs)
    }
}

simd_dispatch! {
    fn textbook_lanes(lights: &LightSet, lanes: &mut Lanes<BATCH>, terms: &mut LightTerms<BATCH>) {
        textbook::shade_lanes(lights, lanes, &mut terms.textbook)
    }
}

/// One point through the `N = 1` kernel of `model`.
pub fn shade_one(model: LightingModel, m: &SurfaceMaterial, lights: &LightSet, p: &SurfacePoint) -> Components {
    let mut lanes = Lanes::<1>::default();
    lanes.push(m, p);
    let mut terms = LightTerms::<1>::default();
    match model {
        LightingModel::Textbook => textbook::shade_lanes(lights, &mut lanes, &mut terms.textbook),
        LightingModel::ThreeJs => threejs::shade_lanes(lights, &mut lanes, &mut terms.threejs),
    }
    lanes.components(0, m.emissive)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shading::lights::{DirectionalLight, Falloff, HemisphereLight, PointLight, SpotLight};
    use crate::test_rng::Rng;

    /// Every kind of light and falloff the kernels specialise on.
    fn lights(model: LightingModel) -> LightSet {
        let falloffs = match model {
            // The cutoff's window with each exponent, and three.js's default (no cutoff, the
            // inverse square).
            LightingModel::ThreeJs => [(6.0, 0.0), (6.0, 1.0), (6.0, 2.0), (6.0, 1.7), (0.0, 2.0)]
                .map(|(distance, decay)| Falloff::Physical { distance, decay }),
            LightingModel::Textbook => {
                [[1.0, 0.2, 0.05], [1.0, 0.0, 0.0], [0.5, 0.1, 0.0], [1.0, 0.0, 0.3], [0.2, 0.0, 1.0]]
                    .map(Falloff::Polynomial)
            }
        };
        let mut set = LightSet {
            ambient: Vec3::new(0.1, 0.2, 0.3),
            hemispheres: vec![HemisphereLight {
                sky: Vec3::new(0.3, 0.4, 0.5),
                ground: Vec3::new(0.2, 0.1, 0.0),
                direction: Vec3::Y,
            }],
            directionals: vec![DirectionalLight { color: Vec3::ONE, direction: Vec3::new(0.6, 0.0, 0.8) }],
            ..Default::default()
        };
        for (i, falloff) in falloffs.into_iter().enumerate() {
            let position = Vec3::new(i as f32 - 1.5, 2.0, 1.0);
            set.points.push(PointLight { color: Vec3::new(0.9, 0.8, 0.7), position, falloff });
            set.spots.push(SpotLight {
                color: Vec3::new(0.5, 0.9, 0.4),
                position,
                direction: position.normalize(),
                cone_cos: 0.8,
                penumbra_cos: if i == 0 { 0.8 } else { 0.9 }, // a hard and a smooth edge
                falloff,
            });
        }
        set
    }

    /// A full batch of random points and materials: Phong and Lambert, whole and fractional
    /// exponents mixed — or, with `shininess`, every lane Phong with that exponent.
    fn random_batch(rng: &mut Rng, shininess: Option<f32>) -> (Lanes<BATCH>, Vec<(SurfaceMaterial, SurfacePoint)>) {
        let mut lanes = Lanes::<BATCH>::default();
        let mut inputs = Vec::new();
        while !lanes.is_full() {
            let m = SurfaceMaterial {
                kind: if rng.next() < 0.7 { MaterialKind::Phong } else { MaterialKind::Lambert },
                color: rng.vec(0.0, 1.0),
                emissive: Vec3::ZERO,
                specular: rng.vec(0.0, 1.0),
                shininess: if rng.next() < 0.5 { 1.0 + 100.0 * rng.next() } else { (1.0 + 100.0 * rng.next()).round() },
                ka: rng.next(),
                kd: rng.next(),
                ks: rng.next(),
            };
            let m = match shininess {
                Some(shininess) => SurfaceMaterial { kind: MaterialKind::Phong, shininess, ..m },
                None => m,
            };
            let position = rng.vec(-3.0, 3.0) - Vec3::Z * 4.0;
            let p = SurfacePoint {
                position,
                normal: rng.vec(-1.0, 1.0).normalize(),
                view: (-position).normalize(),
                base_color: rng.vec(0.0, 1.0),
            };
            lanes.push(&m, &p);
            inputs.push((m, p));
        }
        (lanes, inputs)
    }

    /// The bits of lanes' outputs.
    fn output_bits(lanes: &Lanes<BATCH>) -> Vec<[u32; 9]> {
        (0..BATCH)
            .map(|i| {
                let c = lanes.components(i, Vec3::ZERO);
                let mut bits = [0; 9];
                for (k, v) in [c.ambient, c.diffuse, c.specular].iter().enumerate() {
                    bits[3 * k..3 * k + 3].copy_from_slice(&v.to_array().map(f32::to_bits));
                }
                bits
            })
            .collect()
    }

    #[test]
    fn a_batch_gives_each_point_the_bits_of_the_one_point_kernel() {
        // A point alone has one whole exponent (when it has one), so the one-point kernel raises
        // by it without looking at the lanes' exponents, while a batch of mixed materials looks
        // at each chunk's; a batch of one whole exponent raises as the point does.
        let mut rng = Rng(11);
        for model in [LightingModel::ThreeJs, LightingModel::Textbook] {
            let set = lights(model);
            // (every lane's exponent, the batch's one whole exponent)
            let cases = [(None, None), (Some(30.0), Some(30)), (Some(7.0), Some(7)), (Some(12.5), None)];
            for k in 0..40 {
                let (shininess, whole) = cases[k % cases.len()];
                let (mut lanes, inputs) = random_batch(&mut rng, shininess);
                assert_eq!(uniform_whole_exponent(&lanes), whole);
                shade_lanes(model, &set, &mut lanes, &mut LightTerms::default());
                for (i, (m, p)) in inputs.iter().enumerate() {
                    let one = shade_one(model, m, &set, p);
                    let batch = lanes.components(i, m.emissive);
                    for (a, b) in
                        [(one.ambient, batch.ambient), (one.diffuse, batch.diffuse), (one.specular, batch.specular)]
                    {
                        assert_eq!(
                            a.to_array().map(f32::to_bits),
                            b.to_array().map(f32::to_bits),
                            "{model:?} lane {i}"
                        );
                    }
                }
            }
        }
    }

    impl<const N: usize> LightTerms<N> {
        fn poisoned() -> Self {
            LightTerms { threejs: threejs::DirectTerms::poisoned(), textbook: textbook::Incident::poisoned() }
        }
    }

    #[test]
    fn what_the_outputs_and_the_scratch_held_before_do_not_reach_the_results() {
        // The kernels start their sums at +0 without clearing the outputs first (the first
        // direct light adds to +0), and never clear their scratch: lanes and scratch holding
        // NaN from an earlier batch give the same bits as fresh ones — with many lights, with one directional light (chunks of lanes facing
        // away from it are skipped), and with no direct light at all.
        let mut rng = Rng(23);
        let one_directional = LightSet {
            ambient: Vec3::splat(0.1),
            directionals: vec![DirectionalLight { color: Vec3::ONE, direction: Vec3::Y }],
            ..Default::default()
        };
        let ambient_only = LightSet { ambient: Vec3::splat(0.2), ..Default::default() };
        for model in [LightingModel::ThreeJs, LightingModel::Textbook] {
            for set in [lights(model), one_directional.clone(), ambient_only.clone()] {
                for _ in 0..10 {
                    let (mut fresh, _) = random_batch(&mut rng, None);
                    // Lanes 16..32 face away from the directional light: a whole skipped chunk.
                    for i in 16..32 {
                        fresh.normal.set(i, -Vec3::Y);
                    }
                    let mut stale = fresh.clone();
                    for out in [&mut stale.ambient, &mut stale.diffuse, &mut stale.specular] {
                        out.fill(0..BATCH, Vec3::NAN);
                    }
                    shade_lanes(model, &set, &mut fresh, &mut LightTerms::default());
                    // Stale scratch too: the kernels' per-light terms are never read before
                    // they are written.
                    shade_lanes(model, &set, &mut stale, &mut LightTerms::poisoned());
                    assert_eq!(output_bits(&stale), output_bits(&fresh), "{model:?}");
                }
            }
        }
    }

    #[test]
    fn a_first_light_adding_minus_zero_gives_a_plus_zero_sum() {
        // A black base colour of −0 lit head-on: the diffuse share is −0, and a sum starting
        // at +0 is +0 after it (as the scalar rule: +0 + −0 = +0).
        let m = SurfaceMaterial {
            kind: MaterialKind::Lambert,
            color: Vec3::splat(-0.0),
            emissive: Vec3::ZERO,
            specular: Vec3::ZERO,
            shininess: 30.0,
            ka: 1.0,
            kd: 1.0,
            ks: 1.0,
        };
        let p = SurfacePoint {
            position: Vec3::new(0.0, 0.0, -5.0),
            normal: Vec3::Z,
            view: Vec3::Z,
            base_color: Vec3::splat(-0.0),
        };
        let set = LightSet {
            directionals: vec![DirectionalLight { color: Vec3::ONE, direction: Vec3::Z }],
            ..Default::default()
        };
        for model in [LightingModel::ThreeJs, LightingModel::Textbook] {
            let c = shade_one(model, &m, &set, &p);
            assert_eq!(c.diffuse.to_array().map(f32::to_bits), [0; 3], "{model:?}: +0, not −0");
        }
    }
}
