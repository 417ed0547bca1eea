//! Rasterization-rule tests (DESIGN.md §3, §5, §6).
//!
//! The rules under test, as the design states them:
//!
//! - pixel `(x, y)` is sampled at its centre `(x + ½, y + ½)`, image row 0 at the top;
//! - vertices snap to 1/256 pixel (8 fractional bits);
//! - a centre exactly on an edge belongs to the triangle only if the edge is a *top* or a
//!   *left* edge (top-left fill rule);
//! - so a mesh whose triangles share edges is watertight: every pixel inside it is covered by
//!   exactly one triangle, none twice, none missed.
//!
//! Every test drives the real setup → bin → tile stages through
//! `shadekit::raster::coverage` (no depth test, no culling), and compares with either "exactly
//! once" or an independent brute-force reference rasterizer written here from the rules above.
//! Random cases use a seeded splitmix64 generator; failures print the seed, the triangle in
//! fixed point and the pixel.

use glam::{DMat4, DVec3, Mat4, Vec3, Vec4};
use shadekit::geometry::PlaneGeometry;
use shadekit::raster::coverage::{coverage_counts, coverage_counts_fixed};
use shadekit::render::{render, RenderOptions};
use shadekit::scene::{look_at_matrix, Camera, Material, MaterialKind, Node, Projection, Scene, Side};

/// One pixel in fixed point.
const ONE: i64 = 256;

// ---------------------------------------------------------------------------------------------
// Seeded PRNG (splitmix64): no dependencies, the same sequence on every platform.

struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    fn range_f(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Uniform integer in [lo, hi] (inclusive).
    fn range_i(&mut self, lo: i64, hi: i64) -> i64 {
        assert!(lo <= hi);
        lo + (self.next_u64() % (hi - lo + 1) as u64) as i64
    }

    fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n
    }

    fn coin(&mut self) -> bool {
        self.next_u64() & 1 == 1
    }
}

// ---------------------------------------------------------------------------------------------
// The reference rasterizer: the rules of DESIGN.md §5 written down directly, one pixel centre at
// a time, in exact integer arithmetic. No bounding boxes, no incremental stepping, no clipping.

type Fixed = (i64, i64);
/// A triangle in fixed point, as `coverage_counts_fixed` takes it.
type FixedTri = [(i32, i32); 3];

/// Twice the signed area of (a, b, c) in y-down fixed point.
fn cross(a: Fixed, b: Fixed, c: Fixed) -> i64 {
    (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
}

/// Whether the pixel centre `(px·256 + 128, py·256 + 128)` is covered by triangle `t`
/// (fixed-point vertices, either winding).
fn reference_covers(t: [(i32, i32); 3], px: i64, py: i64) -> bool {
    let [a, mut b, mut c] = t.map(|(x, y)| (x as i64, y as i64));
    let area = cross(a, b, c);
    if area == 0 {
        // Degenerate: no interior, covers nothing.
        return false;
    }
    if area < 0 {
        std::mem::swap(&mut b, &mut c);
    }
    let p = (px * ONE + ONE / 2, py * ONE + ONE / 2);
    [(a, b), (b, c), (c, a)].iter().all(|&(from, to)| {
        // Positive inside (the triangle now has positive area).
        let e = cross(from, to, p);
        let (dx, dy) = (to.0 - from.0, to.1 - from.1);
        // y points down: a top edge is horizontal and runs in +x; a left edge runs upward.
        let top = dy == 0 && dx > 0;
        let left = dy < 0;
        e > 0 || (e == 0 && (top || left))
    })
}

fn reference_mask(t: [(i32, i32); 3], w: u32, h: u32) -> Vec<bool> {
    let mut mask = vec![false; (w * h) as usize];
    for y in 0..h {
        for x in 0..w {
            mask[(y * w + x) as usize] = reference_covers(t, x as i64, y as i64);
        }
    }
    mask
}

/// Pixels whose centre lies exactly on one of the triangle's edges (within the closed
/// triangle): the ties the fill rule decides, whichever way it decides them.
fn tie_pixels(t: [(i32, i32); 3], w: u32, h: u32) -> usize {
    let [a, mut b, mut c] = t.map(|(x, y)| (x as i64, y as i64));
    let area = cross(a, b, c);
    if area == 0 {
        return 0;
    }
    if area < 0 {
        std::mem::swap(&mut b, &mut c);
    }
    let mut n = 0;
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            let p = (x * ONE + ONE / 2, y * ONE + ONE / 2);
            let e = [cross(a, b, p), cross(b, c, p), cross(c, a, p)];
            if e.iter().all(|&e| e >= 0) && e.contains(&0) {
                n += 1;
            }
        }
    }
    n
}

fn fmt_fixed(t: &[(i32, i32); 3]) -> String {
    let px = |v: i32| v as f64 / ONE as f64;
    format!(
        "[({}, {}), ({}, {}), ({}, {})] (= px [({}, {}), ({}, {}), ({}, {})])",
        t[0].0,
        t[0].1,
        t[1].0,
        t[1].1,
        t[2].0,
        t[2].1,
        px(t[0].0),
        px(t[0].1),
        px(t[1].0),
        px(t[1].1),
        px(t[2].0),
        px(t[2].1)
    )
}

// ---------------------------------------------------------------------------------------------
// 1a. Tessellated grids: exactly one hit per pixel.

/// Pixel-space point → clip space with w = 1 (x right, y down → NDC y up).
fn pixel_to_clip(p: (f64, f64), w: u32, h: u32) -> Vec4 {
    let nx = p.0 / (w as f64 / 2.0) - 1.0;
    let ny = 1.0 - p.1 / (h as f64 / 2.0);
    Vec4::new(nx as f32, ny as f32, 0.0, 1.0)
}

#[derive(Clone, Copy, Debug)]
enum Diagonal {
    /// Every quad split along (i, j)–(i+1, j+1).
    Main,
    /// Every quad split along (i+1, j)–(i, j+1).
    Anti,
    /// Chosen per quad at random.
    Mixed,
}

