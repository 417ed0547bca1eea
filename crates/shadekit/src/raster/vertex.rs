//! Vertex stage: object-space positions and normals to view space, and each vertex projected
//! to the image.
//!
//! This is three.js's vertex shader, `mvPosition = modelViewMatrix · p`,
//! `gl_Position = projectionMatrix · mvPosition`, `vNormal = normalize(normalMatrix · n)`, in f32
//! with matrices computed in f64 on the CPU and rounded once, as WebGL uploads them.
//! Structure-of-arrays output, computed in parallel chunks. Clip-space positions are not kept:
//! set-up needs them only for the few triangles that cross the clip volume, and recomputes them
//! there with [`VertexTransform::clip_position`] (the same operations, so the same bits) — a frame of a big mesh
//! is 16 bytes per vertex smaller for it.

use super::setup::{project_vertex_xyzw, ProjectedVertex, Viewport};
use crate::parallel::for_each_part;
use crate::shading::lanes::simd_dispatch;
use glam::{Mat3, Mat4, Vec3, Vec4};

/// The transformed vertices of one draw.
#[derive(Clone, Debug, Default)]
pub struct VertexOutput {
    pub view_position: Vec<Vec3>,
    /// Unit view-space normals, when the mesh has normals.
    pub view_normal: Option<Vec<Vec3>>,
    /// Each vertex projected to the image once, for the triangles that need no clipping.
    pub screen: Vec<ProjectedVertex>,
}

/// The matrices of one draw's vertex stage, as columns of scalars.
///
/// The products are written out per component in glam's order (`Mat4 · v = ((c₀x + c₁y) +
/// c₂z) + c₃w`, `Mat3 · n` likewise), so they are glam's bits (tested) — and a loop over
/// vertices of scalar products vectorises across vertices, where glam's 4-wide products would
/// keep one vertex per register.
#[derive(Clone, Copy, Debug)]
pub struct VertexTransform {
    model_view: [[f32; 4]; 4],
    projection: [[f32; 4]; 4],
    normal_matrix: [[f32; 3]; 3],
}

impl VertexTransform {
    pub fn new(model_view: &Mat4, projection: &Mat4, normal_matrix: &Mat3) -> Self {
        VertexTransform {
            model_view: model_view.to_cols_array_2d(),
            projection: projection.to_cols_array_2d(),
            normal_matrix: normal_matrix.to_cols_array_2d(),
        }
    }

    /// View-space position (with its w) and clip-space position of an object-space point.
    #[inline(always)]
    fn view_and_clip(&self, p: [f32; 3]) -> ([f32; 4], [f32; 4]) {
        let mv = mul4(&self.model_view, [p[0], p[1], p[2], 1.0]);
        (mv, mul4(&self.projection, mv))
    }

    /// View-space position of an object-space point, bit for bit what [`transform`] stores.
    #[inline]
    pub fn view_position(&self, p: Vec3) -> Vec3 {
        let (mv, _) = self.view_and_clip(p.to_array());
        Vec3::new(mv[0], mv[1], mv[2])
    }

    /// `gl_Position` of an object-space point, bit for bit what [`transform`] projects.
    #[inline]
    pub fn clip_position(&self, p: Vec3) -> Vec4 {
        Vec4::from_array(self.view_and_clip(p.to_array()).1)
    }

    /// Unit view-space normal of an object-space normal, bit for bit what [`transform`] stores.
    #[inline]
    pub fn view_normal(&self, n: Vec3) -> Vec3 {
        Vec3::from_array(normalize_or_zero(mul3(&self.normal_matrix, n.to_array())))
    }
}

/// `m · v` for columns `m`, as glam's SSE2 `Mat4 · Vec4` rounds it.
#[inline(always)]
fn mul4(m: &[[f32; 4]; 4], v: [f32; 4]) -> [f32; 4] {
    std::array::from_fn(|k| ((m[0][k] * v[0] + m[1][k] * v[1]) + m[2][k] * v[2]) + m[3][k] * v[3])
}

/// `m · v` for columns `m`, as glam's `Mat3 · Vec3` rounds it.
#[inline(always)]
fn mul3(m: &[[f32; 3]; 3], v: [f32; 3]) -> [f32; 3] {
    std::array::from_fn(|k| (m[0][k] * v[0] + m[1][k] * v[1]) + m[2][k] * v[2])
}

