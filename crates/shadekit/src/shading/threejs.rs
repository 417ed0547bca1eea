//! The threejs model (SHADING.md part T): what three.js r187 computes, in linear light.
//!
//! Lambert: `directDiffuse = Σ NL·C_att ⊙ diffuse/π`, `indirectDiffuse = (ambient + Σ hemi) ⊙
//! diffuse/π`. Phong adds three.js's normalised Blinn-Phong with the exp2 Fresnel-Schlick:
//! `NL·C_att ⊙ F(VH) · (s/2 + 1)/π · NH^s / 4`. Lights are visited in three.js's order
//! (point, spot, directional) so the float sums round as the shader's do. The result maps to
//! [`Components`] as ambient = indirect diffuse, diffuse = direct diffuse,
//! specular = direct specular, emissive = total emissive radiance.

use super::lights::{LightSet, SurfaceMaterial};
use super::{spot_factor, Components, SurfacePoint};
use crate::scene::MaterialKind;
use glam::Vec3;

const RECIPROCAL_PI: f32 = std::f32::consts::FRAC_1_PI;

/// `F_Schlick(f0, f90 = 1, dotVH)` in three.js's exp2 form.
#[inline(always)]
fn fresnel(f0: Vec3, vh: f32) -> Vec3 {
    let f = ((-5.55473 * vh - 6.98316) * vh).exp2();
    f0 * (1.0 - f) + Vec3::splat(f)
}

#[inline(always)]
fn blinn_phong(l: Vec3, v: Vec3, n: Vec3, specular: Vec3, shininess: f32) -> Vec3 {
    let h = (l + v).normalize();
    let nh = n.dot(h).clamp(0.0, 1.0);
    let vh = v.dot(h).clamp(0.0, 1.0);
    let g = 0.25;
    let d = RECIPROCAL_PI * (shininess * 0.5 + 1.0) * nh.powf(shininess);
    fresnel(specular, vh) * (g * d)
}

/// One direct light's contribution, `(diffuse, specular)`, for unit `l` toward the light.
#[inline(always)]
fn direct(m: &SurfaceMaterial, p: &SurfacePoint, brdf_lambert: Vec3, l: Vec3, color: Vec3) -> (Vec3, Vec3) {
    let nl = p.normal.dot(l).clamp(0.0, 1.0);
    let irradiance = nl * color;
    let specular = if m.kind == MaterialKind::Phong {
        irradiance * blinn_phong(l, p.view, p.normal, m.specular, m.shininess)
    } else {
        Vec3::ZERO
    };
    (irradiance * brdf_lambert, specular)
}

pub fn shade(m: &SurfaceMaterial, lights: &LightSet, p: &SurfacePoint) -> Components {
    let diffuse_color = p.base_color;
    if m.kind == MaterialKind::Basic {
        return Components { emissive: diffuse_color, ..Components::ZERO };
    }
    let brdf_lambert = diffuse_color * RECIPROCAL_PI;
    let mut direct_diffuse = Vec3::ZERO;
    let mut direct_specular = Vec3::ZERO;
    for pt in &lights.points {
        let lv = pt.position - p.position;
        let d = lv.length();
        let (dd, ds) = direct(m, p, brdf_lambert, lv.normalize(), pt.color * pt.falloff.at(d));
        direct_diffuse += dd;
        direct_specular += ds;
    }
    for s in &lights.spots {
        let lv = s.position - p.position;
        let d = lv.length();
        let l = lv.normalize();
        let cone = spot_factor(s.cone_cos, s.penumbra_cos, l.dot(s.direction));
        if cone > 0.0 {
            let (dd, ds) = direct(m, p, brdf_lambert, l, s.color * cone * s.falloff.at(d));
            direct_diffuse += dd;
            direct_specular += ds;
        }
    }
    for dl in &lights.directionals {
        let (dd, ds) = direct(m, p, brdf_lambert, dl.direction, dl.color);
        direct_diffuse += dd;
        direct_specular += ds;
    }
    let mut irradiance = lights.ambient;
    for h in &lights.hemispheres {
        let w = 0.5 * p.normal.dot(h.direction) + 0.5;
        irradiance += h.ground.lerp(h.sky, w);
    }
    Components {
        ambient: irradiance * brdf_lambert,
        diffuse: direct_diffuse,
        specular: direct_specular,
        emissive: m.emissive,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::{linear_to_srgb, quantize_u8};
    use crate::shading::lights::DirectionalLight;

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

    #[test]
    fn basic_is_its_colour_as_emitted() {
        let c = head_on(MaterialKind::Basic);
        assert_eq!(c.emissive, Vec3::ONE);
        assert_eq!(c.diffuse + c.ambient + c.specular, Vec3::ZERO);
    }
}
