//! `RenderOptions::time_stages`: each stage of a frame timed, for `shadekit bench` — and only
//! when asked (no clock is read otherwise), and without changing a pixel.

use shadekit::io::{load, Limits};
use shadekit::render::{RenderOptions, Renderer, StageTimes};
use std::path::Path;
use std::time::Duration;

#[test]
fn stages_are_timed_only_when_asked_and_change_no_pixel() {
    // Flat, Gouraud and Phong spheres: every stage has work, vertex lighting included.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/scenes/shading-modes.json");
    let scene = load(&path, &Limits::default()).unwrap();
    let untimed = Renderer::new(&scene, RenderOptions { threads: Some(2), ..Default::default() }).unwrap();
    let timed =
        Renderer::new(&scene, RenderOptions { threads: Some(2), time_stages: true, ..Default::default() }).unwrap();
    assert_eq!(timed.stage_times(), StageTimes::default(), "nothing before the first frame");

    let frame = untimed.render();
    assert_eq!(untimed.stage_times(), StageTimes::default());
    assert_eq!(timed.render(), frame);

    let t = timed.stage_times();
    for (name, stage) in
        [("vertex", t.vertex), ("setup", t.setup), ("vertex_lighting", t.vertex_lighting), ("tiles", t.tiles)]
    {
        assert!(stage > Duration::ZERO, "{name}: {t:?}");
    }
    assert!(t.vertex + t.setup + t.vertex_lighting + t.binning + t.tiles <= t.total, "{t:?}");
    // The last frame's: a second frame replaces them.
    timed.render();
    assert_ne!(timed.stage_times(), t);
}
