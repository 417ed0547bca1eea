//! Triangle setup: viewport mapping, snapping to 1/256 pixel, face culling, edge functions.
//!
//! Screen space here is the image's: x to the right, y **down**, pixel centres at (x + ½, y + ½).
//! A triangle that is counter-clockwise in GL's y-up window space (front-facing) has a negative
//! signed area in this space. After culling, every triangle is stored with positive area, and
//! its edge functions are positive inside. Ties on an edge are broken with the top-left rule
//! (in y-down space, for positive area: a *top* edge runs in +x with dy = 0, a *left* edge has
//! dy < 0), so edges shared by two triangles are covered exactly once.

use super::clip::{clip_triangle, is_inside_xyzw, ClipVertex, Clipped, GUARD_BAND, MAX_CLIPPED_CORNERS};
use super::SUBPIXEL_ONE;
use crate::shading::transcendental::ROUND_MAGIC;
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
/// Within one cache line (64 bytes): a frame holds one per visible piece of every mesh. What
/// is cheap to recompute is not stored: the area and the pixel bounds come from the vertices,
/// the flags and the piece share a word with the draw index, and the barycentric coordinates
/// of the corners in the original triangle are the original vertices (possibly with the last
/// two swapped), or for a piece of a clipped triangle, found again by clipping the original
/// (see [`RasterTriangle::bary`]). The mesh's vertex indices are kept, so the shading set-up
/// reads the vertices' attributes without first reading the index buffer (a dependent load
/// per triangle: 1–2 % of a big mesh's frame). Nothing is owned, so a frame's triangles are
/// plain data: emptying their chunks for the next frame costs nothing per triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RasterTriangle {
    /// Vertex positions, fixed point (1/256 px), y down; ordered for positive area.
    pub x: [i32; 3],
    pub y: [i32; 3],
    /// Window-space depth of each vertex, in [0, 1].
    pub z: [f32; 3],
    /// 1 / w_clip of each vertex (perspective correction).
    pub inv_w: [f32; 3],
    /// The original triangle's vertices (indices into its mesh), in the mesh's order.
    pub vertices: [u32; 3],
    /// The draw index, with the piece (bits [`PIECE_SHIFT`]…) and [`SWAPPED`] and
    /// [`BACK_FACING`] in the top bits. The piece is 0 for a triangle that was not clipped;
    /// for a piece of a clipped one, its place `i` in the fan of the clipped polygon (corners
    /// 0, i and i + 1 of the polygon).
    draw_and_flags: u32,
}

/// The original triangle was back-facing (counts after a mirror flip).
const BACK_FACING: u32 = 1 << 31;
/// The second and third corners swapped (for positive area): of the original triangle, or of
/// the clipped polygon's fan piece.
const SWAPPED: u32 = 1 << 30;
/// Where the piece starts in `draw_and_flags`: three bits, for the fan pieces 1 to 7 of a
/// clipped polygon of up to 9 corners, just below [`SWAPPED`].
const PIECE_SHIFT: u32 = 27;
const PIECE_MASK: u32 = (SWAPPED >> PIECE_SHIFT) - 1;
const DRAW_MASK: u32 = (1 << PIECE_SHIFT) - 1;
const _: () = assert!(MAX_CLIPPED_CORNERS - 2 <= PIECE_MASK as usize);
/// The most draws a frame can hold: a raster triangle keeps its draw's index in 27 bits.
pub const MAX_DRAWS: usize = DRAW_MASK as usize + 1;

const _: () = assert!(std::mem::size_of::<RasterTriangle>() <= 64);

impl RasterTriangle {
    /// The index of the draw the triangle belongs to.
    #[inline]
    pub fn draw(&self) -> u32 {
        self.draw_and_flags & DRAW_MASK
    }

    /// The original triangle was back-facing (counts after a mirror flip).
    #[inline]
    pub fn back_facing(&self) -> bool {
        self.draw_and_flags & BACK_FACING != 0
    }

    #[inline]
    fn piece(&self) -> u32 {
        (self.draw_and_flags >> PIECE_SHIFT) & PIECE_MASK
    }

    #[inline]
    fn swapped(&self) -> bool {
        self.draw_and_flags & SWAPPED != 0
    }

    /// A front-facing, unclipped triangle of draw 0 at these subpixel corners (for tests that
    /// need exact coordinates).
    #[cfg(test)]
    pub fn at_corners(x: [i32; 3], y: [i32; 3]) -> RasterTriangle {
        RasterTriangle { x, y, z: [0.0; 3], inv_w: [1.0; 3], vertices: [0, 1, 2], draw_and_flags: 0 }
    }

