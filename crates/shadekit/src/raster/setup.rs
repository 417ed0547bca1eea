//! Triangle setup: viewport mapping, snapping to 1/256 pixel, face culling, edge functions.
//!
//! Screen space here is the image's: x to the right, y **down**, pixel centres at (x + ½, y + ½).
//! A triangle that is counter-clockwise in GL's y-up window space (front-facing) has a negative
//! signed area in this space. After culling, every triangle is stored with positive area, and
//! its edge functions are positive inside. Ties on an edge are broken with the top-left rule
//! (in y-down space, for positive area: a *top* edge runs in +x with dy = 0, a *left* edge has
//! dy < 0), so edges shared by two triangles are covered exactly once.

use super::clip::{clip_triangle, is_inside, ClipVertex, Clipped};
use super::SUBPIXEL_ONE;
use glam::{Vec3, Vec4};

/// Which faces survive culling.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cull {
    /// Keep front faces (counter-clockwise in window space).
    Back,
    /// Keep back faces.
    Front,
    None,
}

/// A triangle ready for the tile rasterizer.
///
/// Kept small (88 bytes): a frame holds one per visible piece of every mesh. The barycentric
/// coordinates of its corners in the original triangle are stored only for pieces of clipped
/// triangles; an unclipped triangle's corners are the original vertices, possibly with the
/// last two swapped (see [`RasterTriangle::bary`]).
#[derive(Clone, Debug, PartialEq)]
pub struct RasterTriangle {
    /// Vertex positions, fixed point (1/256 px), y down; ordered for positive area.
    pub x: [i32; 3],
    pub y: [i32; 3],
    /// Twice the signed area in fixed-point units squared; always > 0.
    pub area: i64,
    /// Window-space depth of each vertex, in [0, 1].
    pub z: [f32; 3],
    /// 1 / w_clip of each vertex (perspective correction).
    pub inv_w: [f32; 3],
    /// Barycentric coordinates of each vertex in the original triangle, for a piece of a
    /// clipped triangle.
    clipped_bary: Option<Box<[Vec3; 3]>>,
    /// Inclusive pixel bounds, clamped to the image: `[x0, y0, x1, y1]` (image sides are at
    /// most 16384).
    bounds: [u16; 4],
    /// The original triangle was back-facing (counts after a mirror flip).
    pub back_facing: bool,
    /// Unclipped, with the original's second and third vertices swapped (for positive area).
    swapped: bool,
    /// Draw index and triangle index within the draw.
    pub draw: u32,
    pub triangle: u32,
}

const _: () = assert!(crate::image::MAX_IMAGE_SIDE <= u16::MAX as u32 + 1);
const _: () = assert!(std::mem::size_of::<RasterTriangle>() <= 88);

impl RasterTriangle {
    /// Inclusive pixel bounds, clamped to the image: `[x0, y0, x1, y1]`.
    #[inline]
    pub fn bounds(&self) -> [u32; 4] {
        self.bounds.map(u32::from)
    }

    /// Barycentric coordinates of each vertex in the original (unclipped) triangle.
    #[inline]
    pub fn bary(&self) -> [Vec3; 3] {
        match &self.clipped_bary {
            Some(b) => **b,
            None if self.swapped => [Vec3::X, Vec3::Z, Vec3::Y],
            None => [Vec3::X, Vec3::Y, Vec3::Z],
        }
    }

    /// Edge function `k` (the edge opposite vertex `k`) at a fixed-point point.
    #[inline]
    pub fn edge(&self, k: usize, px: i64, py: i64) -> i64 {
        let (a, b) = ((k + 1) % 3, (k + 2) % 3);
        let (ax, ay) = (self.x[a] as i64, self.y[a] as i64);
        let (bx, by) = (self.x[b] as i64, self.y[b] as i64);
        (bx - ax) * (py - ay) - (by - ay) * (px - ax)
    }

    /// 0 when edge `k` is a top or left edge (points on it are inside), else 1.
    #[inline]
    pub fn edge_bias(&self, k: usize) -> i64 {
        let (a, b) = ((k + 1) % 3, (k + 2) % 3);
        let dx = self.x[b] - self.x[a];
        let dy = self.y[b] - self.y[a];
        if (dy == 0 && dx > 0) || dy < 0 {
            0
        } else {
            1
        }
    }
}

/// Maps clip space to the image.
#[derive(Clone, Copy, Debug)]
pub struct Viewport {
    pub width: u32,
    pub height: u32,
}

/// A projected vertex: fixed-point position and the values interpolated across the triangle.
#[derive(Clone, Copy)]
struct ScreenVertex {
    x: i32,
    y: i32,
    z: f32,
    inv_w: f32,
    bary: Vec3,
}

