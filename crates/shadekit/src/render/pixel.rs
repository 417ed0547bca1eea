//! Shading the visible pixels: interpolate what their triangle carries and evaluate the model.
//!
//! flat = the face normal (textbook: the colour computed once per face); Gouraud = the vertex
//! components, interpolated perspective-correctly; Phong = the interpolated, renormalised
//! normal, lit here. Back faces that are drawn use the negated normal (SHADING.md §S).
//!
//! Interpolation uses attribute planes: over a triangle, the screen-space barycentrics λₖ are
//! affine in the pixel position, so `Σ λₖ·(1/wₖ)·aₖ` and `Σ λₖ/wₖ` are planes too, and the
//! perspective-correct value is their quotient. A [`TriangleShader`] sets the planes up once
//! per triangle (relative to the triangle's first pixel, to keep f32 precision); each pixel
//! then costs a few multiply-adds and one division.
//!
//! Pixels that are lit per pixel (Phong, threejs flat) and Gouraud pixels go through a
//! [`LitBatch`]: a triangle's row runs are queued into its lanes and interpolated together, in
//! SIMD lanes, and a full batch of [`BATCH`] is lit (`shading::lanes`) and encoded at once. A
//! triangle of a few pixels fills no vector of its own: its lanes' divisions and square roots
//! wait for the batch's ([`finish_lit`]), to be done with other triangles' in whole vectors.
//! Unlit and textbook-flat pixels are finished one at a time ([`Prepared::unlit_sample`]).
//! Either way each pixel gets the same operations, so its bytes do not depend on the batch it
//! was in. Where a frame is only the colour image, a Gouraud triangle's term planes are made a
//! quicker way that gives the same bytes but not always the same float bits
//! (`SetUp::summed_plane`); the AOVs and float layers get the exact planes.

use super::geometry_pass::{DrawVertices, FaceData, GeometryPass};
use super::prepare::{Draw, Mode, Prepared};
use crate::raster::setup::RasterTriangle;
use crate::raster::triangles::TriangleList;
use crate::raster::SUBPIXEL_ONE;
use crate::scene::LightingModel;
use crate::shading::lanes::{shade_lanes, simd_dispatch, Lanes, LightTerms, Soa3, BATCH};
use crate::shading::{Components, SurfaceMaterial};
use glam::{Vec3, Vec3A};

/// What shading a pixel produced, before resolve.
#[derive(Clone, Copy)]
pub struct Sample {
    pub components: Components,
    /// Unit view-space shading normal.
    pub normal: Vec3,
    /// View-space distance along −Z.
    pub view_depth: f32,
}

/// `c + dx·x + dy·y` for a scalar or vector attribute, x and y relative to the plane's origin.
#[derive(Clone, Copy, Default)]
struct Plane<T> {
    c: T,
    dx: T,
    dy: T,
}

impl Plane<Vec3> {
    /// The plane in 4-lane vectors: the same operations on each component, in one instruction.
    #[inline(always)]
    fn wide(&self) -> Plane<Vec3A> {
        Plane { c: self.c.into(), dx: self.dx.into(), dy: self.dy.into() }
    }
}

impl<T> Plane<T>
where
    T: Copy + std::ops::Mul<f32, Output = T> + std::ops::Add<Output = T>,
{
    /// The plane of `Σ wₖ·aₖ` given the planes of the three weights.
    fn weighted(w: &[Plane<f32>; 3], a: [T; 3]) -> Self {
        let sum = |f: fn(&Plane<f32>) -> f32| a[0] * f(&w[0]) + a[1] * f(&w[1]) + a[2] * f(&w[2]);
        Plane { c: sum(|p| p.c), dx: sum(|p| p.dx), dy: sum(|p| p.dy) }
    }

    #[inline]
    fn at(&self, x: f32, y: f32) -> T {
        self.c + self.dx * x + self.dy * y
    }
}

/// The shading inputs of a triangle whose pixels are finished one at a time (unlit, textbook
/// flat), set up once and evaluated at each of its pixels.
pub struct TriangleShader<'a> {
    draw: &'a Draw<'a>,
    material: &'a SurfaceMaterial,
    face: FaceData,
    back_facing: bool,
    origin: (u32, u32),
    /// `Σ λₖ/wₖ`: the perspective divisor.
    divisor: Plane<f32>,
    /// View-space position and normal; `None` where the draw keeps none (see
    /// [`DrawVertices`]).
    position: Option<Plane<Vec3>>,
    normal: Option<Plane<Vec3>>,
    color: Option<Plane<Vec3>>,
}

/// The shading inputs of a triangle whose pixels go through a [`LitBatch`] (lit per pixel, or
/// Gouraud): what its lanes interpolate, set up once per tile it is visible in.
pub struct BatchedTriangle<'a> {
    /// The first pixel of its box: the origin of its planes.
    origin: (u32, u32),
    material_index: usize,
    material: &'a SurfaceMaterial,
    planes: BatchedPlanes,
}

enum BatchedPlanes {
    Lit(LitTriangle),
    Gouraud(GouraudTriangle),
}

impl BatchedTriangle<'_> {
    /// The kind of batch its lanes go into.
    pub fn kind(&self) -> BatchKind {
        match self.planes {
            BatchedPlanes::Lit(_) => BatchKind::Lit,
            BatchedPlanes::Gouraud(_) => BatchKind::Gouraud,
        }
    }
}

/// A Gouraud triangle's term planes.
#[derive(Clone, Copy)]
struct GouraudPlanes {
    /// Ambient, diffuse, specular, lit at the vertices.
    lit: [Plane<Vec3>; 3],
    /// The emitted term; `None` where it is zero and only the colour image is made: then its
    /// pixels get +0 instead of the interpolated ±0. The two differ only in the sign of a zero,
    /// and only where the other terms sum to −0, which encodes to the same byte as +0 (and a
    /// non-finite sum stays non-finite: the other terms are interpolated with the same divisor).
    emitted: Option<Plane<Vec3>>,
}

/// What every set-up of a visible triangle starts from.
struct SetUp<'a> {
    t: &'a RasterTriangle,
    draw: &'a Draw<'a>,
    verts: &'a DrawVertices,
    /// The original triangle's vertices, and the barycentric coordinates of `t`'s corners in it.
    idx: [u32; 3],
    bary: [Vec3; 3],
    origin: (u32, u32),
    /// The planes of λₖ/wₖ, and their sum: the perspective divisor.
    weights: [Plane<f32>; 3],
    divisor: Plane<f32>,
}

