//! The per-frame geometry work: vertex stage, per-vertex lighting for Gouraud draws, triangle
//! setup, and the per-face data of flat shading.
//!
//! Draws run in parallel; each keeps its triangles in index order, and the results are
//! concatenated in draw order, so the triangle list — and with it the image — does not depend
//! on the number of threads.

use super::prepare::{Draw, Mode, Prepared};
use crate::raster::setup::{
    project_vertex, setup_projected, setup_triangle, ProjectedVertex, RasterTriangle, Viewport,
};
use crate::raster::triangles::{Chunked, MAX_CHUNK_LEN};
use crate::raster::vertex::{transform, VertexOutput};
use crate::scene::{LightingModel, Side};
use crate::shading::lanes::{shade_lanes, Lanes, BATCH};
use crate::shading::{shade, Components, SurfacePoint};
use glam::Vec3;
use rayon::prelude::*;

/// Vertex results of one draw.
pub struct DrawVertices {
    pub out: VertexOutput,
    /// Per-vertex base colour (material colour ⊙ vertex colour); `None`: the material colour.
    pub base_color: Option<Vec<Vec3>>,
    /// Gouraud: lighting evaluated at each vertex with its normal (front) and negated (back).
    pub gouraud_front: Option<Vec<Components>>,
    pub gouraud_back: Option<Vec<Components>>,
    /// Each vertex projected to the image once, for the triangles that need no clipping.
    pub screen: Vec<ProjectedVertex>,
}

/// What flat shading needs of the original triangle.
#[derive(Clone, Copy, Debug, Default)]
pub struct FaceData {
    /// Unit geometric normal of the view-space triangle, oriented toward the viewer.
    pub normal: Vec3,
    /// Textbook flat: the colour components evaluated once at the centroid.
    pub components: Components,
}

pub struct GeometryPass {
    pub vertices: Vec<DrawVertices>,
    pub triangles: Chunked,
}

/// Triangles per set-up work item. Clipping turns one triangle into at most 7, so a chunk's
/// raster triangles stay within [`MAX_CHUNK_LEN`].
pub const SETUP_CHUNK: usize = 8192;
const _: () = assert!(SETUP_CHUNK * 7 <= MAX_CHUNK_LEN);

pub fn view_vector(orthographic: bool, p: Vec3) -> Vec3 {
    if orthographic {
        Vec3::Z
    } else {
        (-p).normalize_or_zero()
    }
}

