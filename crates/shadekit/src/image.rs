//! The rendered frame and the files it is written to.
//!
//! A [`Frame`] holds the final 8-bit sRGB image plus whatever AOVs were asked for, and, for the
//! EXR, the linear float layers. Rows run from the top. Files are written to a temporary name
//! in the destination folder and renamed into place, so a failed write never leaves a
//! half-written file under the requested name.

use std::fmt;
use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Largest image side the renderer accepts (DESIGN.md §4 limits; loaders check the same).
pub const MAX_IMAGE_SIDE: u32 = 16384;
/// Largest image area, pixels (64 M = 64·2²⁰: an 8192 × 8192 image fits).
pub const MAX_IMAGE_PIXELS: u64 = 64 << 20;

/// The arbitrary output variables a render can produce besides the final image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Aov {
    Ambient,
    Diffuse,
    Specular,
    Emissive,
    Normal,
    Depth,
    Washout,
}

impl Aov {
    pub const ALL: [Aov; 7] =
        [Aov::Ambient, Aov::Diffuse, Aov::Specular, Aov::Emissive, Aov::Normal, Aov::Depth, Aov::Washout];

    pub fn name(self) -> &'static str {
        match self {
            Aov::Ambient => "ambient",
            Aov::Diffuse => "diffuse",
            Aov::Specular => "specular",
            Aov::Emissive => "emissive",
            Aov::Normal => "normal",
            Aov::Depth => "depth",
            Aov::Washout => "washout",
        }
    }

    pub fn from_name(name: &str) -> Option<Aov> {
        Aov::ALL.into_iter().find(|a| a.name() == name)
    }
}

impl fmt::Display for Aov {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Pixels of one image, row-major from the top.
#[derive(Clone, Debug, PartialEq)]
pub enum Pixels {
    Rgb8(Vec<u8>),
    Gray16(Vec<u16>),
}

/// A named float layer of the EXR (linear values, `channels` per pixel).
#[derive(Clone, Debug, PartialEq)]
pub struct FloatLayer {
    pub name: &'static str,
    pub channels: &'static [&'static str],
    pub data: Vec<f32>,
}

/// Counts of pixels whose shaded value was not finite (written black).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderReport {
    pub non_finite_pixels: u64,
    /// The first few such pixels, `(x, y)`.
    pub non_finite_examples: Vec<(u32, u32)>,
}

#[derive(Default, Clone, Debug, PartialEq)]
pub struct Frame {
    pub width: u32,
    pub height: u32,
    /// Final image, RGB8 sRGB-encoded (textbook: the clipped values as given).
    pub color: Vec<u8>,
    /// Requested AOVs in the order of [`Aov::ALL`].
    pub aovs: Vec<(Aov, Pixels)>,
    /// Linear float layers for the EXR, when asked for.
    pub float_layers: Vec<FloatLayer>,
    pub report: RenderReport,
}

impl Frame {
    pub fn aov(&self, aov: Aov) -> Option<&Pixels> {
        self.aovs.iter().find(|(a, _)| *a == aov).map(|(_, p)| p)
    }

    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = 3 * (y * self.width + x) as usize;
        [self.color[i], self.color[i + 1], self.color[i + 2]]
    }

    /// Writes the final image as an 8-bit sRGB PNG.
    pub fn write_png(&self, path: &Path) -> Result<(), WriteError> {
        write_png(path, self.width, self.height, &Pixels::Rgb8(self.color.clone()))
    }

    /// Writes the float layers (final colour first) as one multi-layer EXR.
    pub fn write_exr(&self, path: &Path) -> Result<(), WriteError> {
        use exr::prelude::*;
        if self.float_layers.is_empty() {
            return Err(WriteError::new(path, "the frame has no float layers (render with EXR output enabled)"));
        }
        let size = (self.width as usize, self.height as usize);
        let layers: Vec<Layer<AnyChannels<FlatSamples>>> = self
            .float_layers
            .iter()
            .map(|layer| {
                let n = layer.channels.len();
                let channels = layer
                    .channels
                    .iter()
                    .enumerate()
                    .map(|(c, name)| {
                        let samples: Vec<f32> = layer.data.iter().skip(c).step_by(n).copied().collect();
                        AnyChannel::new(*name, FlatSamples::F32(samples))
                    })
                    .collect::<SmallVec<_>>();
                // Blocks in increasing line order: compressed in parallel, but written in a fixed
                // order, so the same frame gives the same file bytes (unspecified order writes
                // them as the threads finish).
                let encoding = Encoding { line_order: LineOrder::Increasing, ..Encoding::FAST_LOSSLESS };
                Layer::new(size, LayerAttributes::named(layer.name), encoding, AnyChannels::sort(channels))
            })
            .collect();
        let image = Image::from_layers(ImageAttributes::new(IntegerBounds::from_dimensions(size)), layers);
        atomic_write(path, |file| image.write().to_buffered(file).map_err(|e| e.to_string()))
    }
}

