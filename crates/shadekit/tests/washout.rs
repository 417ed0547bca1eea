//! The lecture's washout quiz (SHADING.md §A.4), rendered: `examples/scenes/washout.json` sets
//! up a square, seen head-on by an orthographic camera under a head-on directional light, whose
//! four components are exactly the quiz's (8-bit units): ambient (128, 64, 0), diffuse
//! (32, 200, 0), specular (128, 10, 0), emitted (0, 0, 255). Their sum (288, 274, 255) clips to
//! white, with red and green — not blue, which is exactly 255 — marked in the washout AOV.

use shadekit::image::{Aov, Frame, Pixels};
use shadekit::io::{load, Limits};
use shadekit::render::{render, RenderOptions};
use std::path::Path;

fn rgb(frame: &Frame, aov: Aov, x: u32, y: u32) -> [u8; 3] {
    let Some(Pixels::Rgb8(p)) = frame.aov(aov) else { panic!("{aov} missing") };
    let i = 3 * (y * frame.width + x) as usize;
    [p[i], p[i + 1], p[i + 2]]
}

#[test]
fn the_quiz_washes_out_to_white_with_red_and_green_marked() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/scenes/washout.json");
    let scene = load(&path, &Limits::default()).unwrap();
    let options = RenderOptions {
        aovs: vec![Aov::Ambient, Aov::Diffuse, Aov::Specular, Aov::Emissive, Aov::Washout],
        ..Default::default()
    };
    let frame = render(&scene, &options).unwrap();
    // The square spans x ∈ [−1.8, −0.2] of the 4-unit-wide view: pixel (120, 120) is its centre.
    let (x, y) = (120, 120);
    assert_eq!(rgb(&frame, Aov::Ambient, x, y), [128, 64, 0]);
    assert_eq!(rgb(&frame, Aov::Diffuse, x, y), [32, 200, 0]);
    assert_eq!(rgb(&frame, Aov::Specular, x, y), [128, 10, 0]);
    assert_eq!(rgb(&frame, Aov::Emissive, x, y), [0, 0, 255]);
    assert_eq!(frame.pixel(x, y), [255, 255, 255], "the sum clips to white");
    assert_eq!(rgb(&frame, Aov::Washout, x, y), [255, 255, 0], "red and green washed out, blue exactly 1 is not");
    // Background: 0 in every AOV.
    assert_eq!(rgb(&frame, Aov::Washout, 2, 2), [0, 0, 0]);
    assert_eq!(rgb(&frame, Aov::Ambient, 2, 2), [0, 0, 0]);
    assert_eq!(frame.pixel(2, 2), [0x20, 0x20, 0x20]);
}
