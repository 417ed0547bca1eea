//! The textbook model (SHADING.md part A): the lecture's formulas, on colour values as given.
//!
//! ```text
//! ambient  = ka · M ⊙ I_a
//! diffuse  = Σ kd · M ⊙ C_l · a_l · s_l · max(0, N·L)
//! specular = Σ ks · S ⊙ C_l · a_l · s_l · max(0, R·V)^α     where N·L > 0,  R = 2(N·L)N − L
//! emitted  = E · emissiveIntensity
//! ```
//! Nothing is decoded, encoded or clamped here; resolve clips the sum per channel.

use super::lanes::{by_first, shade_one, shininess_powers, sum_so_far, uniform_whole_exponent, Lanes, Soa3, POW_CHUNK};
use super::lights::{with_attenuation, LightSet, SurfaceMaterial};
use super::{spot_factor, Components, SurfacePoint};
use crate::scene::{LightingModel, MaterialKind};
use glam::Vec3;

/// What one light leaves of each lane for [`add_direct`]: its radiance there, N·L, whether the lane gets anything of it (`lit`: N·L > 0 — or NaN, the
/// scalar rule being `N·L ≤ 0 → nothing` — and the light reaches it, which outside a spot's
/// cone it does not), and `max(0, R·V)`.
pub(crate) struct Incident<const N: usize> {
    radiance: Soa3<N>,
    nl: [f32; N],
    lit: [bool; N],
    rv: [f32; N],
}

impl<const N: usize> Incident<N> {
    pub(super) const ZERO: Self = Incident { radiance: Soa3::ZERO, nl: [0.0; N], lit: [false; N], rv: [0.0; N] };

    /// An incident light no lane could have left: NaN everywhere, every lane lit (for the
    /// tests that the kernel never reads what the scratch held before).
    #[cfg(test)]
    pub(super) fn poisoned() -> Self {
        let nan = [f32::NAN; N];
        Incident { radiance: Soa3 { x: nan, y: nan, z: nan }, nl: nan, lit: [true; N], rv: nan }
    }

    /// Records lane `i`'s light, unit `l` toward it, with R = 2(N·L)N − L.
    #[inline(always)]
    fn set(&mut self, b: &Lanes<N>, i: usize, l: Vec3, radiance: Vec3, on: bool) {
        let (n, v) = (b.normal.get(i), b.view.get(i));
        let nl = n.dot(l);
        let r = 2.0 * nl * n - l;
        let rv = r.dot(v);
        self.rv[i] = if rv > 0.0 { rv } else { 0.0 }; // f32::max(rv, 0), NaN → 0
        self.radiance.set(i, radiance);
        self.nl[i] = nl;
        self.lit[i] = on & ((nl > 0.0) | nl.is_nan());
    }
}

/// Adds every lane's share of the light `t` was filled for: first the `max(0, R·V)^α` of
/// each chunk of lanes that has a lit one (a chunk with none adds nothing, whatever its
/// powers: a surface's back to a light comes in whole patches), then the terms of the lit
/// lanes (to +0 for the kernel's first direct light, `FIRST`). `uniform`: the lanes' one whole
/// exponent, when they share one ([`uniform_whole_exponent`]).
#[inline(always)]
fn add_direct<const N: usize, const FIRST: bool>(b: &mut Lanes<N>, t: &Incident<N>, uniform: Option<u32>) {
    let mut powers = [0.0f32; N];
    for start in (0..N).step_by(POW_CHUNK) {
        let lanes = start..(start + POW_CHUNK).min(N);
        if !t.lit[lanes.clone()].iter().fold(false, |any, &lit| any | lit) {
            continue;
        }
        let chunk = shininess_powers(b, &t.rv, lanes.clone(), uniform);
        powers[lanes.clone()].copy_from_slice(&chunk[..lanes.len()]);
    }
    for (i, &power) in powers.iter().enumerate() {
        let (nl, radiance) = (t.nl[i], t.radiance.get(i));
        let diffuse = b.kd[i] * b.base_color.get(i) * radiance * nl;
        let lobe = b.ks[i] * b.specular_color.get(i) * radiance * power;
        let specular = if b.has_specular[i] & t.lit[i] { lobe } else { Vec3::ZERO };
        let diffuse = if t.lit[i] { diffuse } else { Vec3::ZERO };
        // An unlit lane adds +0, which keeps its sums' bits: they start at +0, and a
        // round-to-nearest sum of which one operand is not −0 is never −0. (Storing back a
        // choice between the old and the new sum is compiled to masked stores, slow on Zen.)
        b.diffuse.set(i, sum_so_far::<N, FIRST>(&b.diffuse, i) + diffuse);
        b.specular.set(i, sum_so_far::<N, FIRST>(&b.specular, i) + specular);
    }
}

