//! `TorusKnotGeometry`: a tube swept along the (p, q) torus knot, as three.js r187 builds it
//! (SHADING.md §T9).
//!
//! The knot winds p times around the torus's axis and q times through its hole. At each of the
//! `tubularSegments+1` samples a frame is built from the curve point P1 and a point P2 a little
//! further on (parameter + 0.01): T = P2 − P1 approximates the tangent and P1 + P2 points away
//! from the centre, so B = T × (P1 + P2) and N = B × T are two unit directions across the tube.
//! A ring of `radialSegments+1` vertices (seam duplicated) is placed in the N/B plane; each
//! vertex's normal points from P1 to the vertex. Segment counts are floored, not clamped.

use std::f64::consts::PI;

use super::jsmath::{add, cross, normalize, sub, Buffers, D3};
use super::{Mesh, TorusKnotGeometry};

/// The knot's point at parameter `u`: on a torus of major radius `radius` and minor radius
/// `radius / 2`, turning `q / p` times around the tube per turn around the axis.
fn position_on_curve(u: f64, p: f64, q: f64, radius: f64) -> D3 {
    let (cu, su) = (u.cos(), u.sin());
    let qu_over_p = q / p * u;
    let cs = qu_over_p.cos();
    [radius * (2.0 + cs) * 0.5 * cu, radius * (2.0 + cs) * su * 0.5, radius * qu_over_p.sin() * 0.5]
}

impl TorusKnotGeometry {
    /// (vertex count, triangle count) of [`build`](Self::build), without building. Saturates at
    /// `u64::MAX`.
    pub fn counts(&self) -> (u64, u64) {
        let (ts, rs) = (self.tubular_segments as u64, self.radial_segments as u64);
        ((ts + 1).saturating_mul(rs + 1), (2 * ts).saturating_mul(rs))
    }

    pub fn build(&self) -> Mesh {
        let (ts, rs) = (self.tubular_segments, self.radial_segments);
        let (p, q, radius, tube) = (self.p, self.q, self.radius, self.tube);
        let (nv, nt) = self.counts();
        let mut out = Buffers::with_capacity(nv, nt);

        for i in 0..=ts {
            // p full turns of the parameter close the knot.
            let u = i as f64 / ts as f64 * p * PI * 2.0;
            let p1 = position_on_curve(u, p, q, radius);
            let p2 = position_on_curve(u + 0.01, p, q, radius);
            let t = sub(p2, p1);
            let b = cross(t, add(p2, p1));
            let n = normalize(cross(b, t));
            let b = normalize(b);

            for j in 0..=rs {
                let v = j as f64 / rs as f64 * PI * 2.0;
                let cx = -tube * v.cos();
                let cy = tube * v.sin();
                let vertex =
                    [p1[0] + (cx * n[0] + cy * b[0]), p1[1] + (cx * n[1] + cy * b[1]), p1[2] + (cx * n[2] + cy * b[2])];
                out.vertex(vertex, normalize(sub(vertex, p1)), i as f64 / ts as f64, j as f64 / rs as f64);
            }
        }

        // Here j walks along the tube and i around it, as in three.js.
        let row = rs + 1;
        for j in 1..=ts {
            for i in 1..=rs {
                let a = row * (j - 1) + (i - 1);
                let b = row * j + (i - 1);
                let c = row * j + i;
                let d = row * (j - 1) + i;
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
    fn default_knot() {
        let k = TorusKnotGeometry::default();
        assert_eq!(k.counts(), (585, 1024));
        assert_well_formed(&k.build(), (585, 1024), "default torus knot");
    }

    #[test]
    fn other_knots() {
        let cases = [
            TorusKnotGeometry { tubular_segments: 16, radial_segments: 4, p: 3.0, q: 4.0, ..Default::default() },
            TorusKnotGeometry { radius: 2.0, tube: 0.3, tubular_segments: 100, radial_segments: 6, p: 2.0, q: 5.0 },
        ];
        for (n, k) in cases.iter().enumerate() {
            assert_well_formed(&k.build(), k.counts(), &format!("knot {n}"));
        }
        assert_eq!(cases[0].counts(), (85, 128));
    }

    #[test]
    fn tube_radius_and_closed_seam() {
        let k = TorusKnotGeometry::default();
        let mesh = k.build();
        let row = 9;
        // Each ring lies at distance `tube` from its curve point, along its normal.
        let normals = mesh.normals.as_ref().unwrap();
        for i in 0..=64usize {
            let u = i as f64 / 64.0 * 2.0 * PI * 2.0;
            let c = position_on_curve(u, 2.0, 3.0, 1.0);
            let c = glam::Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32);
            for j in 0..row {
                let p = mesh.positions[i * row + j];
                assert!(((p - c).length() - 0.4).abs() < 1e-5);
                assert!(((p - c) / 0.4 - normals[i * row + j]).length() < 1e-4);
            }
        }
        // The last ring closes onto the first.
        for j in 0..row {
            assert!((mesh.positions[j] - mesh.positions[64 * row + j]).length() < 1e-5);
        }
    }
}