#[derive(Clone, Copy, Debug)]
struct Grid {
    width: u32,
    height: u32,
    /// Rotation of the grid about `centre`, degrees.
    angle_deg: f64,
    /// Grid origin in pixels.
    centre: (f64, f64),
    /// Cell size in pixels.
    cell: (f64, f64),
    /// Random displacement of each (shared) vertex, as a fraction of the cell.
    jitter: f64,
    diagonal: Diagonal,
    /// Give every vertex a random homogeneous w (same projected point, different divide).
    random_w: bool,
    /// Random depth per vertex (must not matter: there is no depth test here).
    random_z: bool,
    seed: u64,
}

impl Grid {
    fn new(width: u32, height: u32, angle_deg: f64, cell: (f64, f64), diagonal: Diagonal, seed: u64) -> Grid {
        Grid {
            width,
            height,
            angle_deg,
            // Deliberately not on a pixel centre nor a pixel corner.
            centre: (width as f64 * 0.5 + 0.327_1, height as f64 * 0.5 - 0.229_1),
            cell,
            jitter: 0.18,
            diagonal,
            random_w: false,
            random_z: false,
            seed,
        }
    }

    /// Clip-space triangles of the grid. Each grid vertex is computed once and shared, as in
    /// an indexed mesh; triangles get random winding and a random first vertex.
    fn triangles(&self) -> Vec<[Vec4; 3]> {
        let mut rng = Rng::new(self.seed);
        let (w, h) = (self.width as f64, self.height as f64);
        // Far enough that the rotated grid covers the whole screen with margin.
        let reach = (w * w + h * h).sqrt() * 0.75 + 2.0 * self.cell.0.max(self.cell.1);
        let nx = (reach / self.cell.0).ceil() as i64;
        let ny = (reach / self.cell.1).ceil() as i64;
        let (s, c) = self.angle_deg.to_radians().sin_cos();
        let cols = (2 * nx + 1) as usize;
        let mut verts = Vec::with_capacity(cols * (2 * ny + 1) as usize);
        for j in -ny..=ny {
            for i in -nx..=nx {
                let lx = (i as f64 + self.jitter * rng.range_f(-1.0, 1.0)) * self.cell.0;
                let ly = (j as f64 + self.jitter * rng.range_f(-1.0, 1.0)) * self.cell.1;
                let p = (self.centre.0 + c * lx - s * ly, self.centre.1 + s * lx + c * ly);
                let mut v = pixel_to_clip(p, self.width, self.height);
                if self.random_z {
                    v.z = rng.range_f(-0.9, 0.9) as f32;
                }
                if self.random_w {
                    let wv = rng.range_f(0.3, 3.0) as f32;
                    v = Vec4::new(v.x * wv, v.y * wv, v.z * wv, wv);
                }
                verts.push(v);
            }
        }
        let at = |i: usize, j: usize| verts[j * cols + i];
        let mut tris = Vec::new();
        for j in 0..(2 * ny) as usize {
            for i in 0..(2 * nx) as usize {
                let (p00, p10, p11, p01) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                let main = match self.diagonal {
                    Diagonal::Main => true,
                    Diagonal::Anti => false,
                    Diagonal::Mixed => rng.coin(),
                };
                let pair = if main { [[p00, p10, p11], [p00, p11, p01]] } else { [[p00, p10, p01], [p10, p11, p01]] };
                for mut t in pair {
                    if rng.coin() {
                        t.swap(1, 2);
                    }
                    t.rotate_left(rng.below(3) as usize);
                    tris.push(t);
                }
            }
        }
        tris
    }
}

/// Asserts that every pixel is covered exactly once, naming the first bad pixel.
fn assert_exactly_once(what: &str, tris: &[[Vec4; 3]], w: u32, h: u32) {
    let counts = coverage_counts(tris, w, h);
    assert_eq!(counts.len(), (w * h) as usize);
    let holes = counts.iter().filter(|&&c| c == 0).count();
    let doubles = counts.iter().filter(|&&c| c > 1).count();
    if let Some(i) = counts.iter().position(|&c| c != 1) {
        let (x, y) = (i as u32 % w, i as u32 / w);
        // Triangles whose projected box is near the pixel, for the report.
        let centre = ((x as f32 + 0.5) / w as f32 * 2.0 - 1.0, 1.0 - (y as f32 + 0.5) / h as f32 * 2.0);
        let near: Vec<String> = tris
            .iter()
            .filter(|t| t.iter().all(|v| v.w > 0.0))
            .map(|t| t.map(|v| ((v.x / v.w + 1.0) * w as f32 / 2.0, (1.0 - v.y / v.w) * h as f32 / 2.0)))
            .filter(|t| {
                let d = |p: &(f32, f32)| {
                    let q = ((centre.0 + 1.0) * w as f32 / 2.0, (1.0 - centre.1) * h as f32 / 2.0);
                    ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt()
                };
                t.iter().any(|p| d(p) < 12.0)
            })
            .take(12)
            .map(|t| format!("{t:?}"))
            .collect();
        panic!(
            "{what}: pixel ({x}, {y}) covered {} times (expected exactly once); {holes} uncovered and {doubles} doubly covered pixels in all.\n\
             Triangles (pixel coordinates) with a vertex near it:\n  {}",
            counts[i],
            near.join("\n  ")
        );
    }
}

#[test]
fn rotated_grids_cover_every_pixel_exactly_once() {
    let sizes = [(97, 61), (128, 128), (203, 131), (5, 3), (64, 1)];
    let angles = [0.0, 17.0, 45.0, 90.0 + 1e-4, 123.4];
    let cells = [(7.318_3, 5.771_1), (1.371_9, 2.113_7), (23.911, 31.303), (3.0 + 1.0 / 3.0, 0.617)];
    let diagonals = [Diagonal::Main, Diagonal::Anti, Diagonal::Mixed];
    let mut case = 0u64;
    for &(w, h) in &sizes {
        for &angle in &angles {
            for &diagonal in &diagonals {
                let cell = cells[(case % cells.len() as u64) as usize];
                let mut grid = Grid::new(w, h, angle, cell, diagonal, 0x5EED_0000 + case);
                grid.random_w = case % 2 == 1;
                grid.random_z = case % 3 == 2;
                let tris = grid.triangles();
                assert_exactly_once(&format!("{grid:?}"), &tris, w, h);
                case += 1;
            }
        }
    }
}

