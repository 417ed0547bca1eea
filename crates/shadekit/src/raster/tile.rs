//! Tile rasterization: coverage by edge functions and the depth test, into a visibility buffer.
//!
//! For each tile, triangles are walked in submission order over the intersection of their
//! bounds with the tile. A pixel is covered when all three edge functions at its centre are
//! positive, or zero on a top-left edge. The depth test is three.js's `LessEqual` against a
//! buffer cleared to 1. The result is, per pixel, which triangle is visible (its position in
//! the tile's list), so the expensive shading runs exactly once per covered pixel afterwards.
//!
//! The depth test takes a row 16 pixels at a time, in vector lanes, with the pixels outside the
//! triangle masked off: for a triangle wider than 16 pixels its exact span per row (one integer
//! division per edge), for a narrower one (most of a big mesh) the edge functions at each pixel,
//! in f32 for a triangle of a few pixels, in i32 for one of up to 64 pixels and in f64 otherwise
//! (exact in each case: see `SMALL_EXTENT`, `MEDIUM_EXTENT` and `EDGE_BOUND`). A few-pixel
//! triangle of two to four rows takes all its rows in one chunk (`SmallBox`); one that meets a
//! single pixel of the tile is tested there alone.

use super::clip::GUARD_BAND;
use super::setup::{is_top_left, RasterTriangle};
use super::triangles::TriangleList;
use super::SUBPIXEL_ONE;
use crate::image::MAX_IMAGE_SIDE;

/// The narrow path tests edge functions in f64, which is exact because their values at the
/// image's pixels are integers below 2^53 in magnitude: a vertex lies within the guard band,
/// so a coordinate difference is at most (GUARD_BAND + 1)·side subpixels (bounded here by
/// (GUARD_BAND + 2)·side), and an edge value is a difference of two products of such.
const EDGE_BOUND: i64 = {
    let d = (GUARD_BAND as i64 + 2) * MAX_IMAGE_SIDE as i64 * SUBPIXEL_ONE;
    2 * d * d
};
const _: () = assert!(EDGE_BOUND < 1 << 53);

/// A triangle whose vertices lie within this many subpixels of each other, across and down
/// (8 pixels), has its edge tests in f32, exactly: at a pixel centre of its box each edge value
/// is an integer of magnitude at most 2·SMALL_EXTENT² = 2²³, its step per column at most
/// SMALL_EXTENT·256 = 2¹⁹, and the box is at most 9 pixels wide, so every value the test
/// compares for a pixel of the box is an integer below 2²⁴ (the lanes outside the box are masked
/// off whatever they compute).
const SMALL_EXTENT: i64 = 8 * SUBPIXEL_ONE;
const _: () = assert!(2 * SMALL_EXTENT * SMALL_EXTENT < 1 << 24 && SMALL_EXTENT * SUBPIXEL_ONE * 9 < 1 << 24);

