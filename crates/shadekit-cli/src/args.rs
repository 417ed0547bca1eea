//! Command-line arguments (clap). Options are order-independent; values are validated here
//! (size format, AOV names, thread count) so a typo is a usage error, exit code 2.

use clap::{Args, Parser, Subcommand, ValueEnum};
use shadekit::image::Aov;
use shadekit::scene::LightingModel;
use std::path::PathBuf;

#[derive(Parser)]
#[command(name = "shadekit", version, about = "Render 3D scenes with the classic lighting and shading models, no GPU")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// Render a scene to a PNG (and optionally AOVs and an EXR).
    Render(RenderArgs),
    /// Print what a scene contains: objects, triangles, lights, materials.
    Info(InfoArgs),
    /// Time frames: load and prepare once, render warm-up and timed frames into memory, print
    /// one JSON line.
    Bench(BenchArgs),
}

#[derive(Args)]
pub struct BenchArgs {
    /// Scene file.
    pub input: PathBuf,
    /// Image size WxH, overriding the scene's.
    #[arg(long, value_parser = parse_size)]
    pub size: Option<[u32; 2]>,
    /// Timed frames.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub frames: u32,
    /// Untimed warm-up frames before them.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(0..=100_000))]
    pub warmup: u32,
    /// Go on warming up until this many milliseconds have passed, however many frames that is
    /// (a machine's threads can take many frames to reach their steady state).
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u32).range(0..=600_000))]
    pub warmup_ms: u32,
    /// Render threads (default: all cores).
    #[arg(long, value_parser = parse_threads)]
    pub threads: Option<usize>,
    /// Also write the last frame as a PNG.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Camera name (three.js JSON).
    #[arg(long)]
    pub camera: Option<String>,
    /// Time two versions of the code in one process: frames alternate between A and B
    /// (`shadekit::ab::b()`), and the JSON line gets the median ratio of consecutive frames.
    /// Needs a build with `--features ab`.
    #[arg(long)]
    pub ab: bool,
}

#[derive(Args)]
pub struct RenderArgs {
    /// Scene file (native JSON, or three.js JSON from `scene.toJSON()`).
    pub input: PathBuf,
    /// Output PNG (8-bit sRGB).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Image size WxH, overriding the scene's.
    #[arg(long, value_parser = parse_size)]
    pub size: Option<[u32; 2]>,
    /// three.js JSON scenes: the name of the camera to view from (default: the first camera in
    /// the tree).
    #[arg(long, value_name = "NAME")]
    pub camera: Option<String>,
    /// Lighting model, overriding the scene's.
    #[arg(long, value_enum)]
    pub model: Option<ModelArg>,
    /// AOVs to write next to the output as STEM.AOV.png (STEM: the output without .png):
    /// ambient, diffuse, specular, emissive, normal, depth, washout (comma-separated).
    #[arg(long, value_delimiter = ',', value_parser = parse_aov)]
    pub aov: Vec<Aov>,
    /// Render threads (default: all cores).
    #[arg(long, value_parser = parse_threads)]
    pub threads: Option<usize>,
    /// Also write a linear float EXR with the AOVs as layers.
    #[arg(long)]
    pub exr: Option<PathBuf>,
}

#[derive(Args)]
pub struct InfoArgs {
    /// Scene file.
    pub input: PathBuf,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum ModelArg {
    Textbook,
    Threejs,
}

impl From<ModelArg> for LightingModel {
    fn from(m: ModelArg) -> Self {
        match m {
            ModelArg::Textbook => LightingModel::Textbook,
            ModelArg::Threejs => LightingModel::ThreeJs,
        }
    }
}

fn parse_size(s: &str) -> Result<[u32; 2], String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("expected WxH (e.g. 800x600), got {s:?}"))?;
    let parse = |v: &str| v.trim().parse::<u32>().map_err(|_| format!("expected WxH with whole numbers, got {s:?}"));
    let (w, h) = (parse(w)?, parse(h)?);
    if w == 0 || h == 0 {
        return Err(format!("image size must be at least 1x1, got {s:?}"));
    }
    Ok([w, h])
}

fn parse_aov(s: &str) -> Result<Aov, String> {
    Aov::from_name(s.trim()).ok_or_else(|| {
        let names: Vec<&str> = Aov::ALL.iter().map(|a| a.name()).collect();
        format!("unknown AOV {s:?} (expected one of {})", names.join(", "))
    })
}

fn parse_threads(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (1..=1024).contains(&n) => Ok(n),
        _ => Err(format!("expected a thread count from 1 to 1024, got {s:?}")),
    }
}