/// A mesh vertex projected once for all its triangles (see [`project_vertex`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct ProjectedVertex {
    pub x: i32,
    pub y: i32,
    pub z: f32,
    pub inv_w: f32,
    /// Inside the clip volume ([`super::clip::is_inside`]): only then is the rest meaningful.
    pub inside: bool,
}

/// Projects a vertex the way set-up projects the corners of an unclipped triangle, so a
/// triangle of three inside vertices can be set up from these ([`setup_projected`]) with the
/// same result as from clip space, without projecting each vertex once per triangle.
pub fn project_vertex(clip: Vec4, viewport: &Viewport) -> ProjectedVertex {
    if !is_inside(clip) {
        return ProjectedVertex::default();
    }
    let v = viewport.project(&ClipVertex { position: clip, bary: Vec3::ZERO });
    ProjectedVertex { x: v.x, y: v.y, z: v.z, inv_w: v.inv_w, inside: true }
}

impl Viewport {
    fn project(&self, v: &ClipVertex) -> ScreenVertex {
        let p = v.position;
        let inv_w = 1.0 / p.w;
        let (nx, ny, nz) = (p.x * inv_w, p.y * inv_w, p.z * inv_w);
        let half_w = self.width as f32 * 0.5;
        let half_h = self.height as f32 * 0.5;
        // GL window x = (ndc + 1)·W/2 from the left; y from the bottom, flipped to rows from the top.
        let wx = nx * half_w + half_w;
        let wy = self.height as f32 - (ny * half_h + half_h);
        // Round half away from zero, as `f64::round` does, without its libm call (the guard
        // band keeps |c·256| far below 2^31, where adding 0.5 and truncating is exact).
        let snap = |c: f32| {
            let v = c as f64 * SUBPIXEL_ONE as f64;
            if v >= 0.0 {
                (v + 0.5) as i32
            } else {
                (v - 0.5) as i32
            }
        };
        ScreenVertex { x: snap(wx), y: snap(wy), z: nz * 0.5 + 0.5, inv_w, bary: v.bary }
    }
}

/// Sets up one triangle given in clip space, appending 0 or more raster triangles to `out`.
/// `mirrored` flips which winding counts as front (a world matrix with negative determinant).
pub fn setup_triangle(
    clip: [Vec4; 3],
    viewport: &Viewport,
    cull: Cull,
    mirrored: bool,
    draw: u32,
    triangle: u32,
    out: &mut Vec<RasterTriangle>,
) {
    let originals = [
        ClipVertex { position: clip[0], bary: Vec3::X },
        ClipVertex { position: clip[1], bary: Vec3::Y },
        ClipVertex { position: clip[2], bary: Vec3::Z },
    ];
    let (poly, len, clipped) = match clip_triangle(clip) {
        Clipped::Rejected => return,
        Clipped::Inside => {
            let mut p = [originals[0]; 9];
            p[..3].copy_from_slice(&originals);
            (p, 3, false)
        }
        Clipped::Polygon(p) => (p.vertices, p.len, true),
    };
    let mut sv = [viewport.project(&poly[0]); 9];
    for i in 1..len {
        sv[i] = viewport.project(&poly[i]);
    }
    setup_polygon(&sv[..len], clipped, viewport, cull, mirrored, draw, triangle, out);
}

/// [`setup_triangle`] for a triangle whose three vertices are all inside the clip volume
/// (`v[k].inside`), from their [`project_vertex`] results: the same raster triangle.
#[inline]
pub fn setup_projected(
    v: [&ProjectedVertex; 3],
    viewport: &Viewport,
    cull: Cull,
    mirrored: bool,
    draw: u32,
    triangle: u32,
    out: &mut Vec<RasterTriangle>,
) {
    debug_assert!(v.iter().all(|p| p.inside));
    let bary = [Vec3::X, Vec3::Y, Vec3::Z];
    let sv: [ScreenVertex; 3] =
        std::array::from_fn(|k| ScreenVertex { x: v[k].x, y: v[k].y, z: v[k].z, inv_w: v[k].inv_w, bary: bary[k] });
    setup_polygon(&sv, false, viewport, cull, mirrored, draw, triangle, out);
}

