//! Per-stage benchmarks (criterion): vertex, setup, bin, raster, shade (one point at a time and
//! in SIMD lanes), resolve, and the whole
//! frame, on a 250k-triangle sphere at 1920×1080 — so a regression shows in the stage where
//! it happens. `cargo bench -p shadekit`. Speed claims against other renderers come from
//! `bench/run`, which measures them side by side.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use glam::{DMat4, DVec3, Mat3, Vec3};
use shadekit::color::SrgbBytes;
use shadekit::geometry::{Mesh, SphereGeometry};
use shadekit::raster::bin::Bins;
use shadekit::raster::setup::{setup_projected, setup_triangle, Cull, DrawSetup, RasterTriangle, Viewport};
use shadekit::raster::tile::TileVisibility;
use shadekit::raster::vertex::{transform, VertexOutput, VertexTransform};
use shadekit::render::{RenderOptions, Renderer};
use shadekit::scene::*;
use shadekit::shading::lanes::{shade_lanes, Lanes, LightTerms, BATCH};
use shadekit::shading::{shade, LightSet, SurfaceMaterial, SurfacePoint};

const W: u32 = 1920;
const H: u32 = 1080;

fn scene() -> Scene {
    let mut s = Scene::new();
    s.size = [W, H];
    s.camera = Some(Camera {
        projection: Projection::Perspective { fov: 40.0, near: 0.1, far: 20.0, aspect: None, zoom: 1.0 },
        world: look_at_matrix(DVec3::new(0.0, 0.0, 3.0), DVec3::ZERO, DVec3::Y),
    });
    s.lights.push(Light { color: Vec3::ONE, intensity: 0.2, kind: LightKind::Ambient });
    s.lights.push(Light {
        color: Vec3::ONE,
        intensity: 2.0,
        kind: LightKind::Directional { position: DVec3::new(1.0, 1.0, 1.0), target: DVec3::ZERO },
    });
    s.lights.push(Light {
        color: Vec3::ONE,
        intensity: 5.0,
        kind: LightKind::Point {
            position: DVec3::new(-2.0, 1.0, 2.0),
            distance: 0.0,
            decay: 2.0,
            attenuation: [1.0, 0.0, 0.0],
        },
    });
    let mut m = Material::new(MaterialKind::Phong);
    m.color = Vec3::new(1.0, 0.5, 0.0);
    s.materials.push(m);
    s.geometries.push(SphereGeometry { width_segments: 500, height_segments: 250, ..Default::default() }.build());
    s.objects.push(Node::mesh(0, 0, DMat4::IDENTITY));
    s
}

fn matrices(s: &Scene) -> (glam::Mat4, glam::Mat4, Mat3) {
    let cam = s.camera.unwrap();
    let mv = cam.view_matrix();
    let normal = glam::DMat3::from_mat4(mv).inverse().transpose();
    (mv.as_mat4(), cam.projection_matrix(W as f64 / H as f64).as_mat4(), normal.as_mat3())
}

fn vertices(mesh: &Mesh, s: &Scene) -> VertexOutput {
    let mut out = VertexOutput::default();
    let viewport = Viewport { width: W, height: H };
    transform(&mesh.positions, mesh.normals.as_deref(), &vertex_transform(s), &viewport, true, &mut out);
    out
}

fn vertex_transform(s: &Scene) -> VertexTransform {
    let (model_view, projection, normal_matrix) = matrices(s);
    VertexTransform::new(&model_view, &projection, &normal_matrix)
}

/// Set-up as the renderer does it: from the projected vertices, or from recomputed clip-space
/// positions for a triangle that crosses the clip volume.
fn triangles(mesh: &Mesh, s: &Scene, v: &VertexOutput) -> Vec<RasterTriangle> {
    let viewport = Viewport { width: W, height: H };
    let d = DrawSetup { viewport: &viewport, cull: Cull::Back, mirrored: false, draw: 0 };
    let m = vertex_transform(s);
    let mut out = Vec::new();
    for idx in mesh.indices.chunks_exact(3) {
        let idx = [idx[0], idx[1], idx[2]];
        let screen = idx.map(|i| &v.screen[i as usize]);
        if screen.iter().all(|p| p.inside()) {
            setup_projected(screen, &d, idx, &mut out);
        } else {
            let clip = idx.map(|i| m.clip_position(mesh.positions[i as usize]));
            setup_triangle(clip, &d, idx, &mut out);
        }
    }
    out
}

fn stages(c: &mut Criterion) {
    let s = scene();
    let mesh = &s.geometries[0];
    let v = vertices(mesh, &s);
    let tris = triangles(mesh, &s, &v);
    let bins = Bins::new(&tris, W, H);
    c.bench_function("vertex 125k vertices", |b| {
        // Into the same output each time, as the renderer reuses a frame's buffers.
        let (m, viewport) = (vertex_transform(&s), Viewport { width: W, height: H });
        let mut out = VertexOutput::default();
        b.iter(|| transform(&mesh.positions, mesh.normals.as_deref(), &m, &viewport, true, black_box(&mut out)))
    });
    c.bench_function("setup 250k triangles", |b| b.iter(|| black_box(triangles(mesh, &s, &v))));
    c.bench_function("bin", |b| b.iter(|| black_box(Bins::new(&tris, W, H))));
    c.bench_function("raster all tiles", |b| {
        b.iter(|| {
            for (i, list) in bins.lists.iter().enumerate() {
                black_box(TileVisibility::rasterize(&tris, list, bins.tile_rect(i, W, H)));
            }
        })
    });
    let view = s.camera.unwrap().view_matrix();
    let lights = LightSet::new(&s, &view, LightingModel::ThreeJs);
    let material = SurfaceMaterial::new(&s.materials[0], LightingModel::ThreeJs);
    let points: Vec<SurfacePoint> = (0..4096)
        .map(|i| {
            let a = i as f32 * 0.001;
            let n = Vec3::new(a.sin() * 0.5, a.cos() * 0.5, 0.7).normalize();
            SurfacePoint {
                position: n - Vec3::new(0.0, 0.0, 3.0),
                normal: n,
                view: Vec3::Z,
                base_color: material.color,
            }
        })
        .collect();
    c.bench_function("shade 4096 points (threejs phong, 3 lights)", |b| {
        b.iter(|| {
            for p in &points {
                black_box(shade(LightingModel::ThreeJs, &material, &lights, p));
            }
        })
    });
    c.bench_function("shade 4096 points in lanes of 64 (threejs phong, 3 lights)", |b| {
        let mut terms = LightTerms::default();
        b.iter(|| {
            for chunk in points.chunks(BATCH) {
                let mut lanes = Lanes::<BATCH>::default();
                for p in chunk {
                    lanes.push(&material, p);
                }
                shade_lanes(LightingModel::ThreeJs, &lights, &mut lanes, &mut terms);
                black_box(&lanes);
            }
        })
    });
    let table = SrgbBytes::get();
    let values: Vec<f32> = (0..4096).map(|i| i as f32 / 4096.0).collect();
    c.bench_function("resolve 4096 values (sRGB bytes)", |b| {
        b.iter(|| values.iter().map(|&x| table.byte(x) as u32).sum::<u32>())
    });
    let renderer = Renderer::new(&s, RenderOptions::default()).unwrap();
    let mut group = c.benchmark_group("frame");
    group.sample_size(10);
    let mut frame = renderer.render();
    group.bench_function("sphere 250k at 1920x1080", |b| b.iter(|| renderer.render_into(black_box(&mut frame))));
    group.finish();
}

criterion_group!(benches, stages);
criterion_main!(benches);
