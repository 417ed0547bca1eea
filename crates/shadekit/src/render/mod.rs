//! The renderer: prepares a scene and runs the pipeline stages for a frame.
//!
//! [`Renderer::new`] does the per-scene work once (draw list, view-space lights, materials in
//! the model's colour space); [`Renderer::render`] runs a frame: the geometry pass (vertex,
//! clip, setup), binning, then bands of tiles in parallel — visibility, shading of each
//! visible pixel (in batches of SIMD lanes), resolve — each band writing its own rows of the
//! frame, so the result does not depend on which thread rendered what.
//! [`Renderer::render_into`] renders into an earlier frame's buffers.

mod auto_camera;
mod geometry_pass;
mod pixel;
mod prepare;
mod resolve;
mod timing;

pub use auto_camera::auto_camera;
pub use timing::StageTimes;

use crate::image::{Aov, FloatLayer, Frame, Pixels, RenderReport, MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE};
use crate::raster::bin::Bins;
use crate::raster::tile::{TileVisibility, NO_TRIANGLE};
use crate::raster::TILE_SIZE;
use crate::scene::Scene;
use prepare::Prepared;
use resolve::{AovValue, LANE_BYTES};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use timing::Stopwatch;

/// How to render.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderOptions {
    /// Overrides the scene's `size`.
    pub size: Option<[u32; 2]>,
    /// Worker threads; `None` uses rayon's default (all cores).
    pub threads: Option<usize>,
    /// AOVs to produce besides the final image.
    pub aovs: Vec<Aov>,
    /// Also produce linear float layers (for the EXR).
    pub float_layers: bool,
    /// Time each stage of every frame ([`Renderer::stage_times`]; it reads a clock, which not
    /// every target has).
    pub time_stages: bool,
}

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(
        "image size {width}x{height} is out of range (1 to {MAX_IMAGE_SIDE} a side, at most {MAX_IMAGE_PIXELS} pixels)"
    )]
    ImageSize { width: u32, height: u32 },
    #[error("{0}")]
    Unsupported(String),
    #[error("cannot start {threads} render threads: {message}")]
    Threads { threads: usize, message: String },
}

pub struct Renderer<'s> {
    prepared: Prepared<'s>,
    options: RenderOptions,
    pool: Option<rayon::ThreadPool>,
    /// The last frame's vertex outputs, raster-triangle chunks and tile lists, for the next
    /// frame to reuse.
    recycled: Mutex<geometry_pass::Recycled>,
    /// Whether every draw's pixels go through the lit batches (lit per pixel, or Gouraud).
    all_batched: bool,
    /// The last frame's stage times (zero unless `options.time_stages`).
    stage_times: Mutex<StageTimes>,
}

/// Renders `scene` once.
pub fn render(scene: &Scene, options: &RenderOptions) -> Result<Frame, RenderError> {
    Ok(Renderer::new(scene, options.clone())?.render())
}

/// One row of tiles' share of the frame's buffers (rows `y0 .. y0 + TILE_SIZE`).
struct Band<'f> {
    y0: u32,
    color: &'f mut [u8],
    /// Per requested AOV, in the order of `RenderOptions::aovs`.
    aovs: Vec<BandPixels<'f>>,
    /// The float layers (with the depth layer last), when asked for.
    floats: Vec<&'f mut [f32]>,
}

enum BandPixels<'f> {
    Rgb8(&'f mut [u8]),
    Gray16(&'f mut [u16]),
}

/// What a thread's tiles reuse: the visibility buffer, the lit-pixel batch, the set-ups of the
/// tile's triangles that are not batched, the runs waiting for the batch.
#[derive(Default)]
struct TileScratch<'a> {
    /// The tile's visibility buffer.
    vis: TileVisibility,
    batch: Box<pixel::LitBatch>,
    /// The shading set-ups of the visible triangles that are not batched (unlit, textbook
    /// flat), whose pixels are finished as they are found. A batched triangle's set-up is
    /// made when its runs are gathered, one at a time.
    shaders: Vec<pixel::TriangleShader<'a>>,
    /// Per position in the tile's list: [`UNSEEN`], [`BATCHED`], or its set-up in `shaders`.
    shader_of: Vec<u32>,
    /// The batch's encoded colours.
    bytes: Box<resolve::LaneBytes>,
    /// The tile's runs to batch, in row order; the same grouped by triangle (`group_end`: the
    /// grouping's scratch).
    queued: Vec<QueuedRun>,
    by_triangle: Vec<QueuedRun>,
    group_end: Vec<u32>,
}