/// Writes RGB8 or 16-bit grey pixels as a PNG.
pub fn write_png(path: &Path, width: u32, height: u32, pixels: &Pixels) -> Result<(), WriteError> {
    atomic_write(path, |file| {
        let mut encoder = png::Encoder::new(BufWriter::new(file), width, height);
        let bytes: Vec<u8> = match pixels {
            Pixels::Rgb8(data) => {
                encoder.set_color(png::ColorType::Rgb);
                encoder.set_depth(png::BitDepth::Eight);
                data.clone()
            }
            Pixels::Gray16(data) => {
                encoder.set_color(png::ColorType::Grayscale);
                encoder.set_depth(png::BitDepth::Sixteen);
                data.iter().flat_map(|v| v.to_be_bytes()).collect()
            }
        };
        let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
        writer.write_image_data(&bytes).map_err(|e| e.to_string())?;
        writer.finish().map_err(|e| e.to_string())
    })
}

/// A file that could not be written.
#[derive(Debug, thiserror::Error)]
#[error("{path}: cannot write: {message}")]
pub struct WriteError {
    pub path: PathBuf,
    pub message: String,
}

impl WriteError {
    fn new(path: &Path, message: impl Into<String>) -> Self {
        WriteError { path: path.to_path_buf(), message: message.into() }
    }
}

/// Writes through `write` into `<dir>/.<name>.tmp-<pid>`, then renames onto `path`.
fn atomic_write(path: &Path, write: impl FnOnce(fs::File) -> Result<(), String>) -> Result<(), WriteError> {
    let name = path.file_name().ok_or_else(|| WriteError::new(path, "not a file name"))?;
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let tmp = dir.join(format!(".{}.tmp-{}", name.to_string_lossy(), std::process::id()));
    let result = fs::File::create(&tmp)
        .map_err(|e| e.to_string())
        .and_then(write)
        .and_then(|_| {
            fs::OpenOptions::new().append(true).open(&tmp).and_then(|mut f| f.flush()).map_err(|e| e.to_string())
        })
        .and_then(|_| fs::rename(&tmp, path).map_err(|e| e.to_string()));
    if let Err(message) = result {
        let _ = fs::remove_file(&tmp);
        return Err(WriteError::new(path, message));
    }
    Ok(())
}

/// Reads an 8-bit RGB or RGBA PNG (used by the golden tests and tools). RGBA drops alpha.
pub fn read_png_rgb8(path: &Path) -> Result<(u32, u32, Vec<u8>), String> {
    let file = fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let decoder = png::Decoder::new(std::io::BufReader::new(file));
    let mut reader = decoder.read_info().map_err(|e| format!("{}: {e}", path.display()))?;
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).map_err(|e| format!("{}: {e}", path.display()))?;
    if info.bit_depth != png::BitDepth::Eight {
        return Err(format!("{}: not an 8-bit PNG", path.display()));
    }
    let data = &buf[..info.buffer_size()];
    let rgb = match info.color_type {
        png::ColorType::Rgb => data.to_vec(),
        png::ColorType::Rgba => data.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect(),
        other => return Err(format!("{}: unsupported colour type {other:?}", path.display())),
    };
    Ok((info.width, info.height, rgb))
}
