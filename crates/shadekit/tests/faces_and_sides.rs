//! Which faces draw and which way their normals face (SHADING.md §S, §T1.4): front faces are
//! counter-clockwise on screen; `side: back` draws only back faces with the normal negated;
//! `double` draws both; a mirrored object (negative determinant) keeps its outside outside.
//! Also: a non-finite shaded value is written black and counted, never written as garbage.

mod common;

use glam::{DMat4, DVec3, Vec3};
use shadekit::geometry::{Mesh, SphereGeometry};
use shadekit::image::Aov;
use shadekit::render::{render, RenderOptions};
use shadekit::scene::*;

fn lit_scene(side: Side, matrix: DMat4) -> Scene {
    let mut s = Scene::new();
    s.size = [96, 96];
    s.camera = Some(Camera {
        projection: Projection::Perspective { fov: 40.0, near: 0.1, far: 20.0, aspect: None, zoom: 1.0 },
        world: look_at_matrix(DVec3::new(0.0, 0.0, 4.0), DVec3::ZERO, DVec3::Y),
    });
    // Light from the upper right, level with the centre: the front lower left faces away.
    s.lights.push(Light {
        color: Vec3::ONE,
        intensity: 3.0,
        kind: LightKind::Directional { position: DVec3::new(3.0, 3.0, 0.0), target: DVec3::ZERO },
    });
    let mut m = Material::new(MaterialKind::Lambert);
    m.side = side;
    s.materials.push(m);
    s.geometries.push(SphereGeometry { width_segments: 48, height_segments: 24, ..Default::default() }.build());
    s.objects.push(Node::mesh(0, 0, matrix));
    s
}

fn brightness(frame: &shadekit::image::Frame, x: u32, y: u32) -> u8 {
    frame.pixel(x, y)[0]
}

#[test]
fn front_side_shows_the_lit_outside() {
    let f = render(&lit_scene(Side::Front, DMat4::IDENTITY), &RenderOptions::default()).unwrap();
    // Upper right of the sphere faces the light, lower left faces away.
    assert!(brightness(&f, 62, 34) > 150, "{}", brightness(&f, 62, 34));
    assert_eq!(brightness(&f, 34, 62), 0);
}

#[test]
fn back_side_shows_the_inside_with_negated_normals() {
    let f = render(&lit_scene(Side::Back, DMat4::IDENTITY), &RenderOptions::default()).unwrap();
    // We now see the far inner wall, with its normals negated to point inward (toward the
    // centre): at the lower left of the screen the wall faces up and right, toward the light,
    // and is lit; at the upper right it faces away.
    assert!(brightness(&f, 34, 62) > 100, "{}", brightness(&f, 34, 62));
    assert_eq!(brightness(&f, 62, 34), 0);
}

#[test]
fn double_side_from_outside_looks_like_front_side() {
    let front = render(&lit_scene(Side::Front, DMat4::IDENTITY), &RenderOptions::default()).unwrap();
    let double = render(&lit_scene(Side::Double, DMat4::IDENTITY), &RenderOptions::default()).unwrap();
    assert_eq!(front.color, double.color, "the front faces hide the back faces, which win no depth test");
}

#[test]
fn a_mirrored_object_keeps_its_outside_faces() {
    let plain = render(&lit_scene(Side::Front, DMat4::IDENTITY), &RenderOptions::default()).unwrap();
    let mirrored =
        render(&lit_scene(Side::Front, DMat4::from_scale(DVec3::new(-1.0, 1.0, 1.0))), &RenderOptions::default())
            .unwrap();
    // The mirror image of a sphere is the same sphere (up to float rounding of the vertices).
    let close = plain.color.iter().zip(&mirrored.color).filter(|(a, b)| a.abs_diff(**b) <= 2).count();
    assert!(close as f64 > 0.995 * plain.color.len() as f64, "{close} of {} channels agree", plain.color.len());
}

#[test]
fn a_point_light_on_a_vertex_gives_non_finite_pixels_written_black_and_counted() {
    let mut s = Scene::new();
    s.model = LightingModel::Textbook;
    s.size = [32, 32];
    s.camera = Some(common::front_orthographic_camera());
    // The light sits exactly on vertex 0: L = 0/0 there, and Gouraud spreads it over the face.
    s.lights.push(Light {
        color: Vec3::ONE,
        intensity: 1.0,
        kind: LightKind::Point {
            position: DVec3::new(-0.9, -0.9, 0.0),
            distance: 0.0,
            decay: 2.0,
            attenuation: [1.0, 0.0, 0.0],
        },
    });
    let mut m = Material::new(MaterialKind::Lambert);
    m.shading = Shading::Gouraud;
    s.materials.push(m);
    s.geometries.push(Mesh {
        positions: vec![Vec3::new(-0.9, -0.9, 0.0), Vec3::new(0.9, -0.9, 0.0), Vec3::new(0.0, 0.9, 0.0)],
        normals: Some(vec![Vec3::Z; 3]),
        indices: vec![0, 1, 2],
        ..Default::default()
    });
    s.objects.push(Node::mesh(0, 0, DMat4::IDENTITY));
    let f = render(&s, &RenderOptions { aovs: vec![Aov::Diffuse, Aov::Washout], ..Default::default() }).unwrap();
    assert!(f.report.non_finite_pixels > 100, "{}", f.report.non_finite_pixels);
    let (x, y) = f.report.non_finite_examples[0];
    assert_eq!(f.pixel(x, y), [0, 0, 0]);
    assert_eq!(f.pixel(16, 16), [0, 0, 0]);
    // Taller, over three bands of tiles: the examples are the first pixels in row order, the
    // same however many threads render the bands and in whatever order.
    s.size = [32, 160];
    let report = |threads| render(&s, &RenderOptions { threads: Some(threads), ..Default::default() }).unwrap().report;
    let one = report(1);
    assert_eq!(one.non_finite_examples.len(), 16);
    let mut sorted = one.non_finite_examples.clone();
    sorted.sort_by_key(|&(x, y)| (y, x));
    assert_eq!(one.non_finite_examples, sorted, "examples in row order");
    for threads in [2, 3] {
        assert_eq!(report(threads), one, "{threads} threads");
    }
}