impl SetUp<'_> {
    /// The plane of a vertex attribute (`get(i)`: its value at vertex `i` of the mesh).
    #[inline]
    fn plane(&self, get: impl Fn(usize) -> Vec3) -> Plane<Vec3> {
        attribute_plane(&self.weights, self.bary, self.idx, get)
    }

    /// [`Self::plane`] for an attribute whose interpolated values only the colour image's sums
    /// of terms read ([`sum_gouraud`]): for a triangle that was not clipped, made from the
    /// values at its corners directly, without the barycentric sums `v₀·b.x + v₁·b.y + v₂·b.z`
    /// whose coefficients are then 1 and 0 (half the plane's arithmetic; 2–3 % of a
    /// million-triangle Gouraud frame). The two differ only where those sums do: a −0 at a
    /// vertex may come out +0 (`−0 + v·0` is +0 for a `v` ≥ +0), and a non-finite value at one
    /// vertex makes every corner NaN there but only its own corner here. So each plane
    /// coefficient is the same number or a zero of the other sign, or non-finite in both, and
    /// so is every pixel's sum (a plane with a non-finite coefficient is non-finite at every
    /// pixel): the same colour bytes (a ±0 sum encodes alike, a non-finite one is black) and
    /// the same pixels reported non-finite. Float layers and AOVs, which would show the zero's
    /// sign, interpolate with [`Self::plane`].
    #[inline(always)]
    fn summed_plane(&self, get: impl Fn(usize) -> Vec3) -> Plane<Vec3> {
        match self.t.original_corners() {
            Some(corners) => corner_plane(&self.weights, corners.map(|k| Vec3A::from(get(self.idx[k] as usize)))),
            None => self.plane(get),
        }
    }

    /// A Gouraud term's plane: [`Self::summed_plane`] where only the sums read it.
    #[inline(always)]
    fn term_plane(&self, summed_only: bool, get: impl Fn(usize) -> Vec3) -> Plane<Vec3> {
        if summed_only {
            self.summed_plane(get)
        } else {
            self.plane(get)
        }
    }

    // The planes of the draw's view-space positions, normals and vertex colours, where it keeps
    // them. Inline, each on its own: returned together as an array from a call, they went
    // through the stack, and reloading them cost the set-ups 2–4 % of a big mesh's frame.

    #[inline(always)]
    fn position_plane(&self) -> Option<Plane<Vec3>> {
        let positions = &self.verts.out.view_position;
        (!positions.is_empty()).then(|| self.plane(|i| positions[i]))
    }

    #[inline(always)]
    fn normal_plane(&self) -> Option<Plane<Vec3>> {
        self.verts.out.view_normal.as_deref().map(|n| self.plane(|i| n[i]))
    }

    #[inline(always)]
    fn color_plane(&self) -> Option<Plane<Vec3>> {
        self.verts.base_color.as_deref().map(|c| self.plane(|i| c[i]))
    }

    /// −1 on back faces: the normal is flipped.
    fn sign(&self) -> f32 {
        if self.t.back_facing() {
            -1.0
        } else {
            1.0
        }
    }
}

/// The planes of λₖ/wₖ (k = 0, 1, 2) over pixel coordinates relative to `origin`. Inline: as a
/// call its array came back through the stack, and the set-ups of a big mesh's visible
/// triangles waited on reloading it (2–4 % of such a frame).
#[inline(always)]
fn weight_planes(t: &RasterTriangle, origin: (u32, u32)) -> [Plane<f32>; 3] {
    let inv_area = 1.0 / t.area() as f64;
    let cx = origin.0 as i64 * SUBPIXEL_ONE + SUBPIXEL_ONE / 2;
    let cy = origin.1 as i64 * SUBPIXEL_ONE + SUBPIXEL_ONE / 2;
    std::array::from_fn(|k| {
        let (a, b) = ((k + 1) % 3, (k + 2) % 3);
        // E_k = (b.x − a.x)(y − a.y) − (b.y − a.y)(x − a.x): ∂/∂x = −(b.y − a.y), ∂/∂y = b.x − a.x.
        let ddx = -((t.y[b] - t.y[a]) as f64) * SUBPIXEL_ONE as f64 * inv_area;
        let ddy = (t.x[b] - t.x[a]) as f64 * SUBPIXEL_ONE as f64 * inv_area;
        let at_origin = t.edge(k, cx, cy) as f64 * inv_area;
        let iw = t.inv_w[k] as f64;
        Plane { c: (at_origin * iw) as f32, dx: (ddx * iw) as f32, dy: (ddy * iw) as f32 }
    })
}

/// The plane of an attribute over a raster triangle from its values at the triangle's corners,
/// in 4-lane vectors: the same operations on each component, a third of the instructions.
#[inline(always)]
fn corner_plane(w: &[Plane<f32>; 3], values: [Vec3A; 3]) -> Plane<Vec3> {
    let p = Plane::weighted(w, values);
    Plane { c: p.c.into(), dx: p.dx.into(), dy: p.dy.into() }
}

/// The plane of a vertex attribute over a raster triangle (`get(i)`: its value at vertex `i`
/// of the mesh; `idx`: the original triangle's vertices; `bary`: the raster triangle's corners
/// in the original).
#[inline]
fn attribute_plane(w: &[Plane<f32>; 3], bary: [Vec3; 3], idx: [u32; 3], get: impl Fn(usize) -> Vec3) -> Plane<Vec3> {
    let orig = idx.map(|i| Vec3A::from(get(i as usize)));
    corner_plane(w, bary.map(|b| orig[0] * b.x + orig[1] * b.y + orig[2] * b.z))
}

