//! Near-plane and camera-plane handling, through full renders of scenes built in Rust.
//!
//! DESIGN.md §3: triangles are clipped against the near (and far) plane in homogeneous space
//! before the divide, so no vertex with w ≤ 0 is ever projected. The visible consequences
//! tested here:
//!
//! - a triangle crossing the camera plane draws exactly its part in front of the camera (checked
//!   against a ray-cast reference, pixel by pixel) and no mirrored "ghost" of the part behind;
//! - a floor passing under and behind the camera reaches the horizon, with background above;
//! - a camera inside a closed box sees the box in every pixel when back faces draw, and nothing
//!   when only front faces (pointing outward) draw;
//! - geometry entirely behind the camera, nearer than the near plane or beyond the far plane
//!   draws nothing;
//! - no pixel of any of these is non-finite (`RenderReport::non_finite_pixels == 0`).
//!
//! The reference is a pinhole ray cast in f64 through each pixel centre. Pixels where the ray
//! cast is not robust — its answer changes within ±0.35 px of the centre, i.e. an edge passes
//! through the pixel — are left out of the comparison; every other pixel must match exactly.

use glam::{DMat4, DVec3, Mat4, Vec3, Vec4};
use shadekit::geometry::{BoxGeometry, Mesh, PlaneGeometry, SphereGeometry};
use shadekit::image::Frame;
use shadekit::raster::coverage::coverage_counts;
use shadekit::render::{render, RenderOptions};
use shadekit::scene::{
    look_at_matrix, Camera, Light, LightKind, Material, MaterialKind, Node, Projection, Scene, Side,
};
use std::f64::consts::FRAC_PI_2;

/// Background: sRGB (0.2, 0.4, 0.6), written unchanged as bytes.
const SKY: [u8; 3] = [51, 102, 153];
const WHITE: [u8; 3] = [255, 255, 255];

fn sky() -> Vec3 {
    Vec3::new(0.2, 0.4, 0.6)
}

#[derive(Clone, Copy)]
struct View {
    eye: DVec3,
    target: DVec3,
    up: DVec3,
    fov: f64,
    near: f64,
    far: f64,
    width: u32,
    height: u32,
}

impl View {
    fn camera(&self) -> Camera {
        Camera {
            projection: Projection::Perspective {
                fov: self.fov,
                near: self.near,
                far: self.far,
                aspect: None,
                zoom: 1.0,
            },
            world: look_at_matrix(self.eye, self.target, self.up),
        }
    }

    /// World-space direction through image point (sx, sy) (pixels, y down), scaled so that its
    /// view-space z is −1: a hit at parameter t lies at view depth t.
    fn ray(&self, sx: f64, sy: f64) -> DVec3 {
        let aspect = self.width as f64 / self.height as f64;
        let tan_half = (self.fov.to_radians() * 0.5).tan();
        let nx = sx / self.width as f64 * 2.0 - 1.0;
        let ny = 1.0 - sy / self.height as f64 * 2.0;
        self.camera().world.transform_vector3(DVec3::new(nx * tan_half * aspect, ny * tan_half, -1.0))
    }

    /// Reference visibility of pixel (x, y): `Some(hit)` when the ray cast through the centre
    /// and through four points ±0.35 px around it agree, `None` when an edge passes nearby.
    /// `hit(origin, dir)` returns the ray parameter of the nearest surface point, if any; it
    /// counts only between the near and far planes.
    fn reference(&self, x: u32, y: u32, hit: &dyn Fn(DVec3, DVec3) -> Option<f64>) -> Option<bool> {
        let offsets = [(0.0, 0.0), (-0.35, -0.35), (0.35, -0.35), (-0.35, 0.35), (0.35, 0.35)];
        let mut answers = offsets.iter().map(|(ox, oy)| {
            let d = self.ray(x as f64 + 0.5 + ox, y as f64 + 0.5 + oy);
            hit(self.eye, d).is_some_and(|t| t >= self.near && t <= self.far)
        });
        let first = answers.next().unwrap();
        answers.all(|a| a == first).then_some(first)
    }