    /// Twice the signed area in fixed-point units squared; always > 0.
    #[inline]
    pub fn area(&self) -> i64 {
        twice_area([self.x[0], self.y[0]], [self.x[1], self.y[1]], [self.x[2], self.y[2]])
    }

    /// Inclusive bounds of the pixels whose centres can lie inside: `[x0, y0, x1, y1]`, clamped
    /// to the image's left and top edges only (set-up stored only triangles whose bounds meet
    /// the image; callers intersect them with a tile or clamp them to the image).
    #[inline]
    pub fn bounds(&self) -> [u32; 4] {
        let [x0, y0, x1, y1] = centre_bounds(self.x, self.y);
        [x0.max(0) as u32, y0.max(0) as u32, x1 as u32, y1 as u32]
    }

    /// Barycentric coordinates of each corner in the original (unclipped) triangle.
    /// `original`: the original triangle in clip space, as set-up was given it, which a piece
    /// of a clipped triangle is clipped again from (the same arithmetic, so the same values
    /// set-up had; clipped pieces are few, and storing their coordinates would make every
    /// triangle own memory).
    #[inline]
    pub fn bary(&self, original: impl FnOnce() -> [Vec4; 3]) -> [Vec3; 3] {
        let [a, b, c] = match self.piece() {
            0 => [Vec3::X, Vec3::Y, Vec3::Z],
            piece => fan_piece_bary(original(), piece as usize),
        };
        if self.swapped() {
            [a, c, b]
        } else {
            [a, b, c]
        }
    }

    /// For a triangle that was not clipped, which of the original triangle's vertices each
    /// corner is (what [`Self::bary`]'s unit vectors say: the identity, or the last two
    /// swapped); `None` for a piece of a clipped triangle.
    #[inline]
    pub fn original_corners(&self) -> Option<[usize; 3]> {
        (self.piece() == 0).then_some(if self.swapped() { [0, 2, 1] } else { [0, 1, 2] })
    }

    /// Edge function `k` (the edge opposite vertex `k`) at a fixed-point point.
    #[inline]
    pub fn edge(&self, k: usize, px: i64, py: i64) -> i64 {
        let (a, b) = ((k + 1) % 3, (k + 2) % 3);
        let (ax, ay) = (self.x[a] as i64, self.y[a] as i64);
        let (bx, by) = (self.x[b] as i64, self.y[b] as i64);
        (bx - ax) * (py - ay) - (by - ay) * (px - ax)
    }

    /// How edge function `k` changes from one pixel centre to the next, `(across, down)`:
    /// ∂E/∂x = −(b.y − a.y)·256 and ∂E/∂y = (b.x − a.x)·256 for edge a→b.
    #[inline]
    pub fn edge_step(&self, k: usize) -> (i64, i64) {
        let (a, b) = ((k + 1) % 3, (k + 2) % 3);
        (-((self.y[b] - self.y[a]) as i64) * SUBPIXEL_ONE, (self.x[b] - self.x[a]) as i64 * SUBPIXEL_ONE)
    }

    /// 0 when edge `k` is a top or left edge (points on it are inside), else 1.
    #[inline]
    pub fn edge_bias(&self, k: usize) -> i64 {
        let (a, b) = ((k + 1) % 3, (k + 2) % 3);
        !is_top_left(self.x[b] - self.x[a], self.y[b] - self.y[a]) as i64
    }
}

/// The fill rule: whether an edge running `(dx, dy)` (subpixels, y down, positive area) is a
/// top edge (`dy = 0`, `dx > 0`) or a left one (`dy < 0`), whose points count as inside.
/// Branch-free, so the set-up and the depth test can take three edges side by side in lanes;
/// on the differences as integers or as the f64 lanes that hold them exactly.
#[inline(always)]
pub fn is_top_left<T: PartialOrd + Default>(dx: T, dy: T) -> bool {
    let zero = T::default();
    (dy == zero) & (dx > zero) | (dy < zero)
}

/// Maps clip space to the image.
#[derive(Clone, Copy, Debug)]
pub struct Viewport {
    pub width: u32,
    pub height: u32,
}

/// What set-up needs of the draw a triangle belongs to.
#[derive(Clone, Copy, Debug)]
pub struct DrawSetup<'a> {
    pub viewport: &'a Viewport,
    pub cull: Cull,
    /// Flips which winding counts as front (a world matrix with negative determinant).
    pub mirrored: bool,
    /// The draw's index, kept in each raster triangle (below [`MAX_DRAWS`]).
    pub draw: u32,
}