impl Prepared<'_> {
    /// What the set-ups of visible triangle `id` start from.
    fn set_up<'a>(&'a self, pass: &'a GeometryPass, id: u32) -> SetUp<'a> {
        let t = pass.triangles.get(id);
        let draw = &self.draws[t.draw() as usize];
        let idx = t.vertices;
        let bounds = t.bounds();
        let origin = (bounds[0], bounds[1]);
        let weights = weight_planes(t, origin);
        let divisor = Plane::weighted(&weights, [1.0f32; 3]);
        // A piece of a clipped triangle: the original in clip space, as the geometry pass
        // clipped it.
        let bary = t.bary(|| {
            let m = self.vertex_transform(draw);
            idx.map(|i| m.clip_position(draw.mesh.positions[i as usize]))
        });
        SetUp { t, draw, verts: &pass.vertices[t.draw() as usize], idx, bary, origin, weights, divisor }
    }

    /// Sets up the shading of visible triangle `id`, one that is not batched
    /// ([`Self::is_batched`]).
    pub fn triangle_shader<'a>(&'a self, pass: &'a GeometryPass, id: u32) -> TriangleShader<'a> {
        let s = self.set_up(pass, id);
        let draw = s.draw;
        debug_assert!(!self.mode_lit_per_pixel(draw.mode) && draw.mode != Mode::Gouraud);
        let needs_face = draw.mode == Mode::Flat || draw.mode == Mode::Unlit && s.verts.out.view_normal.is_none();
        let (position, normal, color) = (s.position_plane(), s.normal_plane(), s.color_plane());
        TriangleShader {
            draw,
            material: &self.materials[draw.material],
            face: if needs_face { self.face_data(draw, s.verts, s.idx) } else { FaceData::default() },
            back_facing: s.t.back_facing(),
            origin: s.origin,
            divisor: s.divisor,
            position,
            normal,
            color,
        }
    }

    /// Sets up the shading of visible triangle `id`, one that is batched ([`Self::is_batched`]).
    pub fn batched_triangle<'a>(&'a self, pass: &'a GeometryPass, id: u32) -> BatchedTriangle<'a> {
        let s = self.set_up(pass, id);
        let (draw, verts) = (s.draw, s.verts);
        let material = &self.materials[draw.material];
        if draw.mode == Mode::Gouraud {
            return self.batched_gouraud(&s, material);
        }
        debug_assert!(self.mode_lit_per_pixel(draw.mode));
        let position = s.position_plane().expect("per-pixel lit draws keep their view positions");
        let (normal, color) = (s.normal_plane(), s.color_plane());
        let flat = draw.mode == Mode::Flat || normal.is_none();
        // The face's normal for a flat draw (which keeps no vertex normals); the zero normal
        // where a smooth one has none.
        let face_normal =
            flat.then(|| if draw.mode == Mode::Flat { self.face_normal(verts, s.idx) } else { Vec3::ZERO });
        let planes = BatchedPlanes::Lit(LitTriangle {
            divisor: s.divisor,
            position,
            normal: normal.unwrap_or_default(),
            color: color.unwrap_or_default(),
            sign: s.sign(),
            face_normal,
            material_color: color.is_none().then_some(material.color),
            orthographic: self.orthographic,
        });
        BatchedTriangle { origin: s.origin, material_index: draw.material, material, planes }
    }

    /// [`Self::batched_triangle`] for a Gouraud draw, from its set-up: only the planes it
    /// reads (the vertex colours are in its vertex lighting already).
    #[inline(always)]
    fn batched_gouraud<'a>(&self, s: &SetUp<'a>, material: &'a SurfaceMaterial) -> BatchedTriangle<'a> {
        let (draw, verts) = (s.draw, s.verts);
        // The geometry only the AOVs and float layers read (a colour-only frame keeps none).
        let (position, normal) = (s.position_plane(), s.normal_plane());
        let per_vertex = if s.t.back_facing() { &verts.gouraud_back } else { &verts.gouraud_front };
        let g = per_vertex.as_ref().expect("gouraud results for the drawn side");
        // A frame that is only the colour image (the draw keeps no positions then) reads the
        // emitted term only in the sum, where a zero one adds nothing (see
        // `GouraudPlanes::emitted`).
        let emissive = material.emissive;
        // Such a frame reads the terms only in their sums (`sum_gouraud`), whose planes may be
        // made the quicker way.
        let summed_only = position.is_none();
        let emitted = (position.is_some() || emissive != Vec3::ZERO).then(|| s.term_plane(summed_only, |_| emissive));
        let planes = BatchedPlanes::Gouraud(GouraudTriangle {
            divisor: s.divisor,
            position: position.unwrap_or_default(),
            normal: normal.unwrap_or_default(),
            planes: GouraudPlanes {
                lit: [
                    s.term_plane(summed_only, |i| g[i].ambient),
                    s.term_plane(summed_only, |i| g[i].diffuse),
                    s.term_plane(summed_only, |i| g[i].specular),
                ],
                emitted,
            },
            sign: s.sign(),
        });
        BatchedTriangle { origin: s.origin, material_index: draw.material, material, planes }
    }

    /// Whether the pixels of a draw in `mode` need lighting per pixel.
    fn mode_lit_per_pixel(&self, mode: Mode) -> bool {
        match mode {
            Mode::Phong => true,
            Mode::Flat => self.model == LightingModel::ThreeJs,
            Mode::Unlit | Mode::Gouraud => false,
        }
    }

    /// Whether the pixels of visible triangle `id` go through a [`LitBatch`] (lit per pixel, or
    /// Gouraud: set up by [`Self::batched_triangle`]) rather than being finished where they are
    /// found ([`Self::triangle_shader`]), known without setting its shading up.
    pub fn is_batched(&self, pass: &GeometryPass, id: u32) -> bool {
        self.mode_batched(self.draws[pass.triangles.get(id).draw() as usize].mode)
    }

    /// Whether the pixels of a draw in `mode` go through a [`LitBatch`].
    pub fn mode_batched(&self, mode: Mode) -> bool {
        self.mode_lit_per_pixel(mode) || mode == Mode::Gouraud
    }

    /// Interpolates the lanes queued since the last gather ([`LitBatch::queue_run`]), all
    /// pixels of triangle `t`, into the batch's lanes (which are of `t.kind()`): the surface
    /// points to light, or the Gouraud terms (`geometry`: also the position and normal, which
    /// only the AOVs and float layers read). Branch-free per pixel, so the loops run in SIMD
    /// lanes; each pixel gets exactly the operations a one-pixel loop would give it.
    pub fn gather(&self, t: &BatchedTriangle, geometry: bool, batch: &mut LitBatch) {
        let lanes = batch.queued();
        if lanes.is_empty() {
            return;
        }
        assert!(batch.kind == t.kind(), "the caller starts a batch of the triangle's kind");
        match &t.planes {
            BatchedPlanes::Lit(triangle) => {
                interpolate_lit(triangle, &batch.at, lanes.clone(), &mut batch.lanes, &mut batch.unfinished);
                batch.fill_material(t.material_index, t.material, lanes.start);
            }
            BatchedPlanes::Gouraud(triangle) if geometry => {
                interpolate_gouraud(triangle, &batch.at, lanes.clone(), &mut batch.lanes, &mut batch.emissive);
                // The interpolated emitted term overwrote what `fill_material` left there.
                batch.material_from = None;
            }
            BatchedPlanes::Gouraud(triangle) => {
                // Only the colour image reads the lanes: their sums are all it needs.
                sum_gouraud(triangle, &batch.at, lanes.clone(), &mut batch.sum);
                batch.summed = true;
            }
        }
        batch.gathered = lanes.end;
    }

    /// Lights a full or final [`LitBatch`] (a Gouraud batch is lit already); lane `i`'s sample
    /// is then [`LitBatch::sample`].
    pub fn light_batch(&self, batch: &mut LitBatch) {
        assert!(batch.is_gathered(), "every queued lane interpolated before lighting");
        if batch.kind == BatchKind::Lit {
            finish_lit(&mut batch.unfinished, &mut batch.lanes);
            shade_lanes(self.model, &self.lights, &mut batch.lanes, &mut batch.terms);
        }
    }

    /// Interpolates pixel (px, py) of the triangle `s` was set up for (one that is not batched:
    /// unlit, or textbook flat, the face's colour). The finished sample.
    pub fn unlit_sample(&self, s: &TriangleShader, px: u32, py: u32) -> Sample {
        debug_assert!(!self.mode_lit_per_pixel(s.draw.mode) && s.draw.mode != Mode::Gouraud);
        let x = (px - s.origin.0) as f32;
        let y = (py - s.origin.1) as f32;
        let inv = 1.0 / s.divisor.at(x, y);
        let position = s.position.expect("unlit draws keep their view positions").at(x, y) * inv;
        let sign = if s.back_facing { -1.0 } else { 1.0 };
        let (components, normal) = match s.draw.mode {
            Mode::Unlit => {
                let base_color = match &s.color {
                    Some(c) => c.at(x, y) * inv,
                    None => s.material.color,
                };
                let normal = s.normal.map(|n| n.at(x, y).normalize_or_zero() * sign).unwrap_or(s.face.normal);
                (Components { emissive: base_color, ..Components::ZERO }, normal)
            }
            Mode::Flat | Mode::Phong | Mode::Gouraud => (s.face.components, s.face.normal),
        };
        Sample { components, normal, view_depth: -position.z }
    }
}

