//! The native JSON scene loader through the public API: DESIGN.md §4's example and every default
//! of its table, then one test per kind of error, checking the message's place (line:col or JSON
//! pointer) and wording, and that no input panics.

use glam::{DMat4, DVec3, Vec3};
use shadekit::io::{load, parse_native, Limits, LoadError};
use shadekit::scene::{
    look_at_matrix, LightKind, LightingModel, MaterialKind, Projection, Scene, Shading, Side, ToneMapping,
};
use std::path::{Path, PathBuf};

const EXAMPLE: &str = r##"{
  "model": "threejs",
  "background": "#000000",
  "camera": { "type": "PerspectiveCamera", "fov": 50, "near": 0.1, "far": 100,
              "position": [0, 1, 5], "lookAt": [0, 0, 0] },
  "toneMapping": "none",
  "lights": [
    { "type": "AmbientLight", "color": "#ffffff", "intensity": 0.3 },
    { "type": "DirectionalLight", "color": "#ffffff", "intensity": 2, "position": [3, 4, 5], "target": [0, 0, 0] },
    { "type": "PointLight", "color": "#ffcc88", "intensity": 20, "position": [-2, 2, 2], "distance": 0, "decay": 2 },
    { "type": "SpotLight", "intensity": 30, "position": [0, 4, 0], "target": [0, 0, 0], "angle": 30, "penumbra": 0.2 },
    { "type": "HemisphereLight", "color": "#87ceeb", "groundColor": "#553311", "intensity": 0.5 }
  ],
  "materials": {
    "red":  { "type": "MeshPhongMaterial", "color": "#ff2020", "specular": "#ffffff", "shininess": 60 },
    "matte": { "type": "MeshLambertMaterial", "color": "#808080", "shading": "gouraud" },
    "glow": { "type": "MeshBasicMaterial", "color": "#00ff88" }
  },
  "objects": [
    { "name": "ball", "geometry": { "type": "SphereGeometry", "radius": 1, "widthSegments": 64, "heightSegments": 32 },
      "material": "red", "position": [-1.2, 0, 0] },
    { "geometry": { "type": "TorusKnotGeometry" }, "material": "matte", "position": [1.2, 0, 0],
      "rotation": [0, 45, 0], "scale": [0.6, 0.6, 0.6] }
  ]
}"##;

fn file() -> &'static Path {
    Path::new("scenes/test.json")
}

fn parse(text: &str) -> Result<Scene, LoadError> {
    parse_native(text, file(), &Limits::default())
}

fn ok(text: &str) -> Scene {
    match parse(text) {
        Ok(scene) => scene,
        Err(e) => panic!("expected the scene to load, got: {e}"),
    }
}

fn err(text: &str) -> LoadError {
    err_with(text, &Limits::default())
}

fn err_with(text: &str, limits: &Limits) -> LoadError {
    match parse_native(text, file(), limits) {
        Ok(_) => panic!("expected an error for {text}"),
        Err(e) => e,
    }
}

/// Asserts a semantic error at `pointer` whose message contains `needle`, and that it prints as
/// one line `FILE: at POINTER: ...`.
fn assert_invalid(text: &str, pointer: &str, needle: &str) -> LoadError {
    let e = err(text);
    check_invalid(&e, pointer, needle);
    e
}

fn check_invalid(e: &LoadError, pointer: &str, needle: &str) {
    let shown = e.to_string();
    assert_eq!(e.pointer(), Some(pointer), "pointer of: {shown}");
    assert!(shown.starts_with(&format!("scenes/test.json: at {pointer}: ")), "format of: {shown}");
    assert!(shown.contains(needle), "expected {needle:?} in: {shown}");
    assert!(!shown.contains('\n'), "one line: {shown}");
}

fn hex(v: u32) -> Vec3 {
    Vec3::new(((v >> 16) & 0xff) as f32 / 255.0, ((v >> 8) & 0xff) as f32 / 255.0, (v & 0xff) as f32 / 255.0)
}

fn close(a: DMat4, b: DMat4) -> bool {
    a.abs_diff_eq(b, 1e-12)
}

