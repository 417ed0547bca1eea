//! `IcosahedronGeometry` through three.js's `PolyhedronGeometry`, as r187 builds it (SHADING.md
//! §T9).
//!
//! Each base face (a, b, c) is split into `(detail+1)²` triangles on a triangular lattice, every
//! lattice point is pushed onto the sphere of the given radius, and uvs come from the point's
//! longitude and latitude, with three.js's two fixes (pole vertices and faces straddling the u
//! seam). three.js's result is non-indexed (each triangle has its own three vertices); the mesh
//! here gets the indices `0..n`. Normals: with detail 0 each triangle's face normal (three.js's
//! `computeVertexNormals` on triangle soup), otherwise the normalised position.
//!
//! The work is done in f64 on three.js's f64 buffers; positions, uvs and normals are rounded to
//! f32 where three.js stores them in `Float32Array`s. Detail-0 normals are computed from the
//! rounded positions and rounded once more before normalising, as three.js's are.

use std::f64::consts::PI;

use glam::Vec3;

use super::jsmath::{
    add, cross, f32x2, f32x3, f64x3, js_max, js_min, lerp, normalize, normalize_f32_normals, scale, sub, D3,
};
use super::{IcosahedronGeometry, Mesh};

/// The 12 vertices of the icosahedron, with t the golden ratio.
fn icosahedron_vertices() -> [D3; 12] {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
}

/// Its 20 faces, counter-clockwise from outside.
const ICOSAHEDRON_FACES: [[usize; 3]; 20] = [
    [0, 11, 5],
    [0, 5, 1],
    [0, 1, 7],
    [0, 7, 10],
    [0, 10, 11],
    [1, 5, 9],
    [5, 11, 4],
    [11, 10, 2],
    [10, 7, 6],
    [7, 1, 8],
    [3, 9, 4],
    [3, 4, 2],
    [3, 2, 6],
    [3, 6, 8],
    [3, 8, 9],
    [4, 9, 5],
    [2, 4, 11],
    [6, 2, 10],
    [8, 6, 7],
    [9, 8, 1],
];

impl IcosahedronGeometry {
    /// (vertex count, triangle count) of [`build`](Self::build), without building: each of the
    /// 20 faces becomes `(detail+1)²` triangles with 3 vertices each. Saturates at `u64::MAX`.
    pub fn counts(&self) -> (u64, u64) {
        let n = self.detail as u64 + 1;
        let triangles = n.saturating_mul(n).saturating_mul(20);
        (triangles.saturating_mul(3), triangles)
    }

    pub fn build(&self) -> Mesh {
        polyhedron(&icosahedron_vertices(), &ICOSAHEDRON_FACES, self.radius, self.detail, self.counts().0)
    }
}

/// three.js's `PolyhedronGeometry(vertices, indices, radius, detail)`.
fn polyhedron(base: &[D3], faces: &[[usize; 3]], radius: f64, detail: u32, vertex_count: u64) -> Mesh {
    let mut points: Vec<D3> = Vec::with_capacity(vertex_count as usize);
    for face in faces {
        subdivide_face(&mut points, base[face[0]], base[face[1]], base[face[2]], detail);
    }

    // Onto the sphere: normalise (times the reciprocal length), then scale.
    for p in &mut points {
        *p = scale(normalize(*p), radius);
    }

    let uvs = uvs(&points);

    let positions: Vec<Vec3> = points.iter().map(|&p| f32x3(p)).collect();
    let mut normals: Vec<Vec3> = if detail == 0 {
        // Face normals from the stored (f32) positions, (C − B) × (A − B), stored as f32.
        positions
            .chunks_exact(3)
            .flat_map(|t| {
                let (a, b, c) = (f64x3(t[0]), f64x3(t[1]), f64x3(t[2]));
                let n = f32x3(cross(sub(c, b), sub(a, b)));
                [n, n, n]
            })
            .collect()
    } else {
        positions.clone()
    };
    normalize_f32_normals(&mut normals);

    Mesh {
        indices: (0..positions.len() as u32).collect(),
        positions,
        normals: Some(normals),
        uvs: Some(uvs.into_iter().map(|[u, v]| f32x2(u, v)).collect()),
        colors: None,
        groups: Vec::new(),
    }
}