/// What the pixels of one triangle interpolate.
struct LitTriangle {
    divisor: Plane<f32>,
    position: Plane<Vec3>,
    normal: Plane<Vec3>,
    color: Plane<Vec3>,
    /// −1 on back faces: the normal is flipped.
    sign: f32,
    /// Flat: the face normal instead of the normal plane.
    face_normal: Option<Vec3>,
    /// No vertex colours: the material colour instead of the colour plane.
    material_color: Option<Vec3>,
    orthographic: bool,
}

simd_dispatch! {
    /// The position, normal, view vector and base colour of the pixels at `at` in `lanes`,
    /// into the same lanes of `b`, or for the common cases what [`finish_lit`] makes them from
    /// (see [`Unfinished`]). Branch-free per pixel (the choices are selects), so it runs in
    /// SIMD lanes with the same operations, hence bits, as pixel by pixel.
    fn interpolate_lit(
        t: &LitTriangle,
        at: &PixelCoords,
        lanes: std::ops::Range<usize>,
        b: &mut Lanes<BATCH>,
        u: &mut Unfinished,
    ) {
        // The common cases (the material colour, a perspective camera) without the work of
        // the others; for a few lanes, with the divisions and square roots left to `finish_lit`.
        let defer = lanes.len() < DEFER_BELOW;
        match (t.face_normal, t.material_color, t.orthographic) {
            (None, Some(color), false) => {
                b.base_color.fill(lanes.clone(), color);
                u.note(lanes.clone(), if defer { Finish::Smooth } else { Finish::Done });
                if defer {
                    u.sign[lanes.clone()].fill(t.sign);
                    interpolate::<SMOOTH, true>(t, at, lanes, b, u);
                } else {
                    interpolate::<SMOOTH, false>(t, at, lanes, b, u);
                }
            }
            (Some(face), Some(color), false) => {
                b.base_color.fill(lanes.clone(), color);
                b.normal.fill(lanes.clone(), face);
                u.note(lanes.clone(), if defer { Finish::Flat } else { Finish::Done });
                if defer {
                    interpolate::<FLAT, true>(t, at, lanes, b, u);
                } else {
                    interpolate::<FLAT, false>(t, at, lanes, b, u);
                }
            }
            _ => {
                u.note(lanes.clone(), Finish::Done);
                interpolate::<ANY, false>(t, at, lanes, b, u);
            }
        }
    }
}

/// A triangle's lanes in a gather are finished by [`finish_lit`] when they are fewer than this
/// (a vector's worth and more are finished where they are interpolated, in whole vectors).
const DEFER_BELOW: usize = VECTOR_LANES;

/// Lanes of an AVX2 vector of f32: the chunk [`finish_lit`] takes at a time, and the width a
/// triangle's lanes are interpolated in when they fill one but not a [`WIDE_LANES`] chunk.
const VECTOR_LANES: usize = 8;
const _: () = assert!(BATCH.is_multiple_of(VECTOR_LANES) && BATCH / VECTOR_LANES <= 32);

/// Lanes of an AVX-512 vector of f32: the width a triangle's lanes are interpolated in when
/// they fill one (two AVX2 vectors, four SSE ones, elsewhere). In whole chunks of
/// [`VECTOR_LANES`] instead, the AVX-512 copies ran on half-width vectors: 1–3 % of a bunny
/// frame.
const WIDE_LANES: usize = 16;

/// Runs `$body` for each lane `$k` of `$start .. $start + $n` (at least `$w` of them) in whole
/// chunks of `$w`, the last one ending with the lanes (overlapping the one before: its lanes
/// are computed twice, to the same values), so that no lane goes to a scalar loop. A macro,
/// not a function taking a closure: `simd_dispatch`'s copies call a closure compiled for the
/// baseline, lane by lane, instead of inlining it.
macro_rules! in_whole_chunks {
    ($w:expr, $start:expr, $n:expr, |$k:ident| $body:expr) => {{
        let (start, n): (usize, usize) = ($start, $n);
        debug_assert!(n >= $w);
        for i in 0..n.div_ceil($w) {
            let first = start + (i * $w).min(n - $w);
            assert!(first + $w <= BATCH);
            for $k in first..first + $w {
                $body;
            }
        }
    }};
}

/// What [`finish_lit`] still does to a lane of a lit batch.
#[repr(u8)]
#[derive(Clone, Copy)]
enum Finish {
    /// The position, the view vector and the normal: the lane holds the planes' values of the
    /// position and normal, undivided and unnormalised, its divisor and its normal's sign.
    Smooth,
    /// The position and the view vector: as `Smooth`, with the face normal (final).
    Flat,
    /// Nothing: the lane is final.
    Done,
}

/// The per-lane values a lit batch's interpolation leaves for [`finish_lit`], which divides
/// and normalises all of a batch's lanes at once: a triangle of a big mesh has one to a few
/// pixels, too few for a vector of its own, and the divisions and square roots, done a lane at
/// a time, were most of its interpolation.
struct Unfinished {
    /// Bit `c`: lanes `c·VECTOR_LANES ..` (a chunk) hold an unfinished lane.
    chunks: u32,
    /// `Σ λₖ/wₖ` at the lane's pixel.
    divisor: [f32; BATCH],
    /// −1 on back faces: the normal is flipped.
    sign: [f32; BATCH],
    /// A [`Finish`]; [`FINISH_CHUNK`] entries past the batch, which [`Self::note`] may write.
    finish: [u8; BATCH + FINISH_CHUNK],
}

/// The entries of [`Unfinished::finish`] written at a time.
const FINISH_CHUNK: usize = 16;

impl Default for Unfinished {
    fn default() -> Self {
        Unfinished {
            chunks: 0,
            divisor: [1.0; BATCH],
            sign: [1.0; BATCH],
            finish: [Finish::Done as u8; BATCH + FINISH_CHUNK],
        }
    }
}

