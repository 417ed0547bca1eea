//! Set-up runs in chunks of up to 8192 triangles that may span draws, and the raster triangles keep
//! those chunks (ids = chunk, index). These tests pin what that must not change: the depth-test
//! tie rule (the later draw wins) across a chunk boundary, and scenes with more draws than a
//! chunk-per-draw split could number.

mod common;

use glam::{DMat4, DVec3, Vec3};
use shadekit::geometry::Mesh;
use shadekit::render::{render, RenderOptions};
use shadekit::scene::*;

fn unlit(color: Vec3) -> Material {
    let mut m = Material::new(MaterialKind::Basic);
    m.color = color;
    m
}

fn scene_with(geometry: Mesh, materials: Vec<Material>, nodes: Vec<Node>) -> Scene {
    let mut s = Scene::new();
    s.size = [32, 32];
    s.camera = Some(common::front_orthographic_camera());
    s.geometries.push(geometry);
    s.materials = materials;
    s.objects = nodes;
    s
}

/// A triangle covering the whole view, at z = 0.
fn full_view_triangle() -> [Vec3; 3] {
    [Vec3::new(-3.0, -3.0, 0.0), Vec3::new(3.0, -3.0, 0.0), Vec3::new(0.0, 3.0, 0.0)]
}

#[test]
fn the_later_draw_wins_a_depth_tie_across_a_chunk_boundary() {
    // 8191 degenerate triangles, then one covering the view: drawn twice, its two copies are
    // 8192 triangles apart, so in two set-up chunks (8192 triangles at most; with one thread,
    // the last triangles of chunks 1 and 3 of 4096).
    let [a, b, c] = full_view_triangle();
    let mut indices = vec![0u32; 8191 * 3];
    indices.extend([1, 2, 3]);
    let mesh = Mesh { positions: vec![Vec3::ZERO, a, b, c], indices, ..Default::default() };
    let red = Vec3::new(1.0, 0.0, 0.0);
    let green = Vec3::new(0.0, 1.0, 0.0);
    let nodes = vec![Node::mesh(0, 0, DMat4::IDENTITY), Node::mesh(0, 1, DMat4::IDENTITY)];
    let scene = scene_with(mesh, vec![unlit(red), unlit(green)], nodes);
    for threads in [1, 3] {
        let frame = render(&scene, &RenderOptions { threads: Some(threads), ..Default::default() }).unwrap();
        assert!(frame.color.chunks_exact(3).all(|p| p == [0, 255, 0]), "{threads} threads: the first draw showed");
    }
}

#[test]
fn seventy_thousand_draws_render() {
    // One small triangle per node, tiled over the view; more draws than 16-bit chunk numbers.
    let mesh = Mesh {
        positions: vec![Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.02, 0.0, 0.0), Vec3::new(0.0, 0.02, 0.0)],
        indices: vec![0, 1, 2],
        ..Default::default()
    };
    let nodes: Vec<Node> = (0..70_000)
        .map(|i| {
            let (x, y) = ((i % 280) as f64 / 140.0 - 1.0, (i / 280) as f64 / 125.0 - 1.0);
            Node::mesh(0, 0, DMat4::from_translation(DVec3::new(x, y, 0.0)))
        })
        .collect();
    let scene = scene_with(mesh, vec![unlit(Vec3::ONE)], nodes);
    let frame = render(&scene, &RenderOptions::default()).unwrap();
    let lit = frame.color.chunks_exact(3).filter(|p| p[0] == 255).count();
    assert!(lit > 32 * 32 / 4, "{lit} pixels covered");
}
