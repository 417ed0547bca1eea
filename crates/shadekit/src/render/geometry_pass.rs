//! The per-frame geometry work: vertex stage, triangle setup, per-vertex lighting for Gouraud
//! draws, and the per-face data of flat shading.
//!
//! Draws run in parallel; each keeps its triangles in index order, and the results are
//! concatenated in draw order, so the triangle list — and with it the image — does not depend
//! on the number of threads. Gouraud vertices are lit after set-up, and only those that a kept
//! triangle uses, per side: the others (behind the mesh, off screen) no pixel reads — for a
//! closed mesh, half its vertices.

use super::prepare::{Draw, Mode, Prepared};
use super::timing::{StageTimes, Stopwatch};
use crate::parallel::{for_each_part, map_parts};
use crate::raster::setup::{setup_projected, setup_triangle, DrawSetup, RasterTriangle, Viewport};
use crate::raster::triangles::{Chunked, MAX_CHUNK_LEN};
use crate::raster::vertex::{refill, transform, VertexOutput, VertexTransform};
use crate::scene::{LightingModel, Side};
use crate::shading::lanes::{shade_lanes, simd_dispatch, Lanes, LightTerms, Soa3, BATCH};
use crate::shading::{shade, Components, SurfacePoint};
use glam::Vec3;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// Vertex results of one draw.
#[derive(Default)]
pub struct DrawVertices {
    /// For a Gouraud draw of a frame that is only the colour image, `view_position` is empty
    /// and `view_normal` `None`: no pixel reads them (a frame of a big mesh is 24 bytes per
    /// vertex smaller for it).
    pub out: VertexOutput,
    /// Per-vertex base colour (material colour ⊙ vertex colour); `None`: the material colour.
    pub base_color: Option<Vec<Vec3>>,
    /// Gouraud: lighting evaluated at each vertex with its normal (front) and negated (back),
    /// at the vertices a set-up triangle of that side uses (the others hold stale values, which
    /// no pixel reads).
    pub gouraud_front: Option<Vec<VertexLight>>,
    pub gouraud_back: Option<Vec<VertexLight>>,
    /// Gouraud: which vertices the set-up triangles of each side use, marked during set-up.
    used_front: Vec<AtomicBool>,
    used_back: Vec<AtomicBool>,
}

/// The lit terms of a Gouraud vertex (the emitted term is the material's, the same at every
/// vertex, so it is not stored per vertex).
#[derive(Clone, Copy, Debug, Default)]
pub struct VertexLight {
    pub ambient: Vec3,
    pub diffuse: Vec3,
    pub specular: Vec3,
}