impl Unfinished {
    /// Notes what is left to do to `lanes` (not empty). In whole chunks of [`FINISH_CHUNK`]
    /// entries, which may run past the lanes: those after them are noted again when they are
    /// gathered, or are past the batch's last lane, which nothing reads. (A fill of exactly
    /// the lanes was a call to `memset` per triangle: 1–2 % of a big mesh's frame.)
    #[inline(always)]
    fn note(&mut self, lanes: std::ops::Range<usize>, finish: Finish) {
        for c in lanes.clone().step_by(FINISH_CHUNK) {
            let chunk: &mut [u8; FINISH_CHUNK] = (&mut self.finish[c..c + FINISH_CHUNK]).try_into().expect("a chunk");
            *chunk = [finish as u8; FINISH_CHUNK];
        }
        if !matches!(finish, Finish::Done) {
            let (first, last) = (lanes.start / VECTOR_LANES, (lanes.end - 1) / VECTOR_LANES);
            self.chunks |= (u32::MAX >> (31 - last)) & (u32::MAX << first);
        }
    }
}

simd_dispatch! {
    /// Finishes the lanes [`interpolate_lit`] left unfinished: the perspective division of the
    /// position, the view vector, the normal's normalisation and sign — the operations
    /// [`interpolate`]'s general loop gives them, lane by lane. A chunk of lanes at a time, in
    /// SIMD lanes, over the chunks that hold one (the finished lanes there are kept).
    fn finish_lit(u: &mut Unfinished, b: &mut Lanes<BATCH>) {
        let mut chunks = std::mem::take(&mut u.chunks);
        while chunks != 0 {
            let c = chunks.trailing_zeros() as usize * VECTOR_LANES;
            chunks &= chunks - 1;
            finish_chunk(u, b, c);
        }
    }
}

/// [`finish_lit`]'s work on lanes `c .. c + VECTOR_LANES`: branch-free, so one vector's worth.
#[inline(always)]
fn finish_chunk(u: &Unfinished, b: &mut Lanes<BATCH>, c: usize) {
    assert!(c + VECTOR_LANES <= BATCH, "a chunk within the batch");
    for k in c..c + VECTOR_LANES {
        let (finish, position, normal) = (u.finish[k], b.position.get(k), b.normal.get(k));
        let p = position * (1.0 / u.divisor[k]);
        let done = finish == Finish::Done as u8;
        b.position.set(k, if done { position } else { p });
        b.view.set(k, if done { b.view.get(k) } else { (-p).normalize_or_zero() });
        let smooth = normal.normalize_or_zero() * u.sign[k];
        b.normal.set(k, if finish == Finish::Smooth as u8 { smooth } else { normal });
    }
}

/// The cases [`interpolate`] is specialised for, all with the material colour (filled in
/// already) and a perspective camera: smooth normals, or the face normal (filled in too). Any
/// other triangle goes through the general loop, [`ANY`].
const SMOOTH: u8 = 0;
const FLAT: u8 = 1;
const ANY: u8 = 2;

/// [`interpolate_lit`]'s loop for the triangles of case `CASE`; with `DEFER` (the two common
/// cases only) it evaluates the planes and leaves the rest to [`finish_lit`]. Each case skips
/// what its triangles do not need and gives the general loop's bits: its choices are selects of
/// values computed the same way, and `finish_lit` does the same operations. It writes through
/// `b` at indices the assert bounds, which is what lets the compiler vectorise it (separate
/// output slices would each need a run-time overlap check).
#[inline(always)]
fn interpolate<const CASE: u8, const DEFER: bool>(
    run: &LitTriangle,
    at: &PixelCoords,
    lanes: std::ops::Range<usize>,
    b: &mut Lanes<BATCH>,
    u: &mut Unfinished,
) {
    let (start, n) = (lanes.start, lanes.len());
    assert!(start + n <= BATCH, "lanes within the batch");
    if DEFER {
        // Fewer lanes than a vector: each lane's three components side by side in one instead.
        let (position, normal) = (run.position.wide(), run.normal.wide());
        for k in start..(start + n).min(BATCH) {
            let (x, y) = (at.x[k], at.y[k]);
            u.divisor[k] = run.divisor.at(x, y);
            b.position.set(k, position.at(x, y).into());
            if CASE == SMOOTH {
                b.normal.set(k, normal.at(x, y).into());
            }
        }
        return;
    }
    // Whole vectors, so no lane goes to a scalar loop.
    if n >= WIDE_LANES {
        in_whole_chunks!(WIDE_LANES, start, n, |k| interpolate_lane::<CASE>(run, at, k, b));
        return;
    }
    if n >= VECTOR_LANES {
        in_whole_chunks!(VECTOR_LANES, start, n, |k| interpolate_lane::<CASE>(run, at, k, b));
        return;
    }
    // A few lanes of the general case. Over lane numbers bounded by BATCH in the loop
    // condition itself: then the compiler drops the arrays' bounds checks.
    for k in start..(start + n).min(BATCH) {
        interpolate_lane::<CASE>(run, at, k, b);
    }
}

/// [`interpolate`]'s work on lane `k`, finished.
#[inline(always)]
fn interpolate_lane<const CASE: u8>(run: &LitTriangle, at: &PixelCoords, k: usize, b: &mut Lanes<BATCH>) {
    let face = run.face_normal.unwrap_or(Vec3::ZERO);
    let material_color = run.material_color.unwrap_or(Vec3::ZERO);
    let (use_face, use_material, ortho) = (run.face_normal.is_some(), run.material_color.is_some(), run.orthographic);
    let (x, y) = (at.x[k], at.y[k]);
    let inv = 1.0 / run.divisor.at(x, y);
    let p = run.position.at(x, y) * inv;
    let v = (-p).normalize_or_zero();
    b.position.set(k, p);
    if CASE == FLAT {
        b.view.set(k, v);
        return;
    }
    // The divisor is positive, so the normal's direction needs no division.
    let smooth = run.normal.at(x, y).normalize_or_zero() * run.sign;
    if CASE == SMOOTH {
        b.normal.set(k, smooth);
        b.view.set(k, v);
        return;
    }
    let color = run.color.at(x, y) * inv;
    b.normal.set(k, if use_face { face } else { smooth });
    b.view.set(k, if ortho { Vec3::Z } else { v });
    b.base_color.set(k, if use_material { material_color } else { color });
}

/// What the pixels of one Gouraud triangle interpolate.
struct GouraudTriangle {
    divisor: Plane<f32>,
    position: Plane<Vec3>,
    normal: Plane<Vec3>,
    planes: GouraudPlanes,
    sign: f32,
}