/// A narrow triangle whose vertices lie within this many subpixels of each other, across and
/// down (64 pixels), has its edge tests in i32, exactly: the test evaluates each edge function
/// `(b.x − a.x)(y − a.y) − (b.y − a.y)(x − a.x)` at pixel centres of its box's rows, at most a
/// chunk's width to either side of the box, as the value at the row's first column (magnitude at
/// most 2·M·(M + (DEPTH_CHUNK + 1)·256) for M = MEDIUM_EXTENT) plus the step per column (at most
/// M·256) times the column's offset (at most M/256 + DEPTH_CHUNK + 1): all within an i32.
const MEDIUM_EXTENT: i64 = 64 * SUBPIXEL_ONE;
const _: () = {
    let m = MEDIUM_EXTENT;
    let reach = m + (DEPTH_CHUNK as i64 + 1) * SUBPIXEL_ONE;
    assert!(2 * m * reach + m * reach < i32::MAX as i64);
};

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
    /// The spans of `t` over `rect`; `None` where its box misses the rectangle. The three edges'
    /// values, steps and fill-rule biases are computed side by side in lanes (lane 3 repeats
    /// edge 0 to fill a vector), as [`RasterTriangle::edge`], [`RasterTriangle::edge_step`] and
    /// [`RasterTriangle::edge_bias`] give them.
    #[inline(always)]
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
        // Lane k: edge k, from corner (k + 1) mod 3 to (k + 2) mod 3.
        const FROM: [usize; 4] = [1, 2, 0, 1];
        const TO: [usize; 4] = [2, 0, 1, 2];
        let (mut row, mut step_x, mut step_y, mut bias) = ([0i64; 4], [0i64; 4], [0i64; 4], [0i64; 4]);
        for l in 0..4 {
            let (ax, ay) = (t.x[FROM[l]], t.y[FROM[l]]);
            let (dx, dy) = (t.x[TO[l]] - ax, t.y[TO[l]] - ay);
            row[l] = dx as i64 * (cy - ay as i64) - dy as i64 * (cx - ax as i64);
            (step_x[l], step_y[l]) = (-(dy as i64) * SUBPIXEL_ONE, dx as i64 * SUBPIXEL_ONE);
            bias[l] = !is_top_left(dx, dy) as i64;
        }
        let edges = |v: [i64; 4]| [v[0], v[1], v[2]];
        Some(Spans { x0, y0, x1, y1, bias: edges(bias), row: edges(row), step_x: edges(step_x), step_y: edges(step_y) })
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

    /// Calls `f(py, e)` for each row of the box; `e` = edge values at x0.
    #[inline]
    fn for_each_row(&self, mut f: impl FnMut(u32, [i64; 3])) {
        let mut row = self.row;
        for py in self.y0..=self.y1 {
            f(py, row);
            for (r, step) in row.iter_mut().zip(self.step_y) {
                *r += step;
            }
        }
    }

    /// Calls `f(py, lo, hi, e)` per row with a covered span; `e` = edge values at x0.
    #[inline]
    fn for_each(&self, mut f: impl FnMut(u32, u32, u32, [i64; 3])) {
        self.for_each_row(|py, e| {
            if let Some((lo, hi)) = self.span(e) {
                f(py, lo, hi, e);
            }
        });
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
///
/// Rows are [`TileVisibility::stride`] apart, the width rounded up to a whole number of
/// [`DEPTH_CHUNK`]s, so that the depth test can work on whole vectors of pixels, with the ones
/// outside a span masked off, instead of a scalar loop over each short span's remainder.
#[derive(Default)]
pub struct TileVisibility {
    pub rect: [u32; 4],
    pub width: u32,
    pub stride: usize,
    pub depth: Vec<f32>,
    /// Per pixel, row-major: the position in the rasterized list of the visible triangle, or
    /// [`NO_TRIANGLE`].
    pub triangle: Vec<u32>,
}

/// Pixels the depth test takes at a time.
pub const DEPTH_CHUNK: usize = 16;

/// Rows the tile buffers have below the tile's last, which cover nothing: a small box's depth
/// test reads and writes back all `DEPTH_CHUNK / 4` rows of its chunk whatever its height.
const PAD_ROWS: usize = DEPTH_CHUNK / 4 - 1;

impl TileVisibility {
    /// Rasterizes `list` (indices into `triangles`, in submission order) over `rect`.
    pub fn rasterize<T: TriangleList + ?Sized>(triangles: &T, list: &[u32], rect: [u32; 4]) -> TileVisibility {
        let mut vis = TileVisibility::default();
        vis.rasterize_into(triangles, list, rect);
        vis
    }

    /// [`Self::rasterize`] into this buffer's memory.
    pub fn rasterize_into<T: TriangleList + ?Sized>(&mut self, triangles: &T, list: &[u32], rect: [u32; 4]) {
        let width = rect[2] - rect[0] + 1;
        let height = rect[3] - rect[1] + 1;
        let stride = (width as usize).div_ceil(DEPTH_CHUNK) * DEPTH_CHUNK;
        let n = stride * (height as usize + PAD_ROWS);
        *self = TileVisibility {
            rect,
            width,
            stride,
            depth: std::mem::take(&mut self.depth),
            triangle: std::mem::take(&mut self.triangle),
        };
        self.depth.clear();
        self.depth.resize(n, 1.0);
        self.triangle.clear();
        self.triangle.resize(n, NO_TRIANGLE);
        depth_test(triangles, list, rect, stride, &mut self.depth, &mut self.triangle);
    }

    /// The visible triangle of each pixel, one row of the tile at a time.
    pub fn rows(&self) -> impl Iterator<Item = &[u32]> {
        self.padded_rows().map(|row| &row[..self.width as usize])
    }

    /// [`Self::rows`] with each row's padding to whole [`DEPTH_CHUNK`]s, which covers nothing
    /// ([`NO_TRIANGLE`]).
    pub fn padded_rows(&self) -> impl Iterator<Item = &[u32]> {
        let rows = (self.rect[3] - self.rect[1] + 1) as usize;
        self.triangle.chunks_exact(self.stride).take(rows)
    }
}

crate::shading::lanes::simd_dispatch! {
    /// The depth test of `list`'s triangles over `rect`, into rows `stride` apart of `depth`
    /// and `visible` (compiled per instruction set: the chunk loop is a handful of f64 vector
    /// operations).
    fn depth_test<T: TriangleList + ?Sized>(
        triangles: &T,
        list: &[u32],
        rect: [u32; 4],
        stride: usize,
        depth: &mut [f32],
        visible: &mut [u32],
    ) {
        for (position, &id) in list.iter().enumerate() {
            let t = triangles.get(id);
            let position = position as u32;
            let Some(spans) = Spans::new(t, rect) else { continue };
            // Depth is affine on screen: z = Σ eₖ·zₖ / area, stepped along the row in f64.
            let inv_area = 1.0 / t.area() as f64;
            let z = t.z.map(|z| z as f64 * inv_area);
            if spans.x0 == spans.x1 && spans.y0 == spans.y1 {
                // One pixel of the tile (a quarter of knots-2m's triangles), tested on its own:
                // its edge values are the spans' first row, and its depth the row's — the
                // narrow rows' operations but the step, which adds ±0 there to a depth that is
                // never −0 (a sum of products of non-negative values), so the same bits.
                let e = spans.row;
                if (e[0] >= spans.bias[0]) & (e[1] >= spans.bias[1]) & (e[2] >= spans.bias[2]) {
                    let z = (e[0] as f64 * z[0] + e[1] as f64 * z[1] + e[2] as f64 * z[2]) as f32;
                    let at = (spans.y0 - rect[1]) as usize * stride + (spans.x0 - rect[0]) as usize;
                    if z <= depth[at] {
                        depth[at] = z;
                        visible[at] = position;
                    }
                }
                continue;
            }
            let dz = spans.step_x[0] as f64 * z[0] + spans.step_x[1] as f64 * z[1] + spans.step_x[2] as f64 * z[2];
            // The spans' offsets are from this column of the tile.
            let origin = (spans.x0 - rect[0]) as usize;
            let row_depth = |py: u32, e: [i64; 3]| {
                let z_row = e[0] as f64 * z[0] + e[1] as f64 * z[1] + e[2] as f64 * z[2];
                ((py - rect[1]) as usize * stride, z_row)
            };
            // Narrow (most triangles of a big mesh): no span ends by division; each row's one or
            // two chunks test the edge functions pixel by pixel (the condition the spans solve
            // for), in vector lanes: in f32 for a small triangle, in i32 for a medium one, else
            // in f64, exactly in each case (see SMALL_EXTENT, MEDIUM_EXTENT and EDGE_BOUND).
            let last = origin + (spans.x1 - spans.x0) as usize;
            // The narrow path with the edge tests in number type `$f`.
            macro_rules! narrow_rows {
                ($f:ty) => {{
                    let (step_x, bias) = (spans.step_x.map(|s| s as $f), spans.bias.map(|b| b as $f));
                    spans.for_each_row(|py, e| {
                        let (row, z_row) = row_depth(py, e);
                        let e = e.map(|e| e as $f);
                        let edge = |k: usize, i: $f| e[k] + step_x[k] * i >= bias[k];
                        let inside = |i: i32| edge(0, i as $f) & edge(1, i as $f) & edge(2, i as $f);
                        let columns = RowRun { row, first: origin, last, origin, z_row, dz, position };
                        depth_test_columns(depth, visible, &columns, stride, inside);
                    });
                }};
            }
            let extent = |v: [i32; 3]| v[0].max(v[1]).max(v[2]) as i64 - v[0].min(v[1]).min(v[2]) as i64;
            // The larger of the extents across and down.
            let extent = extent(t.x).max(extent(t.y));
            if extent <= SMALL_EXTENT {
                let width = SmallBox::width(spans.x1 - spans.x0 + 1, spans.y1 - spans.y0 + 1);
                if width.is_some() {
                    let row0 = (spans.y0 - rect[1]) as usize * stride;
                    let small = SmallBox { spans: &spans, origin, row0, stride, z, dz, position };
                    match width {
                        Some(8) => small.depth_test::<8>(depth, visible),
                        _ => small.depth_test::<4>(depth, visible),
                    }
                    continue;
                }
                narrow_rows!(f32);
                continue;
            }
            if spans.x1 - spans.x0 < DEPTH_CHUNK as u32 {
                if extent <= MEDIUM_EXTENT {
                    narrow_rows!(i32);
                } else {
                    narrow_rows!(f64);
                }
                continue;
            }
            spans.for_each(|py, lo, hi, e| {
                let (row, z_row) = row_depth(py, e);
                let (first, last) = (origin + lo as usize, origin + hi as usize);
                let columns = RowRun { row, first, last, origin, z_row, dz, position };
                depth_test_columns(depth, visible, &columns, stride, |_| true);
            });
        }
    }
}

/// The depth test of a small triangle (see `SMALL_EXTENT`) whose box within the tile is at
/// most `W` columns by `DEPTH_CHUNK / W` rows, `W` being 4 or 8: the whole box in one chunk of
/// lanes, lane `j` at column `j mod W` and row `j div W` of the box, instead of a chunk per row
/// (a triangle of a big mesh seen small covers a few pixels of two to four rows). Each pixel
/// gets the operations the row-by-row test gives it (the row's depth from the edge values at
/// the box's first column, then the step along the row; the edge tests in f32), so the same
/// bits.
struct SmallBox<'a> {
    spans: &'a Spans,
    /// The box's first column in the tile, and its first row's index in the buffers.
    origin: usize,
    row0: usize,
    stride: usize,
    /// The depth plane: the vertices' depths over the area, and the step per column.
    z: [f64; 3],
    dz: f64,
    position: u32,
}