simd_dispatch! {
    /// The view-space positions, normals (times `sign`) and view vectors of mesh vertices
    /// `vertices` into lanes 0.. of `lanes`, recomputed as the vertex stage computes them (the
    /// same operations, so the same bits): a loop over lanes, so that their square roots and
    /// divisions run side by side in vector lanes. The vertices' object-space values are
    /// gathered into lanes first, in a loop of their own: read from the mesh in the loop that
    /// computes, in the order the batch indexes them, they kept it scalar (2 % of a
    /// sphere-1m-gouraud frame).
    fn surface_points(
        m: &VertexTransform,
        positions: &[Vec3],
        normals: &[Vec3],
        vertices: &[usize],
        sign: f32,
        orthographic: bool,
        lanes: &mut Lanes<BATCH>,
    ) {
        let n = vertices.len();
        assert!(n <= BATCH, "a batch of vertices");
        let (mut object_positions, mut object_normals) = (Soa3::<BATCH>::ZERO, Soa3::<BATCH>::ZERO);
        for (k, &i) in vertices.iter().enumerate() {
            object_positions.set(k, positions[i]);
            object_normals.set(k, normals[i]);
        }
        for k in 0..n {
            let position = m.view_position(object_positions.get(k));
            lanes.position.set(k, position);
            lanes.normal.set(k, m.view_normal(object_normals.get(k)) * sign);
            lanes.view.set(k, view_vector(orthographic, position));
        }
    }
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

/// A finished frame's buffers, emptied of meaning, for the next frame to reuse.
#[derive(Default)]
pub struct Recycled {
    chunks: Vec<Vec<RasterTriangle>>,
    vertices: Vec<DrawVertices>,
    /// The bins' tile lists.
    pub tile_lists: Vec<Vec<u32>>,
}

impl GeometryPass {
    /// This frame's buffers for the next, with the bins' `tile_lists`.
    pub fn recycle(self, tile_lists: Vec<Vec<u32>>) -> Recycled {
        Recycled { chunks: self.triangles.into_empty_chunks(), vertices: self.vertices, tile_lists }
    }
}

/// Most triangles per set-up work item. Clipping turns one triangle into at most 7, so a
/// chunk's raster triangles stay within [`MAX_CHUNK_LEN`].
pub const SETUP_CHUNK: usize = 8192;
/// Most vertices per work item of the Gouraud vertex lighting.
const LIGHT_CHUNK: usize = 4096;
const _: () = assert!(SETUP_CHUNK * 7 <= MAX_CHUNK_LEN);

/// The size of the work items a frame's `n` things (triangles, vertices) are split into: at
/// most `most`, less where that gives each thread a few items (a mesh of a few thousand
/// triangles would otherwise be one item, set up, binned and lit on one thread while the
/// others wait), but not under `most / 8`. Where the items end changes no pixel: ids keep the
/// submission order whatever the chunks, and each vertex is lit alike in any item.
fn item_size(n: usize, most: usize) -> usize {
    // Four items per thread, but never more than 1024 items smaller than `most` (so set-up's
    // chunks stay far fewer than `MAX_CHUNKS` however many threads there are).
    let items = (4 * rayon::current_num_threads()).min(1024);
    n.div_ceil(items).clamp(most / 8, most)
}

/// Which sides of a draw's vertices are lit per vertex, `(front, back)`: a Gouraud draw's
/// shown sides; none for other draws.
fn gouraud_sides(draw: &Draw) -> (bool, bool) {
    let lit = |not: Side| draw.mode == Mode::Gouraud && draw.side != not;
    (lit(Side::Back), lit(Side::Front))
}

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

    pub(super) fn vertex_transform(&self, draw: &Draw) -> VertexTransform {
        VertexTransform::new(&draw.model_view, &self.projection, &draw.normal_matrix)
    }

    fn viewport(&self) -> Viewport {
        Viewport { width: self.width, height: self.height }
    }

    /// The vertex stage of one draw into `verts` (a finished frame's, whose allocations it
    /// reuses). `keep_geometry`: the frame has AOVs or float layers, which read the view-space
    /// position and normal of every pixel.
    fn vertex_stage(&self, draw: &Draw, keep_geometry: bool, verts: &mut DrawVertices) {
        let m = self.vertex_transform(draw);
        // A flat draw's pixels take the face's normal, never the vertices'.
        let normals = draw.mesh.normals.as_deref().filter(|_| draw.mode != Mode::Flat);
        let positions = &draw.mesh.positions;
        // A Gouraud draw's pixels read view positions and normals only for the AOVs and float
        // layers; its vertex lighting recomputes them where they are not stored.
        let store_view = keep_geometry || draw.mode != Mode::Gouraud;
        transform(positions, normals, &m, &self.viewport(), store_view, &mut verts.out);
        let color = self.materials[draw.material].color;
        verts.base_color = draw.vertex_colors.then(|| match &draw.mesh.colors {
            Some(cs) => cs.iter().map(|c| color * *c).collect(),
            // three.js multiplies by the default generic attribute (0, 0, 0): black.
            None => vec![Vec3::ZERO; positions.len()],
        });
        // The sides a Gouraud draw lights: nothing marked yet (set-up marks what it keeps).
        let (front, back) = gouraud_sides(draw);
        let unmark = |used: &mut Vec<AtomicBool>, lit: bool| {
            used.clear();
            if lit {
                used.resize_with(positions.len(), || AtomicBool::new(false));
            }
        };
        unmark(&mut verts.used_front, front);
        unmark(&mut verts.used_back, back);
    }

    /// The lighting of a Gouraud draw's vertices that set-up marked, per side, into the last
    /// frame's buffers where it had them.
    fn light_vertices(&self, draw: &Draw, verts: &mut DrawVertices) {
        let (lit_front, lit_back) = gouraud_sides(draw);
        let mut front = lit_front.then(|| verts.gouraud_front.take().unwrap_or_default());
        let mut back = lit_back.then(|| verts.gouraud_back.take().unwrap_or_default());
        if draw.mode == Mode::Gouraud {
            let m = self.vertex_transform(draw);
            let positions = &draw.mesh.positions;
            let material = &self.materials[draw.material];
            let normals = draw.mesh.normals.as_deref().expect("gouraud draws have normals");
            let out = &verts.out;
            // Lit in batches of lanes, as the pixels are: the same kernel, the same bits. Each
            // work item takes a range of vertices and lights the marked ones, a batch at a time:
            // their indices first, then their surface points lane by lane.
            let eval = |sign: f32, lit: &mut Vec<VertexLight>, used: &[AtomicBool]| {
                refill(lit, positions.len(), VertexLight::default());
                let chunk = item_size(positions.len(), LIGHT_CHUNK);
                for_each_part(lit.chunks_mut(chunk).zip(used.chunks(chunk)).collect(), |c, (lit, used)| {
                    let mut lanes = Lanes::<BATCH>::default();
                    let mut terms = LightTerms::default();
                    lanes.fill_material(0..BATCH, material);
                    // The batch's vertices, as indices into the mesh.
                    let mut vertices = [0usize; BATCH];
                    let mut flush = |lanes: &mut Lanes<BATCH>, vertices: &[usize], lit: &mut [VertexLight]| {
                        match &out.view_normal {
                            Some(stored) => {
                                for (k, &i) in vertices.iter().enumerate() {
                                    let position = out.view_position[i];
                                    lanes.position.set(k, position);
                                    lanes.normal.set(k, stored[i] * sign);
                                    lanes.view.set(k, view_vector(self.orthographic, position));
                                }
                            }
                            None => surface_points(&m, positions, normals, vertices, sign, self.orthographic, lanes),
                        }
                        match &verts.base_color {
                            Some(colors) => {
                                vertices.iter().enumerate().for_each(|(k, &i)| lanes.base_color.set(k, colors[i]))
                            }
                            None => lanes.base_color.fill(0..vertices.len(), material.color),
                        }
                        lanes.len = vertices.len();
                        shade_lanes(self.model, &self.lights, lanes, &mut terms);
                        for (k, &i) in vertices.iter().enumerate() {
                            let (ambient, diffuse, specular) =
                                (lanes.ambient.get(k), lanes.diffuse.get(k), lanes.specular.get(k));
                            lit[i - c * chunk] = VertexLight { ambient, diffuse, specular };
                        }
                    };
                    let mut n = 0;
                    for (j, used) in used.iter().enumerate() {
                        if used.load(Ordering::Relaxed) {
                            vertices[n] = c * chunk + j;
                            n += 1;
                            if n == BATCH {
                                flush(&mut lanes, &vertices, lit);
                                n = 0;
                            }
                        }
                    }
                    if n > 0 {
                        flush(&mut lanes, &vertices[..n], lit);
                    }
                });
            };
            if let Some(lit) = &mut front {
                eval(1.0, lit, &verts.used_front);
            }
            if let Some(lit) = &mut back {
                eval(-1.0, lit, &verts.used_back);
            }
        }
        (verts.gouraud_front, verts.gouraud_back) = (front, back);
    }

    /// [`FaceData::normal`] alone, inline: what a flat triangle's batched set-up needs, without
    /// the textbook components (a call to [`Self::face_data`] there cost sphere-1m-flat 3 %).
    #[inline(always)]
    pub fn face_normal(&self, verts: &DrawVertices, idx: [u32; 3]) -> Vec3 {
        self.face_normal_and_centroid(verts, idx).0
    }

    /// The unit geometric normal of triangle `idx` of a draw's view-space vertices, oriented
    /// toward the viewer (what a flat pixel is lit with), and the triangle's centroid.
    #[inline(always)]
    fn face_normal_and_centroid(&self, verts: &DrawVertices, idx: [u32; 3]) -> (Vec3, Vec3) {
        let p = idx.map(|i| verts.out.view_position[i as usize]);
        let centroid = (p[0] + p[1] + p[2]) / 3.0;
        let normal = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
        let toward_viewer = if self.orthographic { normal.z } else { normal.dot(-centroid) };
        (if toward_viewer < 0.0 { -normal } else { normal }, centroid)
    }

    /// What flat shading needs of triangle `idx` of a draw (used where a draw needs it).
    pub fn face_data(&self, draw: &Draw, verts: &DrawVertices, idx: [u32; 3]) -> FaceData {
        let (normal, centroid) = self.face_normal_and_centroid(verts, idx);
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
        let viewport = self.viewport();
        let setup =
            DrawSetup { viewport: &viewport, cull: draw.cull(), mirrored: draw.mirrored, draw: draw_index as u32 };
        let indices = &draw.mesh.indices[draw.first_index + range.start * 3..draw.first_index + range.end * 3];
        // A triangle that crosses the clip volume (rare): clip-space positions recomputed for
        // clipping (as the shading set-up recomputes them for a clipped piece's barycentrics).
        let clip = |idx: [u32; 3], tris: &mut Vec<RasterTriangle>| {
            let transform = self.vertex_transform(draw);
            let positions = idx.map(|i| transform.clip_position(draw.mesh.positions[i as usize]));
            setup_triangle(positions, &setup, idx, tris);
        };
        let marks = draw.mode == Mode::Gouraud;
        set_up_triangles(indices, verts, &setup, marks, &clip, tris);
    }

    /// The frame's geometry work. `recycled`: an earlier frame's buffers, whose allocations
    /// this frame reuses (a frame of a big mesh would otherwise allocate, fault in and free its
    /// size in memory each time). `keep_geometry`: as for [`Self::vertex_stage`]. Its three
    /// stages' times go to `times`, as laps of `watch`.
    pub fn geometry_pass(
        &self,
        recycled: Recycled,
        keep_geometry: bool,
        watch: &mut Stopwatch,
        times: &mut StageTimes,
    ) -> GeometryPass {
        let Recycled { chunks: mut recycled, mut vertices, .. } = recycled;
        vertices.resize_with(self.draws.len(), DrawVertices::default);
        // Draw by draw as rayon splits them (a scene of many small draws, such as knots-2m's
        // 2000, would spend more handing them out one at a time); a big draw's chunks within
        // are shared out (`crate::parallel`).
        self.draws.par_iter().zip(&mut vertices).for_each(|(d, v)| self.vertex_stage(d, keep_geometry, v));
        times.vertex = watch.lap();
        // Set-up work in chunks of `chunk` triangles in (draw, triangle) order, a chunk spanning
        // draws where they are small, so one big mesh spreads over the threads and many small
        // ones do not make many tiny chunks.
        let chunk = item_size(self.draws.iter().map(|d| d.index_count / 3).sum(), SETUP_CHUNK);
        let mut chunks: Vec<Vec<(usize, std::ops::Range<usize>)>> = vec![Vec::new()];
        let mut room = chunk;
        for (i, d) in self.draws.iter().enumerate() {
            let (mut start, n) = (0, d.index_count / 3);
            while start < n {
                if room == 0 {
                    chunks.push(Vec::new());
                    room = chunk;
                }
                let end = n.min(start + room);
                chunks.last_mut().expect("at least one chunk").push((i, start..end));
                room -= end - start;
                start = end;
            }
        }
        recycled.resize_with(chunks.len(), Vec::new);
        let chunks: Vec<Vec<RasterTriangle>> =
            map_parts(chunks.into_iter().zip(recycled).collect(), |_, (segments, mut tris)| {
                // Most triangles give one raster triangle (clipping may give more, culling none).
                tris.clear();
                tris.reserve(segments.iter().map(|(_, r)| r.len()).sum());
                for (i, range) in segments {
                    self.setup_range(i, &self.draws[i], &vertices[i], range, &mut tris);
                }
                tris
            });
        times.setup = watch.lap();
        // Gouraud vertices are lit once set-up has marked the ones its triangles use.
        self.draws.par_iter().zip(&mut vertices).for_each(|(d, v)| self.light_vertices(d, v));
        times.vertex_lighting = watch.lap();
        GeometryPass { vertices, triangles: Chunked::new(chunks) }
    }
}