simd_dispatch! {
    /// The four terms, the position and the normal of the pixels at `at` in `lanes`, of a
    /// Gouraud triangle, into the same lanes of `b` (and `emissive`), in SIMD lanes. (Writing
    /// through the two structs, at indices the assert bounds, is what lets the compiler
    /// vectorise: 18 separate output slices would each need a run-time overlap check.)
    fn interpolate_gouraud(
        run: &GouraudTriangle,
        at: &PixelCoords,
        lanes: std::ops::Range<usize>,
        b: &mut Lanes<BATCH>,
        emissive: &mut Soa3<BATCH>,
    ) {
        let (start, n) = (lanes.start, lanes.len());
        assert!(start + n <= BATCH, "lanes within the batch");
        let [ta, td, ts] = run.planes.lit;
        // A frame with more than the colour image always interpolates the emitted term.
        let te = run.planes.emitted.expect("the emitted plane where the terms are kept");
        // Lane numbers bounded in the loop condition, as in `interpolate`.
        for k in start..(start + n).min(BATCH) {
            let (x, y) = (at.x[k], at.y[k]);
            let inv = 1.0 / run.divisor.at(x, y);
            b.position.set(k, run.position.at(x, y) * inv);
            b.normal.set(k, run.normal.at(x, y).normalize_or_zero() * run.sign);
            b.ambient.set(k, ta.at(x, y) * inv);
            b.diffuse.set(k, td.at(x, y) * inv);
            b.specular.set(k, ts.at(x, y) * inv);
            emissive.set(k, te.at(x, y) * inv);
        }
    }
}

simd_dispatch! {
    /// For the colour image alone: the sum of the four terms of the pixels at `at` in `lanes`
    /// of a Gouraud triangle, into the same lanes of `sum` — [`Components::sum`] of the terms
    /// [`interpolate_gouraud`] gives, operation for operation, but without storing the terms
    /// and loading them back. Without an emitted plane, the zero emitted term is not added
    /// (see [`GouraudPlanes::emitted`]).
    fn sum_gouraud(run: &GouraudTriangle, at: &PixelCoords, lanes: std::ops::Range<usize>, sum: &mut Soa3<BATCH>) {
        match run.planes.emitted {
            Some(te) => sum_gouraud_lanes::<true>(run, te, at, lanes, sum),
            None => sum_gouraud_lanes::<false>(run, Plane::default(), at, lanes, sum),
        }
    }
}

#[inline(always)]
fn sum_gouraud_lanes<const EMITTED: bool>(
    run: &GouraudTriangle,
    te: Plane<Vec3>,
    at: &PixelCoords,
    lanes: std::ops::Range<usize>,
    sum: &mut Soa3<BATCH>,
) {
    let (start, n) = (lanes.start, lanes.len());
    assert!(start + n <= BATCH, "lanes within the batch");
    // Whole vectors, as in `interpolate`.
    if n >= WIDE_LANES {
        in_whole_chunks!(WIDE_LANES, start, n, |k| sum_gouraud_lane::<EMITTED>(run, &te, at, k, sum));
        return;
    }
    if n >= VECTOR_LANES {
        in_whole_chunks!(VECTOR_LANES, start, n, |k| sum_gouraud_lane::<EMITTED>(run, &te, at, k, sum));
        return;
    }
    // Fewer lanes than a vector: each lane's three components side by side in one instead.
    let [ta, td, ts] = [run.planes.lit[0].wide(), run.planes.lit[1].wide(), run.planes.lit[2].wide()];
    let te = te.wide();
    for k in start..(start + n).min(BATCH) {
        let (x, y) = (at.x[k], at.y[k]);
        let inv = 1.0 / run.divisor.at(x, y);
        let lit = td.at(x, y) * inv + ta.at(x, y) * inv + ts.at(x, y) * inv;
        sum.set(k, if EMITTED { lit + te.at(x, y) * inv } else { lit }.into());
    }
}

/// [`sum_gouraud_lanes`]'s work on lane `k` (a function, not a closure: `simd_dispatch`'s
/// copies for each instruction set inline functions, but call closures compiled for the
/// baseline).
#[inline(always)]
fn sum_gouraud_lane<const EMITTED: bool>(
    run: &GouraudTriangle,
    te: &Plane<Vec3>,
    at: &PixelCoords,
    k: usize,
    sum: &mut Soa3<BATCH>,
) {
    let [ta, td, ts] = &run.planes.lit;
    let (x, y) = (at.x[k], at.y[k]);
    let inv = 1.0 / run.divisor.at(x, y);
    // `Components::sum`'s grouping: ((diffuse + ambient) + specular) + emitted.
    let lit = td.at(x, y) * inv + ta.at(x, y) * inv + ts.at(x, y) * inv;
    sum.set(k, if EMITTED { lit + te.at(x, y) * inv } else { lit });
}

/// What a [`LitBatch`]'s lanes hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BatchKind {
    /// Surface points to light ([`interpolate_lit`]).
    Lit,
    /// Terms interpolated from lit vertices ([`interpolate_gouraud`], or only their sums:
    /// [`sum_gouraud`]): nothing to light.
    Gouraud,
}

/// Each lane's pixel, relative to the origin of its triangle's planes (whole numbers, as f32:
/// what the planes are evaluated at). [`QUEUE_CHUNK`] lanes longer than a batch, so that a
/// run is written in whole chunks.
struct PixelCoords {
    x: [f32; BATCH + QUEUE_CHUNK],
    y: [f32; BATCH + QUEUE_CHUNK],
}

/// Lanes [`LitBatch::queue_run`] writes at a time.
const QUEUE_CHUNK: usize = 8;

/// 0, 1, …, `QUEUE_CHUNK − 1`: a chunk's columns after its first.
const CHUNK_STEPS: [f32; QUEUE_CHUNK] = {
    let mut steps = [0.0; QUEUE_CHUNK];
    let mut j = 0;
    while j < QUEUE_CHUNK {
        steps[j] = j as f32;
        j += 1;
    }
    steps
};

/// Up to [`BATCH`] pixels waiting for their lighting, as lanes.
///
/// Pixels come in as row runs ([`LitBatch::queue_run`]), whose lanes get their coordinates;
/// then one gather ([`Prepared::gather`]) interpolates all the lanes queued since the last,
/// which belong to one triangle: a triangle's runs of a tile are queued together, so the
/// interpolation fills whole vectors even where the runs are short.
pub struct LitBatch {
    pub kind: BatchKind,
    pub lanes: Lanes<BATCH>,
    /// The lighting kernel's scratch.
    terms: LightTerms<BATCH>,
    /// What [`finish_lit`] does to the lanes of a lit batch before they are lit.
    unfinished: Unfinished,
    at: PixelCoords,
    /// Lanes `gathered..lanes.len` are queued and not yet interpolated.
    gathered: usize,
    /// Each lane's emitted term (its material's).
    emissive: Soa3<BATCH>,
    /// A Gouraud batch for the colour image alone: each lane's sum of its terms, which are not
    /// kept ([`sum_gouraud`]); `summed` says the batch's lanes hold these.
    sum: Soa3<BATCH>,
    summed: bool,
    /// The row runs the lanes came from, in lane order: `(x0, y, count)`.
    runs: Vec<(u32, u32, u32)>,
    /// `(material, lane)`: lanes `lane..BATCH` hold that material's parameters (see
    /// [`LitBatch::fill_material`]).
    material_from: Option<(usize, usize)>,
}

