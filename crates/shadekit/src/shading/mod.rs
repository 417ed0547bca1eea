//! The lighting models: given a surface point, a material and the lights, the four reflection
//! components.
//!
//! Both models return [`Components`] — ambient, diffuse, specular and emitted kept apart — so
//! that Gouraud shading can interpolate them separately and every term can be written as its
//! own image. The caller (the render stage) sums, tone maps, encodes and clips them at resolve.
//! This module knows nothing about pixels or triangles: it evaluates one point at a time.
//!
//! * [`textbook`]: SHADING.md part A, the lecture's formulas on colour values as given.
//! * [`threejs`]: SHADING.md part T, what three.js r187's MeshLambert/MeshPhong shaders compute,
//!   in linear light.

pub mod lanes;
pub mod lights;
pub mod textbook;
pub mod threejs;
pub mod tonemap;
pub mod transcendental;

pub use lights::{LightSet, SurfaceMaterial};

use crate::scene::LightingModel;
use glam::Vec3;

/// The four terms of the reflection sum, per channel, not yet clipped.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Components {
    pub ambient: Vec3,
    pub diffuse: Vec3,
    pub specular: Vec3,
    pub emissive: Vec3,
}

impl Components {
    pub const ZERO: Components =
        Components { ambient: Vec3::ZERO, diffuse: Vec3::ZERO, specular: Vec3::ZERO, emissive: Vec3::ZERO };

    /// The sum in three.js's order, `directDiffuse + indirectDiffuse + directSpecular + emissive`
    /// (diffuse + ambient + specular + emitted), so the f32 rounding matches the shader's.
    pub fn sum(&self) -> Vec3 {
        self.diffuse + self.ambient + self.specular + self.emissive
    }
}

/// Where and how a surface is seen: all in view space.
#[derive(Clone, Copy, Debug)]
pub struct SurfacePoint {
    /// View-space position of the point.
    pub position: Vec3,
    /// Unit shading normal, already flipped for back faces.
    pub normal: Vec3,
    /// Unit vector toward the eye: `normalize(−P)`, or `(0, 0, 1)` for an orthographic camera.
    pub view: Vec3,
    /// Material colour times the vertex colour, in the model's working space.
    pub base_color: Vec3,
}

/// Evaluates `model` at one point.
pub fn shade(model: LightingModel, material: &SurfaceMaterial, lights: &LightSet, p: &SurfacePoint) -> Components {
    match model {
        LightingModel::Textbook => textbook::shade(material, lights, p),
        LightingModel::ThreeJs => threejs::shade(material, lights, p),
    }
}

/// GLSL `smoothstep`, with three.js's hard step when both edges are equal (SHADING.md §T2.5).
/// Both branches are evaluated and one selected, so a loop over points stays branch-free.
#[inline(always)]
pub(crate) fn spot_factor(cone_cos: f32, penumbra_cos: f32, c: f32) -> f32 {
    let hard = if c > cone_cos { 1.0 } else { 0.0 };
    let t = ((c - cone_cos) / (penumbra_cos - cone_cos)).clamp(0.0, 1.0);
    let smooth = t * t * (3.0 - 2.0 * t);
    if penumbra_cos <= cone_cos {
        hard
    } else {
        smooth
    }
}