    /// Where a world point lands on screen if divided by w *without clipping* (what a renderer
    /// that skipped near clipping would do, mirroring points behind the camera).
    fn naive_project(&self, p: DVec3) -> (f64, f64) {
        let cam = self.camera();
        let clip = cam.projection_matrix(self.width as f64 / self.height as f64) * cam.view_matrix() * p.extend(1.0);
        let (nx, ny) = (clip.x / clip.w, clip.y / clip.w);
        ((nx + 1.0) * self.width as f64 / 2.0, (1.0 - ny) * self.height as f64 / 2.0)
    }
}

/// Möller–Trumbore, both sides: the ray parameter of the hit, if the ray meets the triangle.
fn ray_triangle(o: DVec3, d: DVec3, tri: [DVec3; 3]) -> Option<f64> {
    let e1 = tri[1] - tri[0];
    let e2 = tri[2] - tri[0];
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return None;
    }
    let s = o - tri[0];
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = d.dot(q) / det;
    let t = e2.dot(q) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0).then_some(t)
}

fn triangle_mesh(tri: [DVec3; 3]) -> Mesh {
    Mesh { positions: tri.iter().map(|p| p.as_vec3()).collect(), indices: vec![0, 1, 2], ..Default::default() }
}

fn material(kind: MaterialKind, side: Side) -> Material {
    let mut m = Material::new(kind);
    m.color = Vec3::ONE;
    m.side = side;
    m
}

fn scene(view: &View) -> Scene {
    let mut s = Scene::new();
    s.size = [view.width, view.height];
    s.background = sky();
    s.camera = Some(view.camera());
    s
}

/// Adds `mesh` with `material` under `matrix`.
fn add(scene: &mut Scene, mesh: Mesh, material: Material, matrix: DMat4) {
    scene.geometries.push(mesh);
    scene.materials.push(material);
    scene.objects.push(Node::mesh(scene.geometries.len() - 1, scene.materials.len() - 1, matrix));
}

/// Renders and checks that every value was finite.
fn render_finite(scene: &Scene, what: &str) -> Frame {
    let frame = render(scene, &RenderOptions::default()).unwrap_or_else(|e| panic!("{what}: render failed: {e}"));
    assert_eq!(
        frame.report.non_finite_pixels, 0,
        "{what}: non-finite pixels at {:?}",
        frame.report.non_finite_examples
    );
    assert_eq!(frame.color.len(), (frame.width * frame.height * 3) as usize);
    frame
}

fn count(frame: &Frame, colour: [u8; 3]) -> usize {
    frame.color.chunks_exact(3).filter(|p| **p == colour).count()
}

fn assert_every_pixel(frame: &Frame, colour: [u8; 3], what: &str) {
    for y in 0..frame.height {
        for x in 0..frame.width {
            assert_eq!(frame.pixel(x, y), colour, "{what}: pixel ({x}, {y})");
        }
    }
}

/// Compares a render of white-on-sky geometry with the ray-cast reference at every robust
/// pixel. Returns (robust covered, robust uncovered, ambiguous) pixel counts.
fn assert_matches_reference(
    frame: &Frame,
    view: &View,
    hit: &dyn Fn(DVec3, DVec3) -> Option<f64>,
    what: &str,
) -> (usize, usize, usize) {
    let (mut inside, mut outside, mut ambiguous) = (0, 0, 0);
    for y in 0..view.height {
        for x in 0..view.width {
            let got = frame.pixel(x, y);
            assert!(
                got == WHITE || got == SKY,
                "{what}: pixel ({x}, {y}) is {got:?}, neither the surface nor the background"
            );
            match view.reference(x, y, hit) {
                Some(true) => {
                    inside += 1;
                    assert_eq!(
                        got, WHITE,
                        "{what}: pixel ({x}, {y}) sees the surface (ray cast) but shows the background"
                    );
                }
                Some(false) => {
                    outside += 1;
                    assert_eq!(got, SKY, "{what}: pixel ({x}, {y}) sees nothing (ray cast) but is drawn");
                }
                None => ambiguous += 1,
            }
        }
    }
    eprintln!("{what}: {inside} surface, {outside} background, {ambiguous} edge pixels not compared");
    assert!(
        ambiguous <= (view.width * view.height) as usize / 6,
        "{what}: {ambiguous} ambiguous pixels, the comparison says little"
    );
    (inside, outside, ambiguous)
}

