//! Tile rasterization: coverage by edge functions and the depth test, into a visibility buffer.
//!
//! For each tile, triangles are walked in submission order over the intersection of their
//! bounds with the tile. A pixel is covered when all three edge functions at its centre are
//! positive, or zero on a top-left edge. The depth test is three.js's `LessEqual` against a
//! buffer cleared to 1. The result is, per pixel, which triangle is visible (its position in
//! the tile's list), so the expensive shading runs exactly once per covered pixel afterwards.

use super::setup::RasterTriangle;
use super::triangles::TriangleList;
use super::SUBPIXEL_ONE;

/// Marks a pixel no triangle covers.
pub const NO_TRIANGLE: u32 = u32::MAX;

/// A triangle's coverage over a rectangle, row by row, as exact pixel spans.
///
/// Along a row each edge function is affine in x with an integer step, so the pixels where it
/// passes its fill-rule bias form a half-line whose end is found by one integer division: the
/// same pixels a per-pixel test accepts, without testing them one by one.
struct Spans {
    x0: u32,
    y0: u32,
    x1: u32,
    y1: u32,
    bias: [i64; 3],
    /// Edge values at the centre of pixel (x0, y0).
    row: [i64; 3],
    step_x: [i64; 3],
    step_y: [i64; 3],
}

impl Spans {
    fn new(t: &RasterTriangle, rect: [u32; 4]) -> Option<Spans> {
        let bounds = t.bounds();
        let x0 = bounds[0].max(rect[0]);
        let y0 = bounds[1].max(rect[1]);
        let x1 = bounds[2].min(rect[2]);
        let y1 = bounds[3].min(rect[3]);
        if x0 > x1 || y0 > y1 {
            return None;
        }
        let cx = x0 as i64 * SUBPIXEL_ONE + SUBPIXEL_ONE / 2;
        let cy = y0 as i64 * SUBPIXEL_ONE + SUBPIXEL_ONE / 2;
        // ∂E/∂x = −(b.y − a.y)·256, ∂E/∂y = (b.x − a.x)·256 for edge a→b.
        let step = |k: usize| {
            let (a, b) = ((k + 1) % 3, (k + 2) % 3);
            (-((t.y[b] - t.y[a]) as i64) * SUBPIXEL_ONE, (t.x[b] - t.x[a]) as i64 * SUBPIXEL_ONE)
        };
        let steps = [step(0), step(1), step(2)];
        Some(Spans {
            x0,
            y0,
            x1,
            y1,
            bias: [t.edge_bias(0), t.edge_bias(1), t.edge_bias(2)],
            row: [t.edge(0, cx, cy), t.edge(1, cx, cy), t.edge(2, cx, cy)],
            step_x: steps.map(|s| s.0),
            step_y: steps.map(|s| s.1),
        })
    }

    /// The covered offsets `[lo, hi]` (from x0) of the row whose edge values at x0 are `e`.
    #[inline]
    fn span(&self, e: [i64; 3]) -> Option<(u32, u32)> {
        let (mut lo, mut hi) = (0i64, (self.x1 - self.x0) as i64);
        for ((&s, &bias), &e) in self.step_x.iter().zip(&self.bias).zip(&e) {
            let need = bias - e;
            // Covered where e + s·i ≥ bias, i.e. s·i ≥ need.
            if s > 0 {
                if need > 0 {
                    lo = lo.max((need + s - 1) / s);
                }
            } else if s < 0 {
                if need > 0 {
                    return None;
                }
                hi = hi.min(-need / -s);
            } else if need > 0 {
                return None;
            }
        }
        (lo <= hi).then_some((lo as u32, hi as u32))
    }

    /// Calls `f(py, lo, hi, e)` per row with a covered span; `e` = edge values at x0.
    #[inline]
    fn for_each(&self, mut f: impl FnMut(u32, u32, u32, [i64; 3])) {
        let mut row = self.row;
        for py in self.y0..=self.y1 {
            if let Some((lo, hi)) = self.span(row) {
                f(py, lo, hi, row);
            }
            for (r, step) in row.iter_mut().zip(self.step_y) {
                *r += step;
            }
        }
    }
}

/// Calls `f(px, py)` for every pixel of `rect` (inclusive) whose centre `t` covers.
#[inline]
pub fn for_each_covered(t: &RasterTriangle, rect: [u32; 4], mut f: impl FnMut(u32, u32)) {
    if let Some(spans) = Spans::new(t, rect) {
        spans.for_each(|py, lo, hi, _| {
            for px in spans.x0 + lo..=spans.x0 + hi {
                f(px, py);
            }
        });
    }
}

/// The visibility buffer of one tile.
pub struct TileVisibility {
    pub rect: [u32; 4],
    pub width: u32,
    pub depth: Vec<f32>,
    /// Per pixel, row-major: the position in the rasterized list of the visible triangle, or
    /// [`NO_TRIANGLE`].
    pub triangle: Vec<u32>,
}

impl TileVisibility {
    /// Rasterizes `list` (indices into `triangles`, in submission order) over `rect`.
    pub fn rasterize<T: TriangleList + ?Sized>(triangles: &T, list: &[u32], rect: [u32; 4]) -> TileVisibility {
        let width = rect[2] - rect[0] + 1;
        let height = rect[3] - rect[1] + 1;
        let n = (width * height) as usize;
        let mut depth = vec![1.0f32; n];
        let mut triangle = vec![NO_TRIANGLE; n];
        for (position, &id) in list.iter().enumerate() {
            let t = triangles.get(id);
            let position = position as u32;
            let Some(spans) = Spans::new(t, rect) else { continue };
            // Depth is affine on screen: z = Σ eₖ·zₖ / area, stepped along the row in f64.
            let inv_area = 1.0 / t.area() as f64;
            let z = t.z.map(|z| z as f64 * inv_area);
            let dz = spans.step_x[0] as f64 * z[0] + spans.step_x[1] as f64 * z[1] + spans.step_x[2] as f64 * z[2];
            spans.for_each(|py, lo, hi, e| {
                let z_row = e[0] as f64 * z[0] + e[1] as f64 * z[1] + e[2] as f64 * z[2];
                let base = ((py - rect[1]) * width + (spans.x0 - rect[0])) as usize;
                let span = base + lo as usize..base + hi as usize + 1;
                // Branch-free, over slices of exactly the span (no bounds check to exit the
                // loop early), so the compiler vectorises it.
                let (depth, triangle) = (&mut depth[span.clone()], &mut triangle[span]);
                for (i, (d, t)) in (lo as usize..).zip(depth.iter_mut().zip(triangle.iter_mut())) {
                    let z = (z_row + dz * i as f64) as f32;
                    let pass = z <= *d;
                    *d = if pass { z } else { *d };
                    *t = if pass { position } else { *t };
                }
            });
        }
        TileVisibility { rect, width, depth, triangle }
    }
}
