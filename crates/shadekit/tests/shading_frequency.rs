//! Shading frequency (SHADING.md §S), checked against closed forms computed here.
//!
//! One triangle faces an orthographic camera (so screen-space and perspective-correct weights
//! agree) with three different vertex normals, under one directional light, Lambert, textbook
//! model: Gouraud must give the barycentric blend of the three vertex colours, Phong the colour
//! of the blended, renormalised normal, flat the colour of the face normal everywhere. A
//! perspective variant checks that Gouraud weights are perspective-correct, using barycentrics
//! of the 3D ray–triangle intersection. Tolerance 1/255: the closed forms are f64, the
//! renderer f32.

use glam::{DMat4, DVec3, Vec3};
use shadekit::geometry::{IcosahedronGeometry, Mesh};
use shadekit::render::{render, RenderOptions};
use shadekit::scene::*;
use std::collections::HashSet;

const W: u32 = 64;
const H: u32 = 64;

/// Triangle corners (world = view + (0, 0, −5)); CCW seen from +Z.
const P: [[f64; 3]; 3] = [[-0.9, -0.8, 0.0], [0.9, -0.8, 0.0], [0.0, 0.9, 0.0]];

fn normals() -> [DVec3; 3] {
    [
        DVec3::new(-0.5, -0.3, 1.0).normalize(),
        DVec3::new(0.6, -0.2, 1.0).normalize(),
        DVec3::new(0.0, 0.7, 1.0).normalize(),
    ]
}

fn light() -> DVec3 {
    DVec3::new(0.3, 0.2, 1.0).normalize()
}

fn scene(shading: Shading, perspective: bool, with_normals: bool) -> Scene {
    let mut s = Scene::new();
    s.model = LightingModel::Textbook;
    s.size = [W, H];
    s.camera = Some(Camera {
        projection: if perspective {
            Projection::Perspective { fov: 24.0, near: 0.5, far: 20.0, aspect: None, zoom: 1.0 }
        } else {
            Projection::Orthographic { left: -1.0, right: 1.0, top: 1.0, bottom: -1.0, near: 0.1, far: 10.0, zoom: 1.0 }
        },
        world: look_at_matrix(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y),
    });
    s.lights.push(Light {
        color: Vec3::ONE,
        intensity: 1.0,
        kind: LightKind::Directional { position: light(), target: DVec3::ZERO },
    });
    let mut m = Material::new(MaterialKind::Lambert);
    m.shading = shading;
    s.materials.push(m);
    let mesh = Mesh {
        positions: P.iter().map(|p| Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32)).collect(),
        normals: with_normals.then(|| normals().iter().map(|n| n.as_vec3()).collect()),
        indices: vec![0, 1, 2],
        ..Default::default()
    };
    s.geometries.push(mesh);
    // Perspective variant: tilt the triangle so depth varies across it.
    let matrix = if perspective { DMat4::from_rotation_y(0.9) * DMat4::from_rotation_x(-0.5) } else { DMat4::IDENTITY };
    s.objects.push(Node::mesh(0, 0, matrix));
    s
}

fn byte(v: f64) -> i32 {
    (v.clamp(0.0, 1.0) * 255.0 + 0.5).floor() as i32
}

/// Barycentrics of the pixel centre's intersection with the (transformed) triangle, or None.
fn pixel_barycentrics(s: &Scene, x: u32, y: u32) -> Option<[f64; 3]> {
    let cam = s.camera.unwrap();
    let world = s.objects[0].matrix;
    let v: Vec<DVec3> = P.iter().map(|p| world.transform_point3(DVec3::from_array(*p))).collect();
    let ndc_x = (x as f64 + 0.5) / W as f64 * 2.0 - 1.0;
    let ndc_y = 1.0 - (y as f64 + 0.5) / H as f64 * 2.0;
    let (origin, dir) = match cam.projection {
        Projection::Orthographic { .. } => (DVec3::new(ndc_x, ndc_y, 5.0), DVec3::new(0.0, 0.0, -1.0)),
        Projection::Perspective { fov, .. } => {
            let t = (fov.to_radians() / 2.0).tan();
            (DVec3::new(0.0, 0.0, 5.0), DVec3::new(ndc_x * t, ndc_y * t, -1.0))
        }
    };
    // Möller–Trumbore.
    let (e1, e2) = (v[1] - v[0], v[2] - v[0]);
    let pv = dir.cross(e2);
    let det = e1.dot(pv);
    let tv = origin - v[0];
    let u = tv.dot(pv) / det;
    let qv = tv.cross(e1);
    let w = dir.dot(qv) / det;
    // Keep away from the edges, where fill-rule and snapping decide.
    let margin = 0.03;
    (u > margin && w > margin && u + w < 1.0 - margin).then_some([1.0 - u - w, u, w])
}