/// A scene with one object whose geometry is `geometry` (a JSON object).
fn with_geometry(geometry: &str) -> String {
    format!(r#"{{ "objects": [ {{ "geometry": {geometry} }} ] }}"#)
}

/// A scene with one sphere using the inline material `material`.
fn with_material(material: &str) -> String {
    format!(r#"{{ "objects": [ {{ "geometry": {{ "type": "IcosahedronGeometry" }}, "material": {material} }} ] }}"#)
}

// ---------------------------------------------------------------- the example and the defaults

#[test]
fn design_example_scene_parses_with_its_values() {
    let s = ok(EXAMPLE);
    assert_eq!(s.model, LightingModel::ThreeJs);
    assert_eq!(s.background, Vec3::ZERO);
    assert_eq!(s.size, [800, 600]);
    assert_eq!(s.tone_mapping, ToneMapping::None);
    assert_eq!(s.tone_mapping_exposure, 1.0);

    let cam = s.camera.expect("camera");
    assert_eq!(cam.projection, Projection::Perspective { fov: 50.0, near: 0.1, far: 100.0, aspect: None, zoom: 1.0 });
    let expected = look_at_matrix(DVec3::new(0.0, 1.0, 5.0), DVec3::ZERO, DVec3::Y);
    assert!(close(cam.world, expected));

    assert_eq!(s.lights.len(), 5);
    assert_eq!(s.lights[0].kind, LightKind::Ambient);
    assert_eq!(s.lights[0].intensity, 0.3);
    assert_eq!(s.lights[1].intensity, 2.0);
    assert_eq!(s.lights[1].kind, LightKind::Directional { position: DVec3::new(3.0, 4.0, 5.0), target: DVec3::ZERO });
    assert_eq!(s.lights[2].color, hex(0xffcc88));
    assert_eq!(
        s.lights[2].kind,
        LightKind::Point {
            position: DVec3::new(-2.0, 2.0, 2.0),
            distance: 0.0,
            decay: 2.0,
            attenuation: [1.0, 0.0, 0.0]
        }
    );
    assert_eq!(s.lights[3].color, Vec3::ONE);
    assert_eq!(s.lights[3].intensity, 30.0);
    assert_eq!(
        s.lights[3].kind,
        LightKind::Spot {
            position: DVec3::new(0.0, 4.0, 0.0),
            target: DVec3::ZERO,
            angle: std::f64::consts::PI / 6.0, // 30° (30/180·π is exactly π/6 in f64)
            penumbra: 0.2,
            distance: 0.0,
            decay: 2.0,
            attenuation: [1.0, 0.0, 0.0],
        }
    );
    assert_eq!(s.lights[4].color, hex(0x87ceeb));
    assert_eq!(s.lights[4].kind, LightKind::Hemisphere { ground: hex(0x553311), position: DVec3::Y });

    // Named materials in file order; no default material needed (every object names one).
    assert_eq!(s.materials.len(), 3);
    let red = &s.materials[0];
    assert_eq!(red.name.as_deref(), Some("red"));
    assert_eq!(red.kind, MaterialKind::Phong);
    assert_eq!(red.color, hex(0xff2020));
    assert_eq!(red.specular, Vec3::ONE);
    assert_eq!(red.shininess, 60.0);
    assert_eq!(red.shading, Shading::Phong);
    let matte = &s.materials[1];
    assert_eq!((matte.kind, matte.shading, matte.color), (MaterialKind::Lambert, Shading::Gouraud, hex(0x808080)));
    let glow = &s.materials[2];
    assert_eq!((glow.kind, glow.color), (MaterialKind::Basic, hex(0x00ff88)));

    assert_eq!(s.objects.len(), 2);
    assert_eq!(s.geometries.len(), 2);
    let ball = &s.objects[0];
    assert_eq!(ball.name.as_deref(), Some("ball"));
    assert_eq!((ball.geometry, ball.material), (Some(0), 0));
    assert!(close(ball.matrix, DMat4::from_translation(DVec3::new(-1.2, 0.0, 0.0))));
    assert_eq!(s.geometries[0].vertex_count(), 65 * 33);
    assert_eq!(s.geometries[0].triangle_count(), 2 * 64 * 32 - 2 * 64);
    let knot = &s.objects[1];
    assert_eq!((knot.geometry, knot.material, knot.name.as_deref()), (Some(1), 1, None));
    let expected = DMat4::from_translation(DVec3::new(1.2, 0.0, 0.0))
        * DMat4::from_rotation_y(45f64.to_radians())
        * DMat4::from_scale(DVec3::splat(0.6));
    assert!(close(knot.matrix, expected));
    assert_eq!((s.geometries[1].vertex_count(), s.geometries[1].triangle_count()), (585, 1024));
    assert!(s.geometries.iter().all(|m| m.validate().is_ok()));
}

#[test]
fn top_level_defaults() {
    let s = ok("{}");
    assert_eq!(s.model, LightingModel::ThreeJs);
    assert_eq!(s.background, Vec3::ZERO);
    assert_eq!(s.size, [800, 600]);
    assert_eq!(s.tone_mapping, ToneMapping::None);
    assert_eq!(s.tone_mapping_exposure, 1.0);
    assert!(s.camera.is_none());
    assert!(s.lights.is_empty() && s.materials.is_empty() && s.geometries.is_empty() && s.objects.is_empty());
}

#[test]
fn top_level_values() {
    let s = ok(r#"{ "model": "textbook", "background": [0.5, 1.5, 0], "size": [320, 200], "toneMappingExposure": 2 }"#);
    assert_eq!(s.model, LightingModel::Textbook);
    assert_eq!(s.background, Vec3::new(0.5, 1.5, 0.0));
    assert_eq!(s.size, [320, 200]);
    assert_eq!(s.tone_mapping_exposure, 2.0);
    let s = ok(r#"{ "toneMapping": "linear" }"#);
    assert_eq!(s.tone_mapping, ToneMapping::Linear);
    let s = ok(r#"{ "model": "textbook", "toneMapping": "none" }"#);
    assert_eq!(s.tone_mapping, ToneMapping::None);
}

#[test]
fn perspective_camera_defaults() {
    let s = ok(r#"{ "camera": { "type": "PerspectiveCamera" } }"#);
    let cam = s.camera.unwrap();
    assert_eq!(cam.projection, Projection::Perspective { fov: 50.0, near: 0.1, far: 2000.0, aspect: None, zoom: 1.0 });
    assert_eq!(cam.world, DMat4::IDENTITY);
    // Without lookAt: identity rotation at the position; `up` alone changes nothing.
    let s = ok(
        r#"{ "camera": { "type": "PerspectiveCamera", "position": [1, 2, 3], "up": [1, 0, 0], "aspect": 2, "zoom": 3 } }"#,
    );
    let cam = s.camera.unwrap();
    assert_eq!(cam.world, DMat4::from_translation(DVec3::new(1.0, 2.0, 3.0)));
    assert!(matches!(cam.projection, Projection::Perspective { aspect: Some(a), zoom: z, .. } if a == 2.0 && z == 3.0));
    // `up` is used by lookAt.
    let s = ok(
        r#"{ "camera": { "type": "PerspectiveCamera", "position": [0, 0, 5], "up": [1, 0, 0], "lookAt": [0, 0, 0] } }"#,
    );
    let expected = look_at_matrix(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::X);
    assert!(close(s.camera.unwrap().world, expected));
}

#[test]
fn orthographic_camera_defaults() {
    let s = ok(r#"{ "camera": { "type": "OrthographicCamera" } }"#);
    let cam = s.camera.unwrap();
    assert_eq!(
        cam.projection,
        Projection::Orthographic { left: -1.0, right: 1.0, top: 1.0, bottom: -1.0, near: 0.1, far: 2000.0, zoom: 1.0 }
    );
    assert_eq!(cam.world, DMat4::IDENTITY);
    // fov is a perspective field.
    assert_invalid(
        r#"{ "camera": { "type": "OrthographicCamera", "fov": 40 } }"#,
        "/camera/fov",
        "unknown key \"fov\"",
    );
}

#[test]
fn light_defaults() {
    let s = ok(r#"{ "lights": [
        { "type": "AmbientLight" }, { "type": "HemisphereLight" }, { "type": "DirectionalLight" },
        { "type": "PointLight" }, { "type": "SpotLight" } ] }"#);
    for light in &s.lights {
        assert_eq!((light.color, light.intensity), (Vec3::ONE, 1.0));
    }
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
            angle: 60.0 / 180.0 * std::f64::consts::PI,
            penumbra: 0.0,
            distance: 0.0,
            decay: 2.0,
            attenuation: [1.0, 0.0, 0.0],
        }
    );
    let s =
        ok(r#"{ "lights": [ { "type": "PointLight", "attenuation": [1, 0.5, 0.25], "distance": 10, "decay": 1 } ] }"#);
    assert_eq!(
        s.lights[0].kind,
        LightKind::Point { position: DVec3::ZERO, distance: 10.0, decay: 1.0, attenuation: [1.0, 0.5, 0.25] }
    );
}

#[test]
fn material_defaults() {
    let s = ok(r#"{ "materials": {
        "b": { "type": "MeshBasicMaterial" }, "l": { "type": "MeshLambertMaterial" }, "p": { "type": "MeshPhongMaterial" } } }"#);
    for m in &s.materials {
        assert_eq!(m.color, Vec3::ONE);
        assert_eq!((m.opacity, m.transparent, m.side, m.vertex_colors), (1.0, false, Side::Front, false));
        assert_eq!((m.emissive, m.emissive_intensity, m.shading), (Vec3::ZERO, 1.0, Shading::Phong));
        assert_eq!((m.ka, m.kd, m.ks), (1.0, 1.0, 1.0));
    }
    let p = &s.materials[2];
    assert_eq!(p.specular, hex(0x111111));
    assert_eq!(p.shininess, 30.0);
    let s = ok(r#"{ "materials": { "x": { "type": "MeshPhongMaterial", "opacity": 0.5, "transparent": true,
        "side": "double", "vertexColors": true, "emissive": [2, 0, 0], "emissiveIntensity": 3,
        "flatShading": true, "ka": 0.1, "kd": 0.7, "ks": 0.2 } } }"#);
    let m = &s.materials[0];
    assert_eq!((m.opacity, m.transparent, m.side, m.vertex_colors), (0.5, true, Side::Double, true));
    assert_eq!((m.emissive, m.emissive_intensity, m.shading), (Vec3::new(2.0, 0.0, 0.0), 3.0, Shading::Flat));
    assert_eq!((m.ka, m.kd, m.ks), (0.1, 0.7, 0.2));
    // flatShading with an agreeing shading is fine.
    let s =
        ok(r#"{ "materials": { "x": { "type": "MeshLambertMaterial", "shading": "flat", "flatShading": true } } }"#);
    assert_eq!(s.materials[0].shading, Shading::Flat);
}

#[test]
fn object_defaults_and_default_material() {
    let s = ok(r#"{ "objects": [ { "geometry": { "type": "SphereGeometry" } }, { "children": [ {} ] } ] }"#);
    assert_eq!(s.objects.len(), 2);
    let ball = &s.objects[0];
    assert_eq!(ball.matrix, DMat4::IDENTITY);
    assert_eq!(ball.name, None);
    assert!(ball.children.is_empty());
    let m = &s.materials[ball.material];
    assert_eq!((m.kind, m.color, m.name.as_deref()), (MaterialKind::Basic, Vec3::ONE, None));
    assert_eq!(s.materials.len(), 1, "one default material, shared");
    let group = &s.objects[1];
    assert_eq!(group.geometry, None);
    assert_eq!(group.children.len(), 1);
    assert_eq!(group.children[0].geometry, None);
    // three.js sphere defaults: 32 × 16 segments.
    assert_eq!((s.geometries[0].vertex_count(), s.geometries[0].triangle_count()), (561, 960));
}

#[test]
fn transforms_compose_parent_and_child() {
    let s = ok(r#"{ "objects": [ { "position": [1, 0, 0], "rotation": [90, 0, 0], "scale": 2,
        "children": [ { "geometry": { "type": "BoxGeometry" }, "rotation": [10, 20, 30], "scale": [1, 2, 3] } ] } ] }"#);
    let parent = &s.objects[0];
    let expected = DMat4::from_translation(DVec3::X)
        * DMat4::from_rotation_x(90f64.to_radians())
        * DMat4::from_scale(DVec3::splat(2.0));
    assert!(close(parent.matrix, expected));
    let child = &parent.children[0];
    let r = DMat4::from_rotation_x(10f64.to_radians())
        * DMat4::from_rotation_y(20f64.to_radians())
        * DMat4::from_rotation_z(30f64.to_radians());
    assert!(close(child.matrix, r * DMat4::from_scale(DVec3::new(1.0, 2.0, 3.0))));
    let mut worlds = Vec::new();
    s.visit(|_, w| worlds.push(*w));
    assert!(close(worlds[1], parent.matrix * child.matrix));
}

#[test]
fn primitive_parameters_floor_and_convert_degrees() {
    // widthSegments 8.9 floors to 8; a half sphere (thetaLength 90) loses only the top caps.
    let s = ok(&with_geometry(
        r#"{ "type": "SphereGeometry", "widthSegments": 8.9, "heightSegments": 4, "thetaLength": 90 }"#,
    ));
    let m = &s.geometries[0];
    assert_eq!(m.vertex_count(), 9 * 5);
    assert_eq!(m.triangle_count(), 2 * 8 * 4 - 8);
    // The bottom row of a half sphere lies exactly on y = 0 (90° is exactly π/2).
    assert!(m.positions[9 * 4..].iter().all(|p| p.y.abs() < 1e-7));
    for g in [
        r#"{ "type": "BoxGeometry", "width": 2, "widthSegments": 2 }"#,
        r#"{ "type": "PlaneGeometry", "heightSegments": 3 }"#,
        r#"{ "type": "CylinderGeometry", "radiusTop": 0, "openEnded": false, "thetaLength": 180 }"#,
        r#"{ "type": "TorusKnotGeometry", "p": 3, "q": 4, "tube": 0.2 }"#,
        r#"{ "type": "IcosahedronGeometry", "detail": 2 }"#,
    ] {
        let s = ok(&with_geometry(g));
        assert!(s.geometries[0].validate().is_ok(), "{g}");
    }
    assert_eq!(
        ok(&with_geometry(r#"{ "type": "IcosahedronGeometry", "detail": 1.7 }"#)).geometries[0].vertex_count(),
        240
    );
}

#[test]
fn buffer_geometry_reads_flat_arrays() {
    let s = ok(&with_geometry(
        r#"{ "type": "BufferGeometry", "positions": [0,0,0, 1,0,0, 0,1,0, 1,1,0],
             "normals": [0,0,2, 0,0,1, 0,0,1, 0,0,1], "uvs": [0,0, 1,0, 0,1, 1,1],
             "colors": [1,0,0, 0,1,0, 0,0,1, 1,1,1], "indices": [0,1,2, 2,1,3] }"#,
    ));
    let m = &s.geometries[0];
    assert_eq!(m.vertex_count(), 4);
    assert_eq!(m.indices, vec![0, 1, 2, 2, 1, 3]);
    assert_eq!(m.normals.as_ref().unwrap()[0], Vec3::Z, "given normals are normalised");
    assert_eq!(m.uvs.as_ref().unwrap()[3], glam::Vec2::ONE);
    assert_eq!(m.colors.as_ref().unwrap()[1], Vec3::Y);

    // No indices: consecutive triples. No normals: None (shaded flat).
    let s = ok(&with_geometry(r#"{ "type": "BufferGeometry", "positions": [0,0,0, 1,0,0, 0,1,0] }"#));
    let m = &s.geometries[0];
    assert_eq!(m.indices, vec![0, 1, 2]);
    assert!(m.normals.is_none() && m.uvs.is_none() && m.colors.is_none());

    // computeNormals: angle-weighted normals, here the face normal +Z.
    let s = ok(&with_geometry(
        r#"{ "type": "BufferGeometry", "positions": [0,0,0, 1,0,0, 0,1,0], "computeNormals": true }"#,
    ));
    let normals = s.geometries[0].normals.as_ref().unwrap();
    assert!(normals.iter().all(|n| (*n - Vec3::Z).length() < 1e-6));
}

#[test]
fn each_geometry_object_is_its_own_mesh() {
    let s = ok(r#"{ "materials": { "m": { "type": "MeshBasicMaterial" } }, "objects": [
        { "geometry": { "type": "BoxGeometry" }, "material": "m" },
        { "geometry": { "type": "BoxGeometry" }, "material": "m" } ] }"#);
    assert_eq!(s.geometries.len(), 2);
    assert_eq!((s.objects[0].geometry, s.objects[1].geometry), (Some(0), Some(1)));
    assert_eq!((s.objects[0].material, s.objects[1].material), (0, 0));
}

#[test]
fn inline_materials_are_added_in_use_order() {
    let s = ok(&with_material(r#"{ "type": "MeshLambertMaterial", "color": [0.25, 0.5, 1] }"#));
    assert_eq!(s.materials.len(), 1);
    assert_eq!(s.materials[0].kind, MaterialKind::Lambert);
    assert_eq!(s.materials[0].color, Vec3::new(0.25, 0.5, 1.0));
    assert_eq!(s.objects[0].material, 0);
}

// ---------------------------------------------------------------- errors

#[test]
fn invalid_json_reports_line_and_column() {
    let e = err("{\n  \"model\": \"threejs\",\n  \"size\": [1, 2,]\n}");
    let shown = e.to_string();
    assert_eq!(e.line_column(), Some((3, 17)), "{shown}");
    assert!(shown.starts_with("scenes/test.json:3:17: "), "{shown}");
    assert!(!shown.contains(" at line "), "no duplicate position: {shown}");
    assert_eq!(e.pointer(), None);
    let e = err("");
    assert!(e.to_string().starts_with("scenes/test.json:"), "{e}");
    assert!(e.line_column().is_some());
}

#[test]
fn a_repeated_key_is_an_error_at_the_repeat() {
    let e = err("{\n  \"model\": \"threejs\",\n  \"model\": \"textbook\"\n}");
    assert_eq!(e.line_column(), Some((3, 9)), "{e}");
    assert_eq!(e.to_string(), "scenes/test.json:3:9: duplicate key \"model\" (at /model)");
}

#[test]
fn non_finite_numbers_are_clean_syntax_errors() {
    let e = err(r#"{ "toneMappingExposure": 1e999 }"#);
    let shown = e.to_string();
    assert!(shown.starts_with("scenes/test.json:1:"), "{shown}");
    assert!(shown.contains("number out of range") && shown.contains("finite"), "{shown}");
    assert!(!shown.contains(" at line "), "{shown}");
    for bad in
        [r#"{ "toneMappingExposure": NaN }"#, r#"{ "background": [Infinity, 0, 0] }"#, r#"{ "size": [-Infinity, 1] }"#]
    {
        let e = err(bad);
        let shown = e.to_string();
        assert!(e.line_column().is_some(), "{shown}");
        assert!(shown.contains("NaN and Infinity are not JSON numbers"), "{shown}");
    }
}

#[test]
fn unknown_keys_are_named() {
    let e = assert_invalid(r#"{ "modle": "threejs" }"#, "/modle", "unknown key \"modle\"");
    assert!(e.to_string().contains("\"model\""), "lists what is allowed: {e}");
    assert_invalid(
        r#"{ "objects": [ {}, {}, { "geometry": { "type": "SphereGeometry", "widthSegmnts": 3 } } ] }"#,
        "/objects/2/geometry/widthSegmnts",
        "unknown key \"widthSegmnts\"",
    );
    assert_invalid(
        r#"{ "lights": [ { "type": "AmbientLight", "position": [0, 1, 0] } ] }"#,
        "/lights/0/position",
        "unknown key",
    );
    assert_invalid(r#"{ "objects": [ { "chidren": [] } ] }"#, "/objects/0/chidren", "unknown key");
    // Pointer tokens are escaped (RFC 6901).
    assert_invalid(r#"{ "a/b~c": 1 }"#, "/a~1b~0c", "unknown key \"a/b~c\"");
}

#[test]
fn wrong_types_are_named() {
    assert_invalid(r#"{ "size": "800x600" }"#, "/size", "expected an array, found a string");
    assert_invalid(
        r#"{ "camera": { "type": "PerspectiveCamera", "fov": "50" } }"#,
        "/camera/fov",
        "expected a number, found a string",
    );
    assert_invalid(r#"{ "objects": {} }"#, "/objects", "expected an array, found an object");
    assert_invalid(r#"{ "background": 0 }"#, "/background", "found a number");
    assert_invalid(
        r#"{ "lights": [ { "type": "PointLight", "position": [1, 2] } ] }"#,
        "/lights/0/position",
        "3 numbers",
    );
    assert_invalid(
        &with_material(r#"{ "type": "MeshBasicMaterial", "transparent": 1 }"#),
        "/objects/0/material/transparent",
        "expected a boolean, found a number",
    );
    assert_invalid(
        &with_material("7"),
        "/objects/0/material",
        "expected a material name or a material object, found a number",
    );
    let e = err("[]");
    assert_eq!(e.pointer(), Some(""));
    assert_eq!(e.to_string(), "scenes/test.json: at the top level: expected an object, found an array");
}

#[test]
fn unknown_enum_values_list_the_choices() {
    assert_invalid(r#"{ "model": "phong" }"#, "/model", "expected one of \"threejs\", \"textbook\", found \"phong\"");
    assert_invalid(
        &with_material(r#"{ "type": "MeshLambertMaterial", "side": "both" }"#),
        "/objects/0/material/side",
        "\"double\"",
    );
    assert_invalid(r#"{ "lights": [ { "type": "AreaLight" } ] }"#, "/lights/0/type", "\"SpotLight\"");
    assert_invalid(r##"{ "lights": [ { "color": "#ffffff" } ] }"##, "/lights/0", "missing required field \"type\"");
}

#[test]
fn missing_material_name() {
    let text = r#"{ "materials": { "red": { "type": "MeshBasicMaterial" } },
        "objects": [ { "geometry": { "type": "BoxGeometry" }, "material": "blue" } ] }"#;
    let e = assert_invalid(text, "/objects/0/material", "no material named \"blue\"");
    assert!(e.to_string().contains("red"), "names the defined ones: {e}");
}

#[test]
fn material_without_geometry_is_an_error() {
    assert_invalid(
        r#"{ "materials": { "m": { "type": "MeshBasicMaterial" } }, "objects": [ { "material": "m" } ] }"#,
        "/objects/0/material",
        "needs a geometry",
    );
}

#[test]
fn negative_segment_count() {
    assert_invalid(
        &with_geometry(r#"{ "type": "SphereGeometry", "widthSegments": -4 }"#),
        "/objects/0/geometry/widthSegments",
        "non-negative",
    );
    assert_invalid(
        &with_geometry(r#"{ "type": "BoxGeometry", "depthSegments": 0.5 }"#),
        "/objects/0/geometry/depthSegments",
        "at least 1",
    );
    assert_invalid(
        &with_geometry(r#"{ "type": "TorusKnotGeometry", "tubularSegments": 1e9 }"#),
        "/objects/0/geometry",
        "over the limit",
    );
    assert_invalid(
        &with_geometry(r#"{ "type": "TorusKnotGeometry", "tubularSegments": 1e12 }"#),
        "/objects/0/geometry/tubularSegments",
        "too large",
    );
}

#[test]
fn image_size_checks() {
    assert_invalid(r#"{ "size": [0, 600] }"#, "/size/0", "positive whole number");
    assert_invalid(r#"{ "size": [800, 0.5] }"#, "/size/1", "positive whole number");
    assert_invalid(r#"{ "size": [800] }"#, "/size", "[width, height]");
    assert_invalid(r#"{ "size": [16385, 10] }"#, "/size", "16384 pixels a side");
    assert_invalid(r#"{ "size": [16384, 16384] }"#, "/size", "over the limit");
    assert_invalid(r#"{ "size": [1e15, 1] }"#, "/size", "over the limit");
    assert_invalid(r#"{ "size": [1e30, 1] }"#, "/size/0", "too large");
    let l = Limits::default();
    assert!(l.check_image_size(1920, 1080).is_ok());
    assert!(l.check_image_size(0, 1).is_err());
}

#[test]
fn buffer_geometry_index_out_of_range() {
    assert_invalid(
        &with_geometry(
            r#"{ "type": "BufferGeometry", "positions": [0,0,0, 1,0,0, 0,1,0], "indices": [0, 1, 2, 2, 1, 3] }"#,
        ),
        "/objects/0/geometry/indices/5",
        "index 3 is out of range",
    );
    assert_invalid(
        &with_geometry(r#"{ "type": "BufferGeometry", "positions": [0,0,0, 1,0,0, 0,1,0], "indices": [0, 1, -2] }"#),
        "/objects/0/geometry/indices/2",
        "non-negative whole number",
    );
    assert_invalid(
        &with_geometry(r#"{ "type": "BufferGeometry", "positions": [0,0,0, 1,0,0, 0,1,0], "indices": [0, 1.5, 2] }"#),
        "/objects/0/geometry/indices/1",
        "whole number",
    );
}

#[test]
fn buffer_geometry_shape_errors() {
    assert_invalid(
        &with_geometry(r#"{ "type": "BufferGeometry", "positions": [] }"#),
        "/objects/0/geometry/positions",
        "empty geometry",
    );
    assert_invalid(
        &with_geometry(r#"{ "type": "BufferGeometry", "positions": [0,0,0, 1,0,0, 0,1,0], "indices": [] }"#),
        "/objects/0/geometry/indices",
        "empty geometry",
    );
    assert_invalid(
        &with_geometry(r#"{ "type": "BufferGeometry" }"#),
        "/objects/0/geometry",
        "missing required field \"positions\"",
    );
    assert_invalid(
        &with_geometry(r#"{ "type": "BufferGeometry", "positions": [0,0,0, 1,0] }"#),
        "/objects/0/geometry/positions",
        "multiple of 3",
    );
    assert_invalid(
        &with_geometry(r#"{ "type": "BufferGeometry", "positions": [0,0,0, 1,0,0] }"#),
        "/objects/0/geometry/positions",
        "consecutive triangles",
    );
    assert_invalid(
        &with_geometry(r#"{ "type": "BufferGeometry", "positions": [0,0,0, 1,0,0, 0,1,0], "uvs": [0,0, 1,0] }"#),
        "/objects/0/geometry/uvs",
        "3 vertices need 6",
    );
    assert_invalid(
        &with_geometry(r#"{ "type": "BufferGeometry", "positions": [0,0,0, 1,"0",0, 0,1,0] }"#),
        "/objects/0/geometry/positions/4",
        "expected a number, found a string",
    );
    assert_invalid(
        &with_geometry(r#"{ "type": "BufferGeometry", "positions": [0,0,0, 1,0,0, 0,1,1e300] }"#),
        "/objects/0/geometry/positions/8",
        "too large",
    );
    assert_invalid(
        &with_geometry(
            r#"{ "type": "BufferGeometry", "positions": [0,0,0, 1,0,0, 0,1,0], "normals": [0,0,1, 0,0,0, 0,0,1] }"#,
        ),
        "/objects/0/geometry/normals/3",
        "[0, 0, 0]",
    );
    assert_invalid(
        &with_geometry(
            r#"{ "type": "BufferGeometry", "positions": [0,0,0, 1,0,0, 0,1,0], "normals": [0,0,1, 0,0,1, 0,0,1], "computeNormals": true }"#,
        ),
        "/objects/0/geometry/computeNormals",
        "exclude each other",
    );
}

#[test]
fn standard_material_is_not_supported_yet() {
    assert_invalid(
        r#"{ "materials": { "pbr": { "type": "MeshStandardMaterial", "roughness": 0.5, "metalness": 1 } } }"#,
        "/materials/pbr/type",
        "MeshStandardMaterial is not supported yet",
    );
    // Its fields are still checked first.
    assert_invalid(
        r#"{ "materials": { "pbr": { "type": "MeshStandardMaterial", "roughness": 2 } } }"#,
        "/materials/pbr/roughness",
        "in [0, 1]",
    );
}

#[test]
fn tone_mapping_rules() {
    assert_invalid(
        r#"{ "model": "textbook", "toneMapping": "linear" }"#,
        "/toneMapping",
        "tone mapping belongs to the threejs model",
    );
    assert_invalid(r#"{ "toneMapping": "aces" }"#, "/toneMapping", "\"aces\" is not supported yet");
    for name in ["reinhard", "cineon", "agx", "neutral"] {
        assert_invalid(&format!(r#"{{ "toneMapping": "{name}" }}"#), "/toneMapping", "not supported yet");
    }
    assert_invalid(r#"{ "toneMapping": "filmic" }"#, "/toneMapping", "expected one of");
}

#[test]
fn shading_and_flat_shading_conflict() {
    assert_invalid(
        &with_material(r#"{ "type": "MeshPhongMaterial", "shading": "gouraud", "flatShading": true }"#),
        "/objects/0/material/flatShading",
        "conflicts with shading \"gouraud\"",
    );
    assert_invalid(
        &with_material(r#"{ "type": "MeshPhongMaterial", "shading": "flat", "flatShading": false }"#),
        "/objects/0/material/flatShading",
        "conflicts",
    );
}

#[test]
fn fields_of_other_material_types() {
    let e = assert_invalid(
        &with_material(r##"{ "type": "MeshLambertMaterial", "specular": "#ffffff" }"##),
        "/objects/0/material/specular",
        "\"specular\" is not a field of MeshLambertMaterial",
    );
    assert!(e.to_string().contains("MeshPhongMaterial"), "{e}");
    assert_invalid(
        &with_material(r#"{ "type": "MeshBasicMaterial", "shading": "flat" }"#),
        "/objects/0/material/shading",
        "MeshBasicMaterial is unlit",
    );
    assert_invalid(
        &with_material(r##"{ "type": "MeshBasicMaterial", "emissive": "#ff0000" }"##),
        "/objects/0/material/emissive",
        "unlit",
    );
    assert_invalid(
        &with_material(r#"{ "type": "MeshPhongMaterial", "roughness": 0.5 }"#),
        "/objects/0/material/roughness",
        "MeshStandardMaterial",
    );
}

#[test]
fn value_ranges() {
    let light = |l: &str| format!(r#"{{ "lights": [ {l} ] }}"#);
    assert_invalid(&light(r#"{ "type": "SpotLight", "angle": 0 }"#), "/lights/0/angle", "(0, 90]");
    assert_invalid(&light(r#"{ "type": "SpotLight", "angle": 91 }"#), "/lights/0/angle", "(0, 90]");
    assert!(parse(&light(r#"{ "type": "SpotLight", "angle": 90 }"#)).is_ok());
    assert_invalid(&light(r#"{ "type": "SpotLight", "penumbra": 1.5 }"#), "/lights/0/penumbra", "[0, 1]");
    assert_invalid(&light(r#"{ "type": "PointLight", "decay": -1 }"#), "/lights/0/decay", "≥ 0");
    assert_invalid(&light(r#"{ "type": "PointLight", "distance": -1 }"#), "/lights/0/distance", "≥ 0");
    assert_invalid(
        &light(r#"{ "type": "PointLight", "attenuation": [0, 0, 0] }"#),
        "/lights/0/attenuation",
        "not be all 0",
    );
    assert_invalid(&light(r#"{ "type": "PointLight", "attenuation": [1, -1, 0] }"#), "/lights/0/attenuation/1", "≥ 0");
    assert_invalid(
        &light(r#"{ "type": "DirectionalLight", "position": [0, 0, 0] }"#),
        "/lights/0/position",
        "must differ",
    );
    assert_invalid(&light(r#"{ "type": "AmbientLight", "color": [1, 0.5, -0.1] }"#), "/lights/0/color/2", "≥ 0");
    assert_invalid(&light(r##"{ "type": "AmbientLight", "color": "#fff" }"##), "/lights/0/color", "#rrggbb");
    let cam = |c: &str| format!(r#"{{ "camera": {{ "type": "PerspectiveCamera", {c} }} }}"#);
    assert_invalid(&cam(r#""near": 0"#), "/camera/near", "> 0");
    assert_invalid(&cam(r#""near": 5, "far": 5"#), "/camera/far", "> near");
    assert_invalid(&cam(r#""near": 3000"#), "/camera", "less than far");
    assert_invalid(&cam(r#""fov": 180"#), "/camera/fov", "(0, 180)");
    assert_invalid(&cam(r#""fov": 0"#), "/camera/fov", "(0, 180)");
    assert_invalid(&cam(r#""up": [0, 0, 0]"#), "/camera/up", "[0, 0, 0]");
    assert_invalid(&cam(r#""position": [1, 1, 1], "lookAt": [1, 1, 1]"#), "/camera/lookAt", "differ");
    assert_invalid(
        &with_material(r#"{ "type": "MeshBasicMaterial", "opacity": 1.5 }"#),
        "/objects/0/material/opacity",
        "[0, 1]",
    );
    assert_invalid(
        &with_material(r#"{ "type": "MeshPhongMaterial", "shininess": -1 }"#),
        "/objects/0/material/shininess",
        "≥ 0",
    );
    assert_invalid(r#"{ "objects": [ { "scale": 0 } ] }"#, "/objects/0/scale", "must not be 0");
    assert_invalid(r#"{ "objects": [ { "scale": "big" } ] }"#, "/objects/0/scale", "a number or an array of 3 numbers");
    assert_invalid(r#"{ "toneMappingExposure": -1 }"#, "/toneMappingExposure", "≥ 0");
}

#[test]
fn too_many_lights() {
    let lights = vec![r#"{ "type": "AmbientLight" }"#; 257].join(",");
    assert_invalid(&format!(r#"{{ "lights": [{lights}] }}"#), "/lights", "257 lights, over the limit of 256");
}

#[test]
fn model_file_paths() {
    let file_geometry = |p: &str| with_geometry(&format!(r#"{{ "type": "file", "path": "{p}" }}"#));
    assert_invalid(&file_geometry("../secret.obj"), "/objects/0/geometry/path", "path outside the scene's folder");
    assert_invalid(&file_geometry("models/../../x.obj"), "/objects/0/geometry/path", "path outside the scene's folder");
    assert_invalid(&file_geometry("/etc/passwd"), "/objects/0/geometry/path", "path outside the scene's folder");
    assert_invalid(&file_geometry("C:/x.obj"), "/objects/0/geometry/path", "path outside the scene's folder");
    assert_invalid(&file_geometry("models/bunny.obj"), "/objects/0/geometry/path", "model files are not supported yet");
    assert_invalid(
        &file_geometry("models/./../bunny.obj"),
        "/objects/0/geometry/path",
        "model files are not supported yet",
    );
}

/// `depth` nested objects, the innermost with a geometry.
fn nested(depth: usize) -> String {
    let mut s = r#"{ "geometry": { "type": "PlaneGeometry" } }"#.to_string();
    for _ in 1..depth {
        s = format!(r#"{{ "children": [ {s} ] }}"#);
    }
    format!(r#"{{ "objects": [ {s} ] }}"#)
}

#[test]
fn node_depth_limit() {
    let limits = Limits { max_node_depth: 3, ..Limits::default() };
    assert!(parse_native(&nested(3), file(), &limits).is_ok());
    let e = err_with(&nested(4), &limits);
    check_invalid(&e, "/objects/0/children/0/children/0/children/0", "nest 4 deep, over the limit of 3");
    // Deeper than serde_json's nesting limit: a clean syntax error, no stack overflow.
    let e = err(&nested(200));
    assert!(e.line_column().is_some(), "{e}");
    assert!(e.to_string().contains("recursion limit"), "{e}");
    let e = err(&"[".repeat(100_000));
    assert!(e.line_column().is_some(), "{e}");
}

#[test]
fn node_count_and_mesh_size_limits() {
    let limits = Limits { max_nodes: 3, ..Limits::default() };
    let e = err_with(r#"{ "objects": [ {}, { "children": [ {}, {} ] } ] }"#, &limits);
    check_invalid(&e, "/objects/1/children/1", "more than 3 objects");
    // Vertices are summed over every mesh in the scene.
    let limits = Limits { max_vertices: 1000, ..Limits::default() };
    let sphere = r#"{ "geometry": { "type": "SphereGeometry" } }"#; // 561 vertices
    assert!(parse_native(&format!(r#"{{ "objects": [ {sphere} ] }}"#), file(), &limits).is_ok());
    let e = err_with(&format!(r#"{{ "objects": [ {sphere}, {sphere} ] }}"#), &limits);
    check_invalid(&e, "/objects/1/geometry", "brings the scene to 1122, over the limit of 1000");
    let limits = Limits { max_triangles: 1, ..Limits::default() };
    let e = err_with(
        &with_geometry(r#"{ "type": "BufferGeometry", "positions": [0,0,0, 1,0,0, 0,1,0, 0,0,1, 1,0,1, 0,1,1] }"#),
        &limits,
    );
    check_invalid(&e, "/objects/0/geometry/positions", "2 triangles");
    let limits = Limits { max_input_bytes: 10, ..Limits::default() };
    let e = err_with(EXAMPLE, &limits);
    assert!(e.to_string().contains("over the input limit"), "{e}");
}

#[test]
fn no_input_panics() {
    // Every prefix of the example, and the example with each byte replaced by a few others.
    for end in (0..EXAMPLE.len()).filter(|&i| EXAMPLE.is_char_boundary(i)) {
        let _ = parse(&EXAMPLE[..end]);
    }
    let bytes = EXAMPLE.as_bytes();
    for i in 0..bytes.len() {
        for replacement in [b'0', b'-', b'"', b'[', b'}'] {
            let mut b = bytes.to_vec();
            b[i] = replacement;
            if let Ok(text) = std::str::from_utf8(&b) {
                let _ = parse(text);
            }
        }
    }
    for weird in [
        "null",
        "1",
        "\"x\"",
        "{\"objects\": [null]}",
        "{\"lights\": [[]]}",
        "{\"materials\": []}",
        "{\"objects\": [{\"geometry\": {\"type\": \"SphereGeometry\", \"widthSegments\": 4294967296}}]}",
        "{\"objects\": [{\"geometry\": {\"type\": \"IcosahedronGeometry\", \"detail\": 4294967295}}]}",
        "{\"objects\": [{\"geometry\": {\"type\": \"PlaneGeometry\", \"width\": 1e308, \"height\": 1e308}}]}",
        "{\"objects\": [{\"position\": [1e308, 0, 0], \"scale\": 1e308, \"geometry\": {\"type\": \"BoxGeometry\"}}]}",
        "{\"camera\": {\"type\": \"OrthographicCamera\", \"left\": 1, \"right\": 1}}",
        "{\"objects\": [{\"geometry\": {\"type\": \"TorusKnotGeometry\", \"p\": 0}}]}",
    ] {
        let _ = parse(weird);
    }
}

// ---------------------------------------------------------------- load(): files and dispatch

struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("shadekit-native-loader-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }

    fn write(&self, name: &str, contents: &[u8]) -> PathBuf {
        let path = self.0.join(name);
        std::fs::write(&path, contents).unwrap();
        path
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn load_dispatches_on_extension_and_content() {
    let dir = TempDir::new("dispatch");
    let limits = Limits::default();
    let scene = load(&dir.write("a.json", EXAMPLE.as_bytes()), &limits).expect("native scene");
    assert_eq!(scene.objects.len(), 2);
    // A UTF-8 byte-order mark is skipped.
    let with_bom = [b"\xEF\xBB\xBF".as_slice(), EXAMPLE.as_bytes()].concat();
    assert!(load(&dir.write("bom.json", &with_bom), &limits).is_ok());
    // No extension: sniffed as JSON.
    assert!(load(&dir.write("noext", EXAMPLE.as_bytes()), &limits).is_ok());

    let three = dir.write("three.json", br#"{ "metadata": { "version": 4.6, "type": "Object" }, "object": {} }"#);
    // metadata.type "Object" goes to the three.js JSON loader (tests/threejs_loader.rs).
    let e = load(&three, &limits).unwrap_err();
    assert_eq!(e.pointer(), Some("/object"), "{e}");
    assert!(e.to_string().contains("missing required field \"type\""), "{e}");
    for (name, what) in [("m.gltf", "glTF"), ("m.glb", "glTF"), ("m.obj", "OBJ")] {
        let e = load(&dir.write(name, b"whatever"), &limits).unwrap_err();
        assert!(e.to_string().contains(what) && e.to_string().contains("not supported yet"), "{e}");
        assert_eq!(e.file(), dir.0.join(name));
    }
    let e = load(&dir.write("m.txt", b"hello"), &limits).unwrap_err();
    assert!(e.to_string().contains("unknown file type \".txt\""), "{e}");

    let missing = dir.0.join("missing.json");
    let e = load(&missing, &limits).unwrap_err();
    assert!(e.to_string().starts_with(&format!("{}: cannot read: ", missing.display())), "{e}");

    let e = load(&dir.write("bad.json", b"{ \"model\": }"), &limits).unwrap_err();
    assert_eq!(e.line_column(), Some((1, 12)), "{e}");

    let e = load(&dir.write("latin1.json", b"{ \"model\": \"\xe9\" }"), &limits).unwrap_err();
    assert!(e.to_string().contains("UTF-8"), "{e}");

    let small = Limits { max_input_bytes: 100, ..Limits::default() };
    let e = load(&dir.write("big.json", EXAMPLE.as_bytes()), &small).unwrap_err();
    assert!(e.to_string().contains("over the input limit of 100 bytes"), "{e}");
}
