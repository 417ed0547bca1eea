//! Shading one visible pixel: interpolate what its triangle carries and evaluate the model.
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

use super::geometry_pass::{view_vector, FaceData, GeometryPass};
use super::prepare::{Draw, Mode, Prepared};
use crate::raster::setup::RasterTriangle;
use crate::raster::SUBPIXEL_ONE;
use crate::scene::LightingModel;
use crate::shading::lanes::{shade_lanes, Lanes, BATCH};
use crate::shading::{Components, SurfaceMaterial, SurfacePoint};
use glam::Vec3;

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

/// A triangle's shading inputs, set up once and evaluated at each of its pixels.
pub struct TriangleShader<'a> {
    id: u32,
    draw: &'a Draw<'a>,
    material: &'a SurfaceMaterial,
    face: FaceData,
    back_facing: bool,
    origin: (u32, u32),
    /// `Σ λₖ/wₖ`: the perspective divisor.
    divisor: Plane<f32>,
    position: Plane<Vec3>,
    normal: Option<Plane<Vec3>>,
    color: Option<Plane<Vec3>>,
    gouraud: Option<[Plane<Vec3>; 4]>,
}

impl<'a> TriangleShader<'a> {
    pub fn id(&self) -> u32 {
        self.id
    }
}

/// The planes of λₖ/wₖ (k = 0, 1, 2) over pixel coordinates relative to `origin`.
fn weight_planes(t: &RasterTriangle, origin: (u32, u32)) -> [Plane<f32>; 3] {
    let inv_area = 1.0 / t.area as f64;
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

impl Prepared<'_> {
    /// Sets up the shading of visible triangle `id`.
    pub fn triangle_shader<'a>(&'a self, pass: &'a GeometryPass, id: u32) -> TriangleShader<'a> {
        let t = &pass.triangles[id as usize];
        let draw = &self.draws[t.draw as usize];
        let verts = &pass.vertices[t.draw as usize];
        let first = draw.first_index + t.triangle as usize * 3;
        let idx = [draw.mesh.indices[first], draw.mesh.indices[first + 1], draw.mesh.indices[first + 2]];
        let origin = (t.bounds[0], t.bounds[1]);
        let w = weight_planes(t, origin);
        let divisor = Plane::weighted(&w, [1.0f32; 3]);
        // Each raster vertex's value of an attribute of the original triangle.
        let at_vertices = |attr: &dyn Fn(usize) -> Vec3| {
            let orig = idx.map(|i| attr(i as usize));
            t.bary.map(|b| orig[0] * b.x + orig[1] * b.y + orig[2] * b.z)
        };
        let plane = |attr: &dyn Fn(usize) -> Vec3| Plane::weighted(&w, at_vertices(attr));
        let position = plane(&|i| verts.out.view_position[i]);
        let normal = verts.out.view_normal.as_ref().map(|n| plane(&|i| n[i]));
        let color = verts.base_color.as_ref().map(|c| plane(&|i| c[i]));
        let gouraud = if draw.mode == Mode::Gouraud {
            let per_vertex = if t.back_facing { &verts.gouraud_back } else { &verts.gouraud_front };
            let g = per_vertex.as_ref().expect("gouraud results for the drawn side");
            Some([
                plane(&|i| g[i].ambient),
                plane(&|i| g[i].diffuse),
                plane(&|i| g[i].specular),
                plane(&|i| g[i].emissive),
            ])
        } else {
            None
        };
        TriangleShader {
            id,
            draw,
            material: &self.materials[draw.material],
            face: pass.faces[id as usize],
            back_facing: t.back_facing,
            origin,
            divisor,
            position,
            normal,
            color,
            gouraud,
        }
    }

    /// Starts shading pixel (px, py) of the triangle `s` was set up for: interpolates its
    /// inputs and either finishes the sample (unlit, Gouraud, textbook flat) or queues the
    /// lighting in `batch`'s lanes, done for the whole batch by [`Prepared::finish_batch`].
    pub fn gather_pixel(&self, s: &TriangleShader, px: u32, py: u32, batch: &mut PixelBatch) {
        let x = px as f32 - s.origin.0 as f32;
        let y = py as f32 - s.origin.1 as f32;
        let inv = 1.0 / s.divisor.at(x, y);
        let position = s.position.at(x, y) * inv;
        let sign = if s.back_facing { -1.0 } else { 1.0 };
        // The divisor is positive, so the normal's direction needs no division.
        let smooth_normal = || s.normal.map(|n| n.at(x, y).normalize_or_zero() * sign).unwrap_or(s.face.normal);
        let base_color = || match &s.color {
            Some(c) => c.at(x, y) * inv,
            None => s.material.color,
        };
        let k = batch.len;
        let mut lit = |normal: Vec3| {
            let point = SurfacePoint {
                position,
                normal,
                view: view_vector(self.orthographic, position),
                base_color: base_color(),
            };
            let lane = batch.lit.push(s.material, &point);
            batch.lit_sample[lane] = k as u8;
            (Components { emissive: s.material.emissive, ..Components::ZERO }, normal)
        };
        let (components, normal) = match s.draw.mode {
            Mode::Unlit => (Components { emissive: base_color(), ..Components::ZERO }, smooth_normal()),
            Mode::Flat if self.model == LightingModel::Textbook => (s.face.components, s.face.normal),
            Mode::Flat => lit(s.face.normal),
            Mode::Gouraud => {
                let g = s.gouraud.as_ref().expect("gouraud planes for a gouraud draw");
                let c = Components {
                    ambient: g[0].at(x, y) * inv,
                    diffuse: g[1].at(x, y) * inv,
                    specular: g[2].at(x, y) * inv,
                    emissive: g[3].at(x, y) * inv,
                };
                (c, smooth_normal())
            }
            Mode::Phong => lit(smooth_normal()),
        };
        batch.samples[k] = Sample { components, normal, view_depth: -position.z };
        batch.pixels[k] = (px, py);
        batch.len += 1;
    }

    /// Lights the batch's queued lanes and puts their terms into their samples.
    pub fn finish_batch(&self, batch: &mut PixelBatch) {
        let lit = &mut batch.lit;
        if lit.len > 0 {
            shade_lanes(self.model, &self.lights, lit);
        }
        for lane in 0..lit.len {
            let sample = &mut batch.samples[batch.lit_sample[lane] as usize];
            sample.components = lit.components(lane, sample.components.emissive);
        }
    }
}

/// Up to [`BATCH`] pixels on their way through shading: their samples, and the lanes of
/// those that still need lighting.
pub struct PixelBatch {
    pub len: usize,
    pub pixels: [(u32, u32); BATCH],
    pub samples: [Sample; BATCH],
    lit: Lanes<BATCH>,
    /// Which sample each lit lane belongs to.
    lit_sample: [u8; BATCH],
}

impl Default for PixelBatch {
    fn default() -> Self {
        PixelBatch {
            len: 0,
            pixels: [(0, 0); BATCH],
            samples: [Sample { components: Components::ZERO, normal: Vec3::ZERO, view_depth: 0.0 }; BATCH],
            lit: Lanes::default(),
            lit_sample: [0; BATCH],
        }
    }
}

impl PixelBatch {
    pub fn is_full(&self) -> bool {
        self.len == BATCH
    }

    pub fn clear(&mut self) {
        self.len = 0;
        self.lit.len = 0;
    }
}
