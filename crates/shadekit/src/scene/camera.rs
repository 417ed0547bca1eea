//! Cameras: a projection plus the camera's world matrix (three.js's `matrixWorld`).

use glam::{DMat4, DVec3, DVec4};

/// The projection of a camera, with three.js's parameters (SHADING.md §T6).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    Perspective {
        /// Vertical full angle, degrees.
        fov: f64,
        near: f64,
        far: f64,
        /// `None`: width / height of the image.
        aspect: Option<f64>,
        zoom: f64,
    },
    Orthographic {
        left: f64,
        right: f64,
        top: f64,
        bottom: f64,
        near: f64,
        far: f64,
        zoom: f64,
    },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub projection: Projection,
    /// Camera to world. The view matrix is its inverse.
    pub world: DMat4,
}

impl Camera {
    pub fn view_matrix(&self) -> DMat4 {
        self.world.inverse()
    }

    pub fn is_orthographic(&self) -> bool {
        matches!(self.projection, Projection::Orthographic { .. })
    }

    pub fn near_far(&self) -> (f64, f64) {
        match self.projection {
            Projection::Perspective { near, far, .. } | Projection::Orthographic { near, far, .. } => (near, far),
        }
    }

    /// The WebGL projection matrix (NDC z in [−1, 1]) for an image of `width / height` aspect.
    pub fn projection_matrix(&self, image_aspect: f64) -> DMat4 {
        match self.projection {
            Projection::Perspective { fov, near, far, aspect, zoom } => {
                let aspect = aspect.unwrap_or(image_aspect);
                let top = near * (fov.to_radians() * 0.5).tan() / zoom;
                let height = 2.0 * top;
                let width = aspect * height;
                let left = -0.5 * width;
                frustum(left, left + width, top, top - height, near, far)
            }
            Projection::Orthographic { left, right, top, bottom, near, far, zoom } => {
                let dx = (right - left) / (2.0 * zoom);
                let dy = (top - bottom) / (2.0 * zoom);
                let cx = (right + left) / 2.0;
                let cy = (top + bottom) / 2.0;
                orthographic(cx - dx, cx + dx, cy + dy, cy - dy, near, far)
            }
        }
    }
}

/// three.js `Matrix4.makePerspective` (WebGL clip space).
fn frustum(l: f64, r: f64, t: f64, b: f64, n: f64, f: f64) -> DMat4 {
    let x = 2.0 * n / (r - l);
    let y = 2.0 * n / (t - b);
    let a = (r + l) / (r - l);
    let bb = (t + b) / (t - b);
    let c = -(f + n) / (f - n);
    let d = -2.0 * f * n / (f - n);
    DMat4::from_cols(
        DVec4::new(x, 0.0, 0.0, 0.0),
        DVec4::new(0.0, y, 0.0, 0.0),
        DVec4::new(a, bb, c, -1.0),
        DVec4::new(0.0, 0.0, d, 0.0),
    )
}

/// three.js `Matrix4.makeOrthographic` (WebGL clip space).
fn orthographic(l: f64, r: f64, t: f64, b: f64, n: f64, f: f64) -> DMat4 {
    let w = 1.0 / (r - l);
    let h = 1.0 / (t - b);
    let p = 1.0 / (f - n);
    DMat4::from_cols(
        DVec4::new(2.0 * w, 0.0, 0.0, 0.0),
        DVec4::new(0.0, 2.0 * h, 0.0, 0.0),
        DVec4::new(0.0, 0.0, -2.0 * p, 0.0),
        DVec4::new(-(r + l) * w, -(t + b) * h, -(f + n) * p, 1.0),
    )
}

/// The world matrix of a camera at `eye` looking at `target` (three.js `Object3D.lookAt` for
/// cameras and lights: local −Z toward the target). `up` is used as three.js uses it, including
/// its fallback when `up` is parallel to the view direction.
pub fn look_at_matrix(eye: DVec3, target: DVec3, up: DVec3) -> DMat4 {
    let mut z = eye - target;
    if z.length_squared() == 0.0 {
        z.z = 1.0;
    }
    z = z.normalize();
    let mut x = up.cross(z);
    if x.length_squared() == 0.0 {
        // up and z are parallel: nudge z as three.js's Matrix4.lookAt does.
        if up.z.abs() == 1.0 {
            z.x += 0.0001;
        } else {
            z.z += 0.0001;
        }
        z = z.normalize();
        x = up.cross(z);
    }
    x = x.normalize();
    let y = z.cross(x);
    DMat4::from_cols(x.extend(0.0), y.extend(0.0), z.extend(0.0), eye.extend(1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn perspective_matches_three_js_check_values() {
        // SHADING.md §T6: fov 50, aspect 1.5, n 0.1, f 100.
        let cam = Camera {
            projection: Projection::Perspective { fov: 50.0, near: 0.1, far: 100.0, aspect: Some(1.5), zoom: 1.0 },
            world: DMat4::IDENTITY,
        };
        let p = cam.projection_matrix(1.0);
        assert!((p.x_axis.x - 1.429671).abs() < 1e-6);
        assert!((p.y_axis.y - 2.144507).abs() < 1e-6);
        assert!((p.z_axis.z - -1.002002).abs() < 1e-6);
        assert!((p.w_axis.z - -0.2002).abs() < 1e-6);
        assert_eq!(p.z_axis.w, -1.0);
    }

    #[test]
    fn look_at_points_minus_z_at_target() {
        let m = look_at_matrix(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y);
        let forward = -m.z_axis.truncate();
        assert!((forward - DVec3::new(0.0, 0.0, -1.0)).length() < 1e-12);
        let m = look_at_matrix(DVec3::new(0.0, 5.0, 0.0), DVec3::ZERO, DVec3::Y);
        assert!(m.is_finite());
        assert!((-m.z_axis.truncate() - DVec3::new(0.0, -1.0, 0.0)).length() < 1e-3);
    }
}
