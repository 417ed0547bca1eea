//! Determinism: the same scene gives the same bytes on 1 thread and on many — the final image,
//! every AOV and the float layers. The merge order is fixed and the work split (set-up's chunks
//! are sized by the thread count: see `render::geometry_pass`) changes no pixel, so the thread
//! count can only change timing.

mod common;

use shadekit::image::Aov;
use shadekit::io::{load, Limits};
use shadekit::render::{render, RenderOptions, Renderer};
use std::path::Path;

#[test]
fn demo_is_byte_identical_on_one_and_many_threads() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for name in ["demo", "lights"] {
        let scene = load(&repo.join(format!("examples/scenes/{name}.json")), &Limits::default()).unwrap();
        let options = |threads| RenderOptions {
            threads: Some(threads),
            aovs: Aov::ALL.to_vec(),
            float_layers: true,
            ..Default::default()
        };
        let one = render(&scene, &options(1)).unwrap();
        for threads in [2, 3, 8] {
            let many = render(&scene, &options(threads)).unwrap();
            assert!(one.color == many.color, "{name}: final image differs between 1 and {threads} threads");
            assert_eq!(one.aovs.len(), Aov::ALL.len());
            for ((aov, a), (_, b)) in one.aovs.iter().zip(&many.aovs) {
                assert!(a == b, "{name}: AOV {aov} differs between 1 and {threads} threads");
            }
            for (a, b) in one.float_layers.iter().zip(&many.float_layers) {
                assert!(
                    a.data.iter().map(|v| v.to_bits()).eq(b.data.iter().map(|v| v.to_bits())),
                    "{name}: float layer {} differs",
                    a.name
                );
            }
        }
    }
}

#[test]
fn rendering_into_a_used_frame_gives_the_bytes_of_a_fresh_render() {
    // A frame left by another scene, size and set of AOVs must not leak into the next one:
    // AOVs and float layers are only written where a surface is.
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let demo = load(&repo.join("examples/scenes/demo.json"), &Limits::default()).unwrap();
    let lights = load(&repo.join("examples/scenes/lights.json"), &Limits::default()).unwrap();
    let all = RenderOptions { aovs: Aov::ALL.to_vec(), float_layers: true, ..Default::default() };
    let mut frame = Renderer::new(&lights, all.clone()).unwrap().render();
    for options in [
        all.clone(),
        RenderOptions { aovs: vec![Aov::Depth, Aov::Normal], ..Default::default() },
        RenderOptions { size: Some([123, 45]), ..all.clone() },
        RenderOptions::default(),
    ] {
        let renderer = Renderer::new(&demo, options).unwrap();
        renderer.render_into(&mut frame);
        assert!(frame == renderer.render(), "render_into differs from render");
    }
}

#[test]
fn the_colour_image_does_not_depend_on_the_other_layers_asked_for() {
    // A colour-only frame keeps no view positions or normals for its Gouraud draws (their
    // vertex lighting recomputes them) and interpolates none per pixel: the same bytes.
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for name in ["demo", "shading-modes"] {
        let scene = load(&repo.join(format!("examples/scenes/{name}.json")), &Limits::default()).unwrap();
        let colour_only = render(&scene, &RenderOptions::default()).unwrap();
        for options in [
            RenderOptions { aovs: Aov::ALL.to_vec(), ..Default::default() },
            RenderOptions { float_layers: true, ..Default::default() },
        ] {
            assert!(render(&scene, &options).unwrap().color == colour_only.color, "{name}");
        }
    }
}