fn lambert(n: DVec3, world: &DMat4) -> f64 {
    let n = world.transform_vector3(n).normalize();
    n.dot(light()).max(0.0)
}

fn compare(shading: Shading, perspective: bool, expected: impl Fn([f64; 3]) -> f64) -> usize {
    compare_scene(&scene(shading, perspective, true), shading, perspective, expected)
}

fn compare_scene(s: &Scene, shading: Shading, perspective: bool, expected: impl Fn([f64; 3]) -> f64) -> usize {
    let s = s.clone();
    let frame = render(&s, &RenderOptions::default()).unwrap();
    let mut checked = 0;
    for y in 0..H {
        for x in 0..W {
            let Some(b) = pixel_barycentrics(&s, x, y) else { continue };
            let want = byte(expected(b));
            let got = frame.pixel(x, y)[0] as i32;
            assert!(
                (got - want).abs() <= 1,
                "{shading:?} perspective={perspective} pixel ({x},{y}): got {got}, closed form {want}"
            );
            checked += 1;
        }
    }
    assert!(checked > 300, "only {checked} pixels checked");
    checked
}

#[test]
fn gouraud_interpolates_the_vertex_colours() {
    let world = DMat4::IDENTITY;
    let vertex = normals().map(|n| lambert(n, &world));
    compare(Shading::Gouraud, false, |b| b[0] * vertex[0] + b[1] * vertex[1] + b[2] * vertex[2]);
}

#[test]
fn gouraud_back_faces_interpolate_the_colours_of_the_negated_normals() {
    // The triangle turned half a turn about Y shows the camera its back; double-sided, its
    // vertices are lit with their normals negated (SHADING.md §S).
    let mut s = scene(Shading::Gouraud, false, true);
    s.materials[0].side = Side::Double;
    s.objects[0].matrix = DMat4::from_rotation_y(std::f64::consts::PI);
    let world = s.objects[0].matrix;
    let vertex = normals().map(|n| lambert(-n, &world));
    assert!(vertex.iter().all(|&v| v > 0.3), "the negated normals face the light: {vertex:?}");
    compare_scene(&s, Shading::Gouraud, false, |b| b[0] * vertex[0] + b[1] * vertex[1] + b[2] * vertex[2]);
}

#[test]
fn a_gouraud_vertex_shared_by_a_front_and_a_back_face_is_lit_for_both() {
    // A quad folded along its diagonal past the view direction: one triangle faces the camera,
    // the other shows its back, and they share two vertices. Rendered as one mesh it must give
    // the picture of the two triangles as separate meshes (no vertex shared).
    let positions =
        [Vec3::new(-0.8, -0.8, 0.0), Vec3::new(0.8, 0.8, 0.0), Vec3::new(-0.8, 0.8, 0.0), Vec3::new(0.7, -0.7, -0.9)];
    let normals =
        [Vec3::new(-0.3, 0.2, 1.0), Vec3::new(0.4, 0.1, 1.0), Vec3::new(0.0, 0.6, 1.0), Vec3::new(0.5, -0.4, -1.0)]
            .map(|n| n.normalize());
    // (0, 1, 2) is counter-clockwise on screen (front), (0, 1, 3) clockwise (back).
    let triangles = [[0u32, 1, 2], [0, 1, 3]];
    let picture = |meshes: Vec<Mesh>| {
        let mut s = scene(Shading::Gouraud, false, true);
        s.materials[0].side = Side::Double;
        s.geometries.clear();
        s.objects.clear();
        for (i, mesh) in meshes.into_iter().enumerate() {
            s.geometries.push(mesh);
            s.objects.push(Node::mesh(i, 0, DMat4::IDENTITY));
        }
        render(&s, &RenderOptions::default()).unwrap()
    };
    let shared = picture(vec![Mesh {
        positions: positions.to_vec(),
        normals: Some(normals.to_vec()),
        indices: triangles.concat(),
        ..Default::default()
    }]);
    let separate = picture(
        triangles
            .iter()
            .map(|t| Mesh {
                positions: t.iter().map(|&i| positions[i as usize]).collect(),
                normals: Some(t.iter().map(|&i| normals[i as usize]).collect()),
                indices: vec![0, 1, 2],
                ..Default::default()
            })
            .collect(),
    );
    // Near each triangle's centroid (the back one lit by its third vertex's negated normal).
    for (x, y) in [(23, 23), (39, 39)] {
        assert!(shared.pixel(x, y).iter().any(|&c| c > 40), "pixel ({x}, {y}) unlit: {:?}", shared.pixel(x, y));
    }
    assert!(shared.color == separate.color, "shared vertices change the picture");
}