/// A row run of a visible triangle's pixels waiting for the lit batch: 8 bytes (a tile of tiny
/// triangles queues thousands).
#[derive(Clone, Copy, Default)]
struct QueuedRun {
    /// The triangle's position in the tile's list.
    position: u32,
    /// The first pixel, relative to the tile's corner, and the run's length.
    x: u8,
    y: u8,
    count: u8,
}
const _: () = assert!(TILE_SIZE <= 255 && std::mem::size_of::<QueuedRun>() == 8);

/// [`TileScratch::shader_of`]: a triangle whose pixels have not been met yet, or one whose
/// pixels are batched.
const UNSEEN: u32 = u32::MAX;
const BATCHED: u32 = u32::MAX - 1;

/// `runs` grouped by position into `grouped`: position 0's first, and each position's in the
/// order they come in `runs` (a counting sort; `offsets` is its scratch, one entry per position
/// of the tile's list, `positions` of them).
fn group_by_position(runs: &[QueuedRun], positions: usize, offsets: &mut Vec<u32>, grouped: &mut Vec<QueuedRun>) {
    offsets.clear();
    offsets.resize(positions, 0);
    for r in runs {
        offsets[r.position as usize] += 1;
    }
    // Each position's end, then (stepping back over its runs, last first) its start.
    let mut end = 0;
    for e in offsets.iter_mut() {
        end += *e;
        *e = end;
    }
    grouped.clear();
    grouped.resize(runs.len(), QueuedRun::default());
    for r in runs.iter().rev() {
        let e = &mut offsets[r.position as usize];
        *e -= 1;
        grouped[*e as usize] = *r;
    }
}

/// Locks `m`; a poisoned lock (a panic elsewhere, which is re-raised there) is taken as is.
fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// Where runs of equal values start in `row`, as bits: bit `i` is set when `i` = 0 or
/// `row[i] ≠ row[i − 1]`. `row` is at most 64 values, a whole number of 16: compared sixteen
/// at a time with the same values one place back (SIMD compares), so a row costs a few
/// vector operations however many runs it has, and each run then costs a bit scan.
#[inline]
fn run_starts(row: &[u32]) -> u64 {
    const CHUNK: usize = 16;
    assert!(row.len() <= 64 && row.len().is_multiple_of(CHUNK), "whole chunks of a tile row");
    let mut starts = 1;
    for (k, chunk) in row.chunks_exact(CHUNK).enumerate() {
        let chunk: &[u32; CHUNK] = chunk.try_into().expect("a whole chunk");
        // The values one place back; before the first, the first itself (bit 0 is set anyway).
        let mut before = [row[0]; CHUNK];
        let back = (k * CHUNK).max(1) - 1;
        let from = if k == 0 { 1 } else { 0 };
        before[from..].copy_from_slice(&row[back..back + CHUNK - from]);
        let mut differs = 0u64;
        for j in 0..CHUNK {
            differs |= ((chunk[j] != before[j]) as u64) << j;
        }
        starts |= differs << (k * CHUNK);
    }
    starts
}

crate::shading::lanes::simd_dispatch! {
    /// Copies each run's bytes from `src`, a lit batch's colours packed lane after lane (the
    /// runs' lanes in order, from lane 0), to its pixels in `color`, the band's rows of `stride`
    /// pixels from row `y0`. With AVX-512 a run is one masked store of 64 bytes (up to 21
    /// pixels; three for up to 64), whose size does not depend on the run's length, where
    /// [`copy_short`]'s size classes were a branch that mispredicts on a mesh of runs of mixed
    /// lengths (bunny-gouraud 1080p 4 % faster; bench/NOTES.md); elsewhere, and where the band
    /// has fewer than 192 bytes past a run's start, [`copy_short`].
    fn copy_runs(runs: &[(u32, u32, u32)], src: &[u8; LANE_BYTES], color: &mut [u8], y0: u32, stride: usize) {
        let mut lane = 0;
        for &(x0, y, count) in runs {
            let (from, n) = (3 * lane, 3 * count as usize);
            lane += count as usize;
            let at = ((y - y0) as usize * stride + x0 as usize) * 3;
            multiversion::target::match_target! {
                "x86_64+avx512bw" => {
                    if let Some(dst) = color.get_mut(at..at + MAX_RUN_BYTES) {
                        let src = src[from..from + MAX_RUN_BYTES].try_into().expect("the lanes' padding");
                        copy_masked(dst.try_into().expect("MAX_RUN_BYTES"), src, n);
                        continue;
                    }
                }
                _ => {}
            }
            copy_short(&mut color[at..at + n], &src[from..from + n]);
        }
    }
}