impl SmallBox<'_> {
    /// The columns a row takes in the chunk for a small triangle's box of `columns` × `rows`
    /// pixels: 8 for two rows, 4 for up to four; `None` for one row (a chunk already) or a box
    /// too big for one chunk.
    fn width(columns: u32, rows: u32) -> Option<usize> {
        match rows {
            2 if columns <= 8 => Some(8),
            2..=4 if columns <= 4 => Some(4),
            _ => None,
        }
    }

    #[inline(always)]
    fn depth_test<const W: usize>(&self, depth: &mut [f32], visible: &mut [u32]) {
        const { assert!((W == 4 || W == 8) && DEPTH_CHUNK == 16) };
        let s = self.spans;
        let (columns, rows) = ((s.x1 - s.x0) as i32 + 1, (s.y1 - s.y0) as usize + 1);
        debug_assert!(columns as usize <= W && rows <= DEPTH_CHUNK / W);
        // The W columns read and written: from the box's first, or as far left as the row's
        // padding needs (the offsets from the box's origin then start below 0: masked off).
        let start = self.origin.min(self.stride - W);
        let base = start as i32 - self.origin as i32;
        // Per lane, its row's edge values at the box's first column, in f32 (exact, as in the
        // narrow rows: see SMALL_EXTENT), and the depth there: each row's values written to
        // its W lanes, so that the lane loop loads them as vectors (indexed by row there, they
        // were gathered lane by lane: 6 % of a sphere-1m-gouraud frame).
        let mut e_lane = [[0f32; DEPTH_CHUNK]; 3];
        let mut z_lane = [0f64; DEPTH_CHUNK];
        let mut e = s.row;
        // Every row of the chunk, those below the box included (masked off, and within the
        // buffers' padding rows where the box ends at the tile's last row): loops of a constant
        // count, unrolled, instead of ones the box's height ends.
        let loop_rows = DEPTH_CHUNK / W;
        for r in 0..loop_rows {
            let lanes = r * W..(r + 1) * W;
            for k in 0..3 {
                e_lane[k][lanes.clone()].fill(e[k] as f32);
            }
            z_lane[lanes].fill(e[0] as f64 * self.z[0] + e[1] as f64 * self.z[1] + e[2] as f64 * self.z[2]);
            for (e, step) in e.iter_mut().zip(s.step_y) {
                *e += step;
            }
        }
        let (step_x, bias) = (s.step_x.map(|s| s as f32), s.bias.map(|b| b as f32));
        let (mut old_d, mut old_v) = ([1.0f32; DEPTH_CHUNK], [NO_TRIANGLE; DEPTH_CHUNK]);
        let at = |r: usize| self.row0 + r * self.stride + start;
        for r in 0..loop_rows {
            old_d[r * W..(r + 1) * W].copy_from_slice(&depth[at(r)..at(r) + W]);
            old_v[r * W..(r + 1) * W].copy_from_slice(&visible[at(r)..at(r) + W]);
        }
        let (mut new_d, mut new_v) = (old_d, old_v);
        for j in 0..DEPTH_CHUNK {
            let (r, i) = (j / W, base + (j % W) as i32);
            let edge = |k: usize| e_lane[k][j] + step_x[k] * i as f32 >= bias[k];
            let z = (z_lane[j] + self.dz * i as f64) as f32;
            let pass = (i >= 0) & (i < columns) & (r < rows) & edge(0) & edge(1) & edge(2) & (z <= old_d[j]);
            new_d[j] = if pass { z } else { old_d[j] };
            new_v[j] = if pass { self.position } else { old_v[j] };
        }
        // Stored through an opaque pointer, as in `depth_test_columns`.
        let (new_d, new_v) = std::hint::black_box((&new_d, &new_v));
        for r in 0..loop_rows {
            depth[at(r)..at(r) + W].copy_from_slice(&new_d[r * W..(r + 1) * W]);
            visible[at(r)..at(r) + W].copy_from_slice(&new_v[r * W..(r + 1) * W]);
        }
    }
}

