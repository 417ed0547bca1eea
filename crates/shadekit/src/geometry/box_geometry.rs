//! `BoxGeometry`: six separately gridded faces (+X, −X, +Y, −Y, +Z, −Z), each with its own
//! vertices and its own group (material index = face number), as three.js r187 builds them
//! (SHADING.md §T9).
//!
//! Each face is a plane grid laid along two of the axes (`u`, `v`) at a signed offset along the
//! third (`w`); `udir`/`vdir` flip the grid so that every face is counter-clockwise from outside.
//! three.js floors the segment counts but does not clamp them: with 0 segments a face divides by
//! zero and gets NaN vertices (`0 · ∞`) and no triangles, and this code reproduces that
//! ([`Mesh::validate`] then rejects the mesh).

use super::jsmath::{Buffers, D3};
use super::{BoxGeometry, Mesh};

/// One face of the box: which axes the grid spans, and in which direction.
struct Face {
    u: usize,
    v: usize,
    w: usize,
    udir: f64,
    vdir: f64,
    /// Extent along u and v, and the signed extent along w (its sign picks the side).
    width: f64,
    height: f64,
    depth: f64,
    grid_x: u32,
    grid_y: u32,
}

const X: usize = 0;
const Y: usize = 1;
const Z: usize = 2;

impl BoxGeometry {
    /// The six faces in three.js's order (px, nx, py, ny, pz, nz).
    fn faces(&self) -> [Face; 6] {
        let (w, h, d) = (self.width, self.height, self.depth);
        let (ws, hs, ds) = (self.width_segments, self.height_segments, self.depth_segments);
        let face = |u, v, wa, udir, vdir, width, height, depth, grid_x, grid_y| Face {
            u,
            v,
            w: wa,
            udir,
            vdir,
            width,
            height,
            depth,
            grid_x,
            grid_y,
        };
        [
            face(Z, Y, X, -1.0, -1.0, d, h, w, ds, hs),
            face(Z, Y, X, 1.0, -1.0, d, h, -w, ds, hs),
            face(X, Z, Y, 1.0, 1.0, w, d, h, ws, ds),
            face(X, Z, Y, 1.0, -1.0, w, d, -h, ws, ds),
            face(X, Y, Z, 1.0, -1.0, w, h, d, ws, hs),
            face(X, Y, Z, -1.0, -1.0, w, h, -d, ws, hs),
        ]
    }

    /// (vertex count, triangle count) of [`build`](Self::build), without building. Saturates at
    /// `u64::MAX`.
    pub fn counts(&self) -> (u64, u64) {
        self.faces().iter().fold((0u64, 0u64), |(v, t), f| {
            let (gx, gy) = (f.grid_x as u64, f.grid_y as u64);
            (v.saturating_add((gx + 1).saturating_mul(gy + 1)), t.saturating_add((2 * gx).saturating_mul(gy)))
        })
    }

    pub fn build(&self) -> Mesh {
        let (nv, nt) = self.counts();
        let mut out = Buffers::with_capacity(nv, nt);
        for (material_index, face) in self.faces().iter().enumerate() {
            build_face(&mut out, face, material_index as u32);
        }
        out.into_mesh()
    }
}

fn build_face(out: &mut Buffers, f: &Face, material_index: u32) {
    let base = out.next_index();
    let group_start = out.indices.len() as u32;
    let segment_width = f.width / f.grid_x as f64;
    let segment_height = f.height / f.grid_y as f64;
    let (width_half, height_half, depth_half) = (f.width / 2.0, f.height / 2.0, f.depth / 2.0);
    // The normal points along w, to the side the signed depth picks (0 and NaN give −1).
    let mut n: D3 = [0.0; 3];
    n[f.w] = if f.depth > 0.0 { 1.0 } else { -1.0 };

    for iy in 0..=f.grid_y {
        let y = iy as f64 * segment_height - height_half;
        for ix in 0..=f.grid_x {
            let x = ix as f64 * segment_width - width_half;
            let mut p: D3 = [0.0; 3];
            p[f.u] = x * f.udir;
            p[f.v] = y * f.vdir;
            p[f.w] = depth_half;
            out.vertex(p, n, ix as f64 / f.grid_x as f64, 1.0 - iy as f64 / f.grid_y as f64);
        }
    }

    let row = f.grid_x + 1;
    for iy in 0..f.grid_y {
        for ix in 0..f.grid_x {
            let a = base + ix + row * iy;
            let b = base + ix + row * (iy + 1);
            let c = base + (ix + 1) + row * (iy + 1);
            let d = base + (ix + 1) + row * iy;
            out.indices.extend_from_slice(&[a, b, d, b, c, d]);
        }
    }
    out.group_since(group_start, material_index);
}

