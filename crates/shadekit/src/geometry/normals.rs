//! Face normals and angle-weighted vertex normals, for meshes that come without normals and ask
//! for smooth ones (`"computeNormals": true`, `--smooth-normals`; DESIGN.md §4).
//!
//! Each vertex normal is the sum of the unit normals of the triangles using that vertex, each
//! weighted by the triangle's interior angle at the vertex, then normalised. Angle weighting
//! (Thürmer and Wüthrich) does not depend on how a surface happens to be split into triangles,
//! unlike three.js's area weighting; it is not meant to match three.js's `computeVertexNormals`.
//! The sums are formed in f64 over the f32 positions.
//!
//! Degenerate triangles (zero area, or non-finite corners) contribute nothing. A vertex whose sum
//! is zero — used only by degenerate triangles, not used at all, or whose faces cancel exactly
//! (two coincident opposite-facing triangles) — gets the normal of the first non-degenerate
//! triangle that uses it, or (0, 0, 1) if there is none; such a vertex is never part of a
//! visible triangle with another normal, and a unit normal keeps [`Mesh::validate`] and the
//! shading well defined. Triangles with an out-of-range index, and a trailing incomplete
//! triangle, are skipped (validation reports them).

use glam::Vec3;

use super::jsmath::{cross, f32x3, f64x3, length, scale, sub, D3};
use super::Mesh;

/// The normal used where a vertex has no usable face.
const FALLBACK_NORMAL: D3 = [0.0, 0.0, 1.0];

fn dot(a: D3, b: D3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The unit normal of the triangle (a, b, c), `normalize((b − a) × (c − a))`: it points to the
/// side from which a, b, c are counter-clockwise. A degenerate triangle (zero area or non-finite
/// corners) gives the zero vector.
pub fn face_normal(a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    match unit_cross(f64x3(a), f64x3(b), f64x3(c)) {
        Some((n, _)) => f32x3(n),
        None => Vec3::ZERO,
    }
}

/// `(b − a) × (c − a)` normalised, with its length (twice the area); `None` if degenerate.
fn unit_cross(a: D3, b: D3, c: D3) -> Option<(D3, f64)> {
    let n = cross(sub(b, a), sub(c, a));
    let len = length(n);
    if len > 0.0 && len.is_finite() {
        Some((scale(n, 1.0 / len), len))
    } else {
        None
    }
}

/// Replaces `mesh.normals` with angle-weighted vertex normals (see the module notes).
pub fn compute_vertex_normals(mesh: &mut Mesh) {
    let count = mesh.positions.len();
    let mut sums: Vec<D3> = vec![[0.0; 3]; count];
    let mut first_face: Vec<Option<D3>> = vec![None; count];

    for tri in mesh.indices.chunks_exact(3) {
        let [ia, ib, ic] = [tri[0] as usize, tri[1] as usize, tri[2] as usize];
        if ia >= count || ib >= count || ic >= count {
            continue;
        }
        let (a, b, c) = (f64x3(mesh.positions[ia]), f64x3(mesh.positions[ib]), f64x3(mesh.positions[ic]));
        let Some((n, double_area)) = unit_cross(a, b, c) else {
            continue;
        };
        let (ab, ac, bc) = (sub(b, a), sub(c, a), sub(c, b));
        // The angle between edges e and f is atan2(|e × f|, e · f); |e × f| is the same doubled
        // area at every corner. atan2 stays accurate for angles near 0 and π, where acos does not.
        let angles = [double_area.atan2(dot(ab, ac)), double_area.atan2(-dot(ab, bc)), double_area.atan2(dot(ac, bc))];
        for (&i, angle) in [ia, ib, ic].iter().zip(angles) {
            let s = &mut sums[i];
            for k in 0..3 {
                s[k] += n[k] * angle;
            }
            first_face[i].get_or_insert(n);
        }
    }

    let normals = sums
        .iter()
        .zip(&first_face)
        .map(|(&s, &first)| {
            let len = length(s);
            let n = if len > 0.0 && len.is_finite() { scale(s, 1.0 / len) } else { first.unwrap_or(FALLBACK_NORMAL) };
            f32x3(n)
        })
        .collect();
    mesh.normals = Some(normals);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn face_normal_follows_winding() {
        let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
        assert_eq!(face_normal(a, b, c), Vec3::Z);
        assert_eq!(face_normal(a, c, b), -Vec3::Z);
        assert_eq!(face_normal(a, b, 2.0 * b), Vec3::ZERO);
        assert_eq!(face_normal(a, b, Vec3::new(f32::NAN, 0.0, 0.0)), Vec3::ZERO);
    }

    /// The corner (0,0,0) of the unit cube, seen from outside: its faces x = 0, y = 0, z = 0
    /// face −x, −y, −z. The z = 0 face is split so that two triangles (45° each) meet at the
    /// corner, where each other face has one (90°).
    fn corner() -> Mesh {
        let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z, Vec3::new(1.0, 1.0, 0.0)];
        // z = 0 face (normal −z): (0, Y, X+Y) and (0, X+Y, X), counter-clockwise seen from −z.
        // y = 0 face (normal −y): (0, X, Z). x = 0 face (normal −x): (0, Z, Y).
        let indices = vec![0, 2, 4, 0, 4, 1, 0, 1, 3, 0, 3, 2];
        Mesh { positions, indices, ..Default::default() }
    }

    #[test]
    fn angle_weighting_ignores_the_split() {
        let mut mesh = corner();
        compute_vertex_normals(&mut mesh);
        let n = mesh.normals.as_ref().unwrap()[0];
        let expected = -Vec3::ONE.normalize();
        assert!((n - expected).length() < 1e-6, "{n}");
        // Area weighting would count the split face twice and lean towards −z.
        assert!(mesh.normals.as_ref().unwrap().iter().all(|n| (n.length() - 1.0).abs() < 1e-6));
    }

    #[test]
    fn sphere_normals_approximate_positions() {
        let mut mesh = crate::geometry::SphereGeometry::default().build();
        mesh.normals = None;
        compute_vertex_normals(&mut mesh);
        // The seam vertices are separate, so each sees one side only, but all are close. The
        // last vertex of each pole row is used by no triangle and gets the fallback.
        let normals = mesh.normals.as_ref().unwrap();
        for &i in &mesh.indices {
            let (p, n) = (mesh.positions[i as usize], normals[i as usize]);
            assert!(p.dot(n) > 0.95, "{p} {n}");
        }
        assert_eq!(normals[32], Vec3::Z);
    }

    #[test]
    fn degenerate_and_unused_vertices_get_a_fallback() {
        let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(5.0, 5.0, 5.0), Vec3::new(2.0, 0.0, 0.0)];
        // Triangle 0 is fine; (1, 4, 1) is degenerate; 3 is unused; an out-of-range triangle
        // is skipped.
        let indices = vec![0, 1, 2, 1, 4, 1, 0, 1, 9];
        let mut mesh = Mesh { positions, indices, ..Default::default() };
        compute_vertex_normals(&mut mesh);
        let n = mesh.normals.as_ref().unwrap();
        assert_eq!(n[0], Vec3::Z);
        assert_eq!(n[1], Vec3::Z);
        assert_eq!(n[3], Vec3::Z);
        assert_eq!(n[4], Vec3::Z);
    }

    #[test]
    fn cancelling_faces_use_the_first_face() {
        let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
        let mut mesh = Mesh { positions, indices: vec![0, 2, 1, 0, 1, 2], ..Default::default() };
        compute_vertex_normals(&mut mesh);
        assert!(mesh.normals.as_ref().unwrap().iter().all(|&n| n == -Vec3::Z));
    }
}