// ---------------------------------------------------------------------------------------------
// 2a. A triangle crossing the camera plane.

/// Two vertices 2 units in front of the camera, low in the view; the third 2 units *behind* the
/// camera and above it (w = −2). The visible part rises from the front edge to beyond the top
/// of the image. Divided by w without clipping, the far vertex would land at the bottom centre
/// instead (x/w = 0, y/w < 0): a ghost triangle below the front edge, where the real triangle
/// never is.
const CROSSING: [DVec3; 3] = [DVec3::new(-0.5, -0.3, -2.0), DVec3::new(0.5, -0.3, -2.0), DVec3::new(0.0, 1.0, 2.0)];

fn crossing_view(width: u32, height: u32) -> View {
    View {
        eye: DVec3::ZERO,
        target: DVec3::new(0.0, 0.0, -1.0),
        up: DVec3::Y,
        fov: 60.0,
        near: 0.1,
        far: 100.0,
        width,
        height,
    }
}

#[test]
fn triangle_crossing_the_camera_plane_draws_its_front_part_only() {
    for &(w, h) in &[(80, 80), (97, 61)] {
        let view = crossing_view(w, h);
        let mut s = scene(&view);
        add(&mut s, triangle_mesh(CROSSING), material(MaterialKind::Basic, Side::Double), DMat4::IDENTITY);
        let frame = render_finite(&s, "crossing triangle");
        let hit = |o: DVec3, d: DVec3| ray_triangle(o, d, CROSSING);
        let (inside, outside, ambiguous) =
            assert_matches_reference(&frame, &view, &hit, &format!("crossing triangle {w}x{h}"));
        assert!(inside > (w * h) as usize / 5, "{inside} pixels see the triangle: the geometry no longer tests much");
        assert!(outside > (w * h) as usize / 5 && ambiguous < (w * h) as usize / 10);

        // The ghost a missing near clip would produce: inside the naively projected triangle but
        // robustly outside the real one. It must be sizeable (so the test can see it) and empty.
        let naive = CROSSING.map(|p| view.naive_project(p));
        let inside_2d = |px: f64, py: f64| {
            let e = |a: (f64, f64), b: (f64, f64)| (b.0 - a.0) * (py - a.1) - (b.1 - a.1) * (px - a.0);
            let s = [e(naive[0], naive[1]), e(naive[1], naive[2]), e(naive[2], naive[0])];
            s.iter().all(|&v| v > 0.0) || s.iter().all(|&v| v < 0.0)
        };
        let mut ghost_pixels = 0;
        for y in 0..h {
            for x in 0..w {
                if inside_2d(x as f64 + 0.5, y as f64 + 0.5) && view.reference(x, y, &hit) == Some(false) {
                    ghost_pixels += 1;
                    assert_eq!(
                        frame.pixel(x, y),
                        SKY,
                        "{w}x{h}: pixel ({x}, {y}) shows a mirrored ghost of the part behind the camera"
                    );
                }
            }
        }
        assert!(ghost_pixels > (w * h) as usize / 40, "only {ghost_pixels} ghost pixels: a ghost would go unnoticed");
        // Everything below the front edge's image row is background.
        let front_row = view.naive_project(CROSSING[0]).1; // both front vertices are in front: exact
        for y in (front_row.ceil() as u32 + 1)..h {
            for x in 0..w {
                assert_eq!(frame.pixel(x, y), SKY, "{w}x{h}: pixel ({x}, {y}) below the front edge is drawn");
            }
        }
    }
}