/// Columns `first..=last` of one tile row (starting at buffer index `row`) of a triangle whose
/// box starts at column `origin`, with its depth `z_row` there and step `dz` per column.
struct RowRun {
    row: usize,
    first: usize,
    last: usize,
    origin: usize,
    z_row: f64,
    dz: f64,
    position: u32,
}

/// The depth test of the columns of `r` that `covered` accepts (given their offset from the
/// box's origin), in whole chunks from the first column on, with the other pixels masked off:
/// branch-free over fixed-size arrays, so each chunk is a few vector instructions. A chunk
/// starts at any column (a span of up to `DEPTH_CHUNK` pixels is one chunk wherever it lies;
/// aligned chunks took two for most of them); the last one, where it would run past the row's
/// `stride`, ends at the row's end instead, testing again some pixels the one before it took,
/// which changes nothing (they pass with the depth they were given, or fail again). Offsets are
/// i32 and converted from there, because without AVX-512 there is no vector conversion from i64.
#[inline(always)]
fn depth_test_columns(
    depth: &mut [f32],
    visible: &mut [u32],
    r: &RowRun,
    stride: usize,
    covered: impl Fn(i32) -> bool,
) {
    // Tile columns are below 2^16, so these fit an i32.
    let (first, last) = ((r.first - r.origin) as i32, (r.last - r.origin) as i32);
    for c in (r.first..=r.last).step_by(DEPTH_CHUNK) {
        let c = c.min(stride - DEPTH_CHUNK);
        let at = r.row + c..r.row + c + DEPTH_CHUNK;
        let d: &mut [f32; DEPTH_CHUNK] = (&mut depth[at.clone()]).try_into().expect("a whole chunk");
        let v: &mut [u32; DEPTH_CHUNK] = (&mut visible[at]).try_into().expect("a whole chunk");
        let (old_d, old_v) = (*d, *v);
        let (mut new_d, mut new_v) = (old_d, old_v);
        // The offset of the chunk's first pixel from the box's origin (negative before it).
        let base = c as i32 - r.origin as i32;
        for j in 0..DEPTH_CHUNK {
            let i = base + j as i32;
            let z = (r.z_row + r.dz * i as f64) as f32;
            let pass = (i >= first) & (i <= last) & covered(i) & (z <= old_d[j]);
            new_d[j] = if pass { z } else { old_d[j] };
            new_v[j] = if pass { r.position } else { old_v[j] };
        }
        // Stored whole through an opaque pointer: a blend of the loaded values stored back to
        // the same place is otherwise compiled to a masked store, which costs more than the
        // whole depth test on AMD's Zen (3× slower on `overdraw`).
        let (d, v) = std::hint::black_box((d, v));
        *d = new_d;
        *v = new_v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::setup::{setup_triangle, Cull, DrawSetup, Viewport};
    use glam::Vec4;

    /// A small deterministic generator (xorshift64*).
    struct Rng(u64);

    impl Rng {
        fn unit(&mut self) -> f32 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 40) as f32 / (1u64 << 24) as f32
        }

        fn range(&mut self, lo: f32, hi: f32) -> f32 {
            lo + (hi - lo) * self.unit()
        }
    }

    /// The depth test written pixel by pixel: each covered pixel's depth from its offset to
    /// the first column of the triangle's box within the rectangle, as the renderer steps it.
    fn reference(triangles: &[RasterTriangle], rect: [u32; 4]) -> (Vec<f32>, Vec<u32>) {
        let width = (rect[2] - rect[0] + 1) as usize;
        let n = width * (rect[3] - rect[1] + 1) as usize;
        let (mut depth, mut visible) = (vec![1.0f32; n], vec![NO_TRIANGLE; n]);
        for (position, t) in triangles.iter().enumerate() {
            let x0 = t.bounds()[0].max(rect[0]);
            let inv_area = 1.0 / t.area() as f64;
            let z = t.z.map(|z| z as f64 * inv_area);
            let step = |k: usize| -((t.y[(k + 2) % 3] - t.y[(k + 1) % 3]) as i64) * SUBPIXEL_ONE;
            let dz = (0..3).map(|k| step(k) as f64 * z[k]).sum::<f64>();
            for_each_covered(t, rect, |px, py| {
                let (cx, cy) =
                    (x0 as i64 * SUBPIXEL_ONE + SUBPIXEL_ONE / 2, py as i64 * SUBPIXEL_ONE + SUBPIXEL_ONE / 2);
                let e = [t.edge(0, cx, cy), t.edge(1, cx, cy), t.edge(2, cx, cy)];
                let z_row = e[0] as f64 * z[0] + e[1] as f64 * z[1] + e[2] as f64 * z[2];
                let value = (z_row + dz * (px - x0) as f64) as f32;
                let i = (py - rect[1]) as usize * width + (px - rect[0]) as usize;
                if value <= depth[i] {
                    depth[i] = value;
                    visible[i] = position as u32;
                }
            });
        }
        (depth, visible)
    }

    /// The narrow path's edge tests in f64 are exact where the edge values are largest: on the
    /// biggest image, triangles reaching the guard band, seen through rectangles narrower than
    /// a chunk at the image's corners and middle.
    #[test]
    fn the_narrow_edge_tests_are_exact_at_the_guard_band_of_the_largest_image() {
        let side = MAX_IMAGE_SIDE;
        let vp = Viewport { width: side, height: side };
        let d = DrawSetup { viewport: &vp, cull: Cull::None, mirrored: false, draw: 0 };
        let mut rng = Rng(0xB16);
        let mut triangles = Vec::new();
        for _ in 0..300 {
            let mut v = || Vec4::new(rng.range(-7.99, 7.99), rng.range(-7.99, 7.99), rng.range(-1.0, 1.0), 1.0);
            setup_triangle([v(), v(), v()], &d, [0, 1, 2], &mut triangles);
        }
        let list: Vec<u32> = (0..triangles.len() as u32).collect();
        let mut vis = TileVisibility::default();
        let mut covered = 0;
        let (last, mid) = (side - 1, side / 2);
        for rect in [
            [0, 0, 5, 63],
            [last - 12, last - 40, last, last],
            [mid, mid - 30, mid + 14, mid + 30],
            [7, last - 3, 7, last],
        ] {
            vis.rasterize_into(triangles.as_slice(), &list, rect);
            let (_, visible) = reference(&triangles, rect);
            let got_visible: Vec<u32> = vis.rows().flatten().copied().collect();
            assert_eq!(got_visible, visible, "visible triangles over {rect:?}");
            covered += visible.iter().filter(|&&t| t != NO_TRIANGLE).count();
        }
        assert!(covered > 500, "the triangles should cover much of the rectangles ({covered} pixels)");
    }

    /// The spans' edge values at the box's first centre, their steps and biases are the
    /// triangle's own ([`RasterTriangle::edge`], `edge_step`, `edge_bias`), for either winding,
    /// edges of every direction (axis-aligned ones too: the fill rule's cases) and boxes clipped
    /// by the rectangle.
    #[test]
    fn spans_start_from_the_triangles_edge_functions() {
        let mut rng = Rng(0xED6E);
        let rect = [100, 80, 163, 143];
        for n in 0..20_000 {
            // Corners on a coarse grid every other time, so that edges are often axis-aligned.
            let mut c = |o: f32| {
                let v = rng.range(o - 40.0, o + 40.0);
                (if n % 2 == 0 { (v / 8.0).round() * 8.0 } else { v } * 256.0) as i32
            };
            let t = RasterTriangle::at_corners([c(130.0), c(130.0), c(130.0)], [c(110.0), c(110.0), c(110.0)]);
            let Some(s) = Spans::new(&t, rect) else { continue };
            let (cx, cy) = (s.x0 as i64 * 256 + 128, s.y0 as i64 * 256 + 128);
            for k in 0..3 {
                assert_eq!(s.row[k], t.edge(k, cx, cy), "edge {k} of {:?} {:?}", t.x, t.y);
                assert_eq!((s.step_x[k], s.step_y[k]), t.edge_step(k));
                assert_eq!(s.bias[k], t.edge_bias(k));
            }
        }
    }

    /// The f32 edge tests of small triangles are exact: for triangles spanning up to
    /// SMALL_EXTENT (many exactly that), every edge value the test computes at a pixel centre of
    /// the box, stepped along the row from the box's first column as the test steps it, is the
    /// i64 value.
    #[test]
    fn small_triangles_edge_values_are_exact_in_f32() {
        let mut rng = Rng(0x5A11);
        for n in 0..5000 {
            // At least a pixel across and down, so that the box holds a centre (set-up keeps no other).
            let extent = if n % 2 == 0 { SMALL_EXTENT as f32 } else { rng.range(256.0, SMALL_EXTENT as f32) };
            let (ox, oy) = (rng.range(0.0, 4096.0) as i32, rng.range(0.0, 4096.0) as i32);
            let mut c = |o: i32, pin: bool| if pin { o } else { o + rng.range(0.0, extent) as i32 };
            // One vertex at each end of the extent, across and down, the third anywhere.
            let x = [c(ox, true), ox + extent as i32, c(ox, false)];
            let y = [c(oy, false), c(oy, true), oy + extent as i32];
            let t = RasterTriangle::at_corners(x, y);
            let Some(spans) = Spans::new(&t, [0, 0, 1 << 14, 1 << 14]) else { continue };
            spans.for_each_row(|_, e| {
                for i in 0..=(spans.x1 - spans.x0) as i64 {
                    for (k, (&e, &step)) in e.iter().zip(&spans.step_x).enumerate() {
                        let exact = e + step * i;
                        let f32_value = e as f32 + step as f32 * i as f32;
                        assert_eq!(f32_value as i64, exact, "edge {k} of {x:?} {y:?}, column {i}");
                        assert!(exact.abs() < 1 << 24);
                    }
                }
            });
        }
    }

    /// The i32 edge tests of medium triangles are exact: for triangles spanning up to
    /// MEDIUM_EXTENT across and down (many exactly that), every edge value the test computes
    /// on a row of the box, at the columns of its chunks (up to a chunk's width beyond the box
    /// on either side), is the i64 value, with no overflow on the way.
    #[test]
    fn medium_triangles_edge_values_are_exact_in_i32() {
        let mut rng = Rng(0x3ED1);
        for n in 0..3000 {
            let extent = if n % 2 == 0 { MEDIUM_EXTENT as f32 } else { rng.range(256.0, MEDIUM_EXTENT as f32) };
            let (ox, oy) = (rng.range(0.0, 4096.0) as i32 * 16, rng.range(0.0, 4096.0) as i32 * 16);
            let mut c = |o: i32, pin: bool| if pin { o } else { o + rng.range(0.0, extent) as i32 };
            let x = [c(ox, true), ox + extent as i32, c(ox, false)];
            let y = [c(oy, false), c(oy, true), oy + extent as i32];
            let t = RasterTriangle::at_corners(x, y);
            let Some(spans) = Spans::new(&t, [0, 0, 1 << 14, 1 << 14]) else { continue };
            let reach = DEPTH_CHUNK as i64 - 1;
            spans.for_each_row(|_, e| {
                for i in -reach..=(spans.x1 - spans.x0) as i64 + reach {
                    for (k, (&e, &step)) in e.iter().zip(&spans.step_x).enumerate() {
                        let exact = e + step * i;
                        let i32_value = (e as i32).checked_add((step as i32).checked_mul(i as i32).unwrap());
                        assert_eq!(i32_value.map(i64::from), Some(exact), "edge {k} of {x:?} {y:?}, column {i}");
                    }
                }
            });
        }
    }

    /// Rasterizes `triangles` over `rect` into `vis` and checks its visible triangles and the
    /// depths' bits against [`reference`]; the visible triangles, row by row.
    fn assert_rasterizes_as_reference(
        vis: &mut TileVisibility,
        triangles: &[RasterTriangle],
        rect: [u32; 4],
    ) -> Vec<u32> {
        let list: Vec<u32> = (0..triangles.len() as u32).collect();
        vis.rasterize_into(triangles, &list, rect);
        let (depth, visible) = reference(triangles, rect);
        let width = vis.width as usize;
        let got_visible: Vec<u32> = vis.rows().flatten().copied().collect();
        let rows = (rect[3] - rect[1] + 1) as usize;
        let got_depth: Vec<u32> =
            vis.depth.chunks_exact(vis.stride).take(rows).flat_map(|row| &row[..width]).map(|z| z.to_bits()).collect();
        assert_eq!(got_visible, visible, "visible triangles over {rect:?}");
        assert_eq!(got_depth, depth.iter().map(|z| z.to_bits()).collect::<Vec<_>>(), "depths over {rect:?}");
        visible
    }

    /// Few-pixel triangles of two to four rows take their whole box in one chunk: the same
    /// depths and visible triangles as pixel by pixel, over rectangles of every width up to a
    /// chunk and beyond (boxes at a row's end read the chunk from further left).
    #[test]
    fn small_boxes_in_one_chunk_and_single_pixels_are_the_pixel_by_pixel_test() {
        let vp = Viewport { width: 96, height: 64 };
        let d = DrawSetup { viewport: &vp, cull: Cull::None, mirrored: false, draw: 0 };
        let mut rng = Rng(0x5B0C);
        let mut triangles = Vec::new();
        for _ in 0..10_000 {
            // Up to 8 pixels across and 5 down (a pixel is 2/96 by 2/64 in NDC), overlapping.
            let (cx, cy) = (rng.range(-1.05, 1.05), rng.range(-1.05, 1.05));
            let (sx, sy) = (rng.range(0.5, 8.0) / 48.0, rng.range(0.5, 5.0) / 32.0);
            let mut v = || Vec4::new(cx + rng.range(0.0, sx), cy + rng.range(0.0, sy), rng.range(-1.0, 1.0), 1.0);
            setup_triangle([v(), v(), v()], &d, [0, 1, 2], &mut triangles);
        }
        let mut vis = TileVisibility::default();
        let (mut one_chunk, mut one_pixel) = (0, 0);
        for width in [1, 2, 3, 5, 8, 13, 16, 17, 30, 64, 96] {
            let rect = [96 - width, 0, 95, 63];
            for t in &triangles {
                let Some(s) = Spans::new(t, rect) else { continue };
                let extent = |v: [i32; 3]| *v.iter().max().unwrap() as i64 - *v.iter().min().unwrap() as i64;
                let small = extent(t.x).max(extent(t.y)) <= SMALL_EXTENT;
                one_chunk += (small && SmallBox::width(s.x1 - s.x0 + 1, s.y1 - s.y0 + 1).is_some()) as usize;
                one_pixel += (s.x0 == s.x1 && s.y0 == s.y1) as usize;
            }
            assert_rasterizes_as_reference(&mut vis, &triangles, rect);
        }
        assert!(one_chunk > 4000, "the one-chunk boxes are tested ({one_chunk})");
        assert!(one_pixel > 1000, "the one-pixel boxes are tested ({one_pixel})");
    }

    #[test]
    fn the_chunked_depth_test_is_the_pixel_by_pixel_one_for_any_tile_width() {
        let vp = Viewport { width: 100, height: 80 };
        let d = DrawSetup { viewport: &vp, cull: Cull::None, mirrored: false, draw: 0 };
        let mut rng = Rng(0x5EED);
        let mut triangles = Vec::new();
        for n in 0..400 {
            // Small, medium and large triangles, overlapping, at assorted depths.
            let size = [0.05, 0.3, 1.5][n % 3];
            let (cx, cy) = (rng.range(-1.2, 1.2), rng.range(-1.2, 1.2));
            let mut v =
                || Vec4::new(cx + rng.range(-size, size), cy + rng.range(-size, size), rng.range(-1.0, 1.0), 1.0);
            setup_triangle([v(), v(), v()], &d, [0, 1, 2], &mut triangles);
        }
        let mut vis = TileVisibility::default();
        let mut covered = 0;
        // Widths below, at and above whole chunks; a buffer reused across sizes.
        for rect in [[0, 0, 63, 63], [64, 0, 99, 63], [3, 64, 3, 79], [10, 5, 16, 30], [20, 20, 35, 41], [30, 1, 46, 9]]
        {
            let visible = assert_rasterizes_as_reference(&mut vis, &triangles, rect);
            covered += visible.iter().filter(|&&t| t != NO_TRIANGLE).count();
        }
        assert!(covered > 3000, "the triangles should cover most of the rectangles ({covered} pixels)");
    }
}