/// The most bytes a run has: a tile row's pixels (a batch splits longer runs, and a run never
/// leaves its tile).
const MAX_RUN_BYTES: usize = 3 * TILE_SIZE as usize;

/// 0, 1, …, [`MAX_RUN_BYTES`] − 1, as bytes: each byte's index, compared with a run's length.
const BYTE_INDEX: [u8; MAX_RUN_BYTES] = {
    let mut index = [0; MAX_RUN_BYTES];
    let mut i = 0;
    while i < MAX_RUN_BYTES {
        index[i] = i as u8;
        i += 1;
    }
    index
};
const _: () = assert!(MAX_RUN_BYTES <= 256, "byte indices fit a u8");

/// `dst[..n].copy_from_slice(&src[..n])` as conditional stores of whole arrays, which AVX-512BW
/// compiles to masked stores (`vmovdqu8` under a mask from one byte compare per 64 bytes): the
/// first 64 bytes always, the other 128 only for a run longer than 64 bytes. The index is a
/// byte, so that the mask is made of byte compares, not eight of 64-bit indices.
#[inline(always)]
fn copy_masked(dst: &mut [u8; MAX_RUN_BYTES], src: &[u8; MAX_RUN_BYTES], n: usize) {
    assert!(n <= MAX_RUN_BYTES, "a run within its tile row");
    // At most 192: a byte. (A run of 192 bytes makes n = 192, below 256.)
    let n_byte = n as u8;
    let mut copy = |bytes: std::ops::Range<usize>| {
        for j in bytes {
            if BYTE_INDEX[j] < n_byte {
                dst[j] = src[j];
            }
        }
    };
    copy(0..64);
    if n > 64 {
        copy(64..MAX_RUN_BYTES);
    }
}

/// `dst.copy_from_slice(src)` for the bytes of a run (up to 255 of them, a batch's longest
/// run being a tile row of 64 pixels), inline: two overlapping fixed-size copies per size class
/// instead of a call to `memcpy`, whose entry costs more than such a copy.
#[inline]
fn copy_short(dst: &mut [u8], src: &[u8]) {
    assert_eq!(dst.len(), src.len());
    let n = src.len();
    // The first and the last `K` bytes (K ≤ n ≤ 2K): together all of them.
    macro_rules! two {
        ($k:expr) => {{
            const K: usize = $k;
            let head: [u8; K] = src[..K].try_into().expect("K bytes");
            let tail: [u8; K] = src[n - K..].try_into().expect("K bytes");
            dst[..K].copy_from_slice(&head);
            dst[n - K..].copy_from_slice(&tail);
        }};
    }
    match n {
        0 => {}
        // A run of one pixel (3 bytes), most runs of a million-triangle mesh, too: as a
        // `copy_from_slice` of 1 to 3 bytes it was a `memcpy` call (1–1.5 % of such a frame).
        1 => two!(1),
        2..=3 => two!(2),
        4..=7 => two!(4),
        8..=15 => two!(8),
        16..=31 => two!(16),
        32..=63 => two!(32),
        64..=127 => two!(64),
        128..=255 => two!(128),
        _ => dst.copy_from_slice(src),
    }
}

/// A colour repeated over packed RGB pixels, written from a 192-byte pattern (64 pixels: three
/// 64-byte vectors, whose phase in the colour's three bytes is the same at every multiple of
/// 192), so the fill is whole vector stores from a source in L1. The image's first write of the
/// frame; row by row from a copy of one image row (`memmove` per row) it took 1–4 % longer on
/// the bunnies at 1080p (bench/NOTES.md).
struct BackgroundFill {
    pattern: [u8; BACKGROUND_PATTERN],
}

/// Bytes of [`BackgroundFill`]'s pattern: a multiple of both 3 (a pixel) and 64 (a vector).
const BACKGROUND_PATTERN: usize = 192;

impl BackgroundFill {
    fn new(rgb: [u8; 3]) -> Self {
        BackgroundFill { pattern: std::array::from_fn(|k| rgb[k % 3]) }
    }