/// glam's `Vec3::normalize_or_zero`, on components.
#[inline(always)]
fn normalize_or_zero(v: [f32; 3]) -> [f32; 3] {
    let recip = 1.0 / ((v[0] * v[0] + v[1] * v[1]) + v[2] * v[2]).sqrt();
    let ok = recip.is_finite() & (recip > 0.0);
    v.map(|c| if ok { c * recip } else { 0.0 })
}

const CHUNK: usize = 4096;

/// `v` with `len` elements, in its own allocation where that is big enough. The callers
/// overwrite every element, so a buffer of the right length is left as it is.
pub(crate) fn refill<T: Clone>(v: &mut Vec<T>, len: usize, fill: T) {
    if v.len() != len {
        v.clear();
        v.resize(len, fill);
    }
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
        let parts = out.view_position.chunks_mut(CHUNK).zip(out.screen.chunks_mut(CHUNK)).zip(positions.chunks(CHUNK));
        for_each_part(parts.collect(), |_, ((vp, sp), ps)| project_chunk(m, viewport, ps, vp, sp));
    } else {
        out.view_position = Vec::new();
        let parts = out.screen.chunks_mut(CHUNK).zip(positions.chunks(CHUNK));
        for_each_part(parts.collect(), |_, (sp, ps)| project_chunk(m, viewport, ps, &mut [], sp));
    }
    match normals.filter(|_| view) {
        Some(ns) => {
            let vn = out.view_normal.get_or_insert_with(Vec::new);
            refill(vn, n, Vec3::ZERO);
            for_each_part(vn.chunks_mut(CHUNK).zip(ns.chunks(CHUNK)).collect(), |_, (vn, ns)| normal_chunk(m, ns, vn));
        }
        None => out.view_normal = None,
    }
}

simd_dispatch! {
    /// Projects `positions` into `screen` and, unless `view` is empty, stores their view-space
    /// positions there: one vertex per SIMD lane.
    fn project_chunk(
        m: &VertexTransform,
        viewport: &Viewport,
        positions: &[Vec3],
        view: &mut [Vec3],
        screen: &mut [ProjectedVertex],
    ) {
        assert_eq!(positions.len(), screen.len());
        if view.is_empty() {
            for (p, s) in positions.iter().zip(screen.iter_mut()) {
                *s = project_vertex_xyzw(m.view_and_clip(p.to_array()).1, viewport);
            }
        } else {
            assert_eq!(positions.len(), view.len());
            for ((p, v), s) in positions.iter().zip(view.iter_mut()).zip(screen.iter_mut()) {
                let (mv, clip) = m.view_and_clip(p.to_array());
                *v = Vec3::new(mv[0], mv[1], mv[2]);
                *s = project_vertex_xyzw(clip, viewport);
            }
        }
    }
}

simd_dispatch! {
    /// The unit view-space normals of `normals`, one per SIMD lane.
    fn normal_chunk(m: &VertexTransform, normals: &[Vec3], out: &mut [Vec3]) {
        for (n, o) in normals.iter().zip(out.iter_mut()) {
            *o = Vec3::from_array(normalize_or_zero(mul3(&m.normal_matrix, n.to_array())));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recomputed_positions_are_the_stored_bits() {
        // Set-up recomputes clip positions and Gouraud lighting view positions and normals
        // from these methods: they must be what the stage stores and projects.
        let model_view = Mat4::from_cols_array(&[
            0.8, 0.1, -0.59, 0.0, -0.3, 0.93, 0.2, 0.0, 0.52, 0.35, 0.78, 0.0, 0.13, -0.27, -4.1, 1.0,
        ]);
        let projection = Mat4::perspective_rh_gl(0.7, 1.3, 0.1, 100.0);
        let normal_matrix = Mat3::from_cols_array(&[0.8, 0.1, -0.59, -0.3, 0.93, 0.2, 0.52, 0.35, 0.78]);
        let m = VertexTransform::new(&model_view, &projection, &normal_matrix);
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
            // glam's products, as three.js's shader computes them in f32.
            let mv = model_view * p.extend(1.0);
            assert_eq!(bits(mv.truncate()), bits(with_view.view_position[i]));
            let clip = (projection * mv).to_array().map(f32::to_bits);
            assert_eq!(m.clip_position(*p).to_array().map(f32::to_bits), clip);
            assert_eq!(bits((normal_matrix * normals[i]).normalize_or_zero()), bits(stored_normals[i]));
            assert_eq!(bits(m.view_position(*p)), bits(with_view.view_position[i]));
            assert_eq!(bits(m.view_normal(normals[i])), bits(stored_normals[i]));
            let reprojected = super::super::setup::project_vertex(m.clip_position(*p), &viewport);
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