/// A projected corner of a clipped polygon: fixed-point position, window depth and `1/w`.
#[derive(Clone, Copy)]
struct ScreenVertex {
    x: i32,
    y: i32,
    z: f32,
    inv_w: f32,
}

/// A mesh vertex projected once for all its triangles (see [`project_vertex`]): 16 bytes, one
/// per vertex of every draw in a frame.
#[derive(Clone, Copy, Debug)]
pub struct ProjectedVertex {
    pub x: i32,
    pub y: i32,
    pub z: f32,
    /// `1/w`; NaN marks a vertex outside the clip volume, whose other fields are meaningless
    /// (an inside vertex has a finite `w ≥ 0`, so its `1/w` is never NaN).
    pub inv_w: f32,
}

impl Default for ProjectedVertex {
    /// A vertex outside the clip volume.
    fn default() -> Self {
        ProjectedVertex { x: 0, y: 0, z: 0.0, inv_w: f32::NAN }
    }
}

impl ProjectedVertex {
    /// Inside the clip volume ([`super::clip::is_inside`]): only then is the rest meaningful.
    #[inline]
    pub fn inside(&self) -> bool {
        !self.inv_w.is_nan()
    }
}

/// Projects a vertex the way set-up projects the corners of an unclipped triangle, so a
/// triangle of three inside vertices can be set up from these ([`setup_projected`]) with the
/// same result as from clip space, without projecting each vertex once per triangle.
/// Branch-free, so the vertex stage's loop runs in SIMD lanes: an outside vertex is projected
/// too (whatever that gives) and then marked.
#[inline(always)]
pub fn project_vertex(clip: Vec4, viewport: &Viewport) -> ProjectedVertex {
    project_vertex_xyzw(clip.to_array(), viewport)
}

/// [`project_vertex`] on the components (for the vertex stage's SIMD loop).
#[inline(always)]
pub fn project_vertex_xyzw(clip: [f32; 4], viewport: &Viewport) -> ProjectedVertex {
    let (x, y, z, inv_w) = viewport.project_point(clip);
    let inv_w = if is_inside_xyzw(clip) { inv_w } else { f32::NAN };
    ProjectedVertex { x, y, z, inv_w }
}

impl Viewport {
    fn project(&self, v: &ClipVertex) -> ScreenVertex {
        let (x, y, z, inv_w) = self.project_point(v.position.to_array());
        ScreenVertex { x, y, z, inv_w }
    }

    /// Fixed-point x and y, window depth and `1/w` of a clip-space point.
    #[inline(always)]
    fn project_point(&self, [px, py, pz, pw]: [f32; 4]) -> (i32, i32, f32, f32) {
        let inv_w = 1.0 / pw;
        let (nx, ny, nz) = (px * inv_w, py * inv_w, pz * inv_w);
        let half_w = self.width as f32 * 0.5;
        let half_h = self.height as f32 * 0.5;
        // GL window x = (ndc + 1)·W/2 from the left; y from the bottom, flipped to rows from the top.
        let wx = nx * half_w + half_w;
        let wy = self.height as f32 - (ny * half_h + half_h);
        // Round half away from zero, as `f64::round` does, without its libm call (the guard
        // band keeps |c·256| far below 2^31, where adding ±0.5 and truncating is exact).
        let snap = |c: f32| {
            let v = c as f64 * SUBPIXEL_ONE as f64;
            truncate_to_i32(v + if v >= 0.0 { 0.5 } else { -0.5 })
        };
        (snap(wx), snap(wy), nz * 0.5 + 0.5, inv_w)
    }
}

/// `t as i32` for |t| < 2³¹ (what set-up's coordinates are), in operations that vectorise:
/// Rust's saturating `as i32` from f64 (NaN to 0, clamped to the i32 range) was compiled lane
/// by lane in the vertex stage's loop (a compare, a conditional move and a clamp per
/// coordinate). Here `t` is rounded to the nearest integer `k`, stepped toward zero where that
/// went past `t`, and read from the low 32 bits of `k + 1.5·2⁵²`, all exact in that range;
/// other values give garbage, as for a vertex outside the clip volume, whose coordinates are
/// never used.
#[inline(always)]
fn truncate_to_i32(t: f64) -> i32 {
    let k = (t + ROUND_MAGIC) - ROUND_MAGIC;
    // One step toward zero where rounding went past `t`.
    let k = if t >= 0.0 && k > t {
        k - 1.0
    } else if t < 0.0 && k < t {
        k + 1.0
    } else {
        k
    };
    (k + ROUND_MAGIC).to_bits() as u32 as i32
}

