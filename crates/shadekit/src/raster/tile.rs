//! Tile rasterization: coverage by edge functions and the depth test, into a visibility buffer.
//!
//! For each tile, triangles are walked in submission order over the intersection of their
//! bounds with the tile. A pixel is covered when all three edge functions at its centre are
//! positive, or zero on a top-left edge. The depth test is three.js's `LessEqual` against a
//! buffer cleared to 1. The result is, per pixel, the id of the visible triangle, so the
//! expensive shading runs exactly once per covered pixel afterwards.

use super::setup::RasterTriangle;
use super::SUBPIXEL_ONE;

/// Marks a pixel no triangle covers.
pub const NO_TRIANGLE: u32 = u32::MAX;

/// Calls `f(px, py, edges)` for every pixel of `rect` (inclusive) whose centre `t` covers.
#[inline]
pub fn for_each_covered(t: &RasterTriangle, rect: [u32; 4], mut f: impl FnMut(u32, u32, [i64; 3])) {
    let x0 = t.bounds[0].max(rect[0]);
    let y0 = t.bounds[1].max(rect[1]);
    let x1 = t.bounds[2].min(rect[2]);
    let y1 = t.bounds[3].min(rect[3]);
    if x0 > x1 || y0 > y1 {
        return;
    }
    let cx = x0 as i64 * SUBPIXEL_ONE + SUBPIXEL_ONE / 2;
    let cy = y0 as i64 * SUBPIXEL_ONE + SUBPIXEL_ONE / 2;
    let bias = [t.edge_bias(0), t.edge_bias(1), t.edge_bias(2)];
    let mut row = [t.edge(0, cx, cy), t.edge(1, cx, cy), t.edge(2, cx, cy)];
    // ∂E/∂x = −(b.y − a.y)·256, ∂E/∂y = (b.x − a.x)·256 for edge a→b.
    let mut step_x = [0i64; 3];
    let mut step_y = [0i64; 3];
    for k in 0..3 {
        let (a, b) = ((k + 1) % 3, (k + 2) % 3);
        step_x[k] = -((t.y[b] - t.y[a]) as i64) * SUBPIXEL_ONE;
        step_y[k] = (t.x[b] - t.x[a]) as i64 * SUBPIXEL_ONE;
    }
    for py in y0..=y1 {
        let mut e = row;
        for px in x0..=x1 {
            if e[0] >= bias[0] && e[1] >= bias[1] && e[2] >= bias[2] {
                f(px, py, e);
            }
            for k in 0..3 {
                e[k] += step_x[k];
            }
        }
        for k in 0..3 {
            row[k] += step_y[k];
        }
    }
}

/// The visibility buffer of one tile.
pub struct TileVisibility {
    pub rect: [u32; 4],
    pub width: u32,
    pub depth: Vec<f32>,
    pub triangle: Vec<u32>,
}

impl TileVisibility {
    /// Rasterizes `list` (indices into `triangles`, in submission order) over `rect`.
    pub fn rasterize(triangles: &[RasterTriangle], list: &[u32], rect: [u32; 4]) -> TileVisibility {
        let width = rect[2] - rect[0] + 1;
        let height = rect[3] - rect[1] + 1;
        let n = (width * height) as usize;
        let mut depth = vec![1.0f32; n];
        let mut triangle = vec![NO_TRIANGLE; n];
        for &id in list {
            let t = &triangles[id as usize];
            for_each_covered(t, rect, |px, py, e| {
                let z = t.depth(e);
                let i = ((py - rect[1]) * width + (px - rect[0])) as usize;
                if z <= depth[i] {
                    depth[i] = z;
                    triangle[i] = id;
                }
            });
        }
        TileVisibility { rect, width, depth, triangle }
    }
}
