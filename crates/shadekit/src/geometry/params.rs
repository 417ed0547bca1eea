//! The parameters of the primitive generators, with three.js r187's names and defaults.
//!
//! Angles are radians here, as in three.js's API; the scene loaders convert the files' degrees
//! with `deg / 180 · π`, which is exact for 90, 180 and 360 (so `thetaLength: 180` is exactly π
//! and the pole rules of SHADING.md §T9 fire as they do in three.js).

use std::f64::consts::PI;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereGeometry {
    pub radius: f64,
    pub width_segments: u32,
    pub height_segments: u32,
    pub phi_start: f64,
    pub phi_length: f64,
    pub theta_start: f64,
    pub theta_length: f64,
}

impl Default for SphereGeometry {
    fn default() -> Self {
        SphereGeometry {
            radius: 1.0,
            width_segments: 32,
            height_segments: 16,
            phi_start: 0.0,
            phi_length: 2.0 * PI,
            theta_start: 0.0,
            theta_length: PI,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxGeometry {
    pub width: f64,
    pub height: f64,
    pub depth: f64,
    pub width_segments: u32,
    pub height_segments: u32,
    pub depth_segments: u32,
}

impl Default for BoxGeometry {
    fn default() -> Self {
        BoxGeometry { width: 1.0, height: 1.0, depth: 1.0, width_segments: 1, height_segments: 1, depth_segments: 1 }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneGeometry {
    pub width: f64,
    pub height: f64,
    pub width_segments: u32,
    pub height_segments: u32,
}

impl Default for PlaneGeometry {
    fn default() -> Self {
        PlaneGeometry { width: 1.0, height: 1.0, width_segments: 1, height_segments: 1 }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CylinderGeometry {
    pub radius_top: f64,
    pub radius_bottom: f64,
    pub height: f64,
    pub radial_segments: u32,
    pub height_segments: u32,
    pub open_ended: bool,
    pub theta_start: f64,
    pub theta_length: f64,
}

impl Default for CylinderGeometry {
    fn default() -> Self {
        CylinderGeometry {
            radius_top: 1.0,
            radius_bottom: 1.0,
            height: 1.0,
            radial_segments: 32,
            height_segments: 1,
            open_ended: false,
            theta_start: 0.0,
            theta_length: 2.0 * PI,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorusKnotGeometry {
    pub radius: f64,
    pub tube: f64,
    pub tubular_segments: u32,
    pub radial_segments: u32,
    pub p: f64,
    pub q: f64,
}

impl Default for TorusKnotGeometry {
    fn default() -> Self {
        TorusKnotGeometry { radius: 1.0, tube: 0.4, tubular_segments: 64, radial_segments: 8, p: 2.0, q: 3.0 }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IcosahedronGeometry {
    pub radius: f64,
    pub detail: u32,
}

impl Default for IcosahedronGeometry {
    fn default() -> Self {
        IcosahedronGeometry { radius: 1.0, detail: 0 }
    }
}
