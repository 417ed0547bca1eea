//! The three.js JSON loader (`Object3D.toJSON()` files) through the public API.
//!
//! - SHADING.md §T7's tiny example, value by value.
//! - Fixtures written by three.js 0.187.0 itself (`fixtures/threejs/generate.mjs`): every world
//!   matrix and light position must equal, to the bit, what three.js computes after
//!   `ObjectLoader.parse` (`expected.json`, written by the same script).
//! - Transforms, multi-material groups, typed arrays and normalised attributes, visibility,
//!   layers, render order, cameras, lights.
//! - Every error (with its JSON pointer) and every warning (listed, not fatal).
//! - Twins (`fixtures/twins/`): the same scene written natively and as three.js JSON renders to
//!   the same bytes.

use glam::{DMat4, DQuat, DVec3, Vec2, Vec3};
use serde_json::{json, Value};
use shadekit::color::from_hex_u32;
use shadekit::geometry::Group;
use shadekit::io::{load, load_with, parse_threejs, Limits, LoadError, LoadOptions, Loaded};
use shadekit::render::{render, RenderOptions};
use shadekit::scene::{
    DrawOrder, LightKind, LightingModel, MaterialKind, Node, Projection, Scene, Shading, Side, ToneMapping,
};
use std::path::{Path, PathBuf};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(name)
}

fn file() -> &'static Path {
    Path::new("scenes/three.json")
}

fn parse_with(doc: &Value, options: &LoadOptions) -> Result<Loaded, LoadError> {
    parse_threejs(&doc.to_string(), file(), options)
}

fn ok(doc: &Value) -> Loaded {
    parse_with(doc, &LoadOptions::default()).unwrap_or_else(|e| panic!("expected the scene to load, got: {e}"))
}

fn err(doc: &Value) -> LoadError {
    err_with(doc, &LoadOptions::default())
}

fn err_with(doc: &Value, options: &LoadOptions) -> LoadError {
    match parse_with(doc, options) {
        Ok(_) => panic!("expected an error for {doc}"),
        Err(e) => e,
    }
}

/// The error is at `pointer`, says `needle`, and prints as one line starting with the file.
fn assert_invalid(doc: &Value, pointer: &str, needle: &str) -> LoadError {
    let e = err(doc);
    assert_eq!(e.pointer(), Some(pointer), "{e}");
    assert!(e.to_string().contains(needle), "expected {needle:?} in: {e}");
    assert!(e.to_string().starts_with("scenes/three.json: at "), "{e}");
    assert!(!e.to_string().contains('\n'), "{e}");
    e
}

/// Exactly one warning, at `pointer`, saying `needle`.
fn assert_one_warning(loaded: &Loaded, pointer: &str, needle: &str) {
    assert_eq!(loaded.warnings.len(), 1, "{:#?}", loaded.warnings);
    let w = &loaded.warnings[0];
    assert!(w.starts_with(&format!("scenes/three.json: at {pointer}: ")), "{w}");
    assert!(w.contains(needle), "expected {needle:?} in: {w}");
}

fn hex(v: u32) -> Vec3 {
    from_hex_u32(v)
}

const IDENTITY: [f64; 16] = [1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.];

fn translation(x: f64, y: f64, z: f64) -> Value {
    json!([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, x, y, z, 1])
}

/// A small valid scene: a camera, a light, a box and a triangle, two materials. Tests change it.
fn doc() -> Value {
    json!({
        "metadata": { "version": 4.7, "type": "Object", "generator": "Object3D.toJSON" },
        "geometries": [
            { "uuid": "g-box", "type": "BoxGeometry", "width": 1, "height": 1, "depth": 1 },
            { "uuid": "g-tri", "type": "BufferGeometry", "data": { "attributes": {
                "position": { "itemSize": 3, "type": "Float32Array", "array": [0, 0, 0, 1, 0, 0, 0, 1, 0], "normalized": false }
            } } }
        ],
        "materials": [
            { "uuid": "m-basic", "type": "MeshBasicMaterial", "color": 0xff0000 },
            { "uuid": "m-phong", "type": "MeshPhongMaterial", "color": 0x00ff00 }
        ],
        "object": {
            "uuid": "root", "type": "Scene", "matrix": IDENTITY,
            "children": [
                { "uuid": "cam", "type": "PerspectiveCamera", "name": "main", "fov": 50, "aspect": 2, "near": 0.1, "far": 100,
                  "matrix": translation(0.0, 0.0, 5.0) },
                { "uuid": "light", "type": "DirectionalLight", "intensity": 2, "matrix": translation(1.0, 2.0, 3.0) },
                { "uuid": "box", "type": "Mesh", "name": "box", "geometry": "g-box", "material": "m-basic" },
                { "uuid": "tri", "type": "Mesh", "name": "tri", "geometry": "g-tri", "material": "m-phong",
                  "matrix": translation(2.0, 0.0, 0.0) }
            ]
        }
    })
}

/// `doc()` with `f` applied to the value at `pointer`.
fn edit(pointer: &str, f: impl FnOnce(&mut Value)) -> Value {
    let mut d = doc();
    f(d.pointer_mut(pointer).unwrap_or_else(|| panic!("no {pointer} in the test document")));
    d
}

/// `doc()` with `value` set at `pointer` (an array element, or an object key, created if missing).
fn set(pointer: &str, value: Value) -> Value {
    let (parent, key) = pointer.rsplit_once('/').unwrap();
    edit(parent, |v| match v {
        Value::Array(items) => items[key.parse::<usize>().unwrap()] = value,
        _ => v[key] = value,
    })
}

/// Every node with its world matrix, depth-first.
fn world_matrices(scene: &Scene) -> Vec<(Option<String>, DMat4, Node)> {
    let mut out = Vec::new();
    scene.visit(|node, world| out.push((node.name.clone(), *world, node.clone())));
    out
}

fn named(scene: &Scene, name: &str) -> (DMat4, Node) {
    let all = world_matrices(scene);
    let (_, m, n) = all.into_iter().find(|(n, _, _)| n.as_deref() == Some(name)).unwrap_or_else(|| panic!("no {name}"));
    (m, n)
}

// ------------------------------------------------------------------------------------------------
// SHADING.md §T7