/// Sets up the triangle of mesh vertices `vertices` of draw `d`, given in clip space,
/// appending 0 or more raster triangles to `out`.
pub fn setup_triangle(clip: [Vec4; 3], d: &DrawSetup, vertices: [u32; 3], out: &mut Vec<RasterTriangle>) {
    let (poly, len) = match clip_triangle(clip) {
        Clipped::Rejected => return,
        Clipped::Inside => {
            let v = clip.map(|c| project_vertex(c, d.viewport));
            return setup_projected([&v[0], &v[1], &v[2]], d, vertices, out);
        }
        Clipped::Polygon(p) => (p.vertices, p.len),
    };
    let mut sv = [d.viewport.project(&poly[0]); 9];
    for i in 1..len {
        sv[i] = d.viewport.project(&poly[i]);
    }
    setup_polygon(&sv[..len], d, vertices, out);
}

/// [`setup_triangle`] for a triangle whose three vertices are all inside the clip volume
/// (`v[k].inside()`), from their [`project_vertex`] results: the same raster triangle.
#[inline(always)]
pub fn setup_projected(v: [&ProjectedVertex; 3], d: &DrawSetup, vertices: [u32; 3], out: &mut Vec<RasterTriangle>) {
    debug_assert!(v.iter().all(|p| p.inside()));
    // The one-piece case of `setup_polygon`, written out: this is the path of nearly every
    // triangle of a big mesh, half of which culling drops right after the area.
    let area = twice_area([v[0].x, v[0].y], [v[1].x, v[1].y], [v[2].x, v[2].y]);
    if area == 0 {
        return;
    }
    let back_facing = (area > 0) != d.mirrored;
    if !d.cull.keeps(back_facing) {
        return;
    }
    // Positive area: the last two vertices swapped where it is negative.
    let swapped = area < 0;
    let v = if swapped { [v[0], v[2], v[1]] } else { v };
    let corners =
        Corners { x: v.map(|p| p.x), y: v.map(|p| p.y), z: v.map(|p| p.z), inv_w: v.map(|p| p.inv_w), piece: 0 };
    push_covering(corners, d, back_facing, swapped, vertices, out);
}

impl Cull {
    /// Whether a triangle of this facing survives.
    #[inline(always)]
    fn keeps(self, back_facing: bool) -> bool {
        match self {
            Cull::Back => !back_facing,
            Cull::Front => back_facing,
            Cull::None => true,
        }
    }
}

/// A raster triangle's corners, positively oriented.
struct Corners {
    x: [i32; 3],
    y: [i32; 3],
    z: [f32; 3],
    inv_w: [f32; 3],
    /// See [`RasterTriangle::piece`].
    piece: u8,
}

/// Appends the raster triangle of `c` to `out` unless it covers no pixel centre of the image.
/// `swapped`: the last two corners were swapped.
#[inline(always)]
fn push_covering(
    c: Corners,
    d: &DrawSetup,
    back_facing: bool,
    swapped: bool,
    vertices: [u32; 3],
    out: &mut Vec<RasterTriangle>,
) {
    let Some(bounds) = centres_in_image(c.x, c.y, d.viewport) else { return };
    // A triangle smaller than a few pixels often covers no pixel centre at all (most of a
    // million-triangle mesh seen small): testing its few candidates here keeps it out of the
    // frame's memory, the bins and the tiles.
    let count = centre_count(bounds);
    if count == 1 {
        if !covers_centre(c.x, c.y, bounds[0], bounds[1]) {
            return;
        }
    } else if count <= SMALL_BOX_CENTRES && !covers_a_centre(c.x, c.y, bounds) {
        return;
    }
    debug_assert!((d.draw as usize) < MAX_DRAWS);
    let flags = if back_facing { BACK_FACING } else { 0 } | if swapped { SWAPPED } else { 0 };
    out.push(RasterTriangle {
        x: c.x,
        y: c.y,
        z: c.z,
        inv_w: c.inv_w,
        vertices,
        draw_and_flags: d.draw | (c.piece as u32) << PIECE_SHIFT | flags,
    });
}

