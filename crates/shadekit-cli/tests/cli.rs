//! The `shadekit` binary end to end: outputs, AOV naming, option order, exit codes, and bad
//! input — every malformed scene exits with code 2, one line on stderr that names the problem,
//! and no output file.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn shadekit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shadekit")).args(args).output().expect("runs shadekit")
}

/// A fresh, empty folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("shadekit-cli-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const GOOD: &str = r##"{
  "size": [64, 48],
  "camera": { "type": "PerspectiveCamera", "position": [0, 0, 4], "lookAt": [0, 0, 0] },
  "lights": [ { "type": "DirectionalLight", "intensity": 2, "position": [1, 1, 1] } ],
  "materials": { "m": { "type": "MeshPhongMaterial", "color": "#ff8000" } },
  "objects": [ { "geometry": { "type": "SphereGeometry" }, "material": "m" } ]
}"##;

#[test]
fn render_writes_the_png_and_aovs_beside_it() {
    let dir = scratch("aovs");
    let scene = dir.join("scene.json");
    fs::write(&scene, GOOD).unwrap();
    fs::create_dir_all(dir.join("out")).unwrap();
    let out = dir.join("out/frame.png");
    // Options after the input and before it: order does not matter.
    let o = shadekit(&[
        "render",
        "--aov",
        "diffuse,depth,washout",
        scene.to_str().unwrap(),
        "--size",
        "40x30",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (w, h, _) = shadekit::image::read_png_rgb8(&out).unwrap();
    assert_eq!((w, h), (40, 30), "--size overrides the scene's size");
    assert!(dir.join("out/frame.diffuse.png").exists());
    assert!(dir.join("out/frame.washout.png").exists());
    let depth = fs::read(dir.join("out/frame.depth.png")).unwrap();
    assert_eq!(&depth[1..4], b"PNG");
    // No temporary files are left behind.
    let names: Vec<String> =
        fs::read_dir(dir.join("out")).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(names.len(), 4, "{names:?}");
}

#[test]
fn exr_holds_the_final_image_and_the_aov_layers() {
    use exr::prelude::*;
    let dir = scratch("exr");
    let scene = dir.join("scene.json");
    fs::write(&scene, GOOD).unwrap();
    let png = dir.join("a.png");
    let exr_path = dir.join("a.exr");
    let o = shadekit(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
        "--exr",
        exr_path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let image = read_all_flat_layers_from_file(&exr_path).unwrap();
    let names: Vec<String> = image
        .layer_data
        .iter()
        .map(|l| l.attributes.layer_name.as_ref().map(|t| t.to_string()).unwrap_or_default())
        .collect();
    for expected in ["rgb", "ambient", "diffuse", "specular", "emissive", "normal", "depth"] {
        assert!(names.iter().any(|n| n == expected), "layer {expected} missing from {names:?}");
    }
    let rgb = &image.layer_data[0];
    assert_eq!(rgb.size, Vec2(64, 48));
}

#[test]
fn model_override_changes_the_image() {
    let dir = scratch("model");
    let scene = dir.join("scene.json");
    fs::write(&scene, GOOD).unwrap();
    let a = dir.join("a.png");
    let b = dir.join("b.png");
    assert!(shadekit(&["render", scene.to_str().unwrap(), "-o", a.to_str().unwrap()]).status.success());
    assert!(shadekit(&["render", scene.to_str().unwrap(), "-o", b.to_str().unwrap(), "--model", "textbook"])
        .status
        .success());
    assert_ne!(fs::read(a).unwrap(), fs::read(b).unwrap());
}

#[test]
fn bench_prints_one_json_line_and_writes_the_last_frame() {
    let dir = scratch("bench");
    let scene = dir.join("scene.json");
    fs::write(&scene, GOOD).unwrap();
    let png = dir.join("last.png");
    let s = |p: &Path| p.to_str().unwrap().to_owned();
    let args =
        ["bench", &s(&scene), "--size", "32x24", "--frames", "3", "--warmup", "2", "--warmup-ms", "20", "-o", &s(&png)];
    let out = shadekit(&args);
    assert!(out.status.success(), "{}", stderr(&out));
    let line: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON line");
    assert_eq!(
        (line["width"].as_u64(), line["height"].as_u64(), line["frames"].as_u64()),
        (Some(32), Some(24), Some(3))
    );
    assert!(line["triangles"].as_u64().unwrap() > 0);
    // At least the frames asked for, and as many more as 20 ms of warm-up took.
    assert!(line["warmup_frames"].as_u64().unwrap() >= 2);
    let (min, median, max) =
        (line["min_ms"].as_f64().unwrap(), line["median_ms"].as_f64().unwrap(), line["max_ms"].as_f64().unwrap());
    assert!(0.0 <= min && min <= median && median <= max, "{line}");
    assert!(line["prepare_ms"].as_f64().unwrap() >= 0.0);
    // Where the frames' time went: each stage's median, none of them more than the slowest
    // frame, the tiles more than nothing.
    let stages = line["stages_ms"].as_object().expect("stages_ms");
    let names: Vec<&str> = stages.keys().map(String::as_str).collect();
    assert_eq!(names.len(), 6, "{line}");
    for name in ["vertex", "setup", "vertex_lighting", "binning", "tiles", "other"] {
        let t = stages[name].as_f64().unwrap_or_else(|| panic!("{name}: {line}"));
        assert!((0.0..=max).contains(&t), "{name}: {line}");
    }
    assert!(stages["tiles"].as_f64().unwrap() > 0.0, "{line}");
    let (w, h, _) = shadekit::image::read_png_rgb8(&png).unwrap();
    assert_eq!((w, h), (32, 24));
}

/// `bench --ab`: refused without the `ab` feature (usage error, exit 2); with it, the line has
/// the A/B figures of the pairs of timed frames.
#[test]
fn bench_ab_needs_the_feature_and_reports_pairs_of_frames() {
    let dir = scratch("bench-ab");
    let scene = dir.join("scene.json");
    fs::write(&scene, GOOD).unwrap();
    let args = ["bench", scene.to_str().unwrap(), "--size", "32x24", "--frames", "7", "--warmup", "1", "--ab"];
    let out = shadekit(&args);
    if cfg!(feature = "ab") {
        assert!(out.status.success(), "{}", stderr(&out));
        let line: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON line");
        assert_eq!(line["ab"]["pairs"], 3, "{line}");
        let ratio = line["ab"]["b_over_a"].as_f64().unwrap();
        assert!(ratio > 0.0 && ratio.is_finite(), "{line}");
        // Warm-up frames made even, so that the timed frames start with an A frame.
        assert_eq!(line["warmup_frames"].as_u64().unwrap() % 2, 0, "{line}");
    } else {
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        assert!(stderr(&out).contains("--features ab"), "{}", stderr(&out));
    }
}

#[test]
fn info_lists_objects_triangles_lights_materials() {
    let o = shadekit(&["info", repo().join("examples/scenes/shading-modes.json").to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    // Three 12×8 spheres: 12·(2·8 − 2) = 168 triangles each.
    assert!(text.contains("triangles: 504"), "{text}");
    assert!(text.contains("objects:   3"), "{text}");
    assert!(text.contains("lights:    2"), "{text}");
    assert!(text.contains("DirectionalLight"), "{text}");
    assert!(text.contains("materials: 3"), "{text}");
}

/// Runs `render` on `scene_text` (plus `extra` arguments) and expects exit code 2, a single
/// stderr line containing every word of `expect`, and no output file.
fn expect_bad_input(case: &str, scene_text: &str, extra: &[&str], expect: &[&str]) {
    let dir = scratch(case);
    let scene = dir.join("scene.json");
    fs::write(&scene, scene_text).unwrap();
    let out = dir.join("out.png");
    let mut args = vec!["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = shadekit(&args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{case}: expected exit code 2, stderr: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{case}: expected one line, got: {err}");
    for word in expect {
        assert!(err.contains(word), "{case}: {word:?} not in: {err}");
    }
    assert!(!err.contains("panicked"), "{case}: {err}");
    assert!(!out.exists(), "{case}: output file written");
    assert_eq!(fs::read_dir(&dir).unwrap().count(), 1, "{case}: stray files left");
}

fn with_object(geometry: &str) -> String {
    format!(r#"{{ "objects": [ {{ "geometry": {geometry} }} ] }}"#)
}

#[test]
fn invalid_json() {
    expect_bad_input("invalid-json", "{ \"size\": [64, 48], }", &[], &["scene.json:1:"]);
}

#[test]
fn unknown_key() {
    expect_bad_input("unknown-key", r#"{ "sizee": [64, 48] }"#, &[], &["sizee"]);
}

#[test]
fn wrong_type() {
    expect_bad_input("wrong-type", r#"{ "size": "big" }"#, &[], &["/size"]);
}

#[test]
fn missing_material() {
    expect_bad_input(
        "missing-material",
        r#"{ "objects": [ { "geometry": { "type": "BoxGeometry" }, "material": "nope" } ] }"#,
        &[],
        &["/objects/0/material", "nope"],
    );
}

#[test]
fn nan_in_a_position() {
    expect_bad_input("nan", r#"{ "objects": [ { "position": [NaN, 0, 0] } ] }"#, &[], &["scene.json:1:"]);
}

#[test]
fn infinity_in_a_position() {
    expect_bad_input(
        "infinity",
        r#"{ "objects": [ { "position": [1e999, 0, 0] } ] }"#,
        &[],
        &["scene.json:1:", "out of range"],
    );
}

#[test]
fn negative_segment_count() {
    expect_bad_input(
        "negative-segments",
        &with_object(r#"{ "type": "SphereGeometry", "widthSegments": -4 }"#),
        &[],
        &["/objects/0/geometry/widthSegments"],
    );
}

#[test]
fn zero_size_image() {
    expect_bad_input("zero-size", r#"{ "size": [0, 48] }"#, &[], &["/size"]);
}

#[test]
fn absurd_size_flag() {
    expect_bad_input("huge-size", GOOD, &["--size", "100000x100000"], &["--size", "100000x100000"]);
}

#[test]
fn zero_size_flag() {
    expect_bad_input("zero-size-flag", GOOD, &["--size", "0x10"], &["--size"]);
}

#[test]
fn index_out_of_range() {
    let g = r#"{ "type": "BufferGeometry", "positions": [0,0,0, 1,0,0, 0,1,0], "indices": [0, 1, 3] }"#;
    expect_bad_input("index-range", &with_object(g), &[], &["/objects/0/geometry/indices/2"]);
}

#[test]
fn empty_geometry() {
    expect_bad_input(
        "empty-geometry",
        &with_object(r#"{ "type": "BufferGeometry", "positions": [] }"#),
        &[],
        &["/objects/0/geometry"],
    );
}

#[test]
fn standard_material_is_not_supported_yet() {
    let s = r#"{ "objects": [ { "geometry": { "type": "BoxGeometry" }, "material": { "type": "MeshStandardMaterial" } } ] }"#;
    expect_bad_input("standard", s, &[], &["MeshStandardMaterial", "not supported"]);
}

#[test]
fn path_outside_the_scene_folder() {
    expect_bad_input("outside", &with_object(r#"{ "type": "file", "path": "../../etc/passwd" }"#), &[], &["outside"]);
}

#[test]
fn textbook_with_tone_mapping() {
    expect_bad_input("tonemap", r#"{ "model": "textbook", "toneMapping": "linear" }"#, &[], &["toneMapping"]);
}

#[test]
fn unknown_aov_is_a_usage_error() {
    let dir = scratch("bad-aov");
    let scene = dir.join("scene.json");
    fs::write(&scene, GOOD).unwrap();
    let out = dir.join("out.png");
    let o = shadekit(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--aov", "diffuse,sparkle"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("sparkle"));
    assert!(!out.exists());
}

#[test]
fn missing_input_file() {
    let dir = scratch("missing");
    let out = dir.join("out.png");
    let o = shadekit(&["render", dir.join("nope.json").to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("nope.json"));
    assert!(!out.exists());
}

#[test]
fn unwritable_output_is_exit_code_1_and_leaves_nothing() {
    let dir = scratch("unwritable");
    let scene = dir.join("scene.json");
    fs::write(&scene, GOOD).unwrap();
    let out = dir.join("no-such-folder/out.png");
    let o = shadekit(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("out.png"));
}
