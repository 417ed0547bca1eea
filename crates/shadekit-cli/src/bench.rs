//! `shadekit bench`: the steady-state frame time of a scene, measured through the library.
//!
//! The scene is loaded and prepared once (reported as `prepare_ms`), then `warmup` frames (and
//! more until `warmup_ms` have passed; `warmup_frames` says how many) and `frames` timed frames
//! are rendered into memory — a frame is the whole pipeline up to the
//! resolved 8-bit image, the equivalent of a GPU renderer's draw plus read-back. Frames are
//! rendered into one reused image ([`Renderer::render_into`]), as the GPU peers read back into
//! one preallocated buffer. One JSON line on stdout: what `bench/run` reads, and what anyone
//! can time from outside.

use crate::args::BenchArgs;
use crate::{load_scene, Failure};
use shadekit::io::{Limits, LoadOptions};
use shadekit::render::{RenderError, RenderOptions, Renderer};
use std::time::Instant;

pub fn run(args: BenchArgs) -> Result<(), Failure> {
    let limits = Limits::default();
    if let Some([w, h]) = args.size {
        limits.check_image_size(w as u64, h as u64).map_err(|e| Failure::BadInput(format!("--size {w}x{h}: {e}")))?;
    }
    let start = Instant::now();
    let scene = load_scene(&args.input, &LoadOptions { limits, camera: args.camera.clone() })?.scene;
    let options = RenderOptions { size: args.size, threads: args.threads, ..Default::default() };
    let renderer = Renderer::new(&scene, options).map_err(|e| match e {
        RenderError::Threads { .. } => Failure::Other(e.into()),
        other => Failure::BadInput(format!("{}: {other}", args.input.display())),
    })?;
    let prepare_ms = ms(start.elapsed());
    let mut frame = shadekit::image::Frame::default();
    let warm_start = Instant::now();
    let mut warmup_frames = 0u64;
    let warm_for = std::time::Duration::from_millis(args.warmup_ms.into());
    while warmup_frames < args.warmup.into() || warm_start.elapsed() < warm_for {
        renderer.render_into(std::hint::black_box(&mut frame));
        warmup_frames += 1;
    }
    let mut times = Vec::with_capacity(args.frames as usize);
    for _ in 0..args.frames {
        let t = Instant::now();
        renderer.render_into(&mut frame);
        times.push(ms(t.elapsed()));
        std::hint::black_box(&frame);
    }
    times.sort_by(f64::total_cmp);
    let n = times.len();
    let median = if n % 2 == 1 { times[n / 2] } else { (times[n / 2 - 1] + times[n / 2]) / 2.0 };
    let mut triangles = 0u64;
    scene.visit(|node, _| {
        if let Some(mesh) = node.geometry.and_then(|g| scene.geometries.get(g)) {
            triangles += mesh.triangle_count() as u64;
        }
    });
    let line = serde_json::json!({
        "scene": args.input.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
        "width": renderer.width(),
        "height": renderer.height(),
        "triangles": triangles,
        "frames": args.frames,
        "warmup_frames": warmup_frames,
        "threads": args.threads.unwrap_or_else(rayon_threads),
        "median_ms": round3(median),
        "min_ms": round3(times[0]),
        "max_ms": round3(times[n - 1]),
        "prepare_ms": round3(prepare_ms),
    });
    println!("{line}");
    if let Some(path) = &args.output {
        frame.write_png(path).map_err(|e| Failure::Other(e.into()))?;
    }
    Ok(())
}

fn ms(d: std::time::Duration) -> f64 {
    d.as_secs_f64() * 1000.0
}

fn round3(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

/// The size of rayon's global pool, which renders when `--threads` is not given.
fn rayon_threads() -> usize {
    std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1)
}
