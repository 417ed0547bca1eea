//! Checking a mesh before it is rendered, and normalising given normals.
//!
//! Every loader runs [`Mesh::validate`] on what it produced, so the renderer can index and
//! interpolate without checks of its own (library code never panics on input data, DESIGN.md
//! §5).

use thiserror::Error;

use super::jsmath::normalize_f32_normals;
use super::Mesh;

/// What is wrong with a mesh. Vertex and index positions are 0-based.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum MeshError {
    #[error("the index list has {count} entries, not a multiple of 3")]
    IndexCountNotMultipleOf3 { count: usize },
    #[error("the mesh has no triangles")]
    Empty,
    #[error("index {position} is {index}, but there are only {vertex_count} vertices")]
    IndexOutOfRange { position: usize, index: u32, vertex_count: usize },
    #[error("{attribute} has {len} entries for {vertex_count} vertices")]
    AttributeLength { attribute: &'static str, len: usize, vertex_count: usize },
    #[error("{attribute} of vertex {vertex} is not finite")]
    NonFinite { attribute: &'static str, vertex: usize },
}

impl Mesh {
    /// Checks, in this order: the index count is a multiple of 3; there is at least one
    /// triangle; normals, uvs and colours (where present) have one entry per position; every
    /// index names a vertex; every value of every attribute is finite (unused vertices too).
    /// The first problem found is returned.
    ///
    /// Zero-area triangles and zero-length normals are allowed: the rasteriser draws nothing for
    /// the former, and the latter are the caller's to avoid (see [`normalize_normals`]).
    ///
    /// [`normalize_normals`]: Mesh::normalize_normals
    pub fn validate(&self) -> Result<(), MeshError> {
        if self.triangle_count() * 3 != self.indices.len() {
            return Err(MeshError::IndexCountNotMultipleOf3 { count: self.indices.len() });
        }
        if self.indices.is_empty() {
            return Err(MeshError::Empty);
        }
        let vertex_count = self.positions.len();
        let lengths = [
            ("normals", self.normals.as_ref().map(Vec::len)),
            ("uvs", self.uvs.as_ref().map(Vec::len)),
            ("colors", self.colors.as_ref().map(Vec::len)),
        ];
        for (attribute, len) in lengths {
            if let Some(len) = len.filter(|&len| len != vertex_count) {
                return Err(MeshError::AttributeLength { attribute, len, vertex_count });
            }
        }
        if let Some((position, &index)) = self.indices.iter().enumerate().find(|(_, &i)| i as usize >= vertex_count) {
            return Err(MeshError::IndexOutOfRange { position, index, vertex_count });
        }
        let non_finite = |attribute: &'static str, vertex: Option<usize>| match vertex {
            Some(vertex) => Err(MeshError::NonFinite { attribute, vertex }),
            None => Ok(()),
        };
        non_finite("positions", self.positions.iter().position(|p| !p.is_finite()))?;
        if let Some(normals) = &self.normals {
            non_finite("normals", normals.iter().position(|n| !n.is_finite()))?;
        }
        if let Some(uvs) = &self.uvs {
            non_finite("uvs", uvs.iter().position(|uv| !uv.is_finite()))?;
        }
        if let Some(colors) = &self.colors {
            non_finite("colors", colors.iter().position(|c| !c.is_finite()))?;
        }
        Ok(())
    }

    /// Normalises every given normal to unit length, as three.js's `normalizeNormals` does (in
    /// f64, multiplying by the reciprocal length, stored as f32), so a file's normals are used
    /// as directions only. A zero-length normal stays zero, as in three.js (there is no
    /// direction to give it); a non-finite one stays non-finite and [`validate`] rejects it.
    /// Without normals this does nothing.
    ///
    /// [`validate`]: Mesh::validate
    pub fn normalize_normals(&mut self) {
        if let Some(normals) = &mut self.normals {
            normalize_f32_normals(normals);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Vec2, Vec3};

    fn triangle() -> Mesh {
        Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            normals: Some(vec![Vec3::Z; 3]),
            uvs: Some(vec![Vec2::ZERO; 3]),
            colors: Some(vec![Vec3::ONE; 3]),
            indices: vec![0, 1, 2],
            groups: Vec::new(),
        }
    }

    #[test]
    fn a_good_triangle_validates() {
        assert_eq!(triangle().validate(), Ok(()));
    }

    #[test]
    fn each_error() {
        let mut m = triangle();
        m.indices.push(0);
        assert_eq!(m.validate(), Err(MeshError::IndexCountNotMultipleOf3 { count: 4 }));

        let mut m = triangle();
        m.indices.clear();
        assert_eq!(m.validate(), Err(MeshError::Empty));

        let mut m = triangle();
        m.indices.extend_from_slice(&[2, 1, 3]);
        let e = m.validate().unwrap_err();
        assert_eq!(e, MeshError::IndexOutOfRange { position: 5, index: 3, vertex_count: 3 });
        assert_eq!(e.to_string(), "index 5 is 3, but there are only 3 vertices");

        let mut m = triangle();
        m.uvs.as_mut().unwrap().pop();
        assert_eq!(m.validate(), Err(MeshError::AttributeLength { attribute: "uvs", len: 2, vertex_count: 3 }));

        let mut m = triangle();
        m.colors.as_mut().unwrap().push(Vec3::ONE);
        assert_eq!(m.validate(), Err(MeshError::AttributeLength { attribute: "colors", len: 4, vertex_count: 3 }));

        let mut m = triangle();
        m.positions[1].y = f32::INFINITY;
        assert_eq!(m.validate(), Err(MeshError::NonFinite { attribute: "positions", vertex: 1 }));

        let mut m = triangle();
        m.normals.as_mut().unwrap()[2].x = f32::NAN;
        let e = m.validate().unwrap_err();
        assert_eq!(e, MeshError::NonFinite { attribute: "normals", vertex: 2 });
        assert_eq!(e.to_string(), "normals of vertex 2 is not finite");
    }

    #[test]
    fn normalize_normals_keeps_zero() {
        let mut m = triangle();
        m.normals = Some(vec![Vec3::new(0.0, 3.0, 4.0), Vec3::ZERO, Vec3::new(0.0, 0.0, -2.0)]);
        m.normalize_normals();
        let n = m.normals.as_ref().unwrap();
        assert_eq!(n[0], Vec3::new(0.0, 0.6, 0.8));
        assert_eq!(n[1], Vec3::ZERO);
        assert_eq!(n[2], -Vec3::Z);
        let mut none = Mesh { normals: None, ..triangle() };
        none.normalize_normals();
        assert_eq!(none.normals, None);
    }
}