#[test]
fn gouraud_pixels_without_emission_encode_the_same_whether_the_term_is_interpolated_or_not() {
    // A colour-only frame gives Gouraud pixels of a material that emits nothing +0 as their
    // emitted term instead of interpolating its zero planes (±0): no byte may change, also where
    // the other terms are all zero (no light, or only one from behind), in both models.
    use glam::{DVec3, Vec3};
    use shadekit::scene::{LightKind, LightingModel, Shading};
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let base = load(&repo.join("examples/scenes/shading-modes.json"), &Limits::default()).unwrap();
    for model in [LightingModel::ThreeJs, LightingModel::Textbook] {
        for lights in ["as given", "none", "from behind"] {
            let mut scene = base.clone();
            scene.model = model;
            for m in scene.materials.iter_mut() {
                (m.shading, m.emissive) = (Shading::Gouraud, Vec3::ZERO);
            }
            match lights {
                "none" => scene.lights.clear(),
                "from behind" => {
                    scene.lights.retain(|l| matches!(l.kind, LightKind::Directional { .. }));
                    for l in scene.lights.iter_mut() {
                        l.kind = LightKind::Directional { position: DVec3::new(0.0, 0.0, -10.0), target: DVec3::ZERO };
                    }
                }
                _ => {}
            }
            let colour_only = render(&scene, &RenderOptions::default()).unwrap();
            let with_layers =
                render(&scene, &RenderOptions { aovs: Aov::ALL.to_vec(), float_layers: true, ..Default::default() })
                    .unwrap();
            assert!(colour_only.color == with_layers.color, "{model:?}, lights {lights}");
            assert_eq!(colour_only.report, with_layers.report, "{model:?}, lights {lights}");
        }
    }
}

#[test]
fn frames_that_reuse_the_last_frames_buffers_are_the_same_bytes() {
    // A renderer reuses each frame's vertex outputs and triangle chunks for the next.
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scene = load(&repo.join("examples/scenes/demo.json"), &Limits::default()).unwrap();
    for options in
        [RenderOptions::default(), RenderOptions { aovs: Aov::ALL.to_vec(), float_layers: true, ..Default::default() }]
    {
        let renderer = Renderer::new(&scene, options).unwrap();
        let first = renderer.render();
        for _ in 0..3 {
            assert!(renderer.render() == first);
        }
    }
}

#[test]
fn tiles_without_triangles_show_the_background_in_every_layer() {
    use glam::{DMat4, Vec3};
    use shadekit::geometry::Mesh;
    use shadekit::scene::*;
    // A small triangle in the middle of a 300×300 image: most of the 25 tiles are empty.
    let mut s = Scene::new();
    s.size = [300, 300];
    s.background = Vec3::new(0.2, 0.4, 0.6);
    s.camera = Some(common::front_orthographic_camera());
    s.materials.push(Material::new(MaterialKind::Basic));
    s.geometries.push(Mesh {
        positions: vec![Vec3::new(-0.1, -0.1, 0.0), Vec3::new(0.1, -0.1, 0.0), Vec3::new(0.0, 0.1, 0.0)],
        indices: vec![0, 1, 2],
        ..Default::default()
    });
    s.objects.push(Node::mesh(0, 0, DMat4::IDENTITY));
    let frame = render(&s, &RenderOptions { float_layers: true, ..Default::default() }).unwrap();
    let linear = shadekit::color::srgb_to_linear_rgb(s.background);
    let rgb = &frame.float_layers[0];
    assert_eq!(rgb.name, "rgb");
    let corner_pixels = [(0, 0), (299, 0), (0, 299), (299, 299), (10, 150), (290, 150)];
    for (x, y) in corner_pixels {
        let i = (y * 300 + x) as usize;
        assert_eq!(frame.color[i * 3..i * 3 + 3], [51, 102, 153], "colour at ({x}, {y})");
        assert_eq!(rgb.data[i * 3..i * 3 + 3], linear.to_array(), "rgb layer at ({x}, {y})");
    }
    let centre = (150 * 300 + 150) * 3;
    assert_eq!(frame.color[centre..centre + 3], [255, 255, 255], "the triangle is drawn");
}

#[test]
fn the_exr_file_is_the_same_bytes_every_time() {
    // The blocks are compressed in parallel; they must still be written in a fixed order.
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scene = load(&repo.join("examples/scenes/demo.json"), &Limits::default()).unwrap();
    let frame = render(&scene, &RenderOptions { float_layers: true, ..Default::default() }).unwrap();
    let dir = std::env::temp_dir().join(format!("shadekit-exr-bytes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let files: Vec<Vec<u8>> = (0..4)
        .map(|i| {
            let path = dir.join(format!("{i}.exr"));
            frame.write_exr(&path).unwrap();
            std::fs::read(&path).unwrap()
        })
        .collect();
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(files.windows(2).all(|w| w[0] == w[1]), "the EXR bytes differ between writes");
}
