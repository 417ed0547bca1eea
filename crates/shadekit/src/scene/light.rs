//! Lights, in world space, with three.js's parameters (SHADING.md §A.2, §T2).

use crate::color::Rgb;
use glam::DVec3;

#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    /// sRGB-encoded.
    pub color: Rgb,
    pub intensity: f32,
    pub kind: LightKind,
}

#[derive(Clone, Debug, PartialEq)]
pub enum LightKind {
    Ambient,
    /// Sky colour is [`Light::color`]; only the direction of `position` from the origin matters.
    Hemisphere {
        ground: Rgb,
        position: DVec3,
    },
    Directional {
        position: DVec3,
        target: DVec3,
    },
    Point {
        position: DVec3,
        /// threejs model: range window, 0 = infinite.
        distance: f32,
        /// threejs model: falloff exponent.
        decay: f32,
        /// textbook model: `[k_c, k_l, k_q]`.
        attenuation: [f32; 3],
    },
    Spot {
        position: DVec3,
        target: DVec3,
        /// Half-angle of the cone, **radians** (three.js's unit), in (0, π/2]. Native files give
        /// degrees; their loader converts.
        angle: f64,
        penumbra: f32,
        distance: f32,
        decay: f32,
        attenuation: [f32; 3],
    },
}
