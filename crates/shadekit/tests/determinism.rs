//! Determinism: the same scene gives the same bytes on 1 thread and on many — the final image,
//! every AOV and the float layers. The work split (tiles, draws) and merge order are fixed, so
//! the thread count can only change timing.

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