/// Sets up the triangle of vertices `idx`, which crosses the clip volume.
type ClipSetUp<'a> = dyn Fn([u32; 3], &mut Vec<RasterTriangle>) + 'a;

simd_dispatch! {
    /// Sets up the triangles of `indices` into `tris`; `clip` sets up one that crosses the clip
    /// volume. `marks`: a Gouraud draw, whose kept triangles mark the vertices whose lighting
    /// their pixels will read. Compiled per instruction set with the set-up of a triangle
    /// inside the volume and its small-box test inline (from a loop built for the baseline
    /// they were two calls per triangle: 2–5 % of a big mesh's frame).
    fn set_up_triangles(
        indices: &[u32],
        verts: &DrawVertices,
        setup: &DrawSetup,
        marks: bool,
        clip: &ClipSetUp,
        tris: &mut Vec<RasterTriangle>,
    ) {
        for idx in indices.chunks_exact(3) {
            let idx = [idx[0], idx[1], idx[2]];
            let screen = idx.map(|i| &verts.out.screen[i as usize]);
            let kept = tris.len();
            if screen.iter().all(|v| v.inside()) {
                setup_projected(screen, setup, idx, tris);
            } else {
                clip(idx, tris);
            }
            if marks && tris.len() > kept {
                // Its pixels will read these vertices' lighting, of the side it shows (every
                // piece of a clipped triangle has the original's side). A relaxed store: all
                // stores write `true`, so the marks do not depend on the threads' order.
                let used = if tris[kept].back_facing() { &verts.used_back } else { &verts.used_front };
                for i in idx {
                    used[i as usize].store(true, Ordering::Relaxed);
                }
            }
        }
    }
}
