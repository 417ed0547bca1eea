//! Lights and materials prepared for shading: view space, the model's working colour space.
//!
//! The render stage builds one [`LightSet`] per frame and one [`SurfaceMaterial`] per material,
//! so that the per-pixel code does no colour conversion and no matrix work. Vectors are
//! computed in f64 from the world-space scene and stored as f32, as three.js computes its light
//! uniforms on the CPU in double precision and uploads floats.

use crate::color::{srgb_to_linear_rgb, Rgb};
use crate::scene::{LightKind, LightingModel, Material, MaterialKind, Scene};
use glam::{DMat4, DVec3, Vec3};

/// A material's parameters in the working space of a model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceMaterial {
    pub kind: MaterialKind,
    /// Base (diffuse) colour.
    pub color: Vec3,
    /// `emissive · emissiveIntensity`.
    pub emissive: Vec3,
    pub specular: Vec3,
    /// three.js uses `max(shininess, 1e-4)`; the textbook model uses the value as given.
    pub shininess: f32,
    pub ka: f32,
    pub kd: f32,
    pub ks: f32,
}

impl SurfaceMaterial {
    pub fn new(m: &Material, model: LightingModel) -> Self {
        let conv = |c: Rgb| match model {
            LightingModel::Textbook => c,
            LightingModel::ThreeJs => srgb_to_linear_rgb(c),
        };
        SurfaceMaterial {
            kind: m.kind,
            color: conv(m.color),
            emissive: conv(m.emissive) * m.emissive_intensity,
            specular: conv(m.specular),
            shininess: match model {
                LightingModel::Textbook => m.shininess,
                LightingModel::ThreeJs => m.shininess.max(1e-4),
            },
            ka: m.ka,
            kd: m.kd,
            ks: m.ks,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HemisphereLight {
    pub sky: Vec3,
    pub ground: Vec3,
    /// Unit direction toward the sky, view space.
    pub direction: Vec3,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionalLight {
    pub color: Vec3,
    /// Unit vector toward the light, view space.
    pub direction: Vec3,
}

/// The falloff of a point or spot light, as the model reads it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Falloff {
    /// threejs: `1 / max(d^decay, 0.01)`, windowed by `distance` when > 0.
    Physical { distance: f32, decay: f32 },
    /// textbook: `1 / (k_c + k_l·d + k_q·d²)`.
    Polynomial([f32; 3]),
}

impl Falloff {
    #[inline]
    pub fn at(&self, d: f32) -> f32 {
        with_attenuation!(*self, |attenuation| attenuation(d))
    }
}

/// threejs: `1 / max(d^decay, 0.01)`, times the window `clamp(1 − (d/distance)⁴, 0, 1)²` when
/// `distance > 0` (selected, not branched on, so lane loops stay branch-free).
#[inline(always)]
pub(crate) fn physical_attenuation(d_decay: f32, d: f32, distance: f32) -> f32 {
    let a = uncut_attenuation(d_decay);
    let r = d / distance;
    let w = (1.0 - r * r * r * r).clamp(0.0, 1.0);
    if distance > 0.0 {
        a * (w * w)
    } else {
        a
    }
}

/// [`physical_attenuation`] of a light without a cutoff (`distance` not above 0), `1 /
/// max(d^decay, 0.01)`: the same value, without the window's division and powers, which a
/// lane loop computes before selecting them away.
#[inline(always)]
pub(crate) fn uncut_attenuation(d_decay: f32) -> f32 {
    let d_decay = if d_decay > 0.01 { d_decay } else { 0.01 }; // f32::max, NaN → 0.01
    1.0 / d_decay
}

/// `textbook`: `1 / (k_c + k_l·d + k_q·d²)`.
#[inline(always)]
pub(crate) fn polynomial_attenuation([kc, kl, kq]: [f32; 3], d: f32) -> f32 {
    1.0 / (kc + kl * d + kq * d * d)
}

/// Runs `$body` with `$att` bound to a closure `d ↦ attenuation at distance d` specialised to
/// the falloff's kind, so the choice (and the common exponents 0, 1, 2, computed exactly
/// rather than through `pow`, and three.js's default of no cutoff) is made once per light,
/// outside any loop over points.
macro_rules! with_attenuation {
    ($falloff:expr, |$att:ident| $body:expr) => {{
        use crate::shading::lights::{physical_attenuation, polynomial_attenuation, uncut_attenuation, Falloff};
        use crate::shading::transcendental::pow;
        match $falloff {
            // three.js's default for point and spot lights: the inverse square, no cutoff (its
            // test `distance > 0` fails, NaN included).
            Falloff::Physical { distance, decay } if decay == 2.0 && (distance <= 0.0 || distance.is_nan()) => {
                let $att = |d: f32| uncut_attenuation(d * d);
                $body
            }
            Falloff::Physical { distance, decay } if decay == 0.0 => {
                let $att = |d: f32| physical_attenuation(1.0, d, distance);
                $body
            }
            Falloff::Physical { distance, decay } if decay == 1.0 => {
                let $att = |d: f32| physical_attenuation(d, d, distance);
                $body
            }
            Falloff::Physical { distance, decay } if decay == 2.0 => {
                let $att = |d: f32| physical_attenuation(d * d, d, distance);
                $body
            }
            Falloff::Physical { distance, decay } => {
                let $att = |d: f32| physical_attenuation(pow(d, decay), d, distance);
                $body
            }
            Falloff::Polynomial(k) => {
                let $att = |d: f32| polynomial_attenuation(k, d);
                $body
            }
        }
    }};
}
pub(crate) use with_attenuation;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    pub color: Vec3,
    /// View-space position.
    pub position: Vec3,
    pub falloff: Falloff,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpotLight {
    pub color: Vec3,
    pub position: Vec3,
    /// Unit axis from the target toward the light, view space.
    pub direction: Vec3,
    pub cone_cos: f32,
    pub penumbra_cos: f32,
    pub falloff: Falloff,
}

/// Every light of a scene, in view space, colours times intensity in the working space.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LightSet {
    /// Sum of the ambient lights.
    pub ambient: Vec3,
    pub hemispheres: Vec<HemisphereLight>,
    pub directionals: Vec<DirectionalLight>,
    pub points: Vec<PointLight>,
    pub spots: Vec<SpotLight>,
}

impl LightSet {
    /// Puts the scene's lights into the view space of `view` (world → view).
    pub fn new(scene: &Scene, view: &DMat4, model: LightingModel) -> Self {
        let mut set = LightSet::default();
        let to_dir = |d: DVec3| view.transform_vector3(d).normalize_or_zero().as_vec3();
        let to_point = |p: DVec3| view.transform_point3(p).as_vec3();
        for light in &scene.lights {
            let conv = |c: Rgb| match model {
                LightingModel::Textbook => c,
                LightingModel::ThreeJs => srgb_to_linear_rgb(c),
            };
            let color = conv(light.color) * light.intensity;
            let falloff = |distance: f32, decay: f32, attenuation: [f32; 3]| match model {
                LightingModel::Textbook => Falloff::Polynomial(attenuation),
                LightingModel::ThreeJs => Falloff::Physical { distance, decay },
            };
            match &light.kind {
                LightKind::Ambient => set.ambient += color,
                LightKind::Hemisphere { ground, position } => set.hemispheres.push(HemisphereLight {
                    sky: color,
                    ground: conv(*ground) * light.intensity,
                    direction: to_dir(*position),
                }),
                LightKind::Directional { position, target } => {
                    set.directionals.push(DirectionalLight { color, direction: to_dir(*position - *target) })
                }
                LightKind::Point { position, distance, decay, attenuation } => set.points.push(PointLight {
                    color,
                    position: to_point(*position),
                    falloff: falloff(*distance, *decay, *attenuation),
                }),
                LightKind::Spot { position, target, angle, penumbra, distance, decay, attenuation } => {
                    let angle = *angle;
                    set.spots.push(SpotLight {
                        color,
                        position: to_point(*position),
                        direction: to_dir(*position - *target),
                        cone_cos: angle.cos() as f32,
                        penumbra_cos: (angle * (1.0 - *penumbra as f64)).cos() as f32,
                        falloff: falloff(*distance, *decay, *attenuation),
                    })
                }
            }
        }
        set
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn physical_falloff_is_inverse_square_floored_and_windowed() {
        let f = Falloff::Physical { distance: 0.0, decay: 2.0 };
        assert!((f.at(2.0) - 0.25).abs() < 1e-7);
        assert_eq!(f.at(0.01), 100.0); // max(d², 0.01) floors the gain at 100
        let w = Falloff::Physical { distance: 4.0, decay: 0.0 };
        assert_eq!(w.at(4.0), 0.0);
        assert!((w.at(2.0) - (1.0f32 - 1.0 / 16.0).powi(2)).abs() < 1e-7);
    }

    #[test]
    fn no_cutoff_is_the_windowed_formula_without_the_window() {
        // Distances from 10⁻⁴ to 10⁶ in 1 % steps and their neighbours, those where d² meets
        // the 0.01 floor, and the non-finite ones; every cutoff that three.js takes as none.
        let mut ds = vec![0.0, 0.1f32.next_down(), 0.1, 0.1f32.next_up(), f32::INFINITY, f32::NAN];
        let mut d = 1e-4f32;
        while d < 1e6 {
            ds.extend([d, d.next_up()]);
            d *= 1.01;
        }
        for distance in [0.0, -0.0, -3.0, f32::NAN, f32::NEG_INFINITY] {
            for &d in &ds {
                let general = physical_attenuation(d * d, d, distance);
                assert_eq!(uncut_attenuation(d * d).to_bits(), general.to_bits(), "d {d}, distance {distance}");
                let f = Falloff::Physical { distance, decay: 2.0 };
                assert_eq!(f.at(d).to_bits(), general.to_bits(), "d {d}, distance {distance}");
            }
        }
    }

    #[test]
    fn polynomial_falloff() {
        assert_eq!(Falloff::Polynomial([1.0, 0.0, 0.0]).at(7.0), 1.0);
        assert!((Falloff::Polynomial([1.0, 0.5, 0.25]).at(2.0) - 1.0 / 3.0).abs() < 1e-7);
    }
}