/// Splits the face (a, b, c) into `(detail+1)²` triangles and appends their corners, three per
/// triangle, to `points`.
///
/// Lattice point `v[i][j]` lies on row i (i/n of the way from edge ab towards c) at j/(n−i) of
/// the way from the row's a-side to its b-side; the apex row has the single point c.
fn subdivide_face(points: &mut Vec<D3>, a: D3, b: D3, c: D3, detail: u32) {
    let cols = detail as usize + 1;
    let mut v: Vec<Vec<D3>> = Vec::with_capacity(cols + 1);
    for i in 0..=cols {
        let t = i as f64 / cols as f64;
        let aj = lerp(a, c, t);
        let bj = lerp(b, c, t);
        let rows = cols - i;
        // At the apex (i = cols) rows is 0: three.js takes aj rather than dividing by 0.
        let row = (0..=rows).map(|j| if j == 0 && i == cols { aj } else { lerp(aj, bj, j as f64 / rows as f64) });
        v.push(row.collect());
    }

    // Along row i there are 2(n−i)−1 triangles, alternately pointing away from c and towards it.
    for i in 0..cols {
        for j in 0..2 * (cols - i) - 1 {
            let k = j / 2;
            if j % 2 == 0 {
                points.extend_from_slice(&[v[i][k + 1], v[i + 1][k], v[i][k]]);
            } else {
                points.extend_from_slice(&[v[i][k + 1], v[i + 1][k + 1], v[i + 1][k]]);
            }
        }
    }
}

/// Longitude around y, counter-clockwise seen from above, 0 towards −x.
fn azimuth(p: D3) -> f64 {
    p[2].atan2(-p[0])
}

/// Latitude below the XZ plane (three.js negates y, then flips v).
fn inclination(p: D3) -> f64 {
    (-p[1]).atan2((p[0] * p[0] + p[2] * p[2]).sqrt())
}

/// three.js's `generateUVs`, `correctUVs` and `correctSeam`, on the f64 points.
fn uvs(points: &[D3]) -> Vec<[f64; 2]> {
    let mut uvs: Vec<[f64; 2]> =
        points.iter().map(|&p| [azimuth(p) / 2.0 / PI + 0.5, 1.0 - (inclination(p) / PI + 0.5)]).collect();

    for (tri, tri_uv) in points.chunks_exact(3).zip(uvs.chunks_exact_mut(3)) {
        let centroid = scale(add(add(tri[0], tri[1]), tri[2]), 1.0 / 3.0);
        let azi = azimuth(centroid);
        for (p, uv) in tri.iter().zip(tri_uv.iter_mut()) {
            // A vertex on the seam (u exactly 1) of a face mostly on the negative side moves to 0.
            if azi < 0.0 && uv[0] == 1.0 {
                uv[0] -= 1.0;
            }
            // A pole has no longitude of its own; it takes its face's.
            if p[0] == 0.0 && p[2] == 0.0 {
                uv[0] = azi / 2.0 / PI + 0.5;
            }
        }
    }

    // A face whose u values span almost the whole [0, 1] range straddles the seam: wrap its small
    // u values around (0.9, 0.1 and 0.2 are three.js's thresholds).
    for tri_uv in uvs.chunks_exact_mut(3) {
        let max = js_max(js_max(tri_uv[0][0], tri_uv[1][0]), tri_uv[2][0]);
        let min = js_min(js_min(tri_uv[0][0], tri_uv[1][0]), tri_uv[2][0]);
        if max > 0.9 && min < 0.1 {
            for uv in tri_uv.iter_mut() {
                if uv[0] < 0.2 {
                    uv[0] += 1.0;
                }
            }
        }
    }
    uvs
}

#[cfg(test)]
mod tests {
    use super::super::test_support::assert_well_formed;
    use super::*;

    #[test]
    fn detail_0() {
        let g = IcosahedronGeometry::default();
        assert_eq!(g.counts(), (60, 20));
        let mesh = g.build();
        assert_eq!(mesh.indices, (0..60).collect::<Vec<u32>>());
        assert_well_formed(&mesh, (60, 20), "icosahedron detail 0");
        // Flat: the three corners of a triangle share its face normal.
        let normals = mesh.normals.as_ref().unwrap();
        for t in normals.chunks_exact(3) {
            assert!(t[0] == t[1] && t[1] == t[2]);
        }
    }

    #[test]
    fn subdivided() {
        for detail in 1..=4 {
            let g = IcosahedronGeometry { radius: 2.5, detail };
            let n = (detail + 1) as u64;
            assert_eq!(g.counts(), (60 * n * n, 20 * n * n));
            let mesh = g.build();
            assert_well_formed(&mesh, g.counts(), &format!("icosahedron detail {detail}"));
            for (p, n) in mesh.positions.iter().zip(mesh.normals.as_ref().unwrap()) {
                assert!((p.length() - 2.5).abs() < 1e-5);
                assert!((*p / 2.5 - *n).length() < 1e-6);
            }
        }
    }

    #[test]
    fn uvs_in_range() {
        for detail in 0..=3 {
            let mesh = IcosahedronGeometry { radius: 1.0, detail }.build();
            for uv in mesh.uvs.as_ref().unwrap() {
                // The seam fix can push u up to 1.2.
                assert!((0.0..=1.2).contains(&uv.x) && (0.0..=1.0).contains(&uv.y), "{uv}");
            }
        }
    }

    #[test]
    fn huge_detail_saturates() {
        assert_eq!(IcosahedronGeometry { radius: 1.0, detail: u32::MAX }.counts(), (u64::MAX, u64::MAX));
    }
}