#[test]
fn shading_md_tiny_example() {
    let loaded = load_with(&fixture("threejs/tiny.json"), &LoadOptions::default()).unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let s = &loaded.scene;
    assert_eq!(s.model, LightingModel::ThreeJs);
    assert_eq!(s.draw_order, DrawOrder::ThreeJs);
    assert_eq!(s.tone_mapping, ToneMapping::None);
    assert_eq!(s.background, hex(0x111111));
    assert_eq!(s.size, [800, 533], "800 wide, 800 / 1.5 = 533.33 rounded");

    let camera = s.camera.expect("a camera");
    assert_eq!(
        camera.projection,
        Projection::Perspective { fov: 45.0, near: 0.1, far: 100.0, aspect: Some(1.5), zoom: 1.0 }
    );
    assert_eq!(camera.world, DMat4::from_translation(DVec3::new(0.0, 0.0, 5.0)));
    assert_eq!(loaded.cameras.len(), 1);
    assert!(loaded.cameras[0].selected);
    assert_eq!(loaded.cameras[0].pointer, "/object/children/0");

    // Materials in array order: three.js's material ids.
    assert_eq!(s.materials.len(), 2);
    let (phong, lambert) = (&s.materials[0], &s.materials[1]);
    assert_eq!(phong.kind, MaterialKind::Phong);
    assert_eq!(phong.color, hex(0xff8000));
    assert_eq!(phong.specular, hex(0x333333));
    assert_eq!(phong.shininess, 50.0);
    assert_eq!(phong.emissive, hex(0));
    assert_eq!(phong.shading, Shading::Phong);
    assert_eq!(phong.side, Side::Front);
    assert!(!phong.transparent && phong.opacity == 1.0 && phong.visible);
    assert_eq!(lambert.kind, MaterialKind::Lambert);
    assert_eq!(lambert.color, hex(0x808080));
    assert_eq!(lambert.side, Side::Double);
    assert_eq!(lambert.emissive_intensity, 1.0);

    // Meshes, with their world matrices.
    let meshes: Vec<_> = world_matrices(s).into_iter().filter(|(_, _, n)| n.geometry.is_some()).collect();
    assert_eq!(meshes.len(), 2);
    let (_, world, sphere) = &meshes[0];
    assert_eq!(*world, DMat4::from_translation(DVec3::new(-1.0, 0.0, 0.0)));
    assert_eq!(sphere.material, 0);
    let mesh = &s.geometries[sphere.geometry.unwrap()];
    assert_eq!(mesh.vertex_count(), 25 * 13, "SphereGeometry(1, 24, 12)");
    let (_, world, tri) = &meshes[1];
    assert_eq!(*world, DMat4::from_translation(DVec3::X));
    assert_eq!(tri.material, 1);
    let mesh = &s.geometries[tri.geometry.unwrap()];
    assert_eq!(mesh.positions, vec![Vec3::ZERO, Vec3::X, Vec3::Y]);
    assert_eq!(mesh.normals.as_deref(), Some(&[Vec3::Z; 3][..]));
    assert_eq!(mesh.indices, vec![0, 1, 2]);

    // Lights: world positions; the missing target is the origin.
    assert_eq!(s.lights.len(), 3);
    assert_eq!(s.lights[0].kind, LightKind::Ambient);
    assert_eq!((s.lights[0].color, s.lights[0].intensity), (hex(0xffffff), 0.5));
    assert_eq!(s.lights[1].kind, LightKind::Directional { position: DVec3::new(3.0, 4.0, 5.0), target: DVec3::ZERO });
    assert_eq!(s.lights[1].intensity, 3.0);
    assert_eq!(
        s.lights[2].kind,
        LightKind::Point {
            position: DVec3::new(0.0, 2.0, 2.0),
            distance: 0.0,
            decay: 2.0,
            attenuation: [1.0, 0.0, 0.0]
        }
    );
    assert_eq!((s.lights[2].color, s.lights[2].intensity), (hex(0xffeedd), 20.0));

    // `load` gives the same scene.
    let plain = load(&fixture("threejs/tiny.json"), &Limits::default()).unwrap();
    assert_eq!(plain.size, s.size);
    assert_eq!(plain.lights, s.lights);
}

#[test]
fn light_defaults_are_three_js_defaults() {
    let d = edit("/object/children", |c| {
        let c = c.as_array_mut().unwrap();
        c.clear();
        for ty in ["AmbientLight", "HemisphereLight", "DirectionalLight", "PointLight", "SpotLight"] {
            c.push(json!({ "uuid": ty, "type": ty }));
        }
    });
    let s = ok(&d).scene;
    for light in &s.lights {
        assert_eq!((light.color, light.intensity), (Vec3::ONE, 1.0));
    }
    // Without matrix or position, the constructors' positions: (0, 1, 0) for the directional,
    // spot and hemisphere lights (they copy Object3D.DEFAULT_UP), the origin otherwise.
    assert_eq!(s.lights[0].kind, LightKind::Ambient);
    assert_eq!(s.lights[1].kind, LightKind::Hemisphere { ground: Vec3::ONE, position: DVec3::Y });
    assert_eq!(s.lights[2].kind, LightKind::Directional { position: DVec3::Y, target: DVec3::ZERO });
    assert_eq!(
        s.lights[3].kind,
        LightKind::Point { position: DVec3::ZERO, distance: 0.0, decay: 2.0, attenuation: [1.0, 0.0, 0.0] }
    );
    assert_eq!(
        s.lights[4].kind,
        LightKind::Spot {
            position: DVec3::Y,
            target: DVec3::ZERO,
            angle: std::f64::consts::PI / 3.0,
            penumbra: 0.0,
            distance: 0.0,
            decay: 2.0,
            attenuation: [1.0, 0.0, 0.0],
        }
    );
}

#[test]
fn light_values_and_targets_found_anywhere_in_the_tree() {
    let d = edit("/object/children", |c| {
        let c = c.as_array_mut().unwrap();
        c.clear();
        c.push(json!({ "uuid": "s", "type": "SpotLight", "color": 0x336699, "intensity": 7.5, "distance": 12,
            "angle": 0.5, "penumbra": 0.3, "decay": 1, "target": "t", "matrix": translation(0.0, 5.0, 0.0) }));
        c.push(json!({ "uuid": "p", "type": "PointLight", "distance": 4, "decay": 0 }));
        c.push(json!({ "uuid": "h", "type": "HemisphereLight", "color": 0x87ceeb, "groundColor": 0x553311,
            "matrix": translation(0.0, 1.0, 0.0) }));
        // The target is inside an invisible group: three.js still finds it and updates its matrix.
        c.push(json!({ "uuid": "g", "type": "Group", "visible": false, "matrix": translation(1.0, 0.0, 0.0),
            "children": [ { "uuid": "t", "type": "Object3D", "matrix": translation(0.0, 0.0, -2.0) } ] }));
    });
    let s = ok(&d).scene;
    let LightKind::Spot { position, target, angle, penumbra, distance, decay, .. } = s.lights[0].kind.clone() else {
        panic!()
    };
    assert_eq!((position, target), (DVec3::new(0.0, 5.0, 0.0), DVec3::new(1.0, 0.0, -2.0)));
    assert_eq!((angle, penumbra, distance, decay), (0.5, 0.3, 12.0, 1.0));
    assert_eq!((s.lights[0].color, s.lights[0].intensity), (hex(0x336699), 7.5));
    assert!(matches!(s.lights[1].kind, LightKind::Point { distance: 4.0, decay: 0.0, .. }));
    assert_eq!(s.lights[2].kind, LightKind::Hemisphere { ground: hex(0x553311), position: DVec3::Y });
    assert_eq!(s.objects[0].children.len(), 3, "the invisible group is not in the scene");
}

// ------------------------------------------------------------------------------------------------
// Fixtures written by three.js

fn bits_to_f64s(s: &str) -> Vec<f64> {
    s.split(' ').map(|h| f64::from_bits(u64::from_str_radix(h, 16).unwrap())).collect()
}

/// `f64`s equal bit for bit, except that the sign of a zero does not matter.
fn same_f64s(ours: &[f64], theirs: &[f64]) -> bool {
    ours.len() == theirs.len() && ours.iter().zip(theirs).all(|(a, b)| a == b)
}

