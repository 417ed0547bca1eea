//! Native twins of parity-suite scenes: `fixtures/suite-twins/NAME.json` is the native scene
//! (DESIGN.md §4) that says what `parity/scenes/NAME.json` — written by three.js's `toJSON()` in
//! `parity/generate-scenes.mjs` — says. shadekit must render the two byte-identically: the two
//! loaders build the same matrices (three.js's compose, lookAt and Euler paths, in f64), colours
//! and lights, so the formats are interchangeable. Different draw orders (file order versus
//! three.js's material-then-depth sort) do not matter here, since no two objects tie in depth.

use shadekit::io::{load, Limits};
use shadekit::render::{render, RenderOptions};
use std::path::Path;

fn check(name: &str) {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let native = load(&here.join(format!("tests/fixtures/suite-twins/{name}.json")), &Limits::default()).unwrap();
    let threejs = load(&here.join(format!("../../parity/scenes/{name}.json")), &Limits::default()).unwrap();
    let options = RenderOptions { size: Some([640, 480]), ..Default::default() };
    let a = render(&native, &options).unwrap();
    let b = render(&threejs, &options).unwrap();
    let background = a.pixel(0, 0);
    let drawn = a.color.chunks_exact(3).filter(|p| *p != background).count();
    assert!(drawn > 10_000, "{name}: only {drawn} pixels drawn");
    let differing = a.color.chunks_exact(3).zip(b.color.chunks_exact(3)).filter(|(x, y)| x != y).count();
    assert_eq!(differing, 0, "{name}: {differing} pixels differ between the native twin and the three.js JSON");
}

#[test]
fn directional_phong() {
    check("directional-phong");
}

#[test]
fn spot_penumbra05() {
    check("spot-penumbra05");
}

#[test]
fn nested_groups() {
    check("nested-groups");
}

#[test]
fn ortho_zoom() {
    check("ortho-zoom");
}