/// The kernel: lights outside (directional, point, spot, as the lecture lists them), lanes
/// inside. `t` is scratch ([`super::lanes::LightTerms`]): each light overwrites every lane's
/// entry before [`add_direct`] reads it.
#[inline(always)]
pub(crate) fn shade_lanes<const N: usize>(lights: &LightSet, b: &mut Lanes<N>, t: &mut Incident<N>) {
    // The ambient light: the ambient sum plus each hemisphere.
    for i in 0..N {
        b.ambient.set(i, lights.ambient);
    }
    for h in &lights.hemispheres {
        for i in 0..N {
            let w = 0.5 * b.normal.get(i).dot(h.direction) + 0.5;
            b.ambient.set(i, b.ambient.get(i) + h.ground.lerp(h.sky, w));
        }
    }
    // The direct sums start at +0: the first direct light adds its terms to +0.
    let uniform = uniform_whole_exponent(b);
    let mut first = true;
    for d in &lights.directionals {
        for i in 0..N {
            t.set(b, i, d.direction, d.color, true);
        }
        by_first!(first, add_direct(b, t, uniform));
        first = false;
    }
    for pt in &lights.points {
        with_attenuation!(pt.falloff, |attenuation| {
            for i in 0..N {
                let to_light = pt.position - b.position.get(i);
                let dist = to_light.length();
                t.set(b, i, to_light / dist, pt.color * attenuation(dist), true);
            }
        });
        by_first!(first, add_direct(b, t, uniform));
        first = false;
    }
    for s in &lights.spots {
        with_attenuation!(s.falloff, |attenuation| {
            for i in 0..N {
                let to_light = s.position - b.position.get(i);
                let dist = to_light.length();
                let l = to_light / dist;
                let cone = spot_factor(s.cone_cos, s.penumbra_cos, l.dot(s.direction));
                t.set(b, i, l, s.color * attenuation(dist) * cone, cone > 0.0);
            }
        });
        by_first!(first, add_direct(b, t, uniform));
        first = false;
    }
    if first {
        // No direct light.
        b.diffuse = Soa3::ZERO;
        b.specular = Soa3::ZERO;
    }
    for i in 0..N {
        b.ambient.set(i, b.ka[i] * b.base_color.get(i) * b.ambient.get(i));
    }
}

pub fn shade(m: &SurfaceMaterial, lights: &LightSet, p: &SurfacePoint) -> Components {
    if m.kind == MaterialKind::Basic {
        return Components { emissive: p.base_color, ..Components::ZERO };
    }
    shade_one(LightingModel::Textbook, m, lights, p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shading::lights::{DirectionalLight, Falloff, PointLight};

    fn phong(color: Vec3, specular: Vec3, shininess: f32) -> SurfaceMaterial {
        SurfaceMaterial {
            kind: MaterialKind::Phong,
            color,
            emissive: Vec3::ZERO,
            specular,
            shininess,
            ka: 1.0,
            kd: 1.0,
            ks: 1.0,
        }
    }

    fn facing(normal: Vec3) -> SurfacePoint {
        SurfacePoint { position: Vec3::ZERO, normal, view: Vec3::Z, base_color: Vec3::new(0.5, 0.25, 1.0) }
    }

    #[test]
    fn diffuse_is_cosine_weighted_and_specular_follows_the_reflection() {
        let m = phong(Vec3::new(0.5, 0.25, 1.0), Vec3::ONE, 10.0);
        let l = Vec3::new(0.0, 0.6, 0.8);
        let lights =
            LightSet { directionals: vec![DirectionalLight { color: Vec3::ONE, direction: l }], ..Default::default() };
        let c = shade(&m, &lights, &facing(Vec3::Z));
        assert!((c.diffuse - Vec3::new(0.5, 0.25, 1.0) * 0.8).length() < 1e-6);
        // R = 2(N·L)N − L = (0, −0.6, 0.8); R·V = 0.8.
        assert!((c.specular - Vec3::splat(0.8f32.powf(10.0))).length() < 1e-6);
        assert_eq!(c.ambient, Vec3::ZERO);
    }

    #[test]
    fn light_behind_the_surface_gives_nothing_even_with_shininess_zero() {
        let m = phong(Vec3::ONE, Vec3::ONE, 0.0);
        let lights = LightSet {
            directionals: vec![DirectionalLight { color: Vec3::ONE, direction: -Vec3::Z }],
            ..Default::default()
        };
        let c = shade(&m, &lights, &facing(Vec3::Z));
        assert_eq!(c.diffuse + c.specular, Vec3::ZERO);
        // In front, 0^0 = 1: a constant highlight.
        let lights = LightSet {
            directionals: vec![DirectionalLight { color: Vec3::ONE, direction: Vec3::X }],
            ..Default::default()
        };
        let c = shade(&m, &lights, &facing(Vec3::new(0.6, 0.0, 0.8)));
        assert!((c.specular - Vec3::ONE).length() < 1e-6);
    }

    #[test]
    fn point_light_attenuation_and_ambient_coefficient() {
        let mut m = phong(Vec3::ONE, Vec3::ZERO, 1.0);
        m.ka = 0.5;
        let lights = LightSet {
            ambient: Vec3::splat(0.4),
            points: vec![PointLight {
                color: Vec3::ONE,
                position: Vec3::new(0.0, 0.0, 2.0),
                falloff: Falloff::Polynomial([1.0, 0.0, 0.25]),
            }],
            ..Default::default()
        };
        let mut p = facing(Vec3::Z);
        p.base_color = Vec3::ONE;
        let c = shade(&m, &lights, &p);
        assert!((c.diffuse - Vec3::splat(0.5)).length() < 1e-6); // 1 / (1 + 0.25·4)
        assert!((c.ambient - Vec3::splat(0.2)).length() < 1e-6);
    }
}
