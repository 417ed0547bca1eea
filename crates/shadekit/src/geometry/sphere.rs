//! `SphereGeometry`: a latitude/longitude grid of `(hS+1)·(wS+1)` vertices, built exactly as
//! three.js r187 builds it (SHADING.md §T9).
//!
//! Rows run from the top (θ = thetaStart) down, columns around the y axis with the seam column
//! duplicated (same position, u = 0 and u = 1). A pole row repeats the pole point, and each quad
//! touching a real pole collapses into one triangle. Segment counts are clamped as three.js
//! clamps them: at least 3 around and 2 down.

use std::f64::consts::PI;

use super::jsmath::{js_min, normalize, Buffers};
use super::{Mesh, SphereGeometry};

impl SphereGeometry {
    /// The segment counts three.js actually uses (`max(3, ⌊wS⌋)`, `max(2, ⌊hS⌋)`).
    fn segments(&self) -> (u32, u32) {
        (self.width_segments.max(3), self.height_segments.max(2))
    }

    /// `min(thetaStart + thetaLength, π)`, with `Math.min`'s NaN rule.
    fn theta_end(&self) -> f64 {
        js_min(self.theta_start + self.theta_length, PI)
    }

    /// Whether the top row is a pole, whose quads lose their upper triangle. three.js tests
    /// `thetaStart > 0` to keep it, so a negative start counts as a pole too.
    fn top_is_pole(&self) -> bool {
        self.theta_start <= 0.0 || self.theta_start.is_nan()
    }

    /// Whether the bottom row is a pole (`thetaEnd < π` keeps the lower triangles).
    fn bottom_is_pole(&self) -> bool {
        let end = self.theta_end();
        end >= PI || end.is_nan()
    }

    /// (vertex count, triangle count) of [`build`](Self::build), without building. Saturates at
    /// `u64::MAX` (far above any limit a loader enforces).
    pub fn counts(&self) -> (u64, u64) {
        let (ws, hs) = self.segments();
        let (ws, hs) = (ws as u64, hs as u64);
        let vertices = (ws + 1).saturating_mul(hs + 1);
        // hS ≥ 2, so the top and bottom rows of quads are different rows.
        let mut triangles = (2 * ws).saturating_mul(hs);
        if self.top_is_pole() {
            triangles = triangles.saturating_sub(ws);
        }
        if self.bottom_is_pole() {
            triangles = triangles.saturating_sub(ws);
        }
        (vertices, triangles)
    }

