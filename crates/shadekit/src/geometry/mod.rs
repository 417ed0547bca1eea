//! Indexed triangle meshes and the generators that build them.
//!
//! A [`Mesh`] is always indexed (a non-indexed source gets `0..n`), counter-clockwise seen from
//! the outside. The primitive generators reproduce three.js r187's vertices, normals, uvs and
//! triangle order exactly (SHADING.md §T9): positions are computed in f64, as JavaScript does,
//! and stored as f32, as three.js's Float32Array attributes do.

use glam::{Vec2, Vec3};

/// A range of triangles drawn with one material (three.js `geometry.groups`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Group {
    /// First index (not triangle) of the range, as in three.js.
    pub start: u32,
    /// Number of indices.
    pub count: u32,
    pub material_index: u32,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub positions: Vec<Vec3>,
    /// One per vertex, unit length; `None` means "shade flat" (DESIGN.md §4).
    pub normals: Option<Vec<Vec3>>,
    pub uvs: Option<Vec<Vec2>>,
    /// Linear vertex colours, used raw (only with `vertexColors: true`).
    pub colors: Option<Vec<Vec3>>,
    /// Triangle list, three indices per triangle.
    pub indices: Vec<u32>,
    pub groups: Vec<Group>,
}

impl Mesh {
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }
}

mod box_geometry;
mod cylinder;
mod jsmath;
mod normals;
mod params;
mod plane;
mod polyhedron;
mod sphere;
mod torus_knot;
mod validate;

#[cfg(test)]
mod test_support;

pub use normals::{compute_vertex_normals, face_normal};
pub use params::*;
pub use validate::MeshError;
