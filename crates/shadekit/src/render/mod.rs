//! The renderer: prepares a scene and runs the pipeline stages for a frame.
//!
//! [`Renderer::new`] does the per-scene work once (draw list, view-space lights, materials in
//! the model's colour space); [`Renderer::render`] runs a frame: the geometry pass (vertex,
//! clip, setup), binning, then tiles in parallel — visibility, shading of each visible pixel,
//! resolve — and stitches the tiles in a fixed order.

mod auto_camera;
mod geometry_pass;
mod pixel;
mod prepare;
mod resolve;

pub use auto_camera::auto_camera;

use crate::image::{Aov, FloatLayer, Frame, Pixels, RenderReport, MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE};
use crate::raster::bin::Bins;
use crate::raster::tile::{TileVisibility, NO_TRIANGLE};
use crate::scene::Scene;
use prepare::Prepared;
use rayon::prelude::*;
use resolve::AovValue;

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
}

/// Renders `scene` once.
pub fn render(scene: &Scene, options: &RenderOptions) -> Result<Frame, RenderError> {
    Ok(Renderer::new(scene, options.clone())?.render())
}

/// One tile's finished pixels.
struct TileOutput {
    rect: [u32; 4],
    color: Vec<u8>,
    /// Per requested AOV: RGB8 bytes or 16-bit values.
    aovs: Vec<Pixels>,
    floats: Vec<Vec<f32>>,
    /// View-space depth, one float per pixel (with `floats`).
    depth: Vec<f32>,
    non_finite: Vec<(u32, u32)>,
}

