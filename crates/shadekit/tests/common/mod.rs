//! Scene pieces several integration tests build the same way.

use glam::DVec3;
use shadekit::scene::{look_at_matrix, Camera, Projection};

/// An orthographic camera on +Z looking at the origin, seeing x and y in [−1, 1] (near 0.1,
/// far 10, from z = 5): world units map straight onto the image.
pub fn front_orthographic_camera() -> Camera {
    Camera {
        projection: Projection::Orthographic {
            left: -1.0,
            right: 1.0,
            top: 1.0,
            bottom: -1.0,
            near: 0.1,
            far: 10.0,
            zoom: 1.0,
        },
        world: look_at_matrix(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y),
    }
}