impl Default for LitBatch {
    fn default() -> Self {
        LitBatch {
            kind: BatchKind::Lit,
            lanes: Lanes::default(),
            terms: LightTerms::default(),
            unfinished: Unfinished::default(),
            at: PixelCoords { x: [0.0; BATCH + QUEUE_CHUNK], y: [0.0; BATCH + QUEUE_CHUNK] },
            gathered: 0,
            emissive: Soa3::ZERO,
            sum: Soa3::ZERO,
            summed: false,
            runs: Vec::with_capacity(BATCH),
            material_from: None,
        }
    }
}

impl LitBatch {
    pub fn len(&self) -> usize {
        self.lanes.len
    }

    pub fn room(&self) -> usize {
        BATCH - self.lanes.len
    }

    /// Gives lanes `start..` the parameters of material `index` (`m`). They are written for
    /// the rest of the batch at once and kept while runs of the same material follow — from
    /// one batch to the next too — since writing them per run cost as much as interpolating a
    /// run of a few pixels.
    fn fill_material(&mut self, index: usize, m: &SurfaceMaterial, start: usize) {
        if matches!(self.material_from, Some((i, from)) if i == index && from <= start) {
            return;
        }
        self.lanes.fill_material(start..BATCH, m);
        self.emissive.fill(start..BATCH, m.emissive);
        self.material_from = Some((index, start));
    }

    /// Queues the pixels `x0 .. x0 + count` of row `py`, all covered by triangle `t`; the batch
    /// must have room for them, and every lane queued since the last gather must be of `t`.
    pub fn queue_run(&mut self, t: &BatchedTriangle, x0: u32, py: u32, count: usize) {
        let start = self.lanes.len;
        assert!(start + count <= BATCH, "the caller splits runs to fit the batch");
        // Whole numbers below 2¹⁶, so the float additions below are exact.
        let (x, y) = ((x0 - t.origin.0) as f32, (py - t.origin.1) as f32);
        // Whole chunks (fixed-size loops, a vector add and a few stores each); the lanes
        // written past the run are not queued, and the next run or nothing reads them.
        let mut c = 0;
        while c < count {
            let lanes = start + c..start + c + QUEUE_CHUNK;
            let xs: &mut [f32; QUEUE_CHUNK] = (&mut self.at.x[lanes.clone()]).try_into().expect("a whole chunk");
            let ys: &mut [f32; QUEUE_CHUNK] = (&mut self.at.y[lanes]).try_into().expect("a whole chunk");
            let first = x + c as f32;
            for j in 0..QUEUE_CHUNK {
                xs[j] = first + CHUNK_STEPS[j];
                ys[j] = y;
            }
            c += QUEUE_CHUNK;
        }
        self.lanes.len += count;
        self.runs.push((x0, py, count as u32));
    }

    /// The lanes queued and not yet gathered.
    fn queued(&self) -> std::ops::Range<usize> {
        self.gathered..self.lanes.len
    }

    /// Whether every queued lane has been gathered (the batch can be lit).
    pub fn is_gathered(&self) -> bool {
        self.gathered == self.lanes.len
    }

    pub fn clear(&mut self) {
        self.unfinished.chunks = 0;
        self.lanes.len = 0;
        self.summed = false;
        self.gathered = 0;
        self.runs.clear();
    }

    /// Makes the (empty or `kind`) batch a `kind` batch; false when it holds the other kind.
    pub fn start(&mut self, kind: BatchKind) -> bool {
        if self.len() == 0 {
            self.kind = kind;
        }
        self.kind == kind
    }

    /// The batch's runs as `(first lane, x0, y, count)`.
    /// The row runs the lanes came from, in lane order: `(x0, y, count)` (the first run's
    /// lanes from lane 0, each next run's after them).
    pub fn run_list(&self) -> &[(u32, u32, u32)] {
        &self.runs
    }

