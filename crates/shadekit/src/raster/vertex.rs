//! Vertex stage: object-space positions and normals to view space and clip space.
//!
//! This is three.js's vertex shader, `mvPosition = modelViewMatrix · p`,
//! `gl_Position = projectionMatrix · mvPosition`, `vNormal = normalize(normalMatrix · n)`, in f32
//! with matrices computed in f64 on the CPU and rounded once, as WebGL uploads them.
//! Structure-of-arrays output, computed in parallel chunks.

use glam::{Mat3, Mat4, Vec3, Vec4};
use rayon::prelude::*;

/// The transformed vertices of one draw.
#[derive(Clone, Debug, Default)]
pub struct VertexOutput {
    pub clip: Vec<Vec4>,
    pub view_position: Vec<Vec3>,
    /// Unit view-space normals, when the mesh has normals.
    pub view_normal: Option<Vec<Vec3>>,
}

const CHUNK: usize = 4096;

pub fn transform(
    positions: &[Vec3],
    normals: Option<&[Vec3]>,
    model_view: &Mat4,
    projection: &Mat4,
    normal_matrix: &Mat3,
) -> VertexOutput {
    let mut view_position = vec![Vec3::ZERO; positions.len()];
    let mut clip = vec![Vec4::ZERO; positions.len()];
    view_position.par_chunks_mut(CHUNK).zip(clip.par_chunks_mut(CHUNK)).enumerate().for_each(|(chunk, (vp, cp))| {
        let base = chunk * CHUNK;
        for (i, (v, c)) in vp.iter_mut().zip(cp.iter_mut()).enumerate() {
            let mv = *model_view * positions[base + i].extend(1.0);
            *v = mv.truncate();
            *c = *projection * mv;
        }
    });
    let view_normal = normals.map(|ns| ns.par_iter().map(|n| (*normal_matrix * *n).normalize_or_zero()).collect());
    VertexOutput { clip, view_position, view_normal }
}
