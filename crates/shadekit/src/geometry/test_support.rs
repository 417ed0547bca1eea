//! Checks shared by the generators' unit tests.

use super::{face_normal, Mesh};

/// Every triangle is counter-clockwise seen from outside: its face normal agrees with the
/// normal of each of its corners. Also checks that the mesh validates and the counts match.
pub(super) fn assert_well_formed(mesh: &Mesh, counts: (u64, u64), what: &str) {
    mesh.validate().unwrap_or_else(|e| panic!("{what}: {e}"));
    assert_eq!((mesh.vertex_count() as u64, mesh.triangle_count() as u64), counts, "{what}: counts()");
    let normals = mesh.normals.as_ref().expect("generated meshes have normals");
    for (t, tri) in mesh.indices.chunks_exact(3).enumerate() {
        let p = |k: usize| mesh.positions[tri[k] as usize];
        let n = face_normal(p(0), p(1), p(2));
        assert!(n.length() > 0.5, "{what}: triangle {t} is degenerate");
        for &i in tri {
            let d = n.dot(normals[i as usize]);
            assert!(d > 0.0, "{what}: triangle {t} {tri:?} is not CCW from outside at vertex {i} (dot {d})");
        }
    }
    for (i, n) in normals.iter().enumerate() {
        assert!((n.length() - 1.0).abs() < 1e-6, "{what}: normal {i} = {n} is not unit");
    }
}
