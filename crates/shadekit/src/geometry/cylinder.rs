//! `CylinderGeometry` (and three.js's `ConeGeometry`, which is a cylinder with `radiusTop` 0):
//! a torso grid, then a top and a bottom cap fan, as three.js r187 builds them (SHADING.md §T9).
//!
//! The torso has `heightSegments+1` rings of `radialSegments+1` vertices (the seam duplicated),
//! top ring first; its radius varies linearly from `radiusTop` to `radiusBottom`. A ring of
//! radius 0 is an apex: the quads touching it keep only the triangle that is not degenerate.
//! Each cap (only if not open-ended and its radius is > 0) has `radialSegments` centre vertices,
//! one per wedge so each wedge can carry its own uv, then `radialSegments+1` rim vertices.
//! Groups: 0 torso, 1 top cap, 2 bottom cap. Segment counts are floored but not clamped, as in
//! three.js.

use super::jsmath::{normalize, Buffers};
use super::{CylinderGeometry, Mesh};

/// Not `> 0`: zero, negative or NaN (three.js's `radius > 0` tests fail for all of them).
fn not_positive(x: f64) -> bool {
    x <= 0.0 || x.is_nan()
}

impl CylinderGeometry {
    fn has_top_cap(&self) -> bool {
        !self.open_ended && self.radius_top > 0.0
    }

    fn has_bottom_cap(&self) -> bool {
        !self.open_ended && self.radius_bottom > 0.0
    }

    /// (vertex count, triangle count) of [`build`](Self::build), without building. Saturates at
    /// `u64::MAX`.
    pub fn counts(&self) -> (u64, u64) {
        let (rs, hs) = (self.radial_segments as u64, self.height_segments as u64);
        let mut vertices = (rs + 1).saturating_mul(hs + 1);
        // Per column of quads, 2 triangles per row, less the apex rows' degenerate halves.
        let mut per_column = 2 * hs;
        if hs > 0 && not_positive(self.radius_top) {
            per_column -= 1;
        }
        if hs > 0 && not_positive(self.radius_bottom) {
            per_column -= 1;
        }
        let mut triangles = rs.saturating_mul(per_column);
        for cap in [self.has_top_cap(), self.has_bottom_cap()] {
            if cap {
                vertices = vertices.saturating_add(2 * rs + 1);
                triangles = triangles.saturating_add(rs);
            }
        }
        (vertices, triangles)
    }

    pub fn build(&self) -> Mesh {
        let (nv, nt) = self.counts();
        let mut out = Buffers::with_capacity(nv, nt);
        self.torso(&mut out);
        if self.has_top_cap() {
            self.cap(&mut out, true);
        }
        if self.has_bottom_cap() {
            self.cap(&mut out, false);
        }
        out.into_mesh()
    }

    fn torso(&self, out: &mut Buffers) {
        let (rs, hs) = (self.radial_segments, self.height_segments);
        let (r_top, r_bottom, h) = (self.radius_top, self.radius_bottom, self.height);
        let half_height = h / 2.0;
        // The surface's outward normal leans by the radius change per unit of height.
        let slope = (r_bottom - r_top) / h;

        for y in 0..=hs {
            let v = y as f64 / hs as f64;
            let radius = v * (r_bottom - r_top) + r_top;
            for x in 0..=rs {
                let u = x as f64 / rs as f64;
                let theta = u * self.theta_length + self.theta_start;
                let (sin, cos) = (theta.sin(), theta.cos());
                let p = [radius * sin, -v * h + half_height, radius * cos];
                out.vertex(p, normalize([sin, slope, cos]), u, 1.0 - v);
            }
        }

        // Columns outside, rows inside, as in three.js (the triangle order depends on it).
        let row = rs + 1;
        for x in 0..rs {
            for y in 0..hs {
                let a = y * row + x;
                let b = (y + 1) * row + x;
                let c = (y + 1) * row + x + 1;
                let d = y * row + x + 1;
                if r_top > 0.0 || y != 0 {
                    out.indices.extend_from_slice(&[a, b, d]);
                }
                if r_bottom > 0.0 || y != hs - 1 {
                    out.indices.extend_from_slice(&[b, c, d]);
                }
            }
        }
        out.group_since(0, 0);
    }

