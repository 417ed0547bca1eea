//! Golden images: every scene in `examples/scenes/` rendered and compared with
//! `tests/golden/<name>.png` at the repository root.
//!
//! Tolerance: each channel within 1/255, and at most 0.1 % of pixels differing at all.
//! Rasterization is integer arithmetic and exact, so a coverage or depth-order change moves
//! whole pixels by far more than one step and fails; the one-step allowance is for shading,
//! which runs in f32 through the platform's `powf`/`exp2`/`sin`/`cos`, whose last bit may differ
//! between C libraries and flip a rounding. On the machine that wrote the goldens the match is
//! byte-exact (the test prints the count of differing pixels).
//!
//! On failure the test writes `<name>-actual.png` and `<name>-diff.png` (differences amplified
//! ×32) beside the golden. `SHADEKIT_BLESS=1 cargo test --test golden` rewrites the goldens.

use shadekit::image::{read_png_rgb8, write_png, Pixels};
use shadekit::io::{load, Limits};
use shadekit::render::{render, RenderOptions};
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn check_scene(name: &str) {
    let scene_path = repo().join("examples/scenes").join(format!("{name}.json"));
    let scene = load(&scene_path, &Limits::default()).unwrap_or_else(|e| panic!("{e}"));
    let frame = render(&scene, &RenderOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(frame.report.non_finite_pixels, 0, "{name}: non-finite pixels");
    let golden_dir = repo().join("tests/golden");
    let golden = golden_dir.join(format!("{name}.png"));
    if std::env::var_os("SHADEKIT_BLESS").is_some() {
        std::fs::create_dir_all(&golden_dir).unwrap();
        frame.write_png(&golden).unwrap();
        return;
    }
    let (w, h, expected) =
        read_png_rgb8(&golden).unwrap_or_else(|e| panic!("{e} (run with SHADEKIT_BLESS=1 to create it)"));
    assert_eq!((w, h), (frame.width, frame.height), "{name}: size");
    let mut differing = 0usize;
    let mut worst = 0u8;
    let mut diff = vec![0u8; expected.len()];
    for (i, (a, b)) in frame.color.chunks_exact(3).zip(expected.chunks_exact(3)).enumerate() {
        let d = (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap();
        if d > 0 {
            differing += 1;
            worst = worst.max(d);
            for c in 0..3 {
                diff[i * 3 + c] = a[c].abs_diff(b[c]).saturating_mul(32);
            }
        }
    }
    let allowed = (w * h) as usize / 1000;
    eprintln!("{name}: {differing} pixels differ from the golden (worst {worst}/255)");
    if worst > 1 || differing > allowed {
        frame.write_png(&golden_dir.join(format!("{name}-actual.png"))).unwrap();
        write_png(&golden_dir.join(format!("{name}-diff.png")), w, h, &Pixels::Rgb8(diff)).unwrap();
        panic!("{name}: {differing} pixels differ (allowed {allowed}), worst {worst}/255; wrote {name}-actual.png and {name}-diff.png in tests/golden/");
    }
}

#[test]
fn demo() {
    check_scene("demo");
}

#[test]
fn shading_modes() {
    check_scene("shading-modes");
}

#[test]
fn components() {
    check_scene("components");
}

#[test]
fn washout() {
    check_scene("washout");
}

#[test]
fn lights() {
    check_scene("lights");
}

#[test]
fn every_example_scene_has_a_golden_test() {
    let source = include_str!("golden.rs");
    for entry in std::fs::read_dir(repo().join("examples/scenes")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "json") {
            let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
            assert!(
                source.contains(&format!("check_scene(\"{stem}\")")),
                "examples/scenes/{stem}.json has no golden test"
            );
        }
    }
}
