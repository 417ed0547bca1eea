//! `PlaneGeometry`: a `(wS+1)·(hS+1)` grid in the XY plane facing +Z, as three.js r187 builds it
//! (SHADING.md §T9).
//!
//! Row 0 is the top edge (y = +h/2, v = 1); the grid is walked row by row, left to right. As in
//! three.js the segment counts are floored but not clamped, so 0 segments give NaN vertices and
//! no triangles.

use super::jsmath::Buffers;
use super::{Mesh, PlaneGeometry};

impl PlaneGeometry {
    /// (vertex count, triangle count) of [`build`](Self::build), without building. Saturates at
    /// `u64::MAX`.
    pub fn counts(&self) -> (u64, u64) {
        let (gx, gy) = (self.width_segments as u64, self.height_segments as u64);
        ((gx + 1).saturating_mul(gy + 1), (2 * gx).saturating_mul(gy))
    }

    pub fn build(&self) -> Mesh {
        let (gx, gy) = (self.width_segments, self.height_segments);
        let (nv, nt) = self.counts();
        let mut out = Buffers::with_capacity(nv, nt);
        let (width_half, height_half) = (self.width / 2.0, self.height / 2.0);
        let segment_width = self.width / gx as f64;
        let segment_height = self.height / gy as f64;

        for iy in 0..=gy {
            let y = iy as f64 * segment_height - height_half;
            for ix in 0..=gx {
                let x = ix as f64 * segment_width - width_half;
                // y grows downwards through the rows, so it is negated (row 0 at the top).
                out.vertex([x, -y, 0.0], [0.0, 0.0, 1.0], ix as f64 / gx as f64, 1.0 - iy as f64 / gy as f64);
            }
        }

        let row = gx + 1;
        for iy in 0..gy {
            for ix in 0..gx {
                let a = ix + row * iy;
                let b = ix + row * (iy + 1);
                let c = (ix + 1) + row * (iy + 1);
                let d = (ix + 1) + row * iy;
                out.indices.extend_from_slice(&[a, b, d, b, c, d]);
            }
        }
        out.into_mesh()
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::assert_well_formed;
    use super::*;

    #[test]
    fn three_by_two() {
        let p = PlaneGeometry { width: 2.0, height: 1.0, width_segments: 3, height_segments: 2 };
        assert_eq!(p.counts(), (12, 12));
        let mesh = p.build();
        assert_well_formed(&mesh, p.counts(), "plane");
        // Row 0 is the top edge, left to right.
        assert_eq!(mesh.positions[0].to_array(), [-1.0, 0.5, 0.0]);
        assert_eq!(mesh.positions[3].to_array(), [1.0, 0.5, 0.0]);
        assert_eq!(mesh.positions[11].to_array(), [1.0, -0.5, 0.0]);
        assert_eq!(mesh.uvs.as_ref().unwrap()[0].to_array(), [0.0, 1.0]);
        assert_eq!(mesh.indices[..6], [0, 4, 1, 4, 5, 1]);
        assert!(mesh.normals.as_ref().unwrap().iter().all(|n| n.to_array() == [0.0, 0.0, 1.0]));
    }

    #[test]
    fn default_plane() {
        let p = PlaneGeometry::default();
        assert_eq!(p.counts(), (4, 2));
        assert_well_formed(&p.build(), (4, 2), "default plane");
    }
}
