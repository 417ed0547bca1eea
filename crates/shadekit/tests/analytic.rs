//! Analytic tests: scenes whose every pixel has a closed-form value.
//!
//! A finely tessellated unit sphere, seen by an orthographic camera down −Z and lit by one
//! directional light plus an ambient light, Phong shading. At the centre of a pixel at (x, y)
//! the exact surface normal is (x, y, √(1 − x² − y²)) and V = (0, 0, 1), so each model's value
//! can be written down with no renderer at all. The closed forms below are computed in f64,
//! independently of the library's shading code.
//!
//! Tolerance: 1/255 (one 8-bit step) per channel — the mesh is a 512×256-segment polygonal
//! sphere whose interpolated normals differ from the true sphere's by ~1e-5 rad, and the
//! renderer computes in f32; both are far below one step, which rounding can still reach.
//! Checked pixels: those whose whole footprint lies within radius 0.97 of the centre; at the
//! silhouette the normal of the polygonal sphere departs from the analytic one at grazing angles.

use glam::{DMat4, DVec3, Vec3};
use shadekit::geometry::SphereGeometry;
use shadekit::render::{render, RenderOptions};
use shadekit::scene::{
    look_at_matrix, Camera, Light, LightKind, LightingModel, Material, MaterialKind, Node, Projection, Scene,
};

const SIZE: u32 = 160;
const EXTENT: f64 = 1.1;
const COLOR: [f64; 3] = [0.8, 0.5, 0.3];
const SPECULAR: [f64; 3] = [0.6, 0.6, 0.6];
const SHININESS: f64 = 20.0;
const AMBIENT: f64 = 0.15;
const LIGHT_INTENSITY: f64 = 0.9;

fn light_dir() -> DVec3 {
    DVec3::new(1.0, 1.0, 2.0).normalize()
}

fn sphere_scene(model: LightingModel) -> Scene {
    let mut scene = Scene::new();
    scene.model = model;
    scene.size = [SIZE, SIZE];
    scene.camera = Some(Camera {
        projection: Projection::Orthographic {
            left: -EXTENT,
            right: EXTENT,
            top: EXTENT,
            bottom: -EXTENT,
            near: 0.1,
            far: 10.0,
            zoom: 1.0,
        },
        world: look_at_matrix(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y),
    });
    scene.lights.push(Light { color: Vec3::ONE, intensity: AMBIENT as f32, kind: LightKind::Ambient });
    scene.lights.push(Light {
        color: Vec3::ONE,
        intensity: LIGHT_INTENSITY as f32,
        kind: LightKind::Directional { position: light_dir() * 3.0, target: DVec3::ZERO },
    });
    let mut m = Material::new(MaterialKind::Phong);
    m.color = Vec3::new(COLOR[0] as f32, COLOR[1] as f32, COLOR[2] as f32);
    m.specular = Vec3::new(SPECULAR[0] as f32, SPECULAR[1] as f32, SPECULAR[2] as f32);
    m.shininess = SHININESS as f32;
    scene.materials.push(m);
    scene.geometries.push(SphereGeometry { width_segments: 512, height_segments: 256, ..Default::default() }.build());
    scene.objects.push(Node::mesh(0, 0, DMat4::IDENTITY));
    scene
}

fn textbook_closed_form(n: DVec3) -> [f64; 3] {
    let l = light_dir();
    let v = DVec3::Z;
    let nl = n.dot(l);
    let r = 2.0 * nl * n - l;
    let spec = if nl > 0.0 { r.dot(v).max(0.0).powf(SHININESS) } else { 0.0 };
    std::array::from_fn(|c| {
        AMBIENT * COLOR[c] + COLOR[c] * LIGHT_INTENSITY * nl.max(0.0) + SPECULAR[c] * LIGHT_INTENSITY * spec
    })
}