    fn cap(&self, out: &mut Buffers, top: bool) {
        let rs = self.radial_segments;
        let group_start = out.indices.len() as u32;
        let radius = if top { self.radius_top } else { self.radius_bottom };
        let sign = if top { 1.0 } else { -1.0 };
        let y = self.height / 2.0 * sign;

        let centre_start = out.next_index();
        for _ in 0..rs {
            out.vertex([0.0, y, 0.0], [0.0, sign, 0.0], 0.5, 0.5);
        }
        let rim_start = out.next_index();
        for x in 0..=rs {
            let u = x as f64 / rs as f64;
            let theta = u * self.theta_length + self.theta_start;
            let (sin, cos) = (theta.sin(), theta.cos());
            // The uv disc is mirrored in v on the bottom cap, so both read upright from outside.
            out.vertex([radius * sin, y, radius * cos], [0.0, sign, 0.0], cos * 0.5 + 0.5, sin * 0.5 * sign + 0.5);
        }

        for x in 0..rs {
            let c = centre_start + x;
            let i = rim_start + x;
            if top {
                out.indices.extend_from_slice(&[i, i + 1, c]);
            } else {
                out.indices.extend_from_slice(&[i + 1, i, c]);
            }
        }
        out.group_since(group_start, if top { 1 } else { 2 });
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::assert_well_formed;
    use super::super::Group;
    use super::*;
    use std::f64::consts::PI;

    fn cylinder(r_top: f64, r_bottom: f64, radial: u32, height: u32) -> CylinderGeometry {
        CylinderGeometry {
            radius_top: r_top,
            radius_bottom: r_bottom,
            radial_segments: radial,
            height_segments: height,
            ..Default::default()
        }
    }

    #[test]
    fn default_cylinder() {
        let c = CylinderGeometry::default();
        // Torso 33·2, each cap 32 centres + 33 rim vertices.
        assert_eq!(c.counts(), (66 + 2 * 65, 64 + 32 + 32));
        let mesh = c.build();
        assert_well_formed(&mesh, c.counts(), "default cylinder");
        let groups = [
            Group { start: 0, count: 192, material_index: 0 },
            Group { start: 192, count: 96, material_index: 1 },
            Group { start: 288, count: 96, material_index: 2 },
        ];
        assert_eq!(mesh.groups, groups);
        // Vertex 0: θ = 0 on the top ring is at +z.
        assert_eq!(mesh.positions[0].to_array(), [0.0, 0.5, 1.0]);
    }

    #[test]
    fn cones_and_variants_are_well_formed() {
        let cases = [
            cylinder(0.0, 1.0, 8, 3),
            cylinder(1.0, 0.0, 5, 1),
            cylinder(0.5, 1.5, 7, 2),
            CylinderGeometry { open_ended: true, ..cylinder(1.0, 0.5, 6, 2) },
            CylinderGeometry { theta_start: PI / 4.0, theta_length: PI, ..cylinder(1.0, 1.5, 5, 1) },
        ];
        for (k, c) in cases.iter().enumerate() {
            assert_well_formed(&c.build(), c.counts(), &format!("cylinder {k}"));
        }
        // Cone: the apex row keeps only its lower triangles and there is no top cap.
        assert_eq!(cases[0].counts(), (9 * 4 + 17, 8 * 5 + 8));
        let cone = cases[0].build();
        assert_eq!(cone.groups.iter().map(|g| g.material_index).collect::<Vec<_>>(), [0, 2]);
        // Open-ended: the torso only.
        assert_eq!(cases[3].counts(), (21, 24));
        assert_eq!(cases[3].build().groups.len(), 1);
    }

    #[test]
    fn both_radii_zero_has_no_triangles() {
        let c = cylinder(0.0, 0.0, 4, 1);
        assert_eq!(c.counts(), (10, 0));
        let mesh = c.build();
        assert_eq!(mesh.triangle_count(), 0);
        assert_eq!(mesh.groups, [Group { start: 0, count: 0, material_index: 0 }]);
    }

    #[test]
    fn counts_match_build() {
        for (rt, rb) in [(1.0, 1.0), (0.0, 1.0), (1.0, 0.0), (0.0, 0.0), (-1.0, f64::NAN)] {
            for open_ended in [false, true] {
                for (radial, height) in [(0, 0), (0, 2), (3, 0), (3, 1), (4, 3)] {
                    let c = CylinderGeometry { open_ended, ..cylinder(rt, rb, radial, height) };
                    let mesh = c.build();
                    assert_eq!((mesh.vertex_count() as u64, mesh.triangle_count() as u64), c.counts(), "{c:?}");
                }
            }
        }
    }
}