    pub fn build(&self) -> Mesh {
        let (ws, hs) = self.segments();
        let r = self.radius;
        let theta_end = self.theta_end();
        let (nv, nt) = self.counts();
        let mut out = Buffers::with_capacity(nv, nt);

        for iy in 0..=hs {
            let v = iy as f64 / hs as f64;
            let theta = self.theta_start + v * self.theta_length;
            let y = r * theta.cos();
            let ring_radius = (r * r - y * y).sqrt();
            // The pole vertices take the u of their triangle's middle, half a segment along.
            // These are three.js's exact-equality tests.
            let u_offset = if iy == 0 && self.theta_start == 0.0 {
                0.5 / ws as f64
            } else if iy == hs && theta_end == PI {
                -0.5 / ws as f64
            } else {
                0.0
            };
            for ix in 0..=ws {
                let u = ix as f64 / ws as f64;
                let phi = self.phi_start + u * self.phi_length;
                let p = [-ring_radius * phi.cos(), y, ring_radius * phi.sin()];
                out.vertex(p, normalize(p), u + u_offset, 1.0 - v);
            }
        }

        let (skip_top, skip_bottom) = (self.top_is_pole(), self.bottom_is_pole());
        let row = ws + 1;
        for iy in 0..hs {
            for ix in 0..ws {
                // a, b on row iy (a one column further on), c, d below them.
                let a = iy * row + ix + 1;
                let b = iy * row + ix;
                let c = (iy + 1) * row + ix;
                let d = (iy + 1) * row + ix + 1;
                if iy != 0 || !skip_top {
                    out.indices.extend_from_slice(&[a, b, d]);
                }
                if iy != hs - 1 || !skip_bottom {
                    out.indices.extend_from_slice(&[b, c, d]);
                }
            }
        }

        out.into_mesh()
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::assert_well_formed;
    use super::*;

    fn sphere(ws: u32, hs: u32) -> SphereGeometry {
        SphereGeometry { width_segments: ws, height_segments: hs, ..Default::default() }
    }

    #[test]
    fn four_by_two_index_list() {
        // SHADING.md §T9's example: the pole caps are single triangles.
        let mesh = sphere(4, 2).build();
        assert_eq!(mesh.indices, [0, 5, 6, 1, 6, 7, 2, 7, 8, 3, 8, 9, 6, 5, 11, 7, 6, 12, 8, 7, 13, 9, 8, 14]);
        assert_eq!(mesh.vertex_count(), 15);
        // Pole uvs are shifted half a segment: +0.5/wS on top, −0.5/wS at the bottom.
        let uvs = mesh.uvs.as_ref().unwrap();
        assert_eq!(uvs[0].to_array(), [0.125, 1.0]);
        assert_eq!(uvs[14].to_array(), [1.0 - 0.125, 0.0]);
        assert_eq!(uvs[7].to_array(), [0.5, 0.5]);
    }

    #[test]
    fn default_counts() {
        let s = SphereGeometry::default();
        assert_eq!(s.counts(), (561, 960));
        assert_well_formed(&s.build(), (561, 960), "default sphere");
    }

    #[test]
    fn huge_counts_do_not_overflow() {
        let (v, t) = sphere(u32::MAX, u32::MAX).counts();
        assert_eq!(v, u64::MAX);
        assert!(t > 50_000_000);
    }

    #[test]
    fn segments_are_clamped() {
        assert_eq!(sphere(0, 0).counts(), sphere(3, 2).counts());
        assert_eq!(sphere(2, 1).build(), sphere(3, 2).build());
    }

    #[test]
    fn positions_and_normals() {
        let mesh = SphereGeometry { radius: 2.0, ..sphere(8, 4) }.build();
        let normals = mesh.normals.as_ref().unwrap();
        // Row 2 (the equator), column 0: φ = 0 gives (−r, 0, 0).
        let i = 2 * 9;
        assert!((mesh.positions[i] - glam::Vec3::new(-2.0, 0.0, 0.0)).length() < 1e-6);
        assert!((normals[i] - glam::Vec3::new(-1.0, 0.0, 0.0)).length() < 1e-6);
        // Column 2 (φ = π/2) is at +z.
        assert!((mesh.positions[i + 2] - glam::Vec3::new(0.0, 0.0, 2.0)).length() < 1e-6);
        for (p, n) in mesh.positions.iter().zip(normals) {
            assert!((p.length() - 2.0).abs() < 1e-6);
            assert!((*p / 2.0 - *n).length() < 1e-6);
        }
    }

    #[test]
    fn partial_spheres_are_well_formed() {
        let cases = [
            SphereGeometry {
                phi_start: 0.7,
                phi_length: PI,
                theta_start: PI / 6.0,
                theta_length: PI / 2.0,
                ..sphere(8, 6)
            },
            SphereGeometry { theta_length: PI / 2.0, ..sphere(6, 4) },
            SphereGeometry { theta_start: PI / 2.0, theta_length: PI / 2.0, ..sphere(7, 5) },
            SphereGeometry { theta_start: PI / 3.0, theta_length: 2.0 * PI / 3.0, ..sphere(5, 3) },
        ];
        for (k, s) in cases.iter().enumerate() {
            assert_well_formed(&s.build(), s.counts(), &format!("partial sphere {k}"));
        }
        // Open at both ends: all 2·wS·hS triangles; capped at the top only: wS fewer.
        assert_eq!(cases[0].counts(), (63, 96));
        assert_eq!(cases[1].counts(), (35, 42));
        // A start above 0 that ends exactly at π: a bottom pole only.
        assert_eq!(cases[2].counts(), (48, 63));
        // A negative start still counts as a pole (three.js tests thetaStart > 0); such a sphere
        // folds over the pole, so only its counts are checked.
        let folded = SphereGeometry { theta_start: -0.25, theta_length: 1.0, ..sphere(5, 3) };
        assert_eq!(folded.counts(), (24, 25));
        let mesh = folded.build();
        assert_eq!((mesh.vertex_count() as u64, mesh.triangle_count() as u64), folded.counts());
    }
}