fn expected() -> Value {
    let text = std::fs::read_to_string(fixture("threejs/expected.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// Every world matrix, camera and light of a three.js-written fixture against three.js's own.
fn check_against_three(name: &str, options: &LoadOptions) -> Loaded {
    let loaded = load_with(&fixture(&format!("threejs/{name}.json")), options).unwrap();
    let expected = expected();
    assert_eq!(expected["three"], "0.187.0");
    let objects = expected["scenes"][name]["objects"].as_object().unwrap();
    let mut bad = Vec::new();
    let mut seen = 0;
    for (node_name, world, _) in world_matrices(&loaded.scene) {
        let Some(node_name) = node_name else { continue };
        let theirs = bits_to_f64s(objects[&node_name]["matrixWorld"].as_str().unwrap());
        seen += 1;
        if !same_f64s(&world.to_cols_array(), &theirs) {
            bad.push(format!("{node_name}: ours {:?}\n  three.js {theirs:?}", world.to_cols_array()));
        }
    }
    assert!(bad.is_empty(), "{name}: world matrices differ from three.js's:\n{}", bad.join("\n"));
    assert!(seen >= 4, "{name}: only {seen} named nodes compared");

    // The camera's world matrix is its node's.
    let camera = loaded.scene.camera.unwrap();
    let chosen = loaded.cameras.iter().find(|c| c.selected).unwrap();
    let theirs = bits_to_f64s(objects[chosen.name.as_deref().unwrap()]["matrixWorld"].as_str().unwrap());
    assert!(same_f64s(&camera.world.to_cols_array(), &theirs), "{name}: camera");

    // Lights in tree order (three.js's traverse is pre-order too), ambient lights aside.
    let lights: Vec<_> = loaded.scene.lights.iter().filter(|l| l.kind != LightKind::Ambient).collect();
    let theirs = expected["scenes"][name]["lights"].as_object().unwrap();
    assert_eq!(lights.len(), theirs.len(), "{name}: light count");
    for (light, (light_name, t)) in lights.iter().zip(theirs) {
        let position = bits_to_f64s(t["position"].as_str().unwrap());
        let (ours, target) = match &light.kind {
            LightKind::Directional { position, target } | LightKind::Spot { position, target, .. } => {
                (*position, Some(*target))
            }
            LightKind::Point { position, .. } | LightKind::Hemisphere { position, .. } => (*position, None),
            LightKind::Ambient => unreachable!(),
        };
        assert!(same_f64s(&ours.to_array(), &position), "{name}/{light_name}: position {ours:?} vs {position:?}");
        if let Some(target) = target {
            let theirs = bits_to_f64s(t["target"].as_str().unwrap());
            assert!(same_f64s(&target.to_array(), &theirs), "{name}/{light_name}: target {target:?} vs {theirs:?}");
        }
    }
    loaded
}

#[test]
fn nested_fixture_matches_three_js_to_the_bit() {
    let loaded = check_against_three("nested", &LoadOptions::default());
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let s = &loaded.scene;
    assert_eq!(s.size, [800, 600], "aspect 4/3");
    assert_eq!(s.background, hex(0x202030));
    assert_eq!(loaded.cameras.iter().map(|c| c.name.as_deref().unwrap()).collect::<Vec<_>>(), ["main", "top"]);
    let Projection::Perspective { fov, aspect, near, far, zoom } = s.camera.unwrap().projection else { panic!() };
    assert_eq!((fov, aspect, near, far, zoom), (40.0, Some(4.0 / 3.0), 0.5, 60.0, 1.0));
    // Lights: spot (inside `inner`), sun, bulb, sky, ambient, in tree order.
    let kinds: Vec<&str> = s
        .lights
        .iter()
        .map(|l| match l.kind {
            LightKind::Spot { .. } => "spot",
            LightKind::Directional { .. } => "sun",
            LightKind::Point { .. } => "bulb",
            LightKind::Hemisphere { .. } => "sky",
            LightKind::Ambient => "ambient",
        })
        .collect();
    assert_eq!(kinds, ["spot", "sun", "bulb", "sky", "ambient"]);
    // The spot light's target was never added to the scene: three.js aims it at the origin.
    assert!(matches!(s.lights[0].kind, LightKind::Spot { target: DVec3::ZERO, .. }));
    assert!(matches!(s.lights[1].kind, LightKind::Directional { target, .. } if target == DVec3::new(1.0, 0.0, -1.0)));
    if let LightKind::Spot { angle, penumbra, .. } = s.lights[0].kind {
        assert_eq!((angle, penumbra), (std::f64::consts::PI / 5.0, 0.25));
    }

    // Multi-material: the box's 6 groups, 3 materials.
    let names: Vec<_> = s.materials.iter().map(|m| m.name.clone().unwrap()).collect();
    assert_eq!(names, ["phong", "red", "green", "blue"], "array order");
    let (_, box_node) = named(s, "box");
    assert_eq!(box_node.group_materials, vec![1, 2, 3]);
    assert_eq!(box_node.material, 1);
    let groups = &s.geometries[box_node.geometry.unwrap()].groups;
    assert_eq!(groups.len(), 6);
    assert_eq!(groups.iter().map(|g| g.material_index).collect::<Vec<_>>(), [0, 1, 2, 3, 4, 5]);
    assert_eq!(s.materials[2].side, Side::Double);
    assert_eq!(s.materials[3].kind, MaterialKind::Basic);

    // The sheared matrix (matrixAutoUpdate false) is used verbatim.
    let (world, _) = named(s, "sheared");
    assert_eq!(world.y_axis.x, 0.5);
}

#[test]
fn nested_fixture_other_camera() {
    let options = LoadOptions { camera: Some("top".into()), ..Default::default() };
    let loaded = check_against_three("nested", &options);
    let camera = loaded.scene.camera.unwrap();
    assert_eq!(
        camera.projection,
        Projection::Orthographic { left: -4.0, right: 4.0, top: 3.0, bottom: -3.0, near: 0.1, far: 50.0, zoom: 1.0 }
    );
    assert_eq!(loaded.scene.size, [800, 600]);
    assert!(loaded.cameras[1].selected && !loaded.cameras[0].selected);
}

#[test]
fn buffers_fixture_typed_arrays_and_normalized_attributes() {
    let loaded = check_against_three("buffers", &LoadOptions::default());
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let s = &loaded.scene;
    assert_eq!(s.size, [800, 640], "aspect 1.25");

    let (_, quad) = named(s, "quad");
    let mesh = &s.geometries[quad.geometry.unwrap()];
    // Int16 normalized: c / 32767, and -32768 clamps to -1.
    let p = |c: i32| (c as f64 / 32767.0).max(-1.0) as f32;
    assert_eq!(
        mesh.positions,
        vec![
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, p(16384), 0.0),
            Vec3::new(p(-16384), 1.0, 0.0)
        ]
    );
    // Int8 normalized normals, then normalised as three.js's shader does.
    let normals = mesh.normals.as_ref().unwrap();
    assert_eq!(normals[0], Vec3::Z);
    let n2 = Vec3::new(0.0, (64.0f64 / 127.0) as f32, 1.0);
    assert!((normals[2] - n2.normalize()).length() < 1e-7, "{:?}", normals[2]);
    assert!((normals[3] - Vec3::new(-1.0, 0.0, 1.0).normalize()).length() < 1e-7, "-128 clamps to -1");
    // Uint8 normalized RGBA colours: rgb kept, alpha (all 1) aside.
    let colors = mesh.colors.as_ref().unwrap();
    assert_eq!(colors[0], Vec3::new(1.0, 0.0, 0.0));
    assert_eq!(colors[3], Vec3::splat((128.0f64 / 255.0) as f32));
    assert_eq!(mesh.uvs.as_ref().unwrap()[2], Vec2::ONE);
    assert_eq!(mesh.indices, vec![0, 1, 2, 0, 2, 3]);
    assert_eq!(
        mesh.groups,
        vec![Group { start: 0, count: 3, material_index: 0 }, Group { start: 3, count: 3, material_index: 1 }]
    );
    assert_eq!(quad.group_materials, vec![0, 1]);
    assert!(s.materials[0].vertex_colors);
    assert_eq!(s.materials[1].shading, Shading::Flat);

    // No index: consecutive triangles; no normals: None (flat).
    let (_, tris) = named(s, "tris");
    let mesh = &s.geometries[tris.geometry.unwrap()];
    assert_eq!(mesh.indices, (0..6).collect::<Vec<u32>>());
    assert!(mesh.normals.is_none());
    assert_eq!(mesh.positions[3], Vec3::new(0.1, 0.2, 0.3));

    // Uint8 colours without `normalized` are used as the integers they are (WebGL converts).
    let (_, raw) = named(s, "raw");
    let mesh = &s.geometries[raw.geometry.unwrap()];
    assert_eq!(mesh.colors.as_ref().unwrap()[0], Vec3::new(10.0, 20.0, 30.0));
    assert_eq!(mesh.indices, vec![0, 1, 2]);
}

#[test]
fn extras_fixture_warnings_skips_layers_and_render_order() {
    let loaded = check_against_three("extras", &LoadOptions::default());
    let s = &loaded.scene;
    assert_eq!(s.size, [800, 400], "first camera 'wide', aspect 2");
    // The Line and the Points are warned about; the invisible group's MeshStandardMaterial and
    // TorusGeometry, and the mesh on layer 2, are never drawn, so never checked.
    assert_eq!(loaded.warnings.len(), 2, "{:#?}", loaded.warnings);
    assert!(loaded.warnings[0].contains("/object/children/8: Line is not supported"), "{}", loaded.warnings[0]);
    assert!(loaded.warnings[1].contains("/object/children/9: Points is not supported"), "{}", loaded.warnings[1]);
    let names: Vec<_> = world_matrices(s).into_iter().filter_map(|(n, _, _)| n).collect();
    assert!(!names.iter().any(|n| n == "hidden" || n == "standard-mesh"), "{names:?}");
    let (_, layered) = named(s, "layered");
    assert_eq!(layered.geometry, None, "layer 2 is not seen by the camera");
    assert_eq!(s.materials[4].kind, MaterialKind::Basic, "placeholder for the unused MeshStandardMaterial");
    assert!(!s.materials[4].visible);

    // Cone = Cylinder(0, radius): 17 × 3 side vertices + the bottom cap's 16 + 17.
    let (_, cone) = named(s, "cone");
    let mesh = &s.geometries[cone.geometry.unwrap()];
    assert_eq!(mesh.vertex_count(), 17 * 3 + 16 + 17);
    assert_eq!(mesh.positions[0].x, 0.0, "the apex has radius 0");

    // renderOrder: the sphere sits in a Group with renderOrder -1 (its groupOrder), so it sorts
    // first; the cone (renderOrder 2) last. Ranks of (groupOrder, renderOrder).
    let order = |n: &str| named(s, n).1.render_order;
    assert_eq!((order("sphere"), order("cylinder"), order("knot"), order("cone")), (0, 1, 1, 2));

    let tall =
        load_with(&fixture("threejs/extras.json"), &LoadOptions { camera: Some("tall".into()), ..Default::default() })
            .unwrap();
    assert_eq!(tall.scene.size, [800, 1000], "aspect 0.8");
}

// ------------------------------------------------------------------------------------------------
// Transforms

#[test]
fn nested_trs_compose_like_three_js() {
    // position / rotation (with an order) / scale, no matrix; quaternion wins over rotation.
    let d = edit("/object/children", |c| {
        *c = json!([{ "uuid": "a", "type": "Group", "position": [1, 2, 3], "rotation": [0.3, -0.4, 0.5, "YXZ"],
            "scale": [2, 1, 0.5],
            "children": [{ "uuid": "b", "type": "Group", "rotation": [0.1, 0.2, 0.3],
                "quaternion": [0.1, 0.2, 0.3, 0.9273618495495703], "scale": [1, -3, 1],
                "children": [{ "uuid": "c", "type": "Mesh", "name": "leaf", "geometry": "g-box", "material": "m-basic",
                    "position": [0.5, 0, -1], "rotation": [1.2, 0, 0, "ZYX"] }] }] }]);
    });
    let s = ok(&d).scene;
    let (world, _) = named(&s, "leaf");
    // Euler YXZ is Ry·Rx·Rz; ZYX is Rz·Ry·Rx.
    let a = DMat4::from_translation(DVec3::new(1.0, 2.0, 3.0))
        * DMat4::from_rotation_y(-0.4)
        * DMat4::from_rotation_x(0.3)
        * DMat4::from_rotation_z(0.5)
        * DMat4::from_scale(DVec3::new(2.0, 1.0, 0.5));
    let b = DMat4::from_quat(DQuat::from_xyzw(0.1, 0.2, 0.3, 0.9273618495495703))
        * DMat4::from_scale(DVec3::new(1.0, -3.0, 1.0));
    let c = DMat4::from_translation(DVec3::new(0.5, 0.0, -1.0)) * DMat4::from_rotation_x(1.2);
    let expected = a * b * c;
    assert!(world.abs_diff_eq(expected, 1e-12), "{world:?}\n{expected:?}");
}

#[test]
fn matrices_are_decomposed_and_recomposed_unless_matrix_auto_update_is_false() {
    // A shear: three.js's decompose/compose loses it (matrixAutoUpdate true, the default).
    let shear = json!([1, 0, 0, 0, 0.5, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
    let s = ok(&set("/object/children/2/matrix", shear.clone())).scene;
    let (world, _) = named(&s, "box");
    assert_ne!(world.y_axis.x, 0.5, "the shear is not kept");
    let d = edit("/object/children/2", |n| {
        n["matrix"] = shear;
        n["matrixAutoUpdate"] = json!(false);
    });
    let (world, _) = named(&ok(&d).scene, "box");
    assert_eq!(world.y_axis.x, 0.5);
    // A singular matrix: three.js decomposes it to scale 1 and no rotation (a warning says so).
    let flat = json!([1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 4, 5, 6, 1]);
    let loaded = ok(&set("/object/children/2/matrix", flat));
    assert_one_warning(&loaded, "/object/children/2/matrix", "singular");
    assert_eq!(named(&loaded.scene, "box").0, DMat4::from_translation(DVec3::new(4.0, 5.0, 6.0)));
    // A pivot moves the translation so that rotation acts about it.
    let d = edit("/object/children/2", |n| {
        n["pivot"] = json!([1, 0, 0]);
        n["quaternion"] = json!([0, 0, 1, 0]); // 180° about Z
    });
    let (world, _) = named(&ok(&d).scene, "box");
    assert!(world.abs_diff_eq(
        DMat4::from_translation(DVec3::new(2.0, 0.0, 0.0)) * DMat4::from_rotation_z(std::f64::consts::PI),
        1e-12
    ));
}

// ------------------------------------------------------------------------------------------------
// Nodes, materials, geometry

#[test]
fn visible_false_skips_the_subtree_and_its_lights() {
    let d = edit("/object/children", |c| {
        let c = c.as_array_mut().unwrap();
        c[2]["visible"] = json!(false);
        c[2]["children"] = json!([{ "uuid": "l2", "type": "PointLight" }]);
        c[1]["visible"] = json!(false);
    });
    let s = ok(&d).scene;
    assert!(s.lights.is_empty());
    let names: Vec<_> = world_matrices(&s).into_iter().filter_map(|(n, _, _)| n).collect();
    assert_eq!(names, ["main", "tri"]);
    // An invisible root draws nothing at all.
    let s = ok(&set("/object/visible", json!(false))).scene;
    assert!(s.objects.is_empty() && s.lights.is_empty());
    assert!(s.camera.is_some(), "the camera is still usable");
}

#[test]
fn materials_fields_and_defaults() {
    let d = set(
        "/materials/1",
        json!({ "uuid": "m-phong", "type": "MeshPhongMaterial", "name": "shiny", "color": 0x123456, "emissive": 0x010203,
            "emissiveIntensity": 2.5, "specular": 0xabcdef, "shininess": 80, "flatShading": true, "side": 1,
            "vertexColors": 1, "opacity": 0.5, "transparent": false, "toneMapped": false, "blending": 1,
            "stencilWrite": true, "shadowSide": 2, "premultipliedAlpha": true, "dithering": false }),
    );
    let loaded = ok(&d);
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let m = &loaded.scene.materials[1];
    assert_eq!(m.name.as_deref(), Some("shiny"));
    assert_eq!((m.color, m.emissive, m.specular), (hex(0x123456), hex(0x010203), hex(0xabcdef)));
    assert_eq!((m.emissive_intensity, m.shininess, m.opacity), (2.5, 80.0, 0.5));
    assert_eq!((m.shading, m.side, m.vertex_colors, m.transparent), (Shading::Flat, Side::Back, true, false));

    let defaults = ok(&set("/materials/1", json!({ "uuid": "m-phong", "type": "MeshPhongMaterial" }))).scene;
    let m = &defaults.materials[1];
    assert_eq!((m.color, m.specular, m.emissive, m.shininess), (Vec3::ONE, hex(0x111111), Vec3::ZERO, 30.0));
    assert_eq!((m.shading, m.side, m.vertex_colors, m.visible), (Shading::Phong, Side::Front, false, true));

    // Lit fields on MeshBasicMaterial are ignored, as three.js ignores them.
    let d = edit("/materials/0", |m| {
        m["emissive"] = json!(0xffffff);
        m["flatShading"] = json!(true);
    });
    let m = &ok(&d).scene.materials[0];
    assert_eq!((m.emissive, m.shading), (Vec3::ZERO, Shading::Phong));

    // alphaTest above the opacity discards every fragment: the material draws nothing.
    let d = edit("/materials/0", |m| {
        m["opacity"] = json!(0.25);
        m["alphaTest"] = json!(0.5);
    });
    assert!(!ok(&d).scene.materials[0].visible);
    let d = edit("/materials/0", |m| {
        m["opacity"] = json!(0.75);
        m["alphaTest"] = json!(0.5);
    });
    assert!(ok(&d).scene.materials[0].visible);
}

#[test]
fn material_array_and_defaults_for_meshes_without_material() {
    let d = edit("/object/children", |c| {
        let c = c.as_array_mut().unwrap();
        c[2]["material"] = json!(["m-phong", "m-basic"]);
        c[3].as_object_mut().unwrap().remove("material");
    });
    let s = ok(&d).scene;
    let (_, boxed) = named(&s, "box");
    assert_eq!((boxed.group_materials.clone(), boxed.material), (vec![1, 0], 1));
    let (_, tri) = named(&s, "tri");
    assert_eq!(tri.material, 2, "a new default material after the file's");
    assert_eq!(s.materials[2].kind, MaterialKind::Basic);
    assert_eq!(s.materials[2].color, Vec3::ONE);

    // An empty material array draws nothing.
    let s = ok(&set("/object/children/2/material", json!([]))).scene;
    assert_eq!(named(&s, "box").1.geometry, None);
    // A material array on a geometry without groups draws nothing (as in three.js): a warning.
    let loaded = ok(&set("/object/children/3/material", json!(["m-phong"])));
    assert_one_warning(&loaded, "/object/children/3/material", "without groups draws nothing");
}

#[test]
fn duplicate_uuids_later_entries_win() {
    let d = edit("/materials", |m| {
        m.as_array_mut().unwrap().push(json!({ "uuid": "m-basic", "type": "MeshLambertMaterial", "color": 0x0000ff }));
    });
    let s = ok(&d).scene;
    assert_eq!(s.materials.len(), 3, "one scene material per entry");
    assert_eq!(named(&s, "box").1.material, 2);
}

#[test]
fn geometry_parameters_in_radians_and_defaults() {
    let d = set(
        "/geometries/0",
        json!({ "uuid": "g-box", "type": "SphereGeometry", "radius": 2, "widthSegments": 8.9, "heightSegments": 4,
            "phiLength": std::f64::consts::PI }),
    );
    let s = ok(&d).scene;
    let mesh = &s.geometries[named(&s, "box").1.geometry.unwrap()];
    assert_eq!(mesh.vertex_count(), 9 * 5, "8 × 4 segments (floored)");
    assert!(mesh.positions.iter().all(|p| p.z >= -1e-6), "phiLength π is half a sphere");

    let s = ok(&set("/geometries/0", json!({ "uuid": "g-box", "type": "IcosahedronGeometry" }))).scene;
    assert_eq!(s.geometries[0].triangle_count(), 20);
    let s = ok(&set("/geometries/0", json!({ "uuid": "g-box", "type": "ConeGeometry" }))).scene;
    assert_eq!(s.geometries[0].vertex_count(), 33 * 2 + 32 + 33, "radialSegments 32, heightSegments 1, one cap");
}

#[test]
fn shared_geometries_are_built_once_and_counted_per_use() {
    let d = set("/object/children/3/geometry", json!("g-box"));
    let s = ok(&d).scene;
    assert_eq!(s.geometries.len(), 1);
    // 24 vertices per box use: two uses pass a limit of 47.
    let limits = Limits { max_vertices: 47, ..Limits::default() };
    let e = err_with(&d, &LoadOptions::new(limits));
    assert_eq!(e.pointer(), Some("/geometries/0"), "{e}");
    assert!(e.to_string().contains("over the limit of 47"), "{e}");
}

#[test]
fn buffer_geometry_details() {
    let attr = |ty: &str, item: u32, array: Value, normalized: bool| json!({ "itemSize": item, "type": ty, "array": array, "normalized": normalized });
    let geometry = |attributes: Value, extra: Value| {
        let mut data = json!({ "attributes": attributes });
        for (k, v) in extra.as_object().unwrap() {
            data[k] = v.clone();
        }
        set("/geometries/1", json!({ "uuid": "g-tri", "type": "BufferGeometry", "data": data }))
    };
    let position = attr("Float32Array", 3, json!([0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0]), false);
    // Uint8 index; a partial last triangle is dropped (with a warning), as WebGL drops it.
    let d = geometry(
        json!({ "position": position }),
        json!({ "index": { "type": "Uint8Array", "array": [0, 1, 2, 2, 1] } }),
    );
    let loaded = ok(&d);
    assert_one_warning(&loaded, "/geometries/1/data/index", "not drawn");
    assert_eq!(loaded.scene.geometries[1].indices, vec![0, 1, 2]);
    // Float32 values are rounded as a Float32Array stores them; Float64 too, with a warning.
    let d = geometry(
        json!({ "position": attr("Float64Array", 3, json!([0.1, 0, 0, 1, 0, 0, 0, 1, 0]), false) }),
        json!({}),
    );
    let loaded = ok(&d);
    assert_one_warning(&loaded, "/geometries/1/data/attributes/position", "Float64Array");
    assert_eq!(loaded.scene.geometries[1].positions[0].x, 0.1f32);
    // Unsigned normalized: c / max.
    let d = geometry(
        json!({ "position": attr("Uint16Array", 3, json!([0, 0, 0, 65535, 0, 0, 0, 32768, 0]), true),
                "uv": attr("Uint8Array", 2, json!([0, 0, 255, 0, 0, 51]), true),
                "tangent": attr("Float32Array", 4, json!([0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]), false) }),
        json!({ "boundingSphere": { "center": [0, 0, 0], "radius": 1 }, "groups": [{ "start": 0, "count": 3 }] }),
    );
    let loaded = ok(&d);
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let mesh = &loaded.scene.geometries[1];
    assert_eq!(mesh.positions[1].x, 1.0);
    assert_eq!(mesh.positions[2].y, (32768.0f64 / 65535.0) as f32);
    assert_eq!(mesh.uvs.as_ref().unwrap()[2], Vec2::new(0.0, 0.2));
    assert_eq!(mesh.groups, vec![Group { start: 0, count: 3, material_index: 0 }], "materialIndex defaults to 0");
    // Morph targets: ignored with a warning; an influence other than 0 is an error.
    let morph = json!({ "morphAttributes": { "position": [attr("Float32Array", 3, json!([0, 0, 1, 0, 0, 1, 0, 0, 1]), false)] } });
    let loaded = ok(&geometry(
        json!({ "position": attr("Float32Array", 3, json!([0, 0, 0, 1, 0, 0, 0, 1, 0]), false) }),
        morph.clone(),
    ));
    assert_one_warning(&loaded, "/geometries/1/data/morphAttributes", "morph targets are ignored");
    let mut d =
        geometry(json!({ "position": attr("Float32Array", 3, json!([0, 0, 0, 1, 0, 0, 0, 1, 0]), false) }), morph);
    d["object"]["children"][3]["morphTargetInfluences"] = json!([0.5]);
    assert_eq!(err(&d).pointer(), Some("/object/children/3/morphTargetInfluences"));
    // drawRange is not read by three.js's loader either: a warning.
    let loaded = ok(&geometry(
        json!({ "position": attr("Float32Array", 3, json!([0, 0, 0, 1, 0, 0, 0, 1, 0]), false) }),
        json!({ "drawRange": { "start": 0, "count": 3 } }),
    ));
    assert_one_warning(&loaded, "/geometries/1/data/drawRange", "drawRange is ignored");
}

#[test]
fn float_attributes_round_twice_like_javascript() {
    // Just above the midpoint 1 + 2⁻²⁴ of two f32s: JavaScript parses the decimal to that f64
    // midpoint, which a Float32Array rounds to even (1.0). One rounding, decimal to f32, would
    // give 1 + 2⁻²³. The index stays exact above 2²⁴ too (checked against the vertex count).
    let text = |ty: &str| {
        let mut d = set(
            "/geometries/1/data/attributes/position",
            json!({ "itemSize": 3, "type": ty, "array": [0, 0, 0, "HALF", 0, 0, 0, 0.1, 0] }),
        );
        d["geometries"][1]["data"]["index"] = json!({ "type": "Uint32Array", "array": [0, 1, 16777217] });
        d.to_string().replace("\"HALF\"", "1.0000000596046448")
    };
    for ty in ["Float32Array", "Float64Array"] {
        let e = parse_threejs(&text(ty), file(), &LoadOptions::default()).unwrap_err();
        assert_eq!(e.pointer(), Some("/geometries/1/data/index/array/2"), "{e}");
        assert!(e.to_string().contains("index 16777217 is out of range"), "{e}");
        let fixed = text(ty).replace("16777217", "2");
        let loaded = parse_threejs(&fixed, file(), &LoadOptions::default()).unwrap();
        let mesh = &loaded.scene.geometries[1];
        assert_eq!(mesh.positions[1].x, 1.0, "{ty}");
        assert_eq!(mesh.positions[2].y, 0.1f64 as f32, "{ty}");
    }
}

#[test]
fn layers_hide_meshes_and_lights_from_the_camera() {
    let d = edit("/object/children", |c| {
        let c = c.as_array_mut().unwrap();
        c[0]["layers"] = json!(3); // layers 0 and 1
        c[1]["layers"] = json!(4); // layer 2: not seen
        c[2]["layers"] = json!(2); // layer 1: seen
        c[3]["layers"] = json!(8); // layer 3: not seen
        c[3]["children"] =
            json!([{ "uuid": "child", "type": "Mesh", "name": "child", "geometry": "g-box", "material": "m-basic" }]);
    });
    let s = ok(&d).scene;
    assert!(s.lights.is_empty());
    assert!(named(&s, "box").1.geometry.is_some());
    assert!(named(&s, "tri").1.geometry.is_none());
    assert!(named(&s, "child").1.geometry.is_some(), "children of an unseen node are still drawn");
}

#[test]
fn render_order_is_kept_when_plain() {
    let d = edit("/object/children", |c| {
        c[2]["renderOrder"] = json!(-7);
        c[3]["renderOrder"] = json!(3);
    });
    let s = ok(&d).scene;
    assert_eq!((named(&s, "box").1.render_order, named(&s, "tri").1.render_order), (-7, 3));
    // Fractional renderOrder: ranks that sort the same way.
    let d = edit("/object/children", |c| {
        c[2]["renderOrder"] = json!(0.5);
        c[3]["renderOrder"] = json!(0.25);
    });
    let s = ok(&d).scene;
    assert_eq!((named(&s, "box").1.render_order, named(&s, "tri").1.render_order), (1, 0));
}

// ------------------------------------------------------------------------------------------------
// Cameras

#[test]
fn camera_choice_size_and_orthographic_aspect() {
    let d = edit("/object/children", |c| {
        c.as_array_mut().unwrap().push(json!({ "uuid": "o", "type": "OrthographicCamera", "name": "ortho",
            "left": -3, "right": 3, "top": 1, "bottom": -1, "near": -5, "far": 5, "zoom": 2,
            "matrix": translation(0.0, 0.0, 1.0) }));
    });
    let loaded = ok(&d);
    assert_eq!(loaded.scene.size, [800, 400], "the first camera: aspect 2");
    let loaded = parse_with(&d, &LoadOptions { camera: Some("ortho".into()), ..Default::default() }).unwrap();
    assert_eq!(loaded.scene.size, [800, 267], "6 / 2 = 3: 800 / 3 = 266.7");
    assert_eq!(
        loaded.scene.camera.unwrap().projection,
        Projection::Orthographic { left: -3.0, right: 3.0, top: 1.0, bottom: -1.0, near: -5.0, far: 5.0, zoom: 2.0 }
    );
    assert_eq!(loaded.scene.camera.unwrap().world, DMat4::from_translation(DVec3::Z));

    // Defaults of a bare camera (three.js's constructor defaults).
    let d = set("/object/children/0", json!({ "uuid": "cam", "type": "PerspectiveCamera" }));
    let s = ok(&d).scene;
    assert_eq!(
        s.camera.unwrap().projection,
        Projection::Perspective { fov: 50.0, near: 0.1, far: 2000.0, aspect: Some(1.0), zoom: 1.0 }
    );
    assert_eq!(s.size, [800, 800]);

    // A camera nested in a group: its world matrix.
    let d = edit("/object/children", |c| {
        let cam = c[0].take();
        c[0] = json!({ "uuid": "rig", "type": "Group", "matrix": translation(1.0, 0.0, 0.0), "children": [cam] });
    });
    let world = ok(&d).scene.camera.unwrap().world;
    assert_eq!(world, DMat4::from_translation(DVec3::new(1.0, 0.0, 5.0)));
    // A disabled view and filmOffset 0 are fine.
    let d = edit("/object/children/0", |c| {
        c["view"] = json!({ "enabled": false, "fullWidth": 1, "fullHeight": 1, "offsetX": 0, "offsetY": 0, "width": 1, "height": 1 });
        c["filmOffset"] = json!(0);
    });
    ok(&d);
}

#[test]
fn no_camera_is_the_automatic_view_with_a_warning() {
    let d = edit("/object/children", |c| {
        c.as_array_mut().unwrap().remove(0);
    });
    let loaded = ok(&d);
    assert!(loaded.scene.camera.is_none());
    assert_one_warning(&loaded, "/object", "no camera");
    assert!(loaded.cameras.is_empty());
}

// ------------------------------------------------------------------------------------------------
// Errors

#[test]
fn unknown_uuid_references() {
    assert_invalid(
        &set("/object/children/2/geometry", json!("nope")),
        "/object/children/2/geometry",
        "no geometry with uuid \"nope\"",
    );
    assert_invalid(
        &set("/object/children/2/material", json!("nope")),
        "/object/children/2/material",
        "no material with uuid \"nope\"",
    );
    assert_invalid(
        &set("/object/children/2/material", json!(["m-basic", "nope"])),
        "/object/children/2/material/1",
        "no material with uuid",
    );
}

#[test]
fn unsupported_material_features() {
    assert_invalid(&set("/materials/0/map", json!("tex-1")), "/materials/0/map", "textures are not supported yet");
    assert_invalid(&set("/materials/1/normalMap", json!("tex-2")), "/materials/1/normalMap", "textures");
    let e = assert_invalid(
        &set("/materials/0/type", json!("MeshStandardMaterial")),
        "/materials/0/type",
        "MeshStandardMaterial is not supported yet",
    );
    assert!(e.to_string().contains("the mesh at /object/children/2"), "{e}");
    assert_invalid(&set("/materials/0/type", json!("MeshPhysicalMaterial")), "/materials/0/type", "not supported yet");
    assert_invalid(
        &set("/materials/0/type", json!("MeshToonMaterial")),
        "/materials/0/type",
        "\"MeshToonMaterial\" is not supported",
    );
    assert_invalid(&set("/materials/0/wireframe", json!(true)), "/materials/0/wireframe", "wireframe");
    assert_invalid(&set("/materials/0/blending", json!(2)), "/materials/0/blending", "AdditiveBlending");
    assert_invalid(&set("/materials/0/depthTest", json!(false)), "/materials/0/depthTest", "depthTest");
    assert_invalid(&set("/materials/0/depthWrite", json!(false)), "/materials/0/depthWrite", "opaque");
    assert_invalid(&set("/materials/0/colorWrite", json!(false)), "/materials/0/colorWrite", "colorWrite");
    assert_invalid(&set("/materials/0/depthFunc", json!(7)), "/materials/0/depthFunc", "depthFunc");
    assert_invalid(&set("/materials/0/side", json!(3)), "/materials/0/side", "DoubleSide");
    assert_invalid(&set("/materials/0/color", json!(0x1000000)), "/materials/0/color", "0xffffff");
    let d = edit("/materials/0", |m| {
        m["alphaHash"] = json!(true);
        m["opacity"] = json!(0.5);
    });
    assert_invalid(&d, "/materials/0/alphaHash", "alphaHash");
    // Per-vertex alpha matters for a transparent material.
    let d = edit("", |d| {
        d["geometries"][1]["data"]["attributes"]["color"] =
            json!({ "itemSize": 4, "type": "Float32Array", "array": [1, 1, 1, 0.5, 1, 1, 1, 1, 1, 1, 1, 1] });
        d["materials"][1]["vertexColors"] = json!(true);
        d["materials"][1]["transparent"] = json!(true);
    });
    assert_invalid(&d, "/materials/1", "per-vertex alpha");
    // Scene fog applies to every material with fog: true (the default).
    assert_invalid(
        &set("/object/fog", json!({ "type": "Fog", "color": 0, "near": 1, "far": 10 })),
        "/object/fog",
        "fog is not supported",
    );
    let d = edit("", |d| {
        d["object"]["fog"] = json!({ "type": "FogExp2", "color": 0, "density": 0.1 });
        d["materials"][0]["fog"] = json!(false);
        d["materials"][1]["fog"] = json!(false);
    });
    ok(&d);
}

#[test]
fn unsupported_features_only_count_where_drawn() {
    // A texture and a MeshStandardMaterial on an invisible mesh, and on an invisible material.
    let d = edit("", |d| {
        d["materials"][0]["type"] = json!("MeshStandardMaterial");
        d["materials"][0]["map"] = json!("tex");
        d["object"]["children"][2]["visible"] = json!(false);
    });
    ok(&d);
    let d = edit("/materials/1", |m| {
        m["wireframe"] = json!(true);
        m["visible"] = json!(false);
    });
    let s = ok(&d).scene;
    assert!(!s.materials[1].visible);
    // A geometry type we do not build, unused.
    let d = edit("/geometries", |g| {
        g.as_array_mut().unwrap().push(json!({ "uuid": "g-torus", "type": "TorusGeometry" }));
    });
    ok(&d);
    assert_invalid(
        &set("/geometries/0/type", json!("TorusGeometry")),
        "/geometries/0/type",
        "\"TorusGeometry\" is not supported yet",
    );
}

#[test]
fn geometry_errors() {
    let data = |data: Value| set("/geometries/1/data", data);
    let pos = json!({ "itemSize": 3, "type": "Float32Array", "array": [0, 0, 0, 1, 0, 0, 0, 1, 0] });
    assert_invalid(
        &data(
            json!({ "attributes": { "position": { "isInterleavedBufferAttribute": true, "data": "ib", "itemSize": 3, "offset": 0 } },
            "interleavedBuffers": { "ib": { "buffer": "ab", "type": "Float32Array", "stride": 3 } }, "arrayBuffers": { "ab": [0] } }),
        ),
        "/geometries/1/data/interleavedBuffers",
        "interleaved buffers",
    );
    assert_invalid(
        &data(
            json!({ "attributes": { "position": { "isInterleavedBufferAttribute": true, "data": "ib", "itemSize": 3 } } }),
        ),
        "/geometries/1/data/attributes/position/isInterleavedBufferAttribute",
        "interleaved attributes",
    );
    assert_invalid(
        &data(
            json!({ "attributes": { "position": pos.clone() }, "index": { "type": "Uint16Array", "array": [0, 1, 3] } }),
        ),
        "/geometries/1/data/index/array/2",
        "out of range",
    );
    assert_invalid(
        &data(
            json!({ "attributes": { "position": pos.clone() }, "index": { "type": "Int16Array", "array": [0, 1, 2] } }),
        ),
        "/geometries/1/data/index/type",
        "Uint8Array, Uint16Array or Uint32Array",
    );
    assert_invalid(
        &data(
            json!({ "attributes": { "position": { "itemSize": 3, "type": "Uint8Array", "array": [0, 0, 0, 256, 0, 0, 0, 1, 0] } } }),
        ),
        "/geometries/1/data/attributes/position/array/3",
        "does not fit a Uint8Array",
    );
    assert_invalid(
        &data(
            json!({ "attributes": { "position": { "itemSize": 3, "type": "Int8Array", "array": [0, 0.5, 0, 1, 0, 0, 0, 1, 0] } } }),
        ),
        "/geometries/1/data/attributes/position/array/1",
        "does not fit",
    );
    assert_invalid(
        &data(json!({ "attributes": { "position": { "itemSize": 3, "type": "Float16Array", "array": [] } } })),
        "/geometries/1/data/attributes/position/type",
        "Float32Array",
    );
    assert_invalid(
        &data(
            json!({ "attributes": { "position": { "itemSize": 2, "type": "Float32Array", "array": [0, 0, 1, 0, 0, 1] } } }),
        ),
        "/geometries/1/data/attributes/position/itemSize",
        "needs itemSize 3",
    );
    assert_invalid(
        &data(
            json!({ "attributes": { "position": { "itemSize": 3, "type": "Float32Array", "array": [0, 0, 0, 1] } } }),
        ),
        "/geometries/1/data/attributes/position/array",
        "not a multiple of itemSize 3",
    );
    assert_invalid(
        &data(json!({ "attributes": { "position": pos.clone(),
            "normal": { "itemSize": 3, "type": "Float32Array", "array": [0, 0, 1] } } })),
        "/geometries/1",
        "invalid mesh: normals has 1 entries for 3 vertices",
    );
    assert_invalid(
        &data(json!({ "attributes": {} })),
        "/geometries/1/data/attributes",
        "missing required field \"position\"",
    );
    assert_invalid(
        &data(json!({ "attributes": { "position": pos.clone() }, "groups": [{ "start": -1, "count": 3 }] })),
        "/geometries/1/data/groups/0/start",
        "whole number",
    );
    assert_invalid(&set("/geometries/0/widthSegments", json!(0)), "/geometries/0/widthSegments", "at least 1");
    let limits = Limits { max_triangles: 11, ..Limits::default() };
    let e = err_with(&doc(), &LoadOptions::new(limits));
    assert_eq!(e.pointer(), Some("/geometries/0"), "{e}");
}

#[test]
fn camera_errors() {
    assert_invalid(
        &set(
            "/object/children/0/view",
            json!({ "enabled": true, "fullWidth": 2, "fullHeight": 1, "offsetX": 0, "offsetY": 0, "width": 1, "height": 1 }),
        ),
        "/object/children/0/view",
        "view offset",
    );
    assert_invalid(&set("/object/children/0/filmOffset", json!(0.5)), "/object/children/0/filmOffset", "filmOffset");
    assert_invalid(&set("/object/children/0/fov", json!(180)), "/object/children/0/fov", "(0, 180)");
    assert_invalid(&set("/object/children/0/far", json!(0.05)), "/object/children/0/far", "> near");
    assert_invalid(
        &set("/object/children/0/aspect", json!(2000)),
        "/object/children/0/aspect",
        "the camera's aspect 2000 at the default width of 800 pixels gives image size 800x0: width and height must be at least 1 pixel",
    );
    // The size would not be used where the caller gives one (`--size`): then the aspect is fine.
    let sized = LoadOptions { size: Some([64, 32]), ..Default::default() };
    let loaded = parse_with(&set("/object/children/0/aspect", json!(2000)), &sized).unwrap();
    assert_eq!(loaded.scene.size, [64, 32]);

    let options = LoadOptions { camera: Some("nope".into()), ..Default::default() };
    let e = err_with(&doc(), &options);
    assert_eq!(e.pointer(), Some("/object"), "{e}");
    assert!(e.to_string().contains("no camera named \"nope\" (cameras: \"main\")"), "{e}");
    let d = edit("/object/children", |c| {
        c.as_array_mut().unwrap().push(json!({ "uuid": "x", "type": "OrthographicCamera" }));
    });
    let e = err_with(&d, &options);
    assert!(e.to_string().contains("(cameras: \"main\" and 1 unnamed)"), "{e}");
}

#[test]
fn scene_and_light_errors() {
    assert_invalid(&set("/object/background", json!("tex-uuid")), "/object/background", "texture background");
    assert_invalid(&set("/object/children/1/color", json!("#ffffff")), "/object/children/1/color", "found a string");
    assert_invalid(&set("/object/children/1/matrix", json!([1, 0, 0])), "/object/children/1/matrix", "16 numbers");
    // (rotation is read only without a matrix, as in three.js)
    assert_invalid(
        &set("/object/children/2/rotation", json!([0, 0, 0, "XYY"])),
        "/object/children/2/rotation/3",
        "\"XZY\"",
    );
    let d = edit("/object/children", |c| {
        c.as_array_mut().unwrap().push(json!({ "uuid": "s", "type": "SpotLight", "map": "tex" }));
    });
    assert_invalid(&d, "/object/children/4/map", "projected texture");
    let limits = Limits { max_lights: 0, ..Limits::default() };
    let e = err_with(&doc(), &LoadOptions::new(limits));
    assert_eq!(e.pointer(), Some("/object/children/1"), "{e}");
    let limits = Limits { max_nodes: 3, ..Limits::default() };
    assert!(err_with(&doc(), &LoadOptions::new(limits)).to_string().contains("over the limit"));
    let limits = Limits { max_node_depth: 1, ..Limits::default() };
    assert_eq!(err_with(&doc(), &LoadOptions::new(limits)).pointer(), Some("/object/children/0"));
    assert_invalid(&set("/object/children/0/type", json!(7)), "/object/children/0/type", "expected a string");
}

#[test]
fn native_camera_option_is_refused() {
    let dir = std::env::temp_dir().join(format!("shadekit-threejs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("native.json");
    std::fs::write(&path, r#"{ "objects": [] }"#).unwrap();
    let e = load_with(&path, &LoadOptions { camera: Some("x".into()), ..Default::default() }).unwrap_err();
    assert!(e.to_string().contains("a native scene has one camera"), "{e}");
    assert!(load_with(&path, &LoadOptions::default()).unwrap().warnings.is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}

// ------------------------------------------------------------------------------------------------
// Warnings

#[test]
fn warnings_are_listed_and_not_fatal() {
    let d = edit("/object/children", |c| {
        let c = c.as_array_mut().unwrap();
        c.push(json!({ "uuid": "line", "type": "Line", "geometry": "g-tri", "material": "m-basic",
            "children": [{ "uuid": "kid", "type": "Mesh", "name": "kid", "geometry": "g-box", "material": "m-basic" }] }));
        c.push(json!({ "uuid": "lod", "type": "LOD", "levels": [],
            "children": [{ "uuid": "lodkid", "type": "Mesh", "name": "lodkid", "geometry": "g-box", "material": "m-basic" }] }));
        c.push(json!({ "uuid": "ra", "type": "RectAreaLight", "width": 1, "height": 1 }));
        c.push(json!({ "uuid": "odd", "type": "AudioListener", "name": "odd" }));
        c.push(json!({ "uuid": "nogeo", "type": "Mesh" }));
    });
    let d = {
        let mut d = d;
        d["materials"][0]["dithering"] = json!(true);
        d["object"]["children"][2]["colour"] = json!(5);
        d["extra"] = json!(1);
        d
    };
    let loaded = ok(&d);
    let w = &loaded.warnings;
    let expect = [
        ("/extra", "unknown top-level field \"extra\""),
        ("/object/children/2/colour", "unknown Mesh field \"colour\""),
        ("/materials/0/dithering", "dithering is ignored"),
        ("/object/children/4", "Line is not supported: it is not drawn (its children are)"),
        ("/object/children/5", "LOD is not supported"),
        ("/object/children/6", "RectAreaLight is ignored"),
        ("/object/children/7", "unknown object type \"AudioListener\""),
        ("/object/children/8", "a Mesh without geometry draws nothing"),
    ];
    assert_eq!(w.len(), expect.len(), "{w:#?}");
    for (line, (pointer, needle)) in w.iter().zip(expect) {
        let place = if pointer.is_empty() { "at the top level".to_string() } else { format!("at {pointer}") };
        assert!(line.starts_with(&format!("scenes/three.json: {place}: ")), "{line}");
        assert!(line.contains(needle), "expected {needle:?} in {line}");
        assert!(!line.contains('\n'));
    }
    let names: Vec<_> = world_matrices(&loaded.scene).into_iter().filter_map(|(n, _, _)| n).collect();
    assert!(names.contains(&"kid".to_string()), "children of an unsupported drawable are kept");
    assert!(!names.contains(&"lodkid".to_string()), "an LOD is skipped whole");
    assert!(names.contains(&"odd".to_string()));
}

#[test]
fn no_input_panics() {
    // Every prefix of a real fixture, and a few hostile documents.
    let text = std::fs::read_to_string(fixture("threejs/nested.json")).unwrap();
    for end in (0..text.len()).step_by(97) {
        if text.is_char_boundary(end) {
            let _ = parse_threejs(&text[..end], file(), &LoadOptions::default());
        }
    }
    for bad in [
        json!({ "metadata": { "type": "Object" } }),
        json!({ "metadata": { "type": "Object" }, "object": [] }),
        json!({ "metadata": { "type": "Object" }, "object": { "type": "Scene", "children": [1] } }),
        json!({ "metadata": { "type": "Object" }, "geometries": {}, "object": { "type": "Scene" } }),
        json!({ "metadata": { "type": "Object" }, "materials": [{}], "object": { "type": "Scene" } }),
        set("/object/children/2/matrix", json!([1e308, 0, 0, 0, 0, 1e308, 0, 0, 0, 0, 1e308, 0, 0, 0, 0, 1])),
        set("/object/children/0/quaternion", json!([0, 0, 0, 0])),
        set("/object/children/2/scale", json!([0, 0, 0])),
    ] {
        let _ = parse_with(&bad, &LoadOptions::default());
    }
}

// ------------------------------------------------------------------------------------------------
// Twins: the same scene, native and three.js JSON, renders to the same bytes.

fn render_file(path: &Path, size: [u32; 2]) -> Vec<u8> {
    let scene = load(path, &Limits::default()).unwrap_or_else(|e| panic!("{e}"));
    let frame = render(&scene, &RenderOptions { size: Some(size), threads: Some(1), ..Default::default() })
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    frame.color
}

#[test]
fn twins_render_byte_identically() {
    // The three.js files write 90° rotations as the quaternions that three.js's setFromEuler
    // (and the native loader) compute from π/2 (serde_json reads 16-digit decimals exactly).
    let (s, c) = ((std::f64::consts::FRAC_PI_2 / 2.0).sin(), (std::f64::consts::FRAC_PI_2 / 2.0).cos());
    // cos(π/4) is 1/√2 correctly rounded (…476); sin(π/4) is one ulp below it (…475).
    let one_over_sqrt2 = std::f64::consts::FRAC_1_SQRT_2;
    assert_eq!((s.to_bits(), c), (one_over_sqrt2.to_bits() - 1, one_over_sqrt2));
    for (name, size) in [("phong-sphere", [96, 64]), ("lambert-box", [96, 72]), ("flat-icosahedron", [90, 60])] {
        let native = render_file(&fixture(&format!("twins/{name}.native.json")), size);
        let three = render_file(&fixture(&format!("twins/{name}.threejs.json")), size);
        let lit = native.chunks(3).filter(|p| *p != &native[..3]).count();
        assert!(lit > (size[0] * size[1] / 10) as usize, "{name}: the scene must cover the image ({lit} pixels)");
        let differ = native.chunks(3).zip(three.chunks(3)).filter(|(a, b)| a != b).count();
        assert_eq!(differ, 0, "{name}: {differ} pixels differ between the native and the three.js twin");
    }
}