/// How many triangle set-ups a tile keeps (round-robin replacement).
const SHADER_CACHE: usize = 4;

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
        Ok(Renderer { prepared, options, pool })
    }

    pub fn width(&self) -> u32 {
        self.prepared.width
    }

    pub fn height(&self) -> u32 {
        self.prepared.height
    }

    /// Renders one frame.
    pub fn render(&self) -> Frame {
        match &self.pool {
            Some(pool) => pool.install(|| self.render_frame()),
            None => self.render_frame(),
        }
    }

    fn render_frame(&self) -> Frame {
        let p = &self.prepared;
        let (w, h) = (p.width, p.height);
        let pass = p.geometry_pass();
        let bins = Bins::new(&pass.triangles, w, h);
        let tiles: Vec<TileOutput> = (0..bins.lists.len())
            .into_par_iter()
            .map(|i| self.render_tile(&pass, &bins.lists[i], bins.tile_rect(i, w, h)))
            .collect();
        self.stitch(tiles)
    }

    fn render_tile(&self, pass: &geometry_pass::GeometryPass, list: &[u32], rect: [u32; 4]) -> TileOutput {
        let p = &self.prepared;
        let vis = TileVisibility::rasterize(&pass.triangles, list, rect);
        let n = vis.triangle.len();
        let aovs = &self.options.aovs;
        let mut out = TileOutput {
            rect,
            color: Vec::with_capacity(n * 3),
            aovs: aovs
                .iter()
                .map(|a| if *a == Aov::Depth { Pixels::Gray16(vec![0; n]) } else { Pixels::Rgb8(vec![0; n * 3]) })
                .collect(),
            floats: if self.options.float_layers { vec![vec![0.0; n * 3]; FLOAT_LAYERS.len()] } else { Vec::new() },
            depth: if self.options.float_layers { vec![0.0; n] } else { Vec::new() },
            non_finite: Vec::new(),
        };
        let background = p.background_bytes();
        let background_linear = p.background_linear();
        // The last few triangles' shading set-ups: pixels come in runs of the same triangle,
        // interleaved at edges.
        let mut shaders: Vec<pixel::TriangleShader> = Vec::with_capacity(SHADER_CACHE);
        let mut next_slot = 0;
        for (i, &id) in vis.triangle.iter().enumerate() {
            let px = rect[0] + i as u32 % vis.width;
            let py = rect[1] + i as u32 / vis.width;
            if id == NO_TRIANGLE {
                out.color.extend_from_slice(&background);
                if let Some(rgb) = out.floats.first_mut() {
                    rgb[i * 3..i * 3 + 3].copy_from_slice(&background_linear.to_array());
                }
                continue;
            }
            let slot = match shaders.iter().position(|s| s.id() == id) {
                Some(slot) => slot,
                None if shaders.len() < SHADER_CACHE => {
                    shaders.push(p.triangle_shader(pass, id));
                    shaders.len() - 1
                }
                None => {
                    let slot = next_slot;
                    next_slot = (next_slot + 1) % SHADER_CACHE;
                    shaders[slot] = p.triangle_shader(pass, id);
                    slot
                }
            };
            let sample = p.shade_pixel(&shaders[slot], px, py);
            let r = p.resolve(&sample);
            out.color.extend_from_slice(&r.color);
            if !r.finite {
                out.non_finite.push((px, py));
                continue;
            }
            for (aov, pixels) in aovs.iter().zip(out.aovs.iter_mut()) {
                match (p.resolve_aov(*aov, &sample), pixels) {
                    (AovValue::Rgb(rgb), Pixels::Rgb8(d)) => d[i * 3..i * 3 + 3].copy_from_slice(&rgb),
                    (AovValue::Gray16(v), Pixels::Gray16(d)) => d[i] = v,
                    _ => unreachable!("AOV buffers are allocated by kind"),
                }
            }
            if !out.floats.is_empty() {
                let c = &sample.components;
                let values = [r.linear, c.ambient, c.diffuse, c.specular, c.emissive, sample.normal];
                for (layer, v) in out.floats.iter_mut().zip(values) {
                    layer[i * 3..i * 3 + 3].copy_from_slice(&v.to_array());
                }
                out.depth[i] = sample.view_depth;
            }
        }
        out
    }

    /// Copies tiles into full-frame buffers in tile order.
    fn stitch(&self, tiles: Vec<TileOutput>) -> Frame {
        let (w, h) = (self.prepared.width as usize, self.prepared.height as usize);
        let mut color = vec![0u8; w * h * 3];
        let mut aovs: Vec<(Aov, Pixels)> = self
            .options
            .aovs
            .iter()
            .map(|a| {
                (*a, if *a == Aov::Depth { Pixels::Gray16(vec![0; w * h]) } else { Pixels::Rgb8(vec![0; w * h * 3]) })
            })
            .collect();
        let layers = if self.options.float_layers { FLOAT_LAYERS.len() } else { 0 };
        let mut floats: Vec<Vec<f32>> = vec![vec![0.0; w * h * 3]; layers];
        let mut depth: Vec<f32> = if layers > 0 { vec![0.0; w * h] } else { Vec::new() };
        let mut report = RenderReport::default();
        for t in tiles {
            let [x0, y0, x1, y1] = t.rect.map(|v| v as usize);
            let tw = x1 - x0 + 1;
            for row in 0..=(y1 - y0) {
                let dst = (y0 + row) * w + x0;
                let src = row * tw;
                color[dst * 3..(dst + tw) * 3].copy_from_slice(&t.color[src * 3..(src + tw) * 3]);
                for ((_, full), part) in aovs.iter_mut().zip(&t.aovs) {
                    match (full, part) {
                        (Pixels::Rgb8(f), Pixels::Rgb8(p)) => {
                            f[dst * 3..(dst + tw) * 3].copy_from_slice(&p[src * 3..(src + tw) * 3])
                        }
                        (Pixels::Gray16(f), Pixels::Gray16(p)) => f[dst..dst + tw].copy_from_slice(&p[src..src + tw]),
                        _ => unreachable!("tile and frame AOV kinds match"),
                    }
                }
                for (full, part) in floats.iter_mut().zip(&t.floats) {
                    full[dst * 3..(dst + tw) * 3].copy_from_slice(&part[src * 3..(src + tw) * 3]);
                }
                if !depth.is_empty() {
                    depth[dst..dst + tw].copy_from_slice(&t.depth[src..src + tw]);
                }
            }
            report.non_finite_pixels += t.non_finite.len() as u64;
            for px in t.non_finite {
                if report.non_finite_examples.len() < 16 {
                    report.non_finite_examples.push(px);
                }
            }
        }
        report.non_finite_examples.sort_by_key(|&(x, y)| (y, x));
        let mut float_layers: Vec<FloatLayer> = FLOAT_LAYERS
            .iter()
            .zip(floats)
            .map(|((name, channels), data)| FloatLayer { name, channels, data })
            .collect();
        if !depth.is_empty() {
            float_layers.push(FloatLayer { name: "depth", channels: &["Z"], data: depth });
        }
        Frame { width: w as u32, height: h as u32, color, aovs, float_layers, report }
    }
}