#[test]
fn crossing_triangle_keeps_its_facing_through_the_clip() {
    // Seen from the camera the triangle is counter-clockwise (its normal (0, −4, 1.3) faces the
    // eye), so it is a front face: Side::Front draws exactly what Side::Double draws and
    // Side::Back draws nothing, although clipping replaced the vertex behind the camera.
    let view = crossing_view(80, 80);
    let frame_of = |side: Side| {
        let mut s = scene(&view);
        add(&mut s, triangle_mesh(CROSSING), material(MaterialKind::Basic, side), DMat4::IDENTITY);
        render_finite(&s, &format!("crossing triangle, {side:?}"))
    };
    let double = frame_of(Side::Double);
    assert!(count(&double, WHITE) > 1000);
    assert_eq!(frame_of(Side::Front).color, double.color, "front-facing after clipping");
    assert_every_pixel(&frame_of(Side::Back), SKY, "crossing triangle, Side::Back");
}

#[test]
fn crossing_triangle_with_lighting_stays_finite() {
    // Lit materials interpolate normals and view positions across the clipped polygon; a vertex
    // behind the camera must not leak an infinity or NaN into them.
    let view = crossing_view(97, 61);
    for kind in [MaterialKind::Lambert, MaterialKind::Phong] {
        let mut s = scene(&view);
        s.lights.push(Light { color: Vec3::ONE, intensity: 0.3, kind: LightKind::Ambient });
        s.lights.push(Light {
            color: Vec3::ONE,
            intensity: 1.0,
            kind: LightKind::Directional { position: DVec3::new(1.0, 2.0, 3.0), target: DVec3::ZERO },
        });
        let mut mesh = triangle_mesh(CROSSING);
        let n = (CROSSING[1] - CROSSING[0]).cross(CROSSING[2] - CROSSING[0]).normalize().as_vec3();
        mesh.normals = Some(vec![n; 3]);
        add(&mut s, mesh, material(kind, Side::Double), DMat4::IDENTITY);
        let frame = render_finite(&s, &format!("lit crossing triangle {kind:?}"));
        assert!(frame.color.chunks_exact(3).filter(|p| **p != SKY).count() > 1000);
    }
}

// ---------------------------------------------------------------------------------------------
// 2a. A floor under and behind the camera, out to the horizon.

const FLOOR_HALF: f64 = 1000.0;

fn floor_hit(o: DVec3, d: DVec3) -> Option<f64> {
    if d.y >= 0.0 {
        return None;
    }
    let t = -o.y / d.y;
    let p = o + d * t;
    (p.x.abs() <= FLOOR_HALF && p.z.abs() <= FLOOR_HALF).then_some(t)
}

#[test]
fn floor_through_the_camera_plane_reaches_the_horizon() {
    let views = [
        // Standing 1.5 above the floor, looking a little down: the horizon is above centre.
        View {
            eye: DVec3::new(0.37, 1.5, 0.21),
            target: DVec3::new(3.1, 0.9, -10.0),
            up: DVec3::Y,
            fov: 60.0,
            near: 0.1,
            far: 5000.0,
            width: 96,
            height: 64,
        },
        // Low and steep, rolled: the horizon is tilted and near the top.
        View {
            eye: DVec3::new(-3.3, 0.3, 2.2),
            target: DVec3::new(-2.0, -0.9, 0.8),
            up: DVec3::new(0.3, 1.0, 0.1),
            fov: 75.0,
            near: 0.05,
            far: 5000.0,
            width: 97,
            height: 61,
        },
        // Looking straight along the floor from just above it: horizon through the middle.
        View {
            eye: DVec3::new(12.0, 0.25, -7.0),
            target: DVec3::new(12.0, 0.25, -50.0),
            up: DVec3::Y,
            fov: 50.0,
            near: 0.1,
            far: 5000.0,
            width: 64,
            height: 64,
        },
    ];
    for (k, view) in views.iter().enumerate() {
        let floor =
            PlaneGeometry { width: 2.0 * FLOOR_HALF, height: 2.0 * FLOOR_HALF, width_segments: 8, height_segments: 8 }
                .build();
        for side in [Side::Front, Side::Double] {
            let mut s = scene(view);
            // The plane faces +z; turned −90° about x it lies in y = 0 facing up (+y).
            add(&mut s, floor.clone(), material(MaterialKind::Basic, side), DMat4::from_rotation_x(-FRAC_PI_2));
            let what = format!("floor view {k} {side:?}");
            let frame = render_finite(&s, &what);
            let (inside, outside, _) = assert_matches_reference(&frame, view, &floor_hit, &what);
            let n = (view.width * view.height) as usize;
            assert!(inside > n / 5, "{what}: only {inside} floor pixels");
            assert!(outside > n / 20, "{what}: only {outside} sky pixels");
        }
        // Seen from above, the floor's back face is away from the camera: Side::Back shows sky.
        let mut s = scene(view);
        add(&mut s, floor.clone(), material(MaterialKind::Basic, Side::Back), DMat4::from_rotation_x(-FRAC_PI_2));
        assert_every_pixel(&render_finite(&s, "floor, Side::Back"), SKY, &format!("floor view {k}, Side::Back"));
    }
}