impl Prepared<'_> {
    pub fn base_color(&self, draw: &Draw, verts: &DrawVertices, index: u32) -> Vec3 {
        match &verts.base_color {
            Some(c) => c[index as usize],
            None => self.materials[draw.material].color,
        }
    }

    fn vertex_stage(&self, draw: &Draw) -> DrawVertices {
        let out = transform(
            &draw.mesh.positions,
            draw.mesh.normals.as_deref(),
            &draw.model_view,
            &self.projection,
            &draw.normal_matrix,
        );
        let color = self.materials[draw.material].color;
        let base_color = draw.vertex_colors.then(|| match &draw.mesh.colors {
            Some(cs) => cs.iter().map(|c| color * *c).collect(),
            // three.js multiplies by the default generic attribute (0, 0, 0): black.
            None => vec![Vec3::ZERO; draw.mesh.positions.len()],
        });
        let viewport = Viewport { width: self.width, height: self.height };
        let screen = out.clip.par_iter().with_min_len(4096).map(|c| project_vertex(*c, &viewport)).collect();
        let mut verts = DrawVertices { out, base_color, gouraud_front: None, gouraud_back: None, screen };
        if draw.mode == Mode::Gouraud {
            let material = &self.materials[draw.material];
            let normals = verts.out.view_normal.as_ref().expect("gouraud draws have normals");
            // Lit in batches of lanes, as the pixels are: the same kernel, the same bits.
            let eval = |sign: f32| -> Vec<Components> {
                let mut lit = vec![Components::ZERO; normals.len()];
                lit.par_chunks_mut(BATCH).enumerate().for_each(|(c, out)| {
                    let mut lanes = Lanes::<BATCH>::default();
                    for (k, i) in (c * BATCH..c * BATCH + out.len()).enumerate() {
                        let position = verts.out.view_position[i];
                        let point = SurfacePoint {
                            position,
                            normal: normals[i] * sign,
                            view: view_vector(self.orthographic, position),
                            base_color: self.base_color(draw, &verts, i as u32),
                        };
                        let lane = lanes.push(material, &point);
                        debug_assert_eq!(lane, k);
                    }
                    shade_lanes(self.model, &self.lights, &mut lanes);
                    for (k, o) in out.iter_mut().enumerate() {
                        *o = lanes.components(k, material.emissive);
                    }
                });
                lit
            };
            let front = (draw.side != Side::Back).then(|| eval(1.0));
            let back = (draw.side != Side::Front).then(|| eval(-1.0));
            verts.gouraud_front = front;
            verts.gouraud_back = back;
        }
        verts
    }

    /// What flat shading needs of triangle `idx` of a draw (used where a draw needs it).
    pub fn face_data(&self, draw: &Draw, verts: &DrawVertices, idx: [u32; 3]) -> FaceData {
        let p = idx.map(|i| verts.out.view_position[i as usize]);
        let centroid = (p[0] + p[1] + p[2]) / 3.0;
        let mut normal = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
        let toward_viewer = if self.orthographic { normal.z } else { normal.dot(-centroid) };
        if toward_viewer < 0.0 {
            normal = -normal;
        }
        let mut face = FaceData { normal, components: Components::ZERO };
        if self.model == LightingModel::Textbook && draw.mode == Mode::Flat {
            let base = idx.iter().map(|&i| self.base_color(draw, verts, i)).sum::<Vec3>() / 3.0;
            let point = SurfacePoint {
                position: centroid,
                normal,
                view: view_vector(self.orthographic, centroid),
                base_color: base,
            };
            face.components = shade(self.model, &self.materials[draw.material], &self.lights, &point);
        }
        face
    }

    /// Sets up triangles `range` (triangle numbers within the draw) of one draw into `tris`.
    fn setup_range(
        &self,
        draw_index: usize,
        draw: &Draw,
        verts: &DrawVertices,
        range: std::ops::Range<usize>,
        tris: &mut Vec<RasterTriangle>,
    ) {
        let viewport = Viewport { width: self.width, height: self.height };
        let indices = &draw.mesh.indices[draw.first_index + range.start * 3..draw.first_index + range.end * 3];
        for (t, idx) in indices.chunks_exact(3).enumerate() {
            let idx = [idx[0], idx[1], idx[2]];
            let triangle = (range.start + t) as u32;
            let screen = idx.map(|i| &verts.screen[i as usize]);
            if screen.iter().all(|v| v.inside) {
                setup_projected(screen, &viewport, draw.cull(), draw.mirrored, draw_index as u32, triangle, tris);
            } else {
                let clip = idx.map(|i| verts.out.clip[i as usize]);
                setup_triangle(clip, &viewport, draw.cull(), draw.mirrored, draw_index as u32, triangle, tris);
            }
        }
    }

    /// The frame's geometry work. `recycled`: empty triangle chunks of an earlier frame, whose
    /// allocations set-up reuses (a frame of a big mesh would otherwise allocate, fault in and
    /// free its size in memory each time).
    pub fn geometry_pass(&self, mut recycled: Vec<Vec<RasterTriangle>>) -> GeometryPass {
        let vertices: Vec<DrawVertices> = self.draws.par_iter().map(|d| self.vertex_stage(d)).collect();
        // Set-up work in chunks of SETUP_CHUNK triangles in (draw, triangle) order, a chunk
        // spanning draws where they are small, so one big mesh spreads over the threads and
        // many small ones do not make many tiny chunks.
        let mut chunks: Vec<Vec<(usize, std::ops::Range<usize>)>> = vec![Vec::new()];
        let mut room = SETUP_CHUNK;
        for (i, d) in self.draws.iter().enumerate() {
            let (mut start, n) = (0, d.index_count / 3);
            while start < n {
                if room == 0 {
                    chunks.push(Vec::new());
                    room = SETUP_CHUNK;
                }
                let end = n.min(start + room);
                chunks.last_mut().expect("at least one chunk").push((i, start..end));
                room -= end - start;
                start = end;
            }
        }
        recycled.resize_with(chunks.len(), Vec::new);
        let chunks: Vec<Vec<RasterTriangle>> = chunks
            .into_par_iter()
            .zip(recycled)
            .map(|(segments, mut tris)| {
                // Most triangles give one raster triangle (clipping may give more, culling none).
                tris.clear();
                tris.reserve(segments.iter().map(|(_, r)| r.len()).sum());
                for (i, range) in segments {
                    self.setup_range(i, &self.draws[i], &vertices[i], range, &mut tris);
                }
                tris
            })
            .collect();
        GeometryPass { vertices, triangles: Chunked::new(chunks) }
    }
}
