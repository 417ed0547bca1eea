//! `shadekit render` and `info` on three.js JSON scenes (`scene.toJSON()`): the image size from the
//! camera's aspect, `--camera`, loader warnings on stderr with exit code 0, and a bad camera name
//! as a one-line error with exit code 2.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn shadekit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shadekit")).args(args).output().expect("runs shadekit")
}

/// A three.js-written fixture of the library's tests: cameras "wide" (aspect 2, the first) and
/// "tall" (aspect 0.8), and a Line and Points that we do not draw (two warnings).
fn extras() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../shadekit/tests/fixtures/threejs/extras.json")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("shadekit-threejs-cli-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn renders_800_wide_at_the_camera_aspect_and_prints_warnings() {
    let dir = scratch("size");
    let out = dir.join("wide.png");
    let o = shadekit(&["render", extras().to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (w, h, pixels) = shadekit::image::read_png_rgb8(&out).unwrap();
    assert_eq!((w, h), (800, 400), "800 × round(800 / 2)");
    assert!(pixels.iter().any(|&b| b != 0), "something is drawn");
    // The loader's warnings: one line each, naming the file and the JSON pointer.
    let err = stderr(&o);
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 2, "{err}");
    assert!(
        lines[0].starts_with("warning: ") && lines[0].contains("extras.json: at /object/children/8: Line"),
        "{err}"
    );
    assert!(lines[1].starts_with("warning: ") && lines[1].contains("Points is not supported"), "{err}");
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn camera_picks_a_named_camera_and_size_still_overrides() {
    let dir = scratch("camera");
    let out = dir.join("tall.png");
    let o = shadekit(&["render", extras().to_str().unwrap(), "--camera", "tall", "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (w, h, _) = shadekit::image::read_png_rgb8(&out).unwrap();
    assert_eq!((w, h), (800, 1000), "800 × round(800 / 0.8)");

    let o = shadekit(&[
        "render",
        "--size",
        "64x48",
        extras().to_str().unwrap(),
        "--camera",
        "tall",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (w, h, _) = shadekit::image::read_png_rgb8(&out).unwrap();
    assert_eq!((w, h), (64, 48), "--size overrides the camera's aspect");
    let _ = fs::remove_dir_all(&dir);
}

/// A camera whose aspect leaves no pixel row at the default 800-pixel width: refused, in one
/// line naming the file and the field, unless `--size` gives the image size.
#[test]
fn an_aspect_without_a_default_size_needs_size() {
    let dir = scratch("aspect");
    let mut doc: serde_json::Value = serde_json::from_str(&fs::read_to_string(extras()).unwrap()).unwrap();
    let wide = doc["object"]["children"]
        .as_array_mut()
        .unwrap()
        .iter_mut()
        .find(|c| c["name"] == "wide")
        .expect("the fixture's first camera");
    wide["aspect"] = serde_json::json!(2000);
    let input = dir.join("flat.json");
    fs::write(&input, doc.to_string()).unwrap();
    let out = dir.join("flat.png");
    let o = shadekit(&["render", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("flat.json: at /object/children/") && err.contains("aspect 2000 at the default width"),
        "{err}"
    );
    assert!(!out.exists(), "no output on error");

    let o = shadekit(&["render", input.to_str().unwrap(), "--size", "200x20", "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (w, h, _) = shadekit::image::read_png_rgb8(&out).unwrap();
    assert_eq!((w, h), (200, 20));
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn unknown_camera_name_is_one_line_and_exit_2() {
    let dir = scratch("bad-camera");
    let out = dir.join("x.png");
    let o = shadekit(&["render", extras().to_str().unwrap(), "--camera", "nope", "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("error: ") && err.contains("extras.json: at /object: "), "{err}");
    assert!(err.contains("no camera named \"nope\" (cameras: \"wide\", \"tall\")"), "{err}");
    assert!(!out.exists(), "no output on failure");

    // On a native scene, --camera is bad input too.
    let native = dir.join("native.json");
    fs::write(&native, r#"{ "objects": [] }"#).unwrap();
    let o = shadekit(&["render", native.to_str().unwrap(), "--camera", "main", "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("a native scene has one camera"), "{}", stderr(&o));
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn info_lists_the_cameras() {
    let o = shadekit(&["info", extras().to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("size:      800x400"), "{text}");
    assert!(text.contains("cameras:   2"), "{text}");
    assert!(text.contains("* \"wide\" PerspectiveCamera at /object/children/0"), "{text}");
    assert!(text.contains("  \"tall\" PerspectiveCamera at /object/children/1"), "{text}");
    assert_eq!(stderr(&o).lines().filter(|l| l.starts_with("warning: ")).count(), 2);
}
