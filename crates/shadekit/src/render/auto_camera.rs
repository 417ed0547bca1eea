//! The automatic view for scenes without a camera: frame the bounding sphere of everything that
//! is drawn, from a fixed three-quarter angle.
//!
//! The camera is a 50° perspective camera looking at the sphere's centre from azimuth 30°
//! (toward +X from +Z) and elevation 20°, far enough that the sphere fits the narrower image
//! axis with 5 % margin; near and far bracket the sphere.

use crate::scene::{look_at_matrix, Camera, Projection, Scene};
use glam::DVec3;

const FOV_DEGREES: f64 = 50.0;

pub fn auto_camera(scene: &Scene, aspect: f64) -> Camera {
    let (center, radius) = bounding_sphere(scene).unwrap_or((DVec3::ZERO, 1.0));
    let radius = if radius > 0.0 { radius } else { 1.0 };
    let half_v = (FOV_DEGREES / 2.0).to_radians();
    // The horizontal half-angle is narrower than the vertical one when aspect < 1.
    let half = half_v.tan().min(half_v.tan() * aspect).atan();
    let distance = radius * 1.05 / half.sin();
    let (az, el) = (30f64.to_radians(), 20f64.to_radians());
    let dir = DVec3::new(el.cos() * az.sin(), el.sin(), el.cos() * az.cos());
    let eye = center + dir * distance;
    let near = (distance - radius * 1.5).max(distance * 1e-3);
    let far = distance + radius * 1.5;
    Camera {
        projection: Projection::Perspective { fov: FOV_DEGREES, near, far, aspect: None, zoom: 1.0 },
        world: look_at_matrix(eye, center, DVec3::Y),
    }
}

/// Centre of the world-space bounding box of all drawn vertices and the largest distance from it.
fn bounding_sphere(scene: &Scene) -> Option<(DVec3, f64)> {
    let mut min = DVec3::splat(f64::INFINITY);
    let mut max = DVec3::splat(f64::NEG_INFINITY);
    let mut points = Vec::new();
    scene.visit(|node, world| {
        if let Some(mesh) = node.geometry.and_then(|g| scene.geometries.get(g)) {
            for p in &mesh.positions {
                let w = world.transform_point3(p.as_dvec3());
                min = min.min(w);
                max = max.max(w);
                points.push(w);
            }
        }
    });
    if points.is_empty() {
        return None;
    }
    let center = (min + max) * 0.5;
    let radius = points.iter().map(|p| p.distance(center)).fold(0.0, f64::max);
    Some((center, radius))
}