#[test]
fn gouraud_interpolation_is_perspective_correct() {
    let s = scene(Shading::Gouraud, true, true);
    let world = s.objects[0].matrix;
    let vertex = normals().map(|n| lambert(n, &world));
    compare(Shading::Gouraud, true, |b| b[0] * vertex[0] + b[1] * vertex[1] + b[2] * vertex[2]);
}

#[test]
fn phong_lights_the_interpolated_normal() {
    let n = normals();
    compare(Shading::Phong, false, |b| lambert(n[0] * b[0] + n[1] * b[1] + n[2] * b[2], &DMat4::IDENTITY));
}

#[test]
fn phong_and_gouraud_differ_inside_the_triangle() {
    let g = render(&scene(Shading::Gouraud, false, true), &RenderOptions::default()).unwrap();
    let p = render(&scene(Shading::Phong, false, true), &RenderOptions::default()).unwrap();
    assert_ne!(g.color, p.color);
}

#[test]
fn flat_uses_the_face_normal_everywhere() {
    // Face normal of a triangle in the z = 0 plane: +Z.
    compare(Shading::Flat, false, |_| DVec3::Z.dot(light()));
}

#[test]
fn a_mesh_without_normals_shades_flat_whatever_the_material_says() {
    let a = render(&scene(Shading::Phong, false, false), &RenderOptions::default()).unwrap();
    let b = render(&scene(Shading::Flat, false, true), &RenderOptions::default()).unwrap();
    assert_eq!(a.color, b.color);
}

/// Distinct colours over the object's pixels.
fn distinct_colours(model: LightingModel, kind: MaterialKind, with_point_light: bool) -> usize {
    let mut s = Scene::new();
    s.model = model;
    s.size = [96, 96];
    s.camera = Some(Camera {
        projection: Projection::Perspective { fov: 40.0, near: 0.1, far: 20.0, aspect: None, zoom: 1.0 },
        world: look_at_matrix(DVec3::new(0.0, 0.0, 3.2), DVec3::ZERO, DVec3::Y),
    });
    s.lights.push(Light {
        color: Vec3::ONE,
        intensity: 0.8,
        kind: LightKind::Directional { position: DVec3::new(1.0, 2.0, 3.0), target: DVec3::ZERO },
    });
    if with_point_light {
        s.lights.push(Light {
            color: Vec3::ONE,
            intensity: 2.0,
            kind: LightKind::Point {
                position: DVec3::new(0.5, 0.5, 1.5),
                distance: 0.0,
                decay: 2.0,
                attenuation: [1.0, 0.5, 0.0],
            },
        });
    }
    let mut m = Material::new(kind);
    m.shading = Shading::Flat;
    s.materials.push(m);
    s.geometries.push(IcosahedronGeometry::default().build());
    s.objects.push(Node::mesh(0, 0, DMat4::IDENTITY));
    let frame = render(&s, &RenderOptions::default()).unwrap();
    let background = [0u8, 0, 0];
    frame.color.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).filter(|p| *p != background).collect::<HashSet<_>>().len()
}

#[test]
fn textbook_flat_gives_each_face_one_colour_even_under_a_point_light() {
    // An icosahedron shows at most 20 faces (about 10 from one side).
    let n = distinct_colours(LightingModel::Textbook, MaterialKind::Phong, true);
    assert!(n <= 20, "{n} colours on a flat-shaded icosahedron");
}

#[test]
fn threejs_flat_lights_every_pixel_with_the_face_normal() {
    // Directional light only and no specular: constant per face.
    let n = distinct_colours(LightingModel::ThreeJs, MaterialKind::Lambert, false);
    assert!(n <= 20, "{n} colours");
    // A point light varies across each face, because three.js evaluates per pixel.
    let n = distinct_colours(LightingModel::ThreeJs, MaterialKind::Lambert, true);
    assert!(n > 100, "only {n} colours: the point light was not evaluated per pixel");
}