/// Facing, culling and the fan of raster triangles of a projected convex polygon made by
/// clipping.
fn setup_polygon(sv: &[ScreenVertex], d: &DrawSetup, vertices: [u32; 3], out: &mut Vec<RasterTriangle>) {
    let len = sv.len();
    // Signed area of the whole polygon decides the facing; fan pieces that disagree after
    // snapping are slivers and are dropped.
    let twice_area =
        |a: &ScreenVertex, b: &ScreenVertex, c: &ScreenVertex| twice_area([a.x, a.y], [b.x, b.y], [c.x, c.y]);
    let total: i64 = (1..len - 1).map(|i| twice_area(&sv[0], &sv[i], &sv[i + 1])).sum();
    if total == 0 {
        return;
    }
    // Negative area in y-down space = counter-clockwise in GL window space = front.
    let back_facing = (total > 0) != d.mirrored;
    if !d.cull.keeps(back_facing) {
        return;
    }
    for i in 1..len - 1 {
        let (a, mut b, mut c) = (sv[0], sv[i], sv[i + 1]);
        let area = twice_area(&a, &b, &c);
        if area == 0 || (area > 0) != (total > 0) {
            continue;
        }
        let swapped = area < 0;
        if swapped {
            std::mem::swap(&mut b, &mut c);
        }
        let corners = Corners {
            x: [a.x, b.x, c.x],
            y: [a.y, b.y, c.y],
            z: [a.z, b.z, c.z],
            inv_w: [a.inv_w, b.inv_w, c.inv_w],
            piece: i as u8,
        };
        push_covering(corners, d, back_facing, swapped, vertices, out);
    }
}

/// The barycentric coordinates in the original triangle of corners 0, `piece` and
/// `piece + 1` of the polygon clipping gives it: a fan piece's corners before any swap.
#[cold]
#[inline(never)]
fn fan_piece_bary(original: [Vec4; 3], piece: usize) -> [Vec3; 3] {
    match clip_triangle(original) {
        Clipped::Polygon(p) if piece + 1 < p.len => {
            [p.vertices[0].bary, p.vertices[piece].bary, p.vertices[piece + 1].bary]
        }
        // Set-up made the piece from this very polygon.
        _ => unreachable!("a clipped triangle's piece {piece} is not in its polygon"),
    }
}

/// Whether the triangle of corners `x`, `y` covers the centre of pixel (`px`, `py`): the three
/// edge functions there at least their fill-rule bias, in exact integers.
#[inline(always)]
fn covers_centre(x: [i32; 3], y: [i32; 3], px: i64, py: i64) -> bool {
    let (cx, cy) = (px * SUBPIXEL_ONE + SUBPIXEL_ONE / 2, py * SUBPIXEL_ONE + SUBPIXEL_ONE / 2);
    let edge = |a: usize, b: usize| {
        let (ax, ay) = (x[a] as i64, y[a] as i64);
        let (dx, dy) = (x[b] as i64 - ax, y[b] as i64 - ay);
        dx * (cy - ay) - dy * (cx - ax) >= !is_top_left(dx, dy) as i64
    };
    edge(1, 2) & edge(2, 0) & edge(0, 1)
}

/// Bounding boxes holding at most this many pixel centres are tested centre by centre.
const SMALL_BOX_CENTRES: i64 = 4;

fn centre_count([x0, y0, x1, y1]: [i64; 4]) -> i64 {
    (x1 - x0 + 1) * (y1 - y0 + 1)
}

/// Whether the triangle of corners `x`, `y` covers the centre of a pixel of `bounds`
/// (inclusive, at most [`SMALL_BOX_CENTRES`] centres): all three edge functions there at
/// least their fill-rule bias, the tile rasterizer's test. The three edges side by side in
/// f64 vector lanes (exact: see `SMALL_BOX_EXACT`), over four candidate centres, the first
/// `count` of the box's in row order — candidate `m` at `(m mod w, m div w)` pixels from
/// the first for a box `w` wide, the edge values stepped from there — branch-free. Inline, so
/// that it is compiled for the instruction set of the set-up loop it is in (the geometry pass's
/// is dispatched), without a call per triangle.
#[inline(always)]
fn covers_a_centre(x: [i32; 3], y: [i32; 3], [x0, y0, x1, y1]: [i64; 4]) -> bool {
    let count = centre_count([x0, y0, x1, y1]);
    debug_assert!((1..=SMALL_BOX_CENTRES).contains(&count));
    // Lane k: edge k, from corner (k + 1) mod 3 to corner (k + 2) mod 3; lane 3 repeats
    // edge 0, to fill the vector.
    const FROM: [usize; 4] = [1, 2, 0, 1];
    const TO: [usize; 4] = [2, 0, 1, 2];
    let (cx, cy) = ((x0 * SUBPIXEL_ONE + SUBPIXEL_ONE / 2) as f64, (y0 * SUBPIXEL_ONE + SUBPIXEL_ONE / 2) as f64);
    let (mut e, mut step_x, mut step_y, mut bias) = ([0f64; 4], [0f64; 4], [0f64; 4], [0f64; 4]);
    for l in 0..4 {
        let (ax, ay) = (x[FROM[l]] as f64, y[FROM[l]] as f64);
        let (dx, dy) = (x[TO[l]] as f64 - ax, y[TO[l]] as f64 - ay);
        e[l] = dx * (cy - ay) - dy * (cx - ax);
        (step_x[l], step_y[l]) = (-dy * SUBPIXEL_ONE as f64, dx * SUBPIXEL_ONE as f64);
        bias[l] = if is_top_left(dx, dy) { 0.0 } else { 1.0 };
    }
    // Candidate m's offsets from the first centre, per box width.
    const AT: [[(f64, f64); 4]; 4] = {
        let mut at = [[(0.0, 0.0); 4]; 4];
        let mut w = 1;
        while w <= 4 {
            let mut m = 0;
            while m < 4 {
                at[w - 1][m] = ((m % w) as f64, (m / w) as f64);
                m += 1;
            }
            w += 1;
        }
        at
    };
    let at = &AT[(x1 - x0) as usize];
    let mut covered = false;
    for (m, &(i, j)) in at.iter().enumerate() {
        let mut inside = true;
        for l in 0..4 {
            inside &= e[l] + i * step_x[l] + j * step_y[l] >= bias[l];
        }
        covered |= inside & ((m as i64) < count);
    }
    covered
}