#[test]
fn grids_with_vertices_on_pixel_centres_and_corners_cover_every_pixel_exactly_once() {
    // No jitter, axis-aligned or at 45°: many edges run exactly through pixel centres, so the
    // result depends entirely on the tie-breaking rule.
    for &(w, h) in &[(97, 61), (64, 64), (130, 70)] {
        for (k, &centre) in [(48.5, 30.5), (48.0, 30.0), (48.5, 30.0)].iter().enumerate() {
            for &angle in &[0.0, 90.0, 45.0] {
                for &cell in &[(1.0, 1.0), (3.0, 2.0), (0.5, 1.5), (5.0, 5.0)] {
                    for &diagonal in &[Diagonal::Main, Diagonal::Anti, Diagonal::Mixed] {
                        // At 45° a cell of side √2·n keeps the vertices on the lattice.
                        let cell = if angle == 45.0 {
                            (cell.0 * std::f64::consts::SQRT_2, cell.1 * std::f64::consts::SQRT_2)
                        } else {
                            cell
                        };
                        let mut grid = Grid::new(w, h, angle, cell, diagonal, 77 + k as u64);
                        grid.centre = centre;
                        grid.jitter = 0.0;
                        assert_exactly_once(&format!("{grid:?}"), &grid.triangles(), w, h);
                    }
                }
            }
        }
    }
}

