//! A scene without a camera gets the automatic view: the bounding sphere of everything drawn,
//! framed from a fixed three-quarter angle, fully inside the image.

use shadekit::io::{parse_native, Limits};
use shadekit::render::{render, RenderOptions};
use std::path::Path;

#[test]
fn the_automatic_camera_frames_the_whole_scene() {
    let text = r##"{
      "size": [120, 80],
      "background": "#000000",
      "objects": [
        { "geometry": { "type": "BoxGeometry", "width": 2, "height": 1, "depth": 3 }, "position": [10, -4, 7] },
        { "geometry": { "type": "SphereGeometry", "radius": 0.5 }, "position": [13, -3, 6] }
      ]
    }"##;
    let scene = parse_native(text, Path::new("auto.json"), &Limits::default()).unwrap();
    assert!(scene.camera.is_none());
    let frame = render(&scene, &RenderOptions::default()).unwrap();
    let lit = |x: u32, y: u32| frame.pixel(x, y) != [0, 0, 0];
    let (w, h) = (frame.width, frame.height);
    let border = (0..w).any(|x| lit(x, 0) || lit(x, h - 1)) || (0..h).any(|y| lit(0, y) || lit(w - 1, y));
    assert!(!border, "the scene touches the image border");
    let covered = (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).filter(|&(x, y)| lit(x, y)).count();
    assert!(covered > (w * h / 20) as usize, "the scene covers only {covered} pixels");
    assert!(lit(w / 2, h / 2), "the centre of the view shows the scene");
}