#[test]
fn near_plane_cut_across_the_image_is_exact_and_watertight() {
    // An eye 0.05 above a finely tessellated floor, near plane at 0.1, looking a little down:
    // the floor is cut by the near plane across the lower part of the image, through many
    // triangles that share edges. Below the cut: background; above it: floor, each pixel
    // covered by exactly one triangle.
    let view = View {
        eye: DVec3::new(0.3, 0.05, 0.7),
        target: DVec3::new(0.5, -0.3, -0.3),
        // Rolled, so the cut and the horizon run obliquely across pixel rows.
        up: DVec3::new(0.25, 1.0, 0.0),
        fov: 60.0,
        near: 0.1,
        far: 100.0,
        width: 96,
        height: 64,
    };
    let half = 10.0;
    let floor =
        PlaneGeometry { width: 2.0 * half, height: 2.0 * half, width_segments: 40, height_segments: 40 }.build();
    let world = DMat4::from_rotation_x(-FRAC_PI_2);
    let hit = |o: DVec3, d: DVec3| {
        if d.y >= 0.0 {
            return None;
        }
        let t = -o.y / d.y;
        let p = o + d * t;
        (p.x.abs() <= half && p.z.abs() <= half).then_some(t)
    };
    for side in [Side::Front, Side::Double] {
        let mut s = scene(&view);
        add(&mut s, floor.clone(), material(MaterialKind::Basic, side), world);
        let what = format!("near cut {side:?}");
        let frame = render_finite(&s, &what);
        let (inside, _, _) = assert_matches_reference(&frame, &view, &hit, &what);
        assert!(inside > 1000, "{what}: only {inside} floor pixels");
    }
    // The cut is really on screen: pixels whose ray meets the floor nearer than the near plane.
    let mut cut = 0;
    for y in 0..view.height {
        for x in 0..view.width {
            let d = view.ray(x as f64 + 0.5, y as f64 + 0.5);
            if hit(view.eye, d).is_some_and(|t| t < view.near * 0.9) {
                cut += 1;
            }
        }
    }
    assert!(cut > 200, "only {cut} pixels see the floor nearer than the near plane");

    // Through the raster stages alone: no pixel is covered twice along the clipped edges, and
    // every robust floor pixel exactly once.
    let camera = view.camera();
    let mv: Mat4 = (camera.view_matrix() * world).as_mat4();
    let proj: Mat4 = camera.projection_matrix(view.width as f64 / view.height as f64).as_mat4();
    let clip: Vec<Vec4> = floor.positions.iter().map(|p| proj * (mv * p.extend(1.0))).collect();
    let tris: Vec<[Vec4; 3]> = floor
        .indices
        .chunks_exact(3)
        .map(|i| [clip[i[0] as usize], clip[i[1] as usize], clip[i[2] as usize]])
        .collect();
    let crossing = tris.iter().filter(|t| t.iter().any(|v| v.z < -v.w) && t.iter().any(|v| v.z >= -v.w)).count();
    assert!(crossing > 20, "only {crossing} triangles cross the near plane");
    let counts = coverage_counts(&tris, view.width, view.height);
    for y in 0..view.height {
        for x in 0..view.width {
            let c = counts[(y * view.width + x) as usize];
            assert!(c <= 1, "pixel ({x}, {y}) covered {c} times");
            if view.reference(x, y, &hit) == Some(true) {
                assert_eq!(c, 1, "floor pixel ({x}, {y})");
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 2b. The camera inside a box.

fn inside_box_views() -> Vec<View> {
    let eye = DVec3::new(0.3, -0.2, 0.4);
    [
        DVec3::new(0.0, 0.0, -1.0),
        DVec3::new(1.0, 1.0, 1.0),
        DVec3::new(-1.0, -0.7, -0.4),
        DVec3::new(0.05, -1.0, 0.02),
        DVec3::new(1.0, 0.0, 0.0),
    ]
    .iter()
    .map(|&dir| View { eye, target: eye + dir, up: DVec3::Y, fov: 100.0, near: 0.1, far: 100.0, width: 80, height: 60 })
    .collect()
}

fn boxes() -> Vec<(&'static str, Mesh)> {
    vec![
        ("box 4, 1 segment", BoxGeometry { width: 4.0, height: 4.0, depth: 4.0, ..Default::default() }.build()),
        (
            "box 4, 3×2×5 segments",
            BoxGeometry {
                width: 4.0,
                height: 4.0,
                depth: 4.0,
                width_segments: 3,
                height_segments: 2,
                depth_segments: 5,
            }
            .build(),
        ),
    ]
}

#[test]
fn camera_inside_a_box_sees_box_in_every_pixel_when_back_faces_draw() {
    for (name, mesh) in boxes() {
        for (k, view) in inside_box_views().iter().enumerate() {
            for side in [Side::Double, Side::Back] {
                let mut s = scene(view);
                add(&mut s, mesh.clone(), material(MaterialKind::Basic, side), DMat4::IDENTITY);
                let what = format!("{name}, view {k}, {side:?}");
                assert_every_pixel(&render_finite(&s, &what), WHITE, &what);
            }
        }
    }
}

#[test]
fn camera_inside_a_box_sees_nothing_when_only_front_faces_draw() {
    // The box's faces point outward: from inside every one is a back face and is culled.
    for (name, mesh) in boxes() {
        for (k, view) in inside_box_views().iter().enumerate() {
            let mut s = scene(view);
            add(&mut s, mesh.clone(), material(MaterialKind::Basic, Side::Front), DMat4::IDENTITY);
            let what = format!("{name}, view {k}, Front");
            assert_every_pixel(&render_finite(&s, &what), SKY, &what);
        }
    }
}

#[test]
fn camera_inside_a_lit_box_sees_uniform_ambient_everywhere() {
    // Lambert under ambient light only: the same colour on every face, whichever way it faces.
    for (name, mesh) in boxes() {
        for (k, view) in inside_box_views().iter().enumerate() {
            let mut s = scene(view);
            s.lights.push(Light { color: Vec3::ONE, intensity: 2.0, kind: LightKind::Ambient });
            add(&mut s, mesh.clone(), material(MaterialKind::Lambert, Side::Double), DMat4::IDENTITY);
            let what = format!("{name}, view {k}, Lambert + ambient");
            let frame = render_finite(&s, &what);
            let first = frame.pixel(0, 0);
            assert_ne!(first, SKY, "{what}: the box must not look like the background");
            assert_ne!(first, [0, 0, 0], "{what}: ambient light must reach the inside faces");
            assert_every_pixel(&frame, first, &what);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 2c. Nothing in front of the camera.

/// Objects all behind a camera at the origin looking down −z (z > 0 in world and view space),
/// including a wide plane just behind it that a divide by negative w would mirror onto the
/// whole image.
fn behind_the_camera(s: &mut Scene) {
    let double = material(MaterialKind::Basic, Side::Double);
    add(
        s,
        SphereGeometry { radius: 1.0, ..Default::default() }.build(),
        double.clone(),
        DMat4::from_translation(DVec3::new(0.0, 0.0, 5.0)),
    );
    add(s, BoxGeometry::default().build(), double.clone(), DMat4::from_translation(DVec3::new(2.0, -1.0, 3.0)));
    for z in [0.5, 0.011] {
        add(
            s,
            PlaneGeometry { width: 200.0, height: 200.0, width_segments: 5, height_segments: 5 }.build(),
            double.clone(),
            DMat4::from_translation(DVec3::new(0.0, 0.0, z)),
        );
    }
    // A triangle fanning out from beside the camera to far behind it.
    add(
        s,
        triangle_mesh([DVec3::new(-0.2, 0.1, 0.001), DVec3::new(40.0, -30.0, 60.0), DVec3::new(-50.0, 45.0, 30.0)]),
        double,
        DMat4::IDENTITY,
    );
}

#[test]
fn scene_entirely_behind_the_camera_renders_only_background() {
    for &(w, h, fov) in &[(80, 60, 70.0), (97, 61, 150.0)] {
        let view = View {
            eye: DVec3::ZERO,
            target: DVec3::new(0.0, 0.0, -1.0),
            up: DVec3::Y,
            fov,
            near: 0.1,
            far: 100.0,
            width: w,
            height: h,
        };
        let mut s = scene(&view);
        behind_the_camera(&mut s);
        assert_every_pixel(
            &render_finite(&s, "behind the camera"),
            SKY,
            &format!("behind the camera {w}x{h} fov {fov}"),
        );

        // The same scene seen the other way round is drawn: there is something to not draw.
        let turned = View { target: DVec3::new(0.0, 0.0, 1.0), ..view };
        let mut s = scene(&turned);
        behind_the_camera(&mut s);
        let frame = render_finite(&s, "turned round");
        assert!(count(&frame, WHITE) > (w * h) as usize / 2, "turned round, the scene should fill most of the image");
    }
}

#[test]
fn scene_behind_an_orthographic_camera_renders_only_background() {
    // Orthographic: w = 1 everywhere, and it is the near plane alone that removes what lies
    // behind the camera.
    let ortho = |target: DVec3| {
        let mut s = Scene::new();
        s.size = [80, 60];
        s.background = sky();
        s.camera = Some(Camera {
            projection: Projection::Orthographic {
                left: -4.0,
                right: 4.0,
                top: 3.0,
                bottom: -3.0,
                near: 0.1,
                far: 100.0,
                zoom: 1.0,
            },
            world: look_at_matrix(DVec3::ZERO, target, DVec3::Y),
        });
        behind_the_camera(&mut s);
        render_finite(&s, "orthographic")
    };
    assert_every_pixel(&ortho(DVec3::new(0.0, 0.0, -1.0)), SKY, "behind an orthographic camera");
    assert!(
        count(&ortho(DVec3::new(0.0, 0.0, 1.0)), WHITE) > 80 * 60 / 2,
        "turned round, the scene should fill most of the image"
    );
}

#[test]
fn geometry_nearer_than_near_or_beyond_far_renders_only_background() {
    let view = View {
        eye: DVec3::ZERO,
        target: DVec3::new(0.0, 0.0, -1.0),
        up: DVec3::Y,
        fov: 60.0,
        near: 0.1,
        far: 100.0,
        width: 80,
        height: 60,
    };
    let fill = |s: &mut Scene| {
        let double = material(MaterialKind::Basic, Side::Double);
        // Between the eye and the near plane, covering the whole view.
        add(
            s,
            PlaneGeometry { width: 10.0, height: 10.0, width_segments: 3, height_segments: 3 }.build(),
            double.clone(),
            DMat4::from_translation(DVec3::new(0.0, 0.0, -0.05)),
        );
        // Beyond the far plane.
        add(
            s,
            PlaneGeometry { width: 1000.0, height: 1000.0, width_segments: 4, height_segments: 4 }.build(),
            double,
            DMat4::from_translation(DVec3::new(0.0, 0.0, -150.0)),
        );
    };
    let mut s = scene(&view);
    fill(&mut s);
    assert_every_pixel(&render_finite(&s, "outside near/far"), SKY, "geometry outside [near, far]");

    // With the range widened, both planes are in view and cover every pixel.
    let wide = View { near: 0.01, far: 1000.0, ..view };
    let mut s = scene(&wide);
    fill(&mut s);
    assert_every_pixel(&render_finite(&s, "inside near/far"), WHITE, "the same geometry inside [near, far]");
}
