//! The textbook model (SHADING.md part A): the lecture's formulas, on colour values as given.
//!
//! ```text
//! ambient  = ka · M ⊙ I_a
//! diffuse  = Σ kd · M ⊙ C_l · a_l · s_l · max(0, N·L)
//! specular = Σ ks · S ⊙ C_l · a_l · s_l · max(0, R·V)^α     where N·L > 0,  R = 2(N·L)N − L
//! emitted  = E · emissiveIntensity
//! ```
//! Nothing is decoded, encoded or clamped here; resolve clips the sum per channel.

use super::lights::{LightSet, SurfaceMaterial};
use super::{spot_factor, Components, SurfacePoint};
use crate::scene::MaterialKind;
use glam::Vec3;

/// One light's `(diffuse, specular)` for unit `l` toward it (nothing where N·L ≤ 0).
#[inline(always)]
fn direct(m: &SurfaceMaterial, p: &SurfacePoint, l: Vec3, radiance: Vec3) -> (Vec3, Vec3) {
    let n = p.normal;
    let nl = n.dot(l);
    if nl <= 0.0 {
        return (Vec3::ZERO, Vec3::ZERO);
    }
    let diffuse = m.kd * p.base_color * radiance * nl;
    let specular = if m.kind == MaterialKind::Phong {
        let r = 2.0 * nl * n - l;
        let rv = r.dot(p.view).max(0.0);
        m.ks * m.specular * radiance * rv.powf(m.shininess)
    } else {
        Vec3::ZERO
    };
    (diffuse, specular)
}

pub fn shade(m: &SurfaceMaterial, lights: &LightSet, p: &SurfacePoint) -> Components {
    let base = p.base_color;
    if m.kind == MaterialKind::Basic {
        return Components { emissive: base, ..Components::ZERO };
    }
    let mut ambient_light = lights.ambient;
    for h in &lights.hemispheres {
        let w = 0.5 * p.normal.dot(h.direction) + 0.5;
        ambient_light += h.ground.lerp(h.sky, w);
    }
    let mut diffuse = Vec3::ZERO;
    let mut specular = Vec3::ZERO;
    let mut add = |(d, s): (Vec3, Vec3)| {
        diffuse += d;
        specular += s;
    };
    for d in &lights.directionals {
        add(direct(m, p, d.direction, d.color));
    }
    for pt in &lights.points {
        let to_light = pt.position - p.position;
        let dist = to_light.length();
        add(direct(m, p, to_light / dist, pt.color * pt.falloff.at(dist)));
    }
    for s in &lights.spots {
        let to_light = s.position - p.position;
        let dist = to_light.length();
        let l = to_light / dist;
        let cone = spot_factor(s.cone_cos, s.penumbra_cos, l.dot(s.direction));
        if cone > 0.0 {
            add(direct(m, p, l, s.color * s.falloff.at(dist) * cone));
        }
    }
    Components { ambient: m.ka * base * ambient_light, diffuse, specular, emissive: m.emissive }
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