/// Facing, culling and the fan of raster triangles of a projected convex polygon (`clipped`:
/// made by clipping, else the original triangle with barycentrics X, Y, Z).
#[inline]
#[allow(clippy::too_many_arguments)]
fn setup_polygon(
    sv: &[ScreenVertex],
    clipped: bool,
    viewport: &Viewport,
    cull: Cull,
    mirrored: bool,
    draw: u32,
    triangle: u32,
    out: &mut Vec<RasterTriangle>,
) {
    let len = sv.len();
    // Signed area of the whole polygon decides the facing; fan pieces that disagree after
    // snapping are slivers and are dropped.
    let twice_area = |a: &ScreenVertex, b: &ScreenVertex, c: &ScreenVertex| {
        (b.x as i64 - a.x as i64) * (c.y as i64 - a.y as i64) - (b.y as i64 - a.y as i64) * (c.x as i64 - a.x as i64)
    };
    let total: i64 = (1..len - 1).map(|i| twice_area(&sv[0], &sv[i], &sv[i + 1])).sum();
    if total == 0 {
        return;
    }
    // Negative area in y-down space = counter-clockwise in GL window space = front.
    let back_facing = (total > 0) != mirrored;
    let keep = match cull {
        Cull::Back => !back_facing,
        Cull::Front => back_facing,
        Cull::None => true,
    };
    if !keep {
        return;
    }
    for i in 1..len - 1 {
        let (a, mut b, mut c) = (sv[0], sv[i], sv[i + 1]);
        let mut area = twice_area(&a, &b, &c);
        if area == 0 || (area > 0) != (total > 0) {
            continue;
        }
        let swapped = area < 0;
        if swapped {
            std::mem::swap(&mut b, &mut c);
            area = -area;
        }
        let Some(bounds) = pixel_bounds(&[a, b, c], viewport) else { continue };
        out.push(RasterTriangle {
            x: [a.x, b.x, c.x],
            y: [a.y, b.y, c.y],
            area,
            z: [a.z, b.z, c.z],
            inv_w: [a.inv_w, b.inv_w, c.inv_w],
            clipped_bary: clipped.then(|| Box::new([a.bary, b.bary, c.bary])),
            bounds: bounds.map(|b| b as u16),
            back_facing,
            swapped: swapped && !clipped,
            draw,
            triangle,
        });
    }
}

/// The pixels whose centres can lie inside the triangle, clamped to the image.
fn pixel_bounds(v: &[ScreenVertex; 3], viewport: &Viewport) -> Option<[u32; 4]> {
    let min_x = v.iter().map(|p| p.x as i64).min()?;
    let max_x = v.iter().map(|p| p.x as i64).max()?;
    let min_y = v.iter().map(|p| p.y as i64).min()?;
    let max_y = v.iter().map(|p| p.y as i64).max()?;
    let half = SUBPIXEL_ONE / 2;
    // Pixel p has its centre at p·256 + 128: the first centre ≥ min is ceil((min − 128)/256).
    let x0 = (min_x - half).div_euclid(SUBPIXEL_ONE) + i64::from((min_x - half).rem_euclid(SUBPIXEL_ONE) != 0);
    let y0 = (min_y - half).div_euclid(SUBPIXEL_ONE) + i64::from((min_y - half).rem_euclid(SUBPIXEL_ONE) != 0);
    let x1 = (max_x - half).div_euclid(SUBPIXEL_ONE);
    let y1 = (max_y - half).div_euclid(SUBPIXEL_ONE);
    let x0 = x0.max(0);
    let y0 = y0.max(0);
    let x1 = x1.min(viewport.width as i64 - 1);
    let y1 = y1.min(viewport.height as i64 - 1);
    if x0 > x1 || y0 > y1 {
        return None;
    }
    Some([x0 as u32, y0 as u32, x1 as u32, y1 as u32])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ndc(x: f32, y: f32) -> Vec4 {
        Vec4::new(x, y, 0.0, 1.0)
    }

    #[test]
    fn counter_clockwise_in_ndc_is_front_facing() {
        let vp = Viewport { width: 8, height: 8 };
        let ccw = [ndc(-0.5, -0.5), ndc(0.5, -0.5), ndc(0.0, 0.5)];
        let mut out = Vec::new();
        setup_triangle(ccw, &vp, Cull::Back, false, 0, 0, &mut out);
        assert_eq!(out.len(), 1);
        assert!(!out[0].back_facing);
        assert!(out[0].area > 0);
        out.clear();
        setup_triangle(ccw, &vp, Cull::Front, false, 0, 0, &mut out);
        assert!(out.is_empty());
        setup_triangle(ccw, &vp, Cull::Front, true, 0, 0, &mut out);
        assert_eq!(out.len(), 1, "a mirrored draw flips the winding");
    }

    #[test]
    fn bounds_cover_only_pixel_centres_inside_the_box() {
        let vp = Viewport { width: 16, height: 16 };
        let s =
            |p: f32| ScreenVertex { x: (p * 256.0) as i32, y: (p * 256.0) as i32, z: 0.0, inv_w: 1.0, bary: Vec3::X };
        // From 0.5 (a centre) to 2.4: centres 0.5, 1.5 qualify → pixels 0..=1.
        assert_eq!(pixel_bounds(&[s(0.5), s(2.4), s(1.0)], &vp), Some([0, 0, 1, 1]));
        assert_eq!(pixel_bounds(&[s(0.6), s(1.4), s(1.0)], &vp), None);
    }
}