    pub fn runs(&self) -> impl Iterator<Item = (usize, u32, u32, usize)> + '_ {
        self.runs.iter().scan(0, |lane, &(x0, y, count)| {
            let first = *lane;
            *lane += count as usize;
            Some((first, x0, y, count as usize))
        })
    }

    /// The lanes' sums of their terms, where the batch holds only those (see [`sum_gouraud`]).
    pub fn sums(&self) -> Option<&Soa3<BATCH>> {
        self.summed.then_some(&self.sum)
    }

    /// Lane `i`'s terms, once lit (not of a summed batch).
    #[inline]
    pub fn components(&self, i: usize) -> Components {
        debug_assert!(!self.summed, "a summed batch keeps no terms");
        self.lanes.components(i, self.emissive.get(i))
    }

    /// Lane `i`'s sample, once lit.
    #[inline]
    pub fn sample(&self, i: usize) -> Sample {
        Sample {
            components: self.components(i),
            normal: self.lanes.normal.get(i),
            view_depth: -self.lanes.position.z[i],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_rng::Rng;

    /// Magnitudes from 1e-6 to 1e2, either sign, and some exact zeros.
    fn value(rng: &mut Rng) -> f32 {
        let v = (rng.next() * 2.0 - 1.0) * 10f32.powf(rng.next() * 8.0 - 6.0);
        if rng.next() < 0.1 {
            0.0
        } else {
            v
        }
    }

    /// A vector of [`value`]s.
    fn vector(rng: &mut Rng) -> Vec3 {
        Vec3::new(value(rng), value(rng), value(rng))
    }

    /// A plane whose coefficients are [`vector`]s.
    fn plane(rng: &mut Rng) -> Plane<Vec3> {
        Plane { c: vector(rng), dx: vector(rng), dy: vector(rng) }
    }

    /// A batch's lanes at random pixels of a tile.
    fn pixel_coords(rng: &mut Rng) -> PixelCoords {
        let mut at = PixelCoords { x: [0.0; BATCH + QUEUE_CHUNK], y: [0.0; BATCH + QUEUE_CHUNK] };
        for k in 0..BATCH {
            (at.x[k], at.y[k]) = ((rng.next() * 64.0).floor(), (rng.next() * 64.0).floor());
        }
        at
    }

    /// Whatever path a lane takes — finished where it is interpolated, in whole vectors or one
    /// by one, or left to `finish_lit` — it gets the general loop's bits.
    #[test]
    fn lit_lanes_get_the_general_loops_bits_on_every_path() {
        let mut rng = Rng(0x11F1_7A5E);
        let at = pixel_coords(&mut rng);
        let bits = |s: &Soa3<BATCH>, k: usize| s.get(k).to_array().map(f32::to_bits);
        let (mut b, mut u) = (Lanes::<BATCH>::default(), Unfinished::default());
        let mut checked = 0;
        for round in 0..300 {
            let flat = round % 3 == 0;
            let (face, material) = (vector(&mut rng), vector(&mut rng));
            let t = LitTriangle {
                // A divisor that stays positive over the tile, as a triangle's does.
                divisor: Plane { c: 0.5 + rng.next(), dx: rng.next() * 1e-3, dy: rng.next() * 1e-3 },
                position: plane(&mut rng),
                normal: plane(&mut rng),
                color: plane(&mut rng),
                sign: if round % 2 == 0 { 1.0 } else { -1.0 },
                face_normal: flat.then_some(face),
                material_color: Some(material),
                orthographic: false,
            };
            // Runs of 1 to 40 lanes from assorted starts, so that chunks hold lanes of other
            // runs, finished and not.
            let n = [1, 2, 3, 5, 7, 8, 9, 15, 16, 17, 23, 40][round % 12];
            let start = (rng.next() * (BATCH - n) as f32) as usize;
            let lanes = start..start + n;
            interpolate_lit(&t, &at, lanes.clone(), &mut b, &mut u);
            let deferred = u.chunks != 0;
            assert_eq!(deferred, n < DEFER_BELOW, "{n} lanes");
            finish_lit(&mut u, &mut b);
            let (mut r, mut ru) = (Lanes::<BATCH>::default(), Unfinished::default());
            r.base_color.fill(lanes.clone(), t.material_color.unwrap());
            interpolate::<ANY, false>(&t, &at, lanes.clone(), &mut r, &mut ru);
            for k in lanes {
                let what = format!("lane {k} of {n} from {start}, flat {flat}");
                assert_eq!(bits(&b.position, k), bits(&r.position, k), "position, {what}");
                assert_eq!(bits(&b.view, k), bits(&r.view, k), "view, {what}");
                assert_eq!(bits(&b.normal, k), bits(&r.normal, k), "normal, {what}");
                assert_eq!(bits(&b.base_color, k), bits(&r.base_color, k), "colour, {what}");
                checked += 1;
            }
        }
        assert!(checked > 3000);
    }

    /// What `SetUp::summed_plane` claims: a plane made from the corners' values directly is
    /// the barycentric-sum plane but for the sign of a zero, or non-finite where it is — at
    /// each coefficient and so at each pixel — for whole triangles of either winding.
    #[test]
    fn a_plane_from_the_corners_is_the_barycentric_plane_but_for_a_zeros_sign() {
        let mut rng = Rng(0xC0_12E2);
        let special = [0.0, -0.0, f32::INFINITY, f32::NAN];
        let (mut signs, mut non_finite) = (0, 0);
        for round in 0..4000 {
            let weights = [0; 3].map(|_| Plane { c: value(&mut rng), dx: value(&mut rng), dy: value(&mut rng) });
            // Vertex values with a zero of either sign, or now and then an infinity or a NaN.
            let mut values = [vector(&mut rng), vector(&mut rng), vector(&mut rng)];
            for v in &mut values {
                for c in 0..3 {
                    if rng.next() < 0.15 {
                        v[c] = special[(rng.next() * if round % 8 == 0 { 4.0 } else { 2.0 }) as usize % 4];
                    }
                }
            }
            let corners = if round % 2 == 0 { [0, 1, 2] } else { [0, 2, 1] };
            let exact = attribute_plane(&weights, corners.map(|k| Vec3::AXES[k]), [0, 1, 2], |i| values[i]);
            let direct = corner_plane(&weights, corners.map(|k| Vec3A::from(values[k])));
            let (x, y) = ((rng.next() * 64.0).floor(), (rng.next() * 64.0).floor());
            for (what, a, b) in [
                ("c", exact.c, direct.c),
                ("dx", exact.dx, direct.dx),
                ("dy", exact.dy, direct.dy),
                ("at a pixel", exact.at(x, y), direct.at(x, y)),
            ] {
                for c in 0..3 {
                    let (a, b) = (a[c], b[c]);
                    if a.is_finite() {
                        assert_eq!(a, b, "{what}[{c}] of round {round}");
                        signs += (a.to_bits() != b.to_bits()) as u32;
                    } else {
                        assert!(!b.is_finite(), "{what}[{c}] of round {round}: {a} and {b}");
                        non_finite += (a.is_nan() != b.is_nan()) as u32;
                    }
                }
            }
        }
        // Both differences occur: the bits are not the same.
        assert!(signs > 10 && non_finite > 10, "{signs} zeros of another sign, {non_finite} NaN for ±∞");
    }

    #[test]
    fn a_gouraud_lanes_sum_is_the_sum_of_its_interpolated_terms_bit_for_bit() {
        let mut rng = Rng(0x5EED_0F6A);
        let at = pixel_coords(&mut rng);
        for round in 0..200 {
            let zero = Plane { c: Vec3::ZERO, dx: Vec3::ZERO, dy: Vec3::ZERO };
            let emitted = round % 2 == 0;
            let run = GouraudTriangle {
                // A divisor that stays positive over the tile, as a triangle's does.
                divisor: Plane { c: 0.5 + rng.next(), dx: rng.next() * 1e-3, dy: rng.next() * 1e-3 },
                position: plane(&mut rng),
                normal: plane(&mut rng),
                planes: GouraudPlanes {
                    lit: [plane(&mut rng), plane(&mut rng), plane(&mut rng)],
                    emitted: Some(if emitted { plane(&mut rng) } else { zero }),
                },
                sign: 1.0,
            };
            // Without an emitted term the sum skips it; the terms interpolate its zero plane.
            let summed = GouraudTriangle {
                planes: GouraudPlanes { emitted: emitted.then_some(run.planes.emitted.unwrap()), ..run.planes },
                ..run
            };
            // Runs shorter than a vector, of whole vectors, and between (the last vector
            // overlapping the one before).
            let lanes = 3..3 + [1, 5, 8, 13, 29, BATCH - 8][round % 6];
            let (mut b, mut emissive) = (Lanes::<BATCH>::default(), Soa3::ZERO);
            interpolate_gouraud(&run, &at, lanes.clone(), &mut b, &mut emissive);
            let mut sum = Soa3::ZERO;
            sum_gouraud(&summed, &at, lanes.clone(), &mut sum);
            for k in lanes {
                let terms = b.components(k, emissive.get(k)).sum();
                let got = sum.get(k);
                if emitted {
                    assert_eq!(got.to_array().map(f32::to_bits), terms.to_array().map(f32::to_bits), "lane {k}");
                } else {
                    // The zero emitted term is not added: the same value, a zero's sign aside.
                    assert_eq!(got, terms, "lane {k}");
                }
            }
        }
    }
}
