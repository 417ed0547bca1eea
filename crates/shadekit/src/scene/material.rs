//! Materials: three.js's MeshBasic/Lambert/Phong/Standard fields plus the textbook coefficients.

use crate::color::Rgb;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MaterialKind {
    Basic,
    Lambert,
    Phong,
    Standard,
}

/// Which faces draw (SHADING.md §S: front = counter-clockwise on screen).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Front,
    Back,
    Double,
}

/// Shading frequency (SHADING.md §S).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shading {
    Flat,
    Gouraud,
    Phong,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: Option<String>,
    pub kind: MaterialKind,
    /// sRGB-encoded, like every colour here.
    pub color: Rgb,
    pub opacity: f32,
    pub transparent: bool,
    pub side: Side,
    pub vertex_colors: bool,
    pub emissive: Rgb,
    pub emissive_intensity: f32,
    pub shading: Shading,
    pub specular: Rgb,
    pub shininess: f32,
    pub ka: f32,
    pub kd: f32,
    pub ks: f32,
    pub roughness: f32,
    pub metalness: f32,
    /// three.js `material.visible`: an invisible material draws nothing.
    pub visible: bool,
}

impl Material {
    /// A material of `kind` with every default of DESIGN.md §4.
    pub fn new(kind: MaterialKind) -> Self {
        Material {
            name: None,
            kind,
            color: Rgb::ONE,
            opacity: 1.0,
            transparent: false,
            side: Side::Front,
            vertex_colors: false,
            emissive: Rgb::ZERO,
            emissive_intensity: 1.0,
            shading: Shading::Phong,
            specular: Rgb::splat(17.0 / 255.0),
            shininess: 30.0,
            ka: 1.0,
            kd: 1.0,
            ks: 1.0,
            roughness: 1.0,
            metalness: 0.0,
            visible: true,
        }
    }

    /// Whether lights affect this material at all.
    pub fn is_lit(&self) -> bool {
        self.kind != MaterialKind::Basic
    }
}

impl Default for Material {
    fn default() -> Self {
        Material::new(MaterialKind::Basic)
    }
}