#[cfg(test)]
mod tests {
    use super::super::test_support::assert_well_formed;
    use super::super::Group;
    use super::*;

    #[test]
    fn unit_box_face_0() {
        let mesh = BoxGeometry::default().build();
        assert_eq!(mesh.vertex_count(), 24);
        let first: Vec<[f32; 3]> = mesh.positions[..4].iter().map(|p| p.to_array()).collect();
        assert_eq!(first, [[0.5, 0.5, 0.5], [0.5, 0.5, -0.5], [0.5, -0.5, 0.5], [0.5, -0.5, -0.5]]);
        assert_eq!(mesh.indices[..6], [0, 2, 1, 2, 3, 1]);
        let uvs: Vec<[f32; 2]> = mesh.uvs.as_ref().unwrap()[..4].iter().map(|uv| uv.to_array()).collect();
        assert_eq!(uvs, [[0.0, 1.0], [1.0, 1.0], [0.0, 0.0], [1.0, 0.0]]);
        assert!(mesh.normals.as_ref().unwrap()[..4].iter().all(|n| n.to_array() == [1.0, 0.0, 0.0]));
        let groups: Vec<Group> = (0..6).map(|k| Group { start: 6 * k, count: 6, material_index: k }).collect();
        assert_eq!(mesh.groups, groups);
        assert_well_formed(&mesh, (24, 12), "unit box");
    }

    #[test]
    fn face_normals_in_order() {
        let mesh = BoxGeometry::default().build();
        let normals = mesh.normals.as_ref().unwrap();
        let expected =
            [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]];
        for (face, n) in expected.iter().enumerate() {
            assert_eq!(normals[4 * face].to_array(), *n, "face {face}");
        }
    }

    #[test]
    fn segmented_box() {
        let b = BoxGeometry {
            width: 2.0,
            height: 3.0,
            depth: 4.0,
            width_segments: 2,
            height_segments: 3,
            depth_segments: 1,
        };
        // ±X: 1×3 grids, ±Y: 2×1, ±Z: 2×3.
        let vertices = 2 * (2 * 4) + 2 * (3 * 2) + 2 * (3 * 4);
        let triangles = 2 * 6 + 2 * 4 + 2 * 12;
        assert_eq!(b.counts(), (vertices, triangles));
        let mesh = b.build();
        assert_well_formed(&mesh, b.counts(), "segmented box");
        let counts: Vec<u32> = mesh.groups.iter().map(|g| g.count).collect();
        assert_eq!(counts, [18, 18, 12, 12, 36, 36]);
        let ends: Vec<u32> = mesh.groups.iter().map(|g| g.start + g.count).collect();
        assert_eq!(ends, [18, 36, 48, 60, 96, 132]);
    }

    #[test]
    fn zero_segments_follow_three_js() {
        let b = BoxGeometry { width_segments: 0, ..Default::default() };
        let mesh = b.build();
        assert_eq!((mesh.vertex_count() as u64, mesh.triangle_count() as u64), b.counts());
        assert_eq!(b.counts(), (2 * 4 + 4 * 2, 4));
        assert!(mesh.validate().is_err(), "NaN vertices must not validate");
    }

    #[test]
    fn huge_counts_saturate() {
        let m = u32::MAX;
        let b = BoxGeometry { width_segments: m, height_segments: m, depth_segments: m, ..Default::default() };
        assert_eq!(b.counts(), (u64::MAX, u64::MAX));
    }
}
