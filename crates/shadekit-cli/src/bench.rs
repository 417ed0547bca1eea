//! `shadekit bench`: the steady-state frame time of a scene, measured through the library.
//!
//! The scene is loaded and prepared once (reported as `prepare_ms`), then `warmup` frames (and
//! more until `warmup_ms` have passed; `warmup_frames` says how many) and `frames` timed frames
//! are rendered into memory — a frame is the whole pipeline up to the
//! resolved 8-bit image, the equivalent of a GPU renderer's draw plus read-back. Frames are
//! rendered into one reused image ([`Renderer::render_into`]), as the GPU peers read back into
//! one preallocated buffer. One JSON line on stdout: what `bench/run` reads, and what anyone
//! can time from outside; `stages_ms` says where the timed frames' time went, each stage's
//! median ([`Renderer::stage_times`]).
//!
//! With `--ab` (a build with the `ab` feature) the frames alternate between versions A and B
//! of the code under test (`shadekit::ab`), A first, warm-up frames included, and the line gets
//! an `"ab"` object: the median A and B frames and the median over consecutive pairs of B's
//! frame ÷ A's — the measure of a change that holds on a machine whose speed drifts.

use crate::args::BenchArgs;
use crate::{load_scene, Failure};
use shadekit::io::{Limits, LoadOptions};
use shadekit::render::{RenderError, RenderOptions, Renderer, StageTimes};
use std::time::Instant;

pub fn run(args: BenchArgs) -> Result<(), Failure> {
    if args.ab && !shadekit::ab::ENABLED {
        return Err(Failure::BadInput(
            "--ab needs a build with the `ab` feature (cargo build --release -p shadekit-cli --features ab)".into(),
        ));
    }
    let limits = Limits::default();
    if let Some([w, h]) = args.size {
        limits.check_image_size(w as u64, h as u64).map_err(|e| Failure::BadInput(format!("--size {w}x{h}: {e}")))?;
    }
    let start = Instant::now();
    let scene = load_scene(&args.input, &LoadOptions { limits, camera: args.camera.clone(), size: args.size })?.scene;
    let options = RenderOptions { size: args.size, threads: args.threads, time_stages: true, ..Default::default() };
    let renderer = Renderer::new(&scene, options).map_err(|e| match e {
        RenderError::Threads { .. } => Failure::Other(e.into()),
        other => Failure::BadInput(format!("{}: {other}", args.input.display())),
    })?;
    let prepare_ms = ms(start.elapsed());
    let mut frame = shadekit::image::Frame::default();
    let warm_start = Instant::now();
    let mut warmup_frames = 0u64;
    let warm_for = std::time::Duration::from_millis(args.warmup_ms.into());
    // With --ab, frame k (counted over warm-up and timed frames) runs version B when k is odd.
    let mut frames_rendered = 0u64;
    let mut render = |frame: &mut shadekit::image::Frame| {
        if args.ab {
            shadekit::ab::set_b(frames_rendered % 2 == 1);
        }
        renderer.render_into(std::hint::black_box(frame));
        frames_rendered += 1;
    };
    while warmup_frames < args.warmup.into() || warm_start.elapsed() < warm_for {
        render(&mut frame);
        warmup_frames += 1;
    }
    // The timed frames start with an A frame.
    if args.ab && warmup_frames % 2 == 1 {
        render(&mut frame);
        warmup_frames += 1;
    }
    let mut times = Vec::with_capacity(args.frames as usize);
    let mut stages = Vec::with_capacity(args.frames as usize);
    for _ in 0..args.frames {
        let t = Instant::now();
        render(&mut frame);
        times.push(ms(t.elapsed()));
        std::hint::black_box(&frame);
        stages.push(renderer.stage_times());
    }
    shadekit::ab::set_b(false);
    let ab = args.ab.then(|| ab_summary(&times));
    let (min, max) = times.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &t| (lo.min(t), hi.max(t)));
    let median = median(times).expect("at least one timed frame");
    let mut triangles = 0u64;
    scene.visit(|node, _| {
        if let Some(mesh) = node.geometry.and_then(|g| scene.geometries.get(g)) {
            triangles += mesh.triangle_count() as u64;
        }
    });
    let mut line = serde_json::json!({
        "scene": args.input.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
        "width": renderer.width(),
        "height": renderer.height(),
        "triangles": triangles,
        "frames": args.frames,
        "warmup_frames": warmup_frames,
        "threads": args.threads.unwrap_or_else(rayon_threads),
        "median_ms": round3(median),
        "min_ms": round3(min),
        "max_ms": round3(max),
        "prepare_ms": round3(prepare_ms),
        "stages_ms": stage_medians(&stages),
    });
    if let Some(ab) = ab {
        line["ab"] = ab;
    }
    println!("{line}");
    if let Some(path) = &args.output {
        frame.write_png(path).map_err(|e| Failure::Other(e.into()))?;
    }
    Ok(())
}

/// The `--ab` figures of timed frames that alternate A, B, A, B, …: each version's median
/// frame, and the median over the consecutive (A, B) pairs of B ÷ A (an odd last frame left
/// out).
fn ab_summary(times: &[f64]) -> serde_json::Value {
    let pairs: Vec<(f64, f64)> = times.chunks_exact(2).map(|p| (p[0], p[1])).collect();
    let a: Vec<f64> = pairs.iter().map(|p| p.0).collect();
    let b: Vec<f64> = pairs.iter().map(|p| p.1).collect();
    let ratios: Vec<f64> = pairs.iter().map(|(a, b)| b / a).collect();
    serde_json::json!({
        "pairs": pairs.len(),
        "a_median_ms": median(a).map(round3),
        "b_median_ms": median(b).map(round3),
        "b_over_a": median(ratios).map(|r| (r * 10_000.0).round() / 10_000.0),
    })
}

/// Each stage's median over the timed frames (`Renderer::stage_times`), and the median of
/// what the rest of a frame took: where the frame's time goes, and with `--threads`, which
/// stages gain from more threads.
fn stage_medians(stages: &[StageTimes]) -> serde_json::Value {
    let of = |f: fn(&StageTimes) -> std::time::Duration| median(stages.iter().map(|s| ms(f(s))).collect()).map(round3);
    serde_json::json!({
        "vertex": of(|s| s.vertex),
        "setup": of(|s| s.setup),
        "vertex_lighting": of(|s| s.vertex_lighting),
        "binning": of(|s| s.binning),
        "tiles": of(|s| s.tiles),
        "other": of(|s| s.total.saturating_sub(s.vertex + s.setup + s.vertex_lighting + s.binning + s.tiles)),
    })
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    (n > 0).then(|| if n % 2 == 1 { v[n / 2] } else { (v[n / 2 - 1] + v[n / 2]) / 2.0 })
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

#[cfg(test)]
mod tests {
    use super::ab_summary;

    #[test]
    fn ab_pairs_consecutive_frames_a_first() {
        // Pairs (10, 9), (20, 19), (10, 11): B ÷ A 0.9, 0.95, 1.1 → 0.95; the odd last frame
        // is left out.
        let s = ab_summary(&[10.0, 9.0, 20.0, 19.0, 10.0, 11.0, 99.0]);
        assert_eq!(s["pairs"], 3);
        assert_eq!(s["b_over_a"], 0.95);
        assert_eq!((s["a_median_ms"].as_f64(), s["b_median_ms"].as_f64()), (Some(10.0), Some(11.0)));
        // One frame: no pair.
        assert_eq!(ab_summary(&[5.0])["b_over_a"], serde_json::Value::Null);
    }
}
