//! Vertex stage: object-space positions and normals to view space, and each vertex projected
//! to the image.
//!
//! This is three.js's vertex shader, `mvPosition = modelViewMatrix · p`,
//! `gl_Position = projectionMatrix · mvPosition`, `vNormal = normalize(normalMatrix · n)`, in f32
//! with matrices computed in f64 on the CPU and rounded once, as WebGL uploads them.
//! Structure-of-arrays output, computed in parallel chunks. Clip-space positions are not kept:
//! set-up needs them only for the few triangles that cross the clip volume, and recomputes them
//! there with [`clip_position`] (the same operations, so the same bits) — a frame of a big mesh
//! is 16 bytes per vertex smaller for it.

use super::setup::{project_vertex, ProjectedVertex, Viewport};
use glam::{Mat3, Mat4, Vec3, Vec4};
use rayon::prelude::*;

/// The transformed vertices of one draw.
#[derive(Clone, Debug, Default)]
pub struct VertexOutput {
    pub view_position: Vec<Vec3>,
    /// Unit view-space normals, when the mesh has normals.
    pub view_normal: Option<Vec<Vec3>>,
    /// Each vertex projected to the image once, for the triangles that need no clipping.
    pub screen: Vec<ProjectedVertex>,
}

/// The matrices of one draw's vertex stage.
#[derive(Clone, Copy, Debug)]
pub struct VertexTransform {
    pub model_view: Mat4,
    pub projection: Mat4,
    pub normal_matrix: Mat3,
}

impl VertexTransform {
    /// View-space and clip-space position of an object-space point.
    #[inline]
    fn view_and_clip(&self, p: Vec3) -> (Vec4, Vec4) {
        let mv = self.model_view * p.extend(1.0);
        (mv, self.projection * mv)
    }

    /// View-space position of an object-space point, bit for bit what [`transform`] stores.
    #[inline]
    pub fn view_position(&self, p: Vec3) -> Vec3 {
        self.view_and_clip(p).0.truncate()
    }

    /// Unit view-space normal of an object-space normal, bit for bit what [`transform`] stores.
    #[inline]
    pub fn view_normal(&self, n: Vec3) -> Vec3 {
        (self.normal_matrix * n).normalize_or_zero()
    }

    /// `gl_Position` of an object-space point, bit for bit what [`transform`] projects.
    #[inline]
    pub fn clip_position(&self, p: Vec3) -> Vec4 {
        self.view_and_clip(p).1
    }
}

const CHUNK: usize = 4096;

/// `v` as `len` copies of `fill`, in its own allocation where that is big enough.
fn refill<T: Clone>(v: &mut Vec<T>, len: usize, fill: T) {
    v.clear();
    v.resize(len, fill);
}

/// Transforms a draw's vertices into `out`, reusing its allocations (a frame of a big mesh would
/// otherwise allocate and fault in its size in memory each time). `view`: also store the
/// view-space positions and normals; without it `out` holds only the projections (a draw
/// whose pixels read neither; see [`VertexTransform::view_position`] for computing them where
/// needed).
pub fn transform(
    positions: &[Vec3],
    normals: Option<&[Vec3]>,
    m: &VertexTransform,
    viewport: &Viewport,
    view: bool,
    out: &mut VertexOutput,
) {
    let n = positions.len();
    refill(&mut out.screen, n, ProjectedVertex::default());
    if view {
        refill(&mut out.view_position, n, Vec3::ZERO);
        out.view_position.par_chunks_mut(CHUNK).zip(out.screen.par_chunks_mut(CHUNK)).enumerate().for_each(
            |(chunk, (vp, sp))| {
                let base = chunk * CHUNK;
                for (i, (v, s)) in vp.iter_mut().zip(sp.iter_mut()).enumerate() {
                    let (mv, clip) = m.view_and_clip(positions[base + i]);
                    *v = mv.truncate();
                    *s = project_vertex(clip, viewport);
                }
            },
        );
    } else {
        out.view_position = Vec::new();
        out.screen.par_chunks_mut(CHUNK).enumerate().for_each(|(chunk, sp)| {
            for (i, s) in sp.iter_mut().enumerate() {
                *s = project_vertex(m.clip_position(positions[chunk * CHUNK + i]), viewport);
            }
        });
    }
    match normals.filter(|_| view) {
        Some(ns) => {
            let vn = out.view_normal.get_or_insert_with(Vec::new);
            refill(vn, n, Vec3::ZERO);
            vn.par_chunks_mut(CHUNK).zip(ns.par_chunks(CHUNK)).for_each(|(vn, ns)| {
                for (v, n) in vn.iter_mut().zip(ns) {
                    *v = m.view_normal(*n);
                }
            });
        }
        None => out.view_normal = None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recomputed_positions_are_the_stored_bits() {
        // Set-up recomputes clip positions and Gouraud lighting view positions and normals
        // from these methods: they must be what the stage stores and projects.
        let m = VertexTransform {
            model_view: Mat4::from_cols_array(&[
                0.8, 0.1, -0.59, 0.0, -0.3, 0.93, 0.2, 0.0, 0.52, 0.35, 0.78, 0.0, 0.13, -0.27, -4.1, 1.0,
            ]),
            projection: Mat4::perspective_rh_gl(0.7, 1.3, 0.1, 100.0),
            normal_matrix: Mat3::from_cols_array(&[0.8, 0.1, -0.59, -0.3, 0.93, 0.2, 0.52, 0.35, 0.78]),
        };
        let viewport = Viewport { width: 97, height: 61 };
        let positions: Vec<Vec3> = (0..5000)
            .map(|i| Vec3::new((i as f32 * 0.37).sin(), (i as f32 * 0.11).cos(), (i % 17) as f32 * 0.3 - 2.0))
            .collect();
        let normals: Vec<Vec3> = positions.iter().map(|p| Vec3::new(p.y, p.z, p.x) - *p).collect();
        let mut with_view = VertexOutput::default();
        transform(&positions, Some(&normals), &m, &viewport, true, &mut with_view);
        let mut screen_only = VertexOutput::default();
        transform(&positions, Some(&normals), &m, &viewport, false, &mut screen_only);
        assert!(screen_only.view_position.is_empty() && screen_only.view_normal.is_none());
        let stored_normals = with_view.view_normal.as_ref().unwrap();
        let bits = |v: Vec3| v.to_array().map(f32::to_bits);
        for (i, p) in positions.iter().enumerate() {
            assert_eq!(bits(m.view_position(*p)), bits(with_view.view_position[i]));
            assert_eq!(bits(m.view_normal(normals[i])), bits(stored_normals[i]));
            let reprojected = project_vertex(m.clip_position(*p), &viewport);
            for s in [&with_view.screen[i], &screen_only.screen[i]] {
                assert_eq!((reprojected.x, reprojected.y), (s.x, s.y));
                assert_eq!((reprojected.z.to_bits(), reprojected.inv_w.to_bits()), (s.z.to_bits(), s.inv_w.to_bits()));
            }
        }
        // Reuse: a second, smaller draw into the same output.
        transform(&positions[..10], None, &m, &viewport, true, &mut with_view);
        assert_eq!((with_view.view_position.len(), with_view.screen.len()), (10, 10));
        assert!(with_view.view_normal.is_none());
    }
}