#[test]
fn grids_with_cells_far_beyond_the_guard_band_cover_every_pixel_exactly_once() {
    // Vertices thousands of pixels away: triangles are clipped against the guard band
    // (|x|, |y| ≤ 8·w) before snapping, and clipped edges must still meet without gaps.
    for (k, &(w, h)) in [(97, 61), (128, 96)].iter().enumerate() {
        for &angle in &[0.0, 17.0, 45.0, 123.4] {
            for &cell in &[(700.3, 450.7), (2503.1, 3.7), (61.7, 1900.2)] {
                for &diagonal in &[Diagonal::Main, Diagonal::Anti, Diagonal::Mixed] {
                    let mut grid = Grid::new(w, h, angle, cell, diagonal, 900 + k as u64);
                    grid.jitter = 0.3;
                    grid.random_w = true;
                    let tris = grid.triangles();
                    let beyond = tris
                        .iter()
                        .filter(|t| t.iter().any(|v| v.x.abs() > 8.0 * v.w || v.y.abs() > 8.0 * v.w))
                        .count();
                    assert!(beyond > 0, "{grid:?}: no triangle reaches beyond the guard band");
                    assert_exactly_once(&format!("{grid:?}"), &tris, w, h);
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 1b. A perspective plane: the same mesh the renderer draws, projected as the renderer does.

const PLANE_FOV: f64 = 50.0;

fn plane_camera() -> Camera {
    Camera {
        projection: Projection::Perspective { fov: PLANE_FOV, near: 0.1, far: 100.0, aspect: None, zoom: 1.0 },
        // 4 units above the plane (which lies in z = 0, facing +z), looking down ~30° off its
        // normal, rolled a little: the plane fills the view and is seen obliquely.
        world: look_at_matrix(
            DVec3::new(1.3, -2.1, 4.0),
            DVec3::new(2.9, -0.4, 0.0),
            DVec3::new(0.3, 1.0, 0.0).normalize(),
        ),
    }
}

fn plane_mesh() -> shadekit::geometry::Mesh {
    PlaneGeometry { width: 40.0, height: 40.0, width_segments: 37, height_segments: 23 }.build()
}

/// Clip-space triangles of `mesh` (world = identity), computed as the renderer's vertex stage
/// does: matrices composed in f64 and rounded to f32 once, then `P · (MV · p)` in f32.
fn clip_triangles(
    mesh: &shadekit::geometry::Mesh,
    camera: &Camera,
    w: u32,
    h: u32,
    filter: impl Fn(usize) -> bool,
) -> Vec<[Vec4; 3]> {
    let mv: Mat4 = (camera.view_matrix() * DMat4::IDENTITY).as_mat4();
    let p: Mat4 = camera.projection_matrix(w as f64 / h as f64).as_mat4();
    let clip: Vec<Vec4> = mesh.positions.iter().map(|v: &Vec3| p * (mv * v.extend(1.0))).collect();
    mesh.indices
        .chunks_exact(3)
        .enumerate()
        .filter(|(t, _)| filter(*t))
        .map(|(_, i)| [clip[i[0] as usize], clip[i[1] as usize], clip[i[2] as usize]])
        .collect()
}

#[test]
fn perspective_plane_covers_every_pixel_exactly_once() {
    let mesh = plane_mesh();
    let camera = plane_camera();
    for &(w, h) in &[(97, 61), (160, 120), (64, 200)] {
        let tris = clip_triangles(&mesh, &camera, w, h, |_| true);
        // The plane reaches behind the camera: some triangles cross w = 0 and are near-clipped.
        let crossing = tris.iter().filter(|t| t.iter().any(|v| v.w <= 0.0) && t.iter().any(|v| v.w > 0.0)).count();
        assert!(crossing > 0, "the plane should cross the camera plane");
        assert_exactly_once(&format!("perspective plane {w}x{h}"), &tris, w, h);
    }
}

fn plane_scene(w: u32, h: u32) -> Scene {
    let mut scene = Scene::new();
    scene.size = [w, h];
    scene.background = Vec3::ZERO;
    scene.camera = Some(plane_camera());
    scene
}

fn basic(color: Vec3, side: Side) -> Material {
    let mut m = Material::new(MaterialKind::Basic);
    m.color = color;
    m.side = side;
    m
}

#[test]
fn perspective_plane_render_has_no_background_pixel() {
    for &(w, h) in &[(97, 61), (160, 120)] {
        for side in [Side::Double, Side::Front] {
            let mut scene = plane_scene(w, h);
            scene.materials.push(basic(Vec3::ONE, side));
            scene.geometries.push(plane_mesh());
            scene.objects.push(Node::mesh(0, 0, DMat4::IDENTITY));
            let frame = render(&scene, &RenderOptions::default()).expect("renders");
            assert_eq!(
                frame.report.non_finite_pixels, 0,
                "non-finite pixels at {:?}",
                frame.report.non_finite_examples
            );
            for y in 0..h {
                for x in 0..w {
                    assert_eq!(
                        frame.pixel(x, y),
                        [255, 255, 255],
                        "{w}x{h} {side:?}: pixel ({x}, {y}) is not the white plane"
                    );
                }
            }
        }
    }
}

#[test]
fn perspective_plane_split_into_two_draws_matches_coverage() {
    // Triangles in a checkerboard of two meshes, red and green: the renderer's per-pixel owner
    // must be the one triangle that `coverage_counts` says covers it, across draw boundaries.
    let (w, h) = (97, 61);
    let full = plane_mesh();
    let camera = plane_camera();
    let is_red = |t: usize| (t / 2 + (t / 2) / 37) & 1 == 0;
    let split = |red: bool| {
        let mut m = full.clone();
        m.indices = full
            .indices
            .chunks_exact(3)
            .enumerate()
            .filter(|(t, _)| is_red(*t) == red)
            .flat_map(|(_, i)| i.to_vec())
            .collect();
        m.groups.clear();
        m
    };
    let red_counts = coverage_counts(&clip_triangles(&full, &camera, w, h, is_red), w, h);
    let green_counts = coverage_counts(&clip_triangles(&full, &camera, w, h, |t| !is_red(t)), w, h);
    let mut scene = plane_scene(w, h);
    scene.materials.push(basic(Vec3::new(1.0, 0.0, 0.0), Side::Double));
    scene.materials.push(basic(Vec3::new(0.0, 1.0, 0.0), Side::Double));
    scene.geometries.push(split(true));
    scene.geometries.push(split(false));
    scene.objects.push(Node::mesh(0, 0, DMat4::IDENTITY));
    scene.objects.push(Node::mesh(1, 1, DMat4::IDENTITY));
    let frame = render(&scene, &RenderOptions::default()).expect("renders");
    assert_eq!(frame.report.non_finite_pixels, 0);
    let (mut reds, mut greens) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            let i = (y * w + x) as usize;
            assert_eq!(
                red_counts[i] + green_counts[i],
                1,
                "pixel ({x}, {y}): red {} + green {} hits",
                red_counts[i],
                green_counts[i]
            );
            let expected = if red_counts[i] == 1 { [255, 0, 0] } else { [0, 255, 0] };
            reds += red_counts[i];
            greens += green_counts[i];
            assert_eq!(frame.pixel(x, y), expected, "pixel ({x}, {y})");
        }
    }
    assert!(reds > 500 && greens > 500, "both draws should be visible ({reds} red, {greens} green)");
}

// ---------------------------------------------------------------------------------------------
// 1c. Random triangles against the reference rasterizer.

/// Fixed-point range of "on screen and a bit around", and the farthest off-screen a vertex may
/// go while staying inside the guard band (so no clipping rounds the vertices).
struct Area {
    w: i64,
    h: i64,
    margin_x: i64,
    margin_y: i64,
}

impl Area {
    fn new(w: u32, h: u32) -> Area {
        // Guard band: |x_ndc| ≤ 8 → up to 3.5·W beyond the image edges; stay well inside.
        let margin = |d: u32| (3 * d as i64).min(300).min(7 * d as i64 / 2 - 8);
        Area { w: w as i64, h: h as i64, margin_x: margin(w), margin_y: margin(h) }
    }

    fn any_x(&self, rng: &mut Rng, pad_px: i64) -> i64 {
        rng.range_i(-pad_px * ONE, (self.w + pad_px) * ONE)
    }

    fn any_y(&self, rng: &mut Rng, pad_px: i64) -> i64 {
        rng.range_i(-pad_px * ONE, (self.h + pad_px) * ONE)
    }
}

const CATEGORIES: [&str; 10] = [
    "tiny",
    "sliver",
    "on-centres",
    "on-pixel-edges",
    "half-pixel-lattice",
    "axis-aligned",
    "large",
    "medium",
    "degenerate",
    "vertex-shared-lattice",
];

/// A random triangle of category `kind` (index into [`CATEGORIES`]), random winding.
fn random_triangle(rng: &mut Rng, area: &Area, kind: usize) -> [(i32, i32); 3] {
    let lattice = |rng: &mut Rng, step: i64, offset: i64, pad: i64| -> Fixed {
        let nx = (area.w + 2 * pad) * ONE / step;
        let ny = (area.h + 2 * pad) * ONE / step;
        (rng.range_i(0, nx) * step - pad * ONE + offset, rng.range_i(0, ny) * step - pad * ONE + offset)
    };
    let v: [Fixed; 3] = match kind {
        0 => {
            // Sub-pixel: all three within ~1 px of each other.
            let base = (area.any_x(rng, 2), area.any_y(rng, 2));
            let mut jit = || (base.0 + rng.range_i(-300, 300), base.1 + rng.range_i(-300, 300));
            [jit(), jit(), jit()]
        }
        1 => {
            // Long and thin: the third vertex a few units from the line through the others.
            let a = (area.any_x(rng, 20), area.any_y(rng, 20));
            let b = (area.any_x(rng, 20), area.any_y(rng, 20));
            let t = rng.unit();
            let (dx, dy) = ((b.0 - a.0) as f64, (b.1 - a.1) as f64);
            let len = (dx * dx + dy * dy).sqrt().max(1.0);
            let off = rng.range_f(-40.0, 40.0);
            let c = (
                (a.0 as f64 + t * dx - dy / len * off).round() as i64,
                (a.1 as f64 + t * dy + dx / len * off).round() as i64,
            );
            [a, b, c]
        }
        2 => {
            let pad = rng.range_i(0, 4);
            [lattice(rng, ONE, ONE / 2, pad), lattice(rng, ONE, ONE / 2, pad), lattice(rng, ONE, ONE / 2, pad)]
        }
        3 => [lattice(rng, ONE, 0, 3), lattice(rng, ONE, 0, 3), lattice(rng, ONE, 0, 3)],
        4 => {
            // Coordinates on multiples of ½ px, close together: edges through many centres.
            let base = lattice(rng, ONE / 2, 0, 2);
            let mut near = || (base.0 + rng.range_i(-12, 12) * ONE / 2, base.1 + rng.range_i(-12, 12) * ONE / 2);
            [near(), near(), near()]
        }
        5 => {
            // A right angle with one horizontal and one vertical edge; corners on centres, on
            // pixel edges or anywhere.
            let snap = |rng: &mut Rng, c: i64| match rng.below(3) {
                0 => c.div_euclid(ONE) * ONE + ONE / 2,
                1 => c.div_euclid(ONE) * ONE,
                _ => c,
            };
            let x0 = area.any_x(rng, 3);
            let x1 = x0 + rng.range_i(-12, 12) * ONE + rng.range_i(-255, 255);
            let y0 = area.any_y(rng, 3);
            let y1 = y0 + rng.range_i(-12, 12) * ONE + rng.range_i(-255, 255);
            let (x0, x1, y0, y1) = (snap(rng, x0), snap(rng, x1), snap(rng, y0), snap(rng, y1));
            [(x0, y0), (x1, y0), (x0, y1)]
        }
        6 => {
            // Large, partly off-screen by up to a few hundred pixels (inside the guard band).
            let mut far = || {
                (
                    rng.range_i(-area.margin_x * ONE, (area.w + area.margin_x) * ONE),
                    rng.range_i(-area.margin_y * ONE, (area.h + area.margin_y) * ONE),
                )
            };
            [far(), far(), far()]
        }
        7 => [
            (area.any_x(rng, 4), area.any_y(rng, 4)),
            (area.any_x(rng, 4), area.any_y(rng, 4)),
            (area.any_x(rng, 4), area.any_y(rng, 4)),
        ],
        8 => {
            // Zero area: collinear or coincident vertices.
            let a = (area.any_x(rng, 2), area.any_y(rng, 2));
            let d = (rng.range_i(-2000, 2000), rng.range_i(-2000, 2000));
            match rng.below(3) {
                0 => [a, (a.0 + d.0, a.1 + d.1), (a.0 + 2 * d.0, a.1 + 2 * d.1)],
                1 => [a, a, (a.0 + d.0, a.1 + d.1)],
                _ => [a, (a.0 + d.0, a.1 + d.1), (a.0 - 3 * d.0, a.1 - 3 * d.1)],
            }
        }
        _ => {
            // Mixed: one vertex on a centre, one on a corner, one anywhere.
            [lattice(rng, ONE, ONE / 2, 1), lattice(rng, ONE, 0, 1), (area.any_x(rng, 1), area.any_y(rng, 1))]
        }
    };
    let mut t = v.map(|(x, y)| (x as i32, y as i32));
    if rng.coin() {
        t.swap(1, 2);
    }
    t.rotate_left(rng.below(3) as usize);
    t
}

fn edge_report(t: [(i32, i32); 3], x: u32, y: u32) -> String {
    let v = t.map(|(a, b)| (a as i64, b as i64));
    let p = (x as i64 * ONE + ONE / 2, y as i64 * ONE + ONE / 2);
    let e: Vec<i64> = (0..3).map(|k| cross(v[k], v[(k + 1) % 3], p)).collect();
    format!(
        "centre {p:?}, edge functions (as given, v0→v1, v1→v2, v2→v0) {e:?}, twice area {}",
        cross(v[0], v[1], v[2])
    )
}

fn check_random_triangles(w: u32, h: u32, seed: u64, count: usize) -> (usize, usize) {
    let area = Area::new(w, h);
    let mut rng = Rng::new(seed);
    let (mut ties, mut covered) = (0, 0);
    for n in 0..count {
        let kind = (rng.below(CATEGORIES.len() as u64)) as usize;
        let t = random_triangle(&mut rng, &area, kind);
        let expected = reference_mask(t, w, h);
        let got = coverage_counts_fixed(&[t], w, h);
        for (i, (&e, &g)) in expected.iter().zip(&got).enumerate() {
            if g != e as u32 {
                let (x, y) = (i as u32 % w, i as u32 / w);
                panic!(
                    "{w}x{h} seed {seed:#x} triangle #{n} ({}): {}\npixel ({x}, {y}): rasterizer count {g}, reference {}\n{}",
                    CATEGORIES[kind],
                    fmt_fixed(&t),
                    e as u32,
                    edge_report(t, x, y)
                );
            }
        }
        ties += tie_pixels(t, w, h);
        covered += expected.iter().filter(|&&c| c).count();
    }
    (ties, covered)
}

#[test]
fn random_triangles_match_the_reference_rasterizer() {
    for &(w, h) in &[(64, 64), (128, 32)] {
        for &seed in &[0x0001_u64, 0xC0FFEE, 0x5EED_5EED_5EED] {
            let (ties, covered) = check_random_triangles(w, h, seed, 2000);
            eprintln!("{w}x{h} seed {seed:#x}: 2000 triangles, {covered} covered pixels, {ties} centres exactly on an edge (tie-broken)");
            // The cases must actually exercise the fill rule.
            assert!(ties > 1000, "only {ties} tie pixels: the generator no longer tests the top-left rule");
        }
    }
}

#[test]
fn random_triangles_across_tiles_match_the_reference_rasterizer() {
    // Several 64×64 tiles: triangles binned into more than one tile must not be counted twice
    // or cut at tile seams.
    let (ties, _) = check_random_triangles(256, 128, 0xB1_7E5, 600);
    assert!(ties > 100);
}

/// A random point strictly on one side of the line a→b (`side` = ±1).
fn point_on_side(rng: &mut Rng, area: &Area, a: Fixed, b: Fixed, side: i64) -> Fixed {
    loop {
        let p = match rng.below(3) {
            0 => ((rng.range_i(-2, area.w + 2)) * ONE + ONE / 2, (rng.range_i(-2, area.h + 2)) * ONE + ONE / 2),
            1 => (area.any_x(rng, 6), area.any_y(rng, 6)),
            _ => (a.0 + rng.range_i(-600, 600), a.1 + rng.range_i(-600, 600)),
        };
        if cross(a, b, p).signum() == side {
            return p;
        }
    }
}

#[test]
fn triangles_sharing_an_edge_cover_its_pixels_exactly_once() {
    for &(w, h) in &[(64, 64), (128, 32)] {
        let area = Area::new(w, h);
        for &seed in &[7u64, 0xDEAD_BEEF, 0x1234_5678_9ABC] {
            let mut rng = Rng::new(seed);
            let mut shared_ties = 0;
            for n in 0..1500 {
                // The shared edge: on pixel centres, on a ½-px lattice, or anywhere.
                let (a, b) = match rng.below(3) {
                    0 => {
                        let mut c = || {
                            (rng.range_i(-2, area.w + 2) * ONE + ONE / 2, rng.range_i(-2, area.h + 2) * ONE + ONE / 2)
                        };
                        (c(), c())
                    }
                    1 => {
                        let a = (area.any_x(&mut rng, 2) / 128 * 128, area.any_y(&mut rng, 2) / 128 * 128);
                        let b = (a.0 + rng.range_i(-40, 40) * 128, a.1 + rng.range_i(-40, 40) * 128);
                        (a, b)
                    }
                    _ => (
                        (area.any_x(&mut rng, 4), area.any_y(&mut rng, 4)),
                        (area.any_x(&mut rng, 4), area.any_y(&mut rng, 4)),
                    ),
                };
                if a == b {
                    continue;
                }
                let c = point_on_side(&mut rng, &area, a, b, 1);
                let d = point_on_side(&mut rng, &area, a, b, -1);
                let to_i32 = |v: [Fixed; 3]| v.map(|(x, y)| (x as i32, y as i32));
                let t1 = to_i32([a, b, c]);
                let t2 = to_i32([b, a, d]);
                let r1 = reference_mask(t1, w, h);
                let r2 = reference_mask(t2, w, h);
                let got = coverage_counts_fixed(&[t1, t2], w, h);
                for i in 0..got.len() {
                    let (x, y) = (i as u32 % w, i as u32 / w);
                    assert!(
                        !(r1[i] && r2[i]),
                        "reference itself covers ({x}, {y}) twice: {} / {}",
                        fmt_fixed(&t1),
                        fmt_fixed(&t2)
                    );
                    let expected = r1[i] as u32 + r2[i] as u32;
                    assert_eq!(
                        got[i],
                        expected,
                        "{w}x{h} seed {seed:#x} pair #{n}: pixel ({x}, {y}) covered {} times, reference union {}\n  t1 {}\n  t2 {}\n  t1: {}\n  t2: {}",
                        got[i],
                        expected,
                        fmt_fixed(&t1),
                        fmt_fixed(&t2),
                        edge_report(t1, x, y),
                        edge_report(t2, x, y)
                    );
                    let p = (x as i64 * ONE + ONE / 2, y as i64 * ONE + ONE / 2);
                    if expected == 1 && cross(a, b, p) == 0 {
                        shared_ties += 1;
                    }
                }
            }
            assert!(shared_ties > 200, "{w}x{h} seed {seed:#x}: only {shared_ties} centres on a shared edge");
        }
    }
}

#[test]
fn fans_around_a_shared_vertex_cover_each_pixel_once() {
    // A closed fan (star polygon) around a centre vertex: every pixel inside is covered exactly
    // once, including the centre vertex's own pixel when it sits on a pixel centre.
    let (w, h) = (64, 64);
    let area = Area::new(w, h);
    let mut rng = Rng::new(0xFA17);
    for n in 0..400 {
        let centre = match rng.below(3) {
            0 => (rng.range_i(4, 60) * ONE + ONE / 2, rng.range_i(4, 60) * ONE + ONE / 2),
            1 => (rng.range_i(4, 60) * ONE, rng.range_i(4, 60) * ONE),
            _ => (area.any_x(&mut rng, 0), area.any_y(&mut rng, 0)),
        };
        let spokes = rng.range_i(3, 11) as usize;
        // Angles in increasing order with every gap below 180°.
        let mut angles = Vec::new();
        let step = std::f64::consts::TAU / spokes as f64;
        let start = rng.unit() * step;
        for k in 0..spokes {
            angles.push(start + step * (k as f64 + rng.range_f(-0.3, 0.3)));
        }
        let ring: Vec<Fixed> = angles
            .iter()
            .map(|a| {
                let r = rng.range_f(1.0, 30.0) * ONE as f64;
                let mut p =
                    ((centre.0 as f64 + r * a.cos()).round() as i64, (centre.1 as f64 + r * a.sin()).round() as i64);
                if rng.below(4) == 0 {
                    // Snap some ring vertices to a pixel centre.
                    p = (p.0.div_euclid(ONE) * ONE + ONE / 2, p.1.div_euclid(ONE) * ONE + ONE / 2);
                }
                p
            })
            .collect();
        let tris: Vec<[(i32, i32); 3]> = (0..spokes)
            .map(|k| [centre, ring[k], ring[(k + 1) % spokes]].map(|(x, y)| (x as i32, y as i32)))
            .filter(|t| {
                let v = t.map(|(x, y)| (x as i64, y as i64));
                cross(v[0], v[1], v[2]) != 0
            })
            .collect();
        let got = coverage_counts_fixed(&tris, w, h);
        let refs: Vec<Vec<bool>> = tris.iter().map(|t| reference_mask(*t, w, h)).collect();
        for i in 0..got.len() {
            let (x, y) = (i as u32 % w, i as u32 / w);
            let expected: u32 = refs.iter().map(|r| r[i] as u32).sum();
            assert!(
                got[i] <= 1 && got[i] == expected,
                "fan #{n}: pixel ({x}, {y}) covered {} times, reference {expected}; fan {:?}",
                got[i],
                tris
            );
        }
        if centre.0 % ONE == ONE / 2 && centre.1 % ONE == ONE / 2 {
            let (x, y) = (centre.0 / ONE, centre.1 / ONE);
            let i = (y * w as i64 + x) as usize;
            // The fan's angular gaps are all below 180°, so the centre is interior to the fan.
            assert_eq!(
                got[i], 1,
                "fan #{n}: the pixel of the shared vertex ({x}, {y}) must be covered exactly once; fan {:?}",
                tris
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 1d. Exact cases, worked out by hand.

/// Fixed point from pixel coordinates given as exact binary fractions.
fn fx(x: f64, y: f64) -> (i32, i32) {
    ((x * ONE as f64) as i32, (y * ONE as f64) as i32)
}

/// Asserts that exactly the pixels whose centre (cx, cy) satisfies `inside` are covered once.
fn assert_covers_exactly(what: &str, tris: &[[(i32, i32); 3]], inside: impl Fn(f64, f64) -> bool) {
    let (w, h) = (16, 16);
    let got = coverage_counts_fixed(tris, w, h);
    let mut n = 0;
    for y in 0..h {
        for x in 0..w {
            let (cx, cy) = (x as f64 + 0.5, y as f64 + 0.5);
            let expected = inside(cx, cy) as u32;
            n += expected;
            assert_eq!(got[(y * w + x) as usize], expected, "{what}: pixel ({x}, {y}) with centre ({cx}, {cy})");
        }
    }
    assert!(n > 0, "{what}: the expectation covers nothing");
}

#[test]
fn rectangle_with_edges_through_pixel_centres_takes_its_top_and_left_rows_only() {
    // x ∈ [1.5, 5.5], y ∈ [2.5, 6.5] (y down): all four edges pass through pixel centres.
    // Top edge (y = 2.5) and left edge (x = 1.5) include their centres; bottom (y = 6.5) and
    // right (x = 5.5) exclude them: pixels x ∈ 1..=4, y ∈ 2..=5, 16 in all.
    let (l, r, t, b) = (1.5, 5.5, 2.5, 6.5);
    let inside = |cx: f64, cy: f64| cx >= l && cx < r && cy >= t && cy < b;
    let (tl, tr, br, bl) = (fx(l, t), fx(r, t), fx(r, b), fx(l, b));
    let splits: [(&str, [FixedTri; 2]); 4] = [
        ("main diagonal", [[tl, tr, br], [tl, br, bl]]),
        ("main diagonal, other winding", [[tl, br, tr], [tl, bl, br]]),
        ("anti-diagonal", [[tl, tr, bl], [tr, br, bl]]),
        ("anti-diagonal, other winding", [[bl, tr, tl], [bl, br, tr]]),
    ];
    for (name, tris) in splits {
        assert_covers_exactly(name, &tris, inside);
    }
    let got = coverage_counts_fixed(&[[tl, tr, br], [tl, br, bl]], 16, 16);
    assert_eq!(got.iter().sum::<u32>(), 16);
}

#[test]
fn horizontal_top_edge_includes_and_bottom_edge_excludes_pixel_centres() {
    // Flat top at y = 2.5 (through centres), apex below at (4.5, 5.5): 45° sides.
    // Left side c→a runs upward (a left edge, included): cy − cx ≤ 1; right side b→c runs
    // downward (excluded): cx + cy < 10; top edge included: cy ≥ 2.5.
    let down = [fx(1.5, 2.5), fx(7.5, 2.5), fx(4.5, 5.5)];
    assert_covers_exactly("flat top", &[down], |cx, cy| cy >= 2.5 && cy - cx <= 1.0 && cx + cy < 10.0);
    // Row 2 (centres on the top edge) is covered from x = 1 to 6, the right corner excluded.
    let got = coverage_counts_fixed(&[down], 16, 16);
    let row2: Vec<u32> = (0..16).map(|x| got[2 * 16 + x]).collect();
    assert_eq!(row2, [0, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0]);

    // Flat bottom at y = 4.5 (through centres), apex above at (4.5, 1.5): the bottom row of
    // centres is excluded; left side (running up) included, right side (running down) not.
    let up = [fx(4.5, 1.5), fx(7.5, 4.5), fx(1.5, 4.5)];
    assert_covers_exactly("flat bottom", &[up], |cx, cy| cy < 4.5 && cx - cy < 3.0 && cx + cy >= 6.0);
    let got = coverage_counts_fixed(&[up], 16, 16);
    assert!((0..16).all(|x| got[4 * 16 + x] == 0), "no centre on the bottom edge y = 4.5 is covered");
    // The apex itself is a pixel centre: on the left edge (included) and the right edge
    // (excluded) at once, so it is not covered.
    assert_eq!(got[16 + 4], 0, "apex (4.5, 1.5)");
}

#[test]
fn vertical_left_edge_includes_and_right_edge_excludes_pixel_centres() {
    // Left edge x = 2.5 from y = 1.5 to y = 9.5 (through centres), apex to the right at
    // (6.5, 5.5). In positive order a = (2.5, 1.5), b = (6.5, 5.5), c = (2.5, 9.5):
    // a→b runs down (dy > 0, excluded): cy − cx > −1; b→c runs down (excluded): cx + cy < 12;
    // c→a runs up (dy < 0: a left edge, included): cx ≥ 2.5.
    let right_pointing = [fx(2.5, 1.5), fx(6.5, 5.5), fx(2.5, 9.5)];
    assert_covers_exactly("left vertical edge", &[right_pointing], |cx, cy| {
        cx >= 2.5 && cy - cx > -1.0 && cx + cy < 12.0
    });
    let got = coverage_counts_fixed(&[right_pointing], 16, 16);
    let col2: Vec<u32> = (0..16).map(|y| got[y * 16 + 2]).collect();
    // Column 2's centres lie on the left edge: covered in rows 2..=8 (row 1 is the top vertex,
    // also on the excluded upper side; row 9 is the bottom vertex, on the excluded lower side).
    assert_eq!(col2, [0, 0, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0]);

    // The mirror image: right edge x = 6.5, apex to the left at (2.5, 5.5). In positive order
    // a = (6.5, 1.5), b = (6.5, 9.5), c = (2.5, 5.5): a→b runs down (the right edge, excluded):
    // cx < 6.5; b→c runs up (included): cy − cx ≤ 3; c→a runs up (included): cx + cy ≥ 8.
    let left_pointing = [fx(6.5, 1.5), fx(6.5, 9.5), fx(2.5, 5.5)];
    assert_covers_exactly("right vertical edge", &[left_pointing], |cx, cy| {
        cx < 6.5 && cy - cx <= 3.0 && cx + cy >= 8.0
    });
    let got = coverage_counts_fixed(&[left_pointing], 16, 16);
    assert!((0..16).all(|y| got[y * 16 + 6] == 0), "no centre on the right edge x = 6.5 is covered");
    // Its apex (2.5, 5.5) is a centre on two included edges: covered.
    assert_eq!(got[5 * 16 + 2], 1, "apex (2.5, 5.5)");
}

#[test]
fn sub_pixel_triangles_cover_a_pixel_only_when_they_contain_its_centre() {
    // Pixel (3, 3) cut along its diagonal x + y = 7, which passes through its centre. In the
    // upper-left half the diagonal runs down-left (a right edge): the centre is not covered. In
    // the lower-right half it runs up-right (a left edge): covered. Together: exactly once.
    let upper_left = [fx(3.0, 3.0), fx(4.0, 3.0), fx(3.0, 4.0)];
    let lower_right = [fx(4.0, 3.0), fx(4.0, 4.0), fx(3.0, 4.0)];
    assert!(coverage_counts_fixed(&[upper_left], 16, 16).iter().all(|&c| c == 0), "upper-left half");
    assert_covers_exactly("lower-right half", &[lower_right], |cx, cy| (cx, cy) == (3.5, 3.5));
    assert_covers_exactly("both halves", &[upper_left, lower_right], |cx, cy| (cx, cy) == (3.5, 3.5));
    // Smaller than that, the centre is outside (x + y = 7 > 6.75): nothing.
    let got = coverage_counts_fixed(&[[fx(3.0, 3.0), fx(3.75, 3.0), fx(3.0, 3.75)]], 16, 16);
    assert!(got.iter().all(|&c| c == 0));
    // A tiny triangle around (5.5, 5.5) covers that pixel only.
    assert_covers_exactly("around a centre", &[[fx(5.25, 5.25), fx(5.75, 5.5), fx(5.25, 5.75)]], |cx, cy| {
        (cx, cy) == (5.5, 5.5)
    });
    // Zero area covers nothing, even through pixel centres.
    let got = coverage_counts_fixed(&[[fx(0.5, 0.5), fx(8.5, 8.5), fx(4.5, 4.5)]], 16, 16);
    assert!(got.iter().all(|&c| c == 0));
}

#[test]
fn vertices_snap_to_the_nearest_256th_of_a_pixel() {
    // A square with its top-left corner δ below and right of the centre (2.5, 2.5), in clip
    // space (not already on the fixed-point grid). With 8 fractional bits the corner snaps to
    // the nearest 1/256 px: for δ < ½/256 onto the centre, so row 2 and column 2 (centres on
    // the top and left edges) are covered; for δ > ½/256 one step past it, and they are not.
    // Exact arithmetic, coarser snapping or truncation would each get one of the cases wrong.
    let (w, h) = (16u32, 16u32);
    let clip = |x: f64, y: f64| Vec4::new((x / 8.0 - 1.0) as f32, (1.0 - y / 8.0) as f32, 0.0, 1.0);
    for (delta, covered) in
        [(0.4 / 256.0, true), (0.6 / 256.0, false), (-0.4 / 256.0, true), (-0.6 / 256.0, true), (1.4 / 256.0, false)]
    {
        let (l, t) = (2.5 + delta, 2.5 + delta);
        let (r, b) = (6.5, 6.5);
        let tris = [[clip(l, t), clip(r, t), clip(r, b)], [clip(l, t), clip(r, b), clip(l, b)]];
        let got = coverage_counts(&tris, w, h);
        for i in 2..6 {
            assert_eq!(
                got[(2 * w + i) as usize],
                covered as u32,
                "δ = {} /256 px: top row pixel ({i}, 2)",
                delta * 256.0
            );
            assert_eq!(
                got[(i * w + 2) as usize],
                covered as u32,
                "δ = {} /256 px: left column pixel (2, {i})",
                delta * 256.0
            );
        }
        // Row 1 and column 1 are never covered; pixel (3, 3) always.
        assert_eq!(got[(w + 3) as usize] + got[(3 * w + 1) as usize], 0);
        assert_eq!(got[(3 * w + 3) as usize], 1);
    }
}

#[test]
fn coverage_does_not_depend_on_the_homogeneous_scale() {
    // The same triangles with (x, y, z, w) scaled by a power of two project to the same points
    // and must cover the same pixels.
    let (w, h) = (64u32, 64u32);
    let area = Area::new(w, h);
    let mut rng = Rng::new(42);
    for _ in 0..300 {
        let kind = rng.below(8) as usize;
        let t = random_triangle(&mut rng, &area, kind);
        let clip = t.map(|(x, y)| {
            Vec4::new(x as f32 / (w as f32 * 128.0) - 1.0, 1.0 - y as f32 / (h as f32 * 128.0), 0.25, 1.0)
        });
        let base = coverage_counts(&[clip], w, h);
        assert_eq!(base, coverage_counts_fixed(&[t], w, h));
        for s in [0.5f32, 2.0, 8.0, 1.0 / 64.0] {
            assert_eq!(coverage_counts(&[clip.map(|v| v * s)], w, h), base, "scale {s}: {}", fmt_fixed(&t));
        }
    }
}