/// [`covers_a_centre`]'s edge values are exact in f64: at a pixel centre within 4 pixels of the
/// image, with corners in the guard band, a coordinate difference is below this many subpixels,
/// so each product is an integer below its square and the values below twice that, < 2⁵³.
const SMALL_BOX_EXACT: i64 = (GUARD_BAND as i64 + 2) * crate::image::MAX_IMAGE_SIDE as i64 * SUBPIXEL_ONE;
const _: () = assert!(2 * SMALL_BOX_EXACT * SMALL_BOX_EXACT < 1 << 53);

/// Twice the signed area of triangle (a, b, c), in fixed-point units squared.
#[inline]
fn twice_area(a: [i32; 2], b: [i32; 2], c: [i32; 2]) -> i64 {
    let d = |p: [i32; 2], q: [i32; 2], k: usize| p[k] as i64 - q[k] as i64;
    d(b, a, 0) * d(c, a, 1) - d(b, a, 1) * d(c, a, 0)
}

/// The pixels whose centres lie in the triangle's bounding box, `[x0, y0, x1, y1]` inclusive,
/// not clamped (empty when `x0 > x1` or `y0 > y1`).
#[inline]
fn centre_bounds(x: [i32; 3], y: [i32; 3]) -> [i64; 4] {
    let half = SUBPIXEL_ONE / 2;
    let lo = |v: [i32; 3]| v[0].min(v[1]).min(v[2]) as i64 - half;
    let hi = |v: [i32; 3]| v[0].max(v[1]).max(v[2]) as i64 - half;
    // Pixel p has its centre at p·256 + 128: the first centre ≥ min is ceil((min − 128)/256),
    // the last ≤ max is floor((max − 128)/256).
    let first = |m: i64| (m + SUBPIXEL_ONE - 1).div_euclid(SUBPIXEL_ONE);
    let last = |m: i64| m.div_euclid(SUBPIXEL_ONE);
    [first(lo(x)), first(lo(y)), last(hi(x)), last(hi(y))]
}