    /// Writes the colour over `pixels`, packed RGB starting at a pixel's first byte.
    fn fill(&self, pixels: &mut [u8]) {
        fill_with_pattern(pixels, &self.pattern);
    }
}

crate::shading::lanes::simd_dispatch! {
    /// `pattern` repeated over `out` (the last copy cut short), compiled per instruction set so
    /// the copies are the widest vectors the CPU has.
    fn fill_with_pattern(out: &mut [u8], pattern: &[u8; BACKGROUND_PATTERN]) {
        let mut whole = out.chunks_exact_mut(BACKGROUND_PATTERN);
        for chunk in &mut whole {
            chunk.copy_from_slice(pattern);
        }
        let rest = whole.into_remainder();
        let n = rest.len();
        rest.copy_from_slice(&pattern[..n]);
    }
}

/// The EXR's float layers besides depth: the final colour, the four terms, the normal.
const FLOAT_LAYERS: [(&str, &[&str]); 6] = [
    ("rgb", &["R", "G", "B"]),
    ("ambient", &["R", "G", "B"]),
    ("diffuse", &["R", "G", "B"]),
    ("specular", &["R", "G", "B"]),
    ("emissive", &["R", "G", "B"]),
    ("normal", &["X", "Y", "Z"]),
];

impl<'s> Renderer<'s> {
    pub fn new(scene: &'s Scene, mut options: RenderOptions) -> Result<Self, RenderError> {
        options.aovs.sort();
        options.aovs.dedup();
        let size = options.size.unwrap_or(scene.size);
        let prepared = prepare::prepare(scene, size)?;
        let pool = match options.threads {
            Some(n) => Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map_err(|e| RenderError::Threads { threads: n, message: e.to_string() })?,
            ),
            None => None,
        };
        let all_batched = prepared.draws.iter().all(|d| prepared.mode_batched(d.mode));
        Ok(Renderer {
            prepared,
            options,
            pool,
            recycled: Default::default(),
            all_batched,
            stage_times: Default::default(),
        })
    }

    pub fn width(&self) -> u32 {
        self.prepared.width
    }

    pub fn height(&self) -> u32 {
        self.prepared.height
    }

    /// Renders one frame.
    pub fn render(&self) -> Frame {
        let mut frame = Frame::default();
        self.render_into(&mut frame);
        frame
    }

    /// Renders one frame into `frame`, reusing its buffers when they have the right sizes (a
    /// program rendering many frames saves an allocation and the zeroing of fresh memory per
    /// frame). The result is the same as [`Self::render`]'s, whatever `frame` held before.
    pub fn render_into(&self, frame: &mut Frame) {
        match &self.pool {
            Some(pool) => pool.install(|| self.render_frame(frame)),
            None => self.render_frame(frame),
        }
    }

    /// How long each stage of the last frame rendered took; all zero unless
    /// [`RenderOptions::time_stages`] asked for it (or before the first frame).
    pub fn stage_times(&self) -> StageTimes {
        *lock(&self.stage_times)
    }

    /// Sizes `frame`'s buffers for this renderer. Every pixel of the colour image and of the
    /// float layer "rgb" is written by each frame; the other buffers (AOVs and float layers
    /// are written only where a surface is) are cleared.
    fn reset_frame(&self, frame: &mut Frame) {
        let p = &self.prepared;
        let n = p.width as usize * p.height as usize;
        (frame.width, frame.height) = (p.width, p.height);
        frame.report = RenderReport::default();
        frame.color.resize(n * 3, 0);
        let aovs_match = frame.aovs.len() == self.options.aovs.len()
            && frame.aovs.iter().zip(&self.options.aovs).all(|((a, _), b)| a == b);
        if !aovs_match {
            frame.aovs = self.options.aovs.iter().map(|a| (*a, Pixels::Rgb8(Vec::new()))).collect();
        }
        for (aov, pixels) in frame.aovs.iter_mut() {
            match (pixels, *aov == Aov::Depth) {
                (Pixels::Gray16(d), true) => {
                    d.clear();
                    d.resize(n, 0);
                }
                (Pixels::Rgb8(d), false) => {
                    d.clear();
                    d.resize(n * 3, 0);
                }
                (pixels, true) => *pixels = Pixels::Gray16(vec![0; n]),
                (pixels, false) => *pixels = Pixels::Rgb8(vec![0; n * 3]),
            }
        }
        if !self.options.float_layers {
            frame.float_layers.clear();
        } else {
            let names = FLOAT_LAYERS.iter().map(|(name, _)| *name).chain(["depth"]);
            if !frame.float_layers.iter().map(|l| l.name).eq(names) {
                frame.float_layers = FLOAT_LAYERS
                    .iter()
                    .map(|(name, channels)| FloatLayer { name, channels, data: Vec::new() })
                    .chain([FloatLayer { name: "depth", channels: &["Z"], data: Vec::new() }])
                    .collect();
            }
            for layer in frame.float_layers.iter_mut() {
                layer.data.clear();
                layer.data.resize(n * layer.channels.len(), 0.0);
            }
        }
    }

    fn render_frame(&self, frame: &mut Frame) {
        let p = &self.prepared;
        let mut watch = Stopwatch::start(self.options.time_stages);
        let mut times = StageTimes::default();
        let w = p.width as usize;
        let mut recycled = std::mem::take(&mut *lock(&self.recycled));
        let tile_lists = std::mem::take(&mut recycled.tile_lists);
        let pass = p.geometry_pass(recycled, !self.colour_only(), &mut watch, &mut times);
        let bins = Bins::from_chunks_into(&pass.triangles, p.width, p.height, tile_lists);
        times.binning = watch.lap();
        self.reset_frame(frame);
        // A band is one row of tiles: a contiguous run of image rows in every buffer, so the
        // bands render in parallel straight into the frame.
        let rows = TILE_SIZE as usize;
        let mut bands: Vec<Band> = frame
            .color
            .chunks_mut(rows * w * 3)
            .enumerate()
            .map(|(i, color)| Band { y0: (i * rows) as u32, color, aovs: Vec::new(), floats: Vec::new() })
            .collect();
        for (_, pixels) in frame.aovs.iter_mut() {
            match pixels {
                Pixels::Rgb8(d) => {
                    d.chunks_mut(rows * w * 3).zip(&mut bands).for_each(|(c, b)| b.aovs.push(BandPixels::Rgb8(c)))
                }
                Pixels::Gray16(d) => {
                    d.chunks_mut(rows * w).zip(&mut bands).for_each(|(c, b)| b.aovs.push(BandPixels::Gray16(c)))
                }
            }
        }
        for layer in frame.float_layers.iter_mut() {
            let n = layer.channels.len();
            layer.data.chunks_mut(rows * w * n).zip(&mut bands).for_each(|(c, b)| b.floats.push(c));
        }
        let tiles_x = bins.tiles_x as usize;
        // Every band starts as the background, all its rows in one fill (the band's rows are
        // then in cache for the tiles); the tiles overwrite what they cover.
        let background = BackgroundFill::new(p.background_bytes());
        // The bands with the most binned triangles first, handed out one at a time to whichever
        // thread is free (longest-processing-time order), so that the threads finish together
        // (a contiguous split of the bands puts a small mesh's busy middle rows on one thread).
        // Which thread renders a band does not change its pixels.
        let cost = |ty: usize| bins.lists[ty * tiles_x..(ty + 1) * tiles_x].iter().map(Vec::len).sum::<usize>();
        let mut order: Vec<usize> = (0..bands.len()).collect();
        order.sort_by_key(|&ty| std::cmp::Reverse(cost(ty)));
        let bands: Vec<Mutex<Option<Band>>> = bands.into_iter().map(|b| Mutex::new(Some(b))).collect();
        let non_finite: Vec<Mutex<Vec<(u32, u32)>>> = bands.iter().map(|_| Mutex::new(Vec::new())).collect();
        let next = AtomicUsize::new(0);
        // Not a stage: sizing the buffers and handing out the bands.
        watch.lap();
        rayon::broadcast(|_| {
            let mut scratch = TileScratch::default();
            while let Some(&ty) = order.get(next.fetch_add(1, Ordering::Relaxed)) {
                let mut band = lock(&bands[ty]).take().expect("each band is handed out once");
                background.fill(band.color);
                let mut found = Vec::new();
                for tx in 0..tiles_x {
                    let i = ty * tiles_x + tx;
                    self.render_tile(
                        &pass,
                        &bins.lists[i],
                        bins.tile_rect(i, p.width, p.height),
                        &mut band,
                        &mut scratch,
                        &mut found,
                    );
                }
                *lock(&non_finite[ty]) = found;
            }
        });
        times.tiles = watch.lap();
        let non_finite: Vec<Vec<(u32, u32)>> =
            non_finite.into_iter().map(|m| m.into_inner().unwrap_or_else(|e| e.into_inner())).collect();
        *lock(&self.recycled) = pass.recycle(bins.lists);
        for pixel in non_finite.into_iter().flatten() {
            frame.report.non_finite_pixels += 1;
            if frame.report.non_finite_examples.len() < 16 {
                frame.report.non_finite_examples.push(pixel);
            }
        }
        times.total = watch.total();
        *lock(&self.stage_times) = times;
    }

    /// Rasterizes, shades and resolves one tile into its band of the frame.
    fn render_tile<'a>(
        &'a self,
        pass: &'a geometry_pass::GeometryPass,
        list: &[u32],
        rect: [u32; 4],
        band: &mut Band,
        scratch: &mut TileScratch<'a>,
        non_finite: &mut Vec<(u32, u32)>,
    ) {
        let TileScratch { vis, batch, shader_of, bytes, shaders, queued, by_triangle, group_end } = scratch;
        // Whether anything reads a sample's position and normal besides lighting.
        let geometry = !self.colour_only();
        let p = &self.prepared;
        let stride = p.width as usize;
        let background_linear = p.background_linear();
        let width = (rect[2] - rect[0] + 1) as usize;
        // The background over `count` pixels from band index `at` in the float layer "rgb" (the
        // colour image has it already: see `render_frame`).
        let fill_background = |band: &mut Band, at: usize, count: usize| {
            if let Some(rgb) = band.floats.first_mut() {
                for c in rgb[at * 3..(at + count) * 3].chunks_exact_mut(3) {
                    c.copy_from_slice(&background_linear.to_array());
                }
            }
        };
        if list.is_empty() {
            // Nothing to rasterize: the background, row by row.
            if !band.floats.is_empty() {
                for py in rect[1]..=rect[3] {
                    fill_background(band, (py - band.y0) as usize * stride + rect[0] as usize, width);
                }
            }
            return;
        }
        vis.rasterize_into(&pass.triangles, list, rect);
        // Where every draw is batched, each run is queued as it is found, without the lookup of
        // its triangle's draw.
        let all_batched = self.all_batched;
        shaders.clear();
        shader_of.clear();
        if !all_batched {
            shader_of.resize(list.len(), UNSEEN);
        }
        queued.clear();
        let reported = non_finite.len();
        // Runs of pixels of one triangle (or of none) along each row. The background and the
        // pixels finished one by one are done here; the runs to batch are queued, to be
        // interpolated a triangle at a time.
        // The tile's columns as bits (the rows are padded to whole chunks past them).
        let columns = u64::MAX >> (64 - width);
        for (py, row) in (rect[1]..).zip(vis.padded_rows()) {
            let mut starts = run_starts(row) & columns;
            while starts != 0 {
                let x = starts.trailing_zeros() as usize;
                starts &= starts - 1;
                let run = if starts == 0 { width } else { starts.trailing_zeros() as usize } - x;
                let id = row[x];
                let x0 = rect[0] + x as u32;
                if id == NO_TRIANGLE {
                    fill_background(band, (py - band.y0) as usize * stride + x0 as usize, run);
                    continue;
                }
                let shader = if all_batched {
                    BATCHED
                } else {
                    let shader = &mut shader_of[id as usize];
                    if *shader == UNSEEN {
                        *shader = if p.is_batched(pass, list[id as usize]) {
                            BATCHED
                        } else {
                            shaders.push(p.triangle_shader(pass, list[id as usize]));
                            shaders.len() as u32 - 1
                        };
                    }
                    *shader
                };
                if shader == BATCHED {
                    let (x, y) = ((x0 - rect[0]) as u8, (py - rect[1]) as u8);
                    queued.push(QueuedRun { position: id, x, y, count: run as u8 });
                } else {
                    let shader = &shaders[shader as usize];
                    for px in x0..x0 + run as u32 {
                        let sample = p.unlit_sample(shader, px, py);
                        self.write_sample(px, py, &sample, band, non_finite);
                    }
                }
            }
        }
        // Then a triangle at a time, in the tile list's order: the order of the triangles and of
        // their vertices in memory, which the set-ups then read mostly in sequence (in the order
        // their first pixels come, a big mesh's set-ups waited on memory: 8 % of its frame).
        group_by_position(queued, list.len(), group_end, by_triangle);
        for group in by_triangle.chunk_by(|a, b| a.position == b.position) {
            let triangle = &p.batched_triangle(pass, list[group[0].position as usize]);
            let kind = triangle.kind();
            if !batch.start(kind) {
                self.write_lit_batch(batch, bytes, band, non_finite);
                batch.start(kind);
            }
            for r in group {
                let (x0, y, count) = (rect[0] + r.x as u32, rect[1] + r.y as u32, r.count as u32);
                let mut done = 0;
                while done < count {
                    let take = (count - done).min(batch.room() as u32);
                    batch.queue_run(triangle, x0 + done, y, take as usize);
                    done += take;
                    if batch.room() == 0 {
                        p.gather(triangle, geometry, batch);
                        self.write_lit_batch(batch, bytes, band, non_finite);
                    }
                }
            }
            p.gather(triangle, geometry, batch);
        }
        self.write_lit_batch(batch, bytes, band, non_finite);
        // Non-finite pixels reported in row order within the tile, whatever order they were
        // shaded in.
        non_finite[reported..].sort_unstable_by_key(|&(x, y)| (y, x));
    }

    /// Whether the frame has only the colour image (no AOV, no float layer).
    fn colour_only(&self) -> bool {
        self.options.aovs.is_empty() && !self.options.float_layers
    }

    /// Lights the batch's pixels, resolves them into the band and empties the batch.
    fn write_lit_batch(
        &self,
        batch: &mut pixel::LitBatch,
        bytes: &mut resolve::LaneBytes,
        band: &mut Band,
        non_finite: &mut Vec<(u32, u32)>,
    ) {
        if batch.len() == 0 {
            return;
        }
        let p = &self.prepared;
        p.light_batch(batch);
        let stride = p.width as usize;
        if self.colour_only() {
            // No sample to build.
            p.encode_lanes(batch, bytes);
            let bytes = &*bytes;
            copy_runs(batch.run_list(), &bytes.rgb, band.color, band.y0, stride);
            // Lanes with a non-finite sum are rare: found by one pass over the batch.
            if !bytes.finite[..batch.len()].iter().fold(true, |all, &f| all & f) {
                for (first, x0, y, count) in batch.runs() {
                    for (i, &finite) in bytes.finite[first..first + count].iter().enumerate() {
                        if !finite {
                            non_finite.push((x0 + i as u32, y));
                        }
                    }
                }
            }
        } else {
            for (first, x0, y, count) in batch.runs() {
                for i in first..first + count {
                    self.write_sample(x0 + (i - first) as u32, y, &batch.sample(i), band, non_finite);
                }
            }
        }
        batch.clear();
    }

    /// Resolves one shaded pixel into the band: the colour, the AOVs, the float layers.
    #[inline]
    fn write_sample(
        &self,
        px: u32,
        py: u32,
        sample: &pixel::Sample,
        band: &mut Band,
        non_finite: &mut Vec<(u32, u32)>,
    ) {
        let p = &self.prepared;
        // Index of the pixel in the band's buffers.
        let at = (py - band.y0) as usize * p.width as usize + px as usize;
        let r = p.resolve(sample);
        band.color[at * 3..at * 3 + 3].copy_from_slice(&r.color);
        if !r.finite {
            non_finite.push((px, py));
            return;
        }
        for (aov, pixels) in self.options.aovs.iter().zip(band.aovs.iter_mut()) {
            match (p.resolve_aov(*aov, sample), pixels) {
                (AovValue::Rgb(rgb), BandPixels::Rgb8(d)) => d[at * 3..at * 3 + 3].copy_from_slice(&rgb),
                (AovValue::Gray16(v), BandPixels::Gray16(d)) => d[at] = v,
                _ => unreachable!("AOV buffers are allocated by kind"),
            }
        }
        if !band.floats.is_empty() {
            let c = &sample.components;
            let values = [r.linear, c.ambient, c.diffuse, c.specular, c.emissive, sample.normal];
            for (layer, v) in band.floats.iter_mut().zip(values) {
                layer[at * 3..at * 3 + 3].copy_from_slice(&v.to_array());
            }
            band.floats[FLOAT_LAYERS.len()][at] = sample.view_depth;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{copy_runs, copy_short, group_by_position, run_starts, BackgroundFill, QueuedRun, LANE_BYTES};

    #[test]
    fn runs_are_grouped_by_position_in_position_order_keeping_their_order() {
        let run = |position: u32, x: u8| QueuedRun { position, x, y: 0, count: 1 };
        let runs = [run(2, 0), run(0, 1), run(2, 2), run(1, 3), run(0, 4), run(2, 5)];
        let (mut offsets, mut grouped) = (Vec::new(), vec![run(9, 9)]);
        group_by_position(&runs, 4, &mut offsets, &mut grouped);
        let got: Vec<(u32, u8)> = grouped.iter().map(|r| (r.position, r.x)).collect();
        assert_eq!(got, [(0, 1), (0, 4), (1, 3), (2, 0), (2, 2), (2, 5)]);
    }

    #[test]
    fn the_background_fill_writes_the_colour_on_every_byte_of_every_length() {
        let rgb = [17, 200, 3];
        let fill = BackgroundFill::new(rgb);
        for pixels in 0..=200 {
            let mut out = vec![0xAAu8; pixels * 3 + 1];
            fill.fill(&mut out[..pixels * 3]);
            let expected: Vec<u8> = rgb.iter().copied().cycle().take(pixels * 3).collect();
            assert_eq!(&out[..pixels * 3], &expected[..], "{pixels} pixels");
            assert_eq!(out[pixels * 3], 0xAA, "{pixels} pixels: nothing past the end written");
        }
    }

    /// Every run length of a tile row (1 to 64 pixels), from every lane a batch can start it at
    /// in turn, over a band of three rows of 100 pixels: at the band's start, mid-row, and ending
    /// at its last pixel (fewer than 192 bytes left: `copy_short`'s path); each run's bytes land
    /// at its pixels and no other byte changes (the masked stores write nothing past a run).
    #[test]
    fn copied_runs_write_their_pixels_and_nothing_else() {
        const STRIDE: usize = 100;
        let src: [u8; LANE_BYTES] = std::array::from_fn(|i| (i * 7 + 3) as u8);
        for count in 1..=64u32 {
            let places = [(0, 0), (17, 1), (36, 2), (STRIDE as u32 - count, 2)];
            let mut lane = 0;
            let mut runs = Vec::new();
            for (x0, y) in places {
                if lane + count as usize > 128 {
                    break;
                }
                runs.push((x0, y + 5, count));
                lane += count as usize;
            }
            let mut color = vec![0xEEu8; 3 * STRIDE * 3];
            copy_runs(&runs, &src, &mut color, 5, STRIDE);
            let mut expected = vec![0xEEu8; 3 * STRIDE * 3];
            let mut lane = 0;
            for &(x0, y, n) in &runs {
                let at = 3 * ((y - 5) as usize * STRIDE + x0 as usize);
                let n = 3 * n as usize;
                expected[at..at + n].copy_from_slice(&src[3 * lane..3 * lane + n]);
                lane += n / 3;
            }
            assert_eq!(color, expected, "runs of {count} pixels");
        }
    }

    #[test]
    fn copy_short_copies_every_length() {
        let src: Vec<u8> = (0..300u32).map(|i| (i * 7 + 3) as u8).collect();
        for n in 0..=300 {
            let mut dst = vec![0u8; n + 2];
            copy_short(&mut dst[1..n + 1], &src[..n]);
            assert_eq!(&dst[1..n + 1], &src[..n], "length {n}");
            assert_eq!((dst[0], dst[n + 1]), (0, 0), "length {n}: nothing outside written");
        }
    }

    #[test]
    fn run_starts_marks_where_each_run_of_equal_values_starts() {
        let mut rng = crate::test_rng::Rng(0x5741_2751);
        for len in [16, 32, 48, 64] {
            for round in 0..500 {
                // Runs of assorted lengths (longer in later rounds), values from a few.
                let mut row = Vec::with_capacity(len);
                while row.len() < len {
                    let (value, run) = ((rng.next() * 4.0) as u32, 1 + (rng.next() * (round % 20) as f32) as usize);
                    row.extend(std::iter::repeat_n(value, run.min(len - row.len())));
                }
                let expected = (0..len).fold(0u64, |m, i| m | ((i == 0 || row[i] != row[i - 1]) as u64) << i);
                assert_eq!(run_starts(&row), expected, "{row:?}");
            }
        }
    }
}