fn srgb_decode(c: f64) -> f64 {
    if c < 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn srgb_encode(c: f64) -> f64 {
    if c <= 0.0031308 {
        12.92 * c
    } else {
        1.055 * c.powf(0.41666) - 0.055
    }
}

fn threejs_closed_form(n: DVec3) -> [f64; 3] {
    let pi = std::f64::consts::PI;
    let l = light_dir();
    let v = DVec3::Z;
    let h = (l + v).normalize();
    let nl = n.dot(l).clamp(0.0, 1.0);
    let nh = n.dot(h).clamp(0.0, 1.0);
    let vh = v.dot(h).clamp(0.0, 1.0);
    let fresnel = ((-5.55473 * vh - 6.98316) * vh).exp2();
    std::array::from_fn(|c| {
        let base = srgb_decode(COLOR[c]);
        let f0 = srgb_decode(SPECULAR[c]);
        let f = f0 * (1.0 - fresnel) + fresnel;
        let diffuse = nl * LIGHT_INTENSITY * base / pi;
        let ambient = AMBIENT * base / pi;
        let specular = nl * LIGHT_INTENSITY * f * (SHININESS + 2.0) / (8.0 * pi) * nh.powf(SHININESS);
        srgb_encode(ambient + diffuse + specular)
    })
}

fn check(model: LightingModel, closed_form: fn(DVec3) -> [f64; 3]) {
    let frame = render(&sphere_scene(model), &RenderOptions::default()).expect("renders");
    let pixel = 2.0 * EXTENT / SIZE as f64;
    let (mut checked, mut worst) = (0, 0i32);
    for y in 0..SIZE {
        for x in 0..SIZE {
            let cx = -EXTENT + (x as f64 + 0.5) * pixel;
            let cy = EXTENT - (y as f64 + 0.5) * pixel;
            // Farthest corner of the footprint from the centre.
            let far = ((cx.abs() + pixel / 2.0).powi(2) + (cy.abs() + pixel / 2.0).powi(2)).sqrt();
            if far > 0.97 {
                continue;
            }
            let n = DVec3::new(cx, cy, (1.0 - cx * cx - cy * cy).sqrt());
            let expected = closed_form(n).map(|c| (c.clamp(0.0, 1.0) * 255.0 + 0.5).floor() as i32);
            let got = frame.pixel(x, y);
            for c in 0..3 {
                let d = (got[c] as i32 - expected[c]).abs();
                worst = worst.max(d);
                assert!(d <= 1, "{model:?} pixel ({x}, {y}) channel {c}: got {:?}, closed form {:?}", got, expected);
            }
            checked += 1;
        }
    }
    assert!(checked > 15_000, "only {checked} pixels checked");
    eprintln!("{model:?}: {checked} pixels within 1/255 of the closed form (worst {worst})");
}

#[test]
fn textbook_phong_sphere_matches_the_closed_form() {
    check(LightingModel::Textbook, textbook_closed_form);
}

#[test]
fn threejs_phong_sphere_matches_the_closed_form() {
    check(LightingModel::ThreeJs, threejs_closed_form);
}

#[test]
fn background_outside_the_sphere() {
    let mut scene = sphere_scene(LightingModel::ThreeJs);
    scene.background = Vec3::new(0.2, 0.4, 0.6);
    let frame = render(&scene, &RenderOptions::default()).unwrap();
    assert_eq!(frame.pixel(0, 0), [51, 102, 153]);
}

#[test]
fn normal_and_depth_aovs_match_the_sphere() {
    use shadekit::image::{Aov, Pixels};
    let options = RenderOptions { aovs: vec![Aov::Normal, Aov::Depth], ..Default::default() };
    let frame = render(&sphere_scene(LightingModel::Textbook), &options).unwrap();
    let (Some(Pixels::Rgb8(normal)), Some(Pixels::Gray16(depth))) = (frame.aov(Aov::Normal), frame.aov(Aov::Depth))
    else {
        panic!("AOVs missing")
    };
    let pixel = 2.0 * EXTENT / SIZE as f64;
    let mut checked = 0;
    for y in (0..SIZE).step_by(3) {
        for x in (0..SIZE).step_by(3) {
            let cx = -EXTENT + (x as f64 + 0.5) * pixel;
            let cy = EXTENT - (y as f64 + 0.5) * pixel;
            let i = (y * SIZE + x) as usize;
            if cx * cx + cy * cy > 0.9 {
                if cx * cx + cy * cy > 1.1 {
                    assert_eq!(depth[i], 0, "background depth is 0");
                    assert_eq!(&normal[i * 3..i * 3 + 3], &[0, 0, 0], "background normal is 0");
                }
                continue;
            }
            let z = (1.0 - cx * cx - cy * cy).sqrt();
            // View space: the camera sits at z = 5 looking down −Z, so the normal is unchanged.
            let want_n = [cx, cy, z].map(|c| ((c / 2.0 + 0.5) * 255.0 + 0.5).floor() as i32);
            for c in 0..3 {
                assert!((normal[i * 3 + c] as i32 - want_n[c]).abs() <= 1, "normal at ({x},{y})");
            }
            // Depth: view-space distance along −Z, near 0.1 → 0, far 10 → 65535.
            let want_d = ((5.0 - z - 0.1) / 9.9 * 65535.0 + 0.5).floor() as i32;
            assert!((depth[i] as i32 - want_d).abs() <= 2, "depth at ({x},{y}): {} vs {want_d}", depth[i]);
            checked += 1;
        }
    }
    assert!(checked > 1000);
}