/// The pixels of the image whose centres lie in the triangle's bounding box, inclusive; `None`
/// when there are none (then the triangle covers none).
#[inline]
fn centres_in_image(x: [i32; 3], y: [i32; 3], viewport: &Viewport) -> Option<[i64; 4]> {
    let [x0, y0, x1, y1] = centre_bounds(x, y);
    let clamped = [x0.max(0), y0.max(0), x1.min(viewport.width as i64 - 1), y1.min(viewport.height as i64 - 1)];
    (clamped[0] <= clamped[2] && clamped[1] <= clamped[3]).then_some(clamped)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ndc(x: f32, y: f32) -> Vec4 {
        Vec4::new(x, y, 0.0, 1.0)
    }

    #[test]
    fn truncation_to_i32_is_the_cast_within_the_i32_range() {
        let mut rng = crate::test_rng::Rng(0x7e57_c0de);
        let mut values = vec![0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 0.3, -0.3, 0.7, -0.7, 1e-300, -1e-300];
        // Just inside the range, and whole numbers, halves and near-halves of every size.
        values.extend([2147483647.0, 2147483646.75, -2147483648.0, -2147483647.5]);
        for e in 0..31 {
            let m = (1u64 << e) as f64;
            for t in [m, m - 0.5, m + 0.5, m - 1e-9 * m, m + 0.25, m - 0.75] {
                values.extend([t, -t]);
            }
        }
        for _ in 0..100_000 {
            let magnitude = (2f64).powf(rng.next() as f64 * 31.0);
            values.push((rng.next() as f64 * 2.0 - 1.0) * magnitude);
        }
        for t in values.into_iter().filter(|t| t.abs() < 2147483648.0) {
            assert_eq!(truncate_to_i32(t), t as i32, "{t:?}");
        }
    }

    #[test]
    fn counter_clockwise_in_ndc_is_front_facing() {
        let vp = Viewport { width: 8, height: 8 };
        let ccw = [ndc(-0.5, -0.5), ndc(0.5, -0.5), ndc(0.0, 0.5)];
        let mut out = Vec::new();
        let d = |cull, mirrored| DrawSetup { viewport: &vp, cull, mirrored, draw: 0 };
        setup_triangle(ccw, &d(Cull::Back, false), [0, 1, 2], &mut out);
        assert_eq!(out.len(), 1);
        assert!(!out[0].back_facing());
        assert!(out[0].area() > 0);
        out.clear();
        setup_triangle(ccw, &d(Cull::Front, false), [0, 1, 2], &mut out);
        assert!(out.is_empty());
        setup_triangle(ccw, &d(Cull::Front, true), [0, 1, 2], &mut out);
        assert_eq!(out.len(), 1, "a mirrored draw flips the winding");
    }

    /// Each raster triangle's barycentric coordinates place its corners in the original
    /// triangle: interpolating the original's clip-space corners with them and projecting gives
    /// the corners set-up stored, for pieces of clipped triangles (either winding, so swapped
    /// fan pieces too) and for whole ones. Every piece keeps the original's vertices and draw
    /// (the largest draw index, whose bits sit next to the piece's).
    #[test]
    fn barycentrics_locate_each_corner_in_the_original_triangle() {
        let vp = Viewport { width: 64, height: 48 };
        let draw = (MAX_DRAWS - 1) as u32;
        let d = DrawSetup { viewport: &vp, cull: Cull::None, mirrored: false, draw };
        let mut rng = crate::test_rng::Rng(0xC11B);
        let (mut pieces, mut swapped_pieces, mut whole) = (0, 0, 0);
        for n in 0..400 {
            // Corners in front of and behind the near plane (z = −w) and past the guard band,
            // or every other triangle, within the clip volume.
            let spread = if n % 2 == 0 { [24.0, 3.0] } else { [1.5, 1.0] };
            let mut v = || {
                let w = 0.5 + rng.next() * 2.0;
                let mut r = |s: f32| (rng.next() - 0.5) * s * w;
                Vec4::new(r(spread[0]), r(spread[0]), r(spread[1]), w)
            };
            let clip = [v(), v(), v()];
            let mut out = Vec::new();
            let vertices = [3 * n, 3 * n + 1, 3 * n + 2];
            setup_triangle(clip, &d, vertices, &mut out);
            for t in &out {
                assert_eq!((t.vertices, t.draw()), (vertices, draw), "triangle {n}");
                let bary = t.bary(|| clip);
                for (k, b) in bary.iter().enumerate() {
                    let p = clip[0] * b.x + clip[1] * b.y + clip[2] * b.z;
                    let (x, y, _, _) = vp.project_point(p.to_array());
                    let near = |a: i32, b: i32| (a - b).abs() <= 2;
                    assert!(near(x, t.x[k]) && near(y, t.y[k]), "corner {k} of piece {} of triangle {n}", t.piece());
                }
                // A whole triangle's corners are vertices of the original: which ones, both
                // ways.
                match t.original_corners() {
                    Some(corners) => {
                        assert_eq!(t.piece(), 0);
                        assert_eq!(corners.map(|k| Vec3::AXES[k]), bary, "triangle {n}");
                    }
                    None => assert_ne!(t.piece(), 0),
                }
                match (t.piece(), t.swapped()) {
                    (0, _) => whole += 1,
                    (_, false) => pieces += 1,
                    (_, true) => swapped_pieces += 1,
                }
            }
        }
        assert!(pieces > 50 && swapped_pieces > 50 && whole > 100, "{pieces} + {swapped_pieces} pieces, {whole} whole");
    }

    #[test]
    fn a_small_triangle_that_covers_no_centre_is_not_kept() {
        // 4×4 image: pixel centres at 0.5, 1.5, … in NDC units of ½ pixel per 0.25.
        let vp = Viewport { width: 4, height: 4 };
        let px = |x: f32, y: f32| Vec4::new(x / 2.0 - 1.0, 1.0 - y / 2.0, 0.0, 1.0);
        let mut out = Vec::new();
        // Its box holds the centre (1.5, 1.5), but the triangle passes beside it.
        let d = DrawSetup { viewport: &vp, cull: Cull::None, mirrored: false, draw: 0 };
        setup_triangle([px(1.2, 1.2), px(1.9, 1.2), px(1.9, 1.6)], &d, [0, 1, 2], &mut out);
        assert!(out.is_empty());
        // Moved so that it holds the centre: kept.
        setup_triangle([px(1.2, 1.2), px(2.0, 1.2), px(1.2, 2.0)], &d, [3, 4, 5], &mut out);
        assert_eq!(out.len(), 1);
        assert_eq!(out[0].vertices, [3, 4, 5]);
        assert_eq!(out[0].bounds(), [1, 1, 1, 1]);
    }

    /// The branch-free small-box test is the definition, centre by centre, for every box shape
    /// of up to four centres; so is the one-centre test.
    #[test]
    fn small_boxes_are_tested_centre_by_centre() {
        let mut rng = crate::test_rng::Rng(0xC0FFEE);
        let (mut kept, mut dropped, mut one) = (0, 0, 0);
        for round in 0..40_000 {
            // Vertices within a few pixels of (8, 8), in subpixels, either winding; every other
            // time on a half-pixel grid, so that edges pass through pixel centres (the fill
            // rule's ties).
            let grid = if round % 2 == 0 { 1 } else { 128 };
            let mut v = || (8.0 * 256.0 + (rng.next() - 0.5) * 4.0 * 256.0) as i32 / grid * grid;
            let (x, y) = ([v(), v(), v()], [v(), v(), v()]);
            let bounds = centre_bounds(x, y);
            let count = centre_count(bounds);
            if bounds[0] > bounds[2] || bounds[1] > bounds[3] || count > SMALL_BOX_CENTRES {
                continue;
            }
            let t = RasterTriangle::at_corners(x, y);
            let [x0, y0, x1, y1] = bounds;
            let definition = (y0..=y1).any(|py| {
                (x0..=x1).any(|px| {
                    let (cx, cy) = (px * SUBPIXEL_ONE + SUBPIXEL_ONE / 2, py * SUBPIXEL_ONE + SUBPIXEL_ONE / 2);
                    (0..3).all(|k| t.edge(k, cx, cy) >= t.edge_bias(k))
                })
            });
            assert_eq!(covers_a_centre(x, y, bounds), definition, "{x:?} {y:?} over {bounds:?}");
            if count == 1 {
                assert_eq!(covers_centre(x, y, x0, y0), definition, "{x:?} {y:?} at {bounds:?}");
                one += 1;
            }
            if definition {
                kept += 1;
            } else {
                dropped += 1;
            }
        }
        assert!(kept > 1000 && dropped > 1000, "both outcomes are tested ({kept} kept, {dropped} dropped)");
        assert!(one > 1000, "one-centre boxes are tested ({one})");
    }

    #[test]
    fn bounds_cover_only_pixel_centres_inside_the_box() {
        let vp = Viewport { width: 16, height: 16 };
        let s = |p: [f32; 3]| p.map(|c| (c * 256.0) as i32);
        // From 0.5 (a centre) to 2.4: centres 0.5, 1.5 qualify → pixels 0..=1.
        assert_eq!(centre_bounds(s([0.5, 2.4, 1.0]), s([0.5, 2.4, 1.0])), [0, 0, 1, 1]);
        assert_eq!(centres_in_image(s([0.5, 2.4, 1.0]), s([0.5, 2.4, 1.0]), &vp), Some([0, 0, 1, 1]));
        // Between the centres 0.5 and 1.5: none.
        assert_eq!(centres_in_image(s([0.6, 1.4, 1.0]), s([0.6, 1.4, 1.0]), &vp), None);
        // Right of the image's last centre (15.5), or left of its first.
        assert_eq!(centres_in_image(s([15.6, 16.4, 16.0]), s([1.0, 2.0, 1.5]), &vp), None);
        assert_eq!(centres_in_image(s([15.5, 16.4, 16.0]), s([1.0, 2.0, 1.5]), &vp), Some([15, 1, 15, 1]));
        assert_eq!(centres_in_image(s([-2.0, 0.4, -1.0]), s([1.0, 2.0, 1.5]), &vp), None);
    }
}
