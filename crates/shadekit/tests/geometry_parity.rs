//! Bit-for-bit parity of the primitive generators with three.js r187.
//!
//! `tests/fixtures/geometry/threejs_r187.json` was written by `generate.mjs` (next to it; how to
//! rerun it is at its top) from three.js 0.187.0 under Node. For every case the test builds the
//! same geometry with shadekit and requires every position, normal and uv to have exactly the
//! Float32Array bits three.js stored (signed zeros included; a NaN only has to be a NaN, as
//! three.js's 0-segment boxes make them), the same index list (`0..n` for the non-indexed
//! icosahedron) and the same groups.
//!
//! Exactness is possible because both sides do the same f64 operations in the same order and
//! round to f32 once. The transcendental functions (sin, cos, atan2) are the one place where
//! V8's Math and Rust's libm could differ by an ulp in f64; no case here needs the 1-ulp
//! allowance `MAX_ULPS` would give, so it is 0.

use std::collections::BTreeMap;

use serde_json::Value;
use shadekit::geometry::{
    BoxGeometry, CylinderGeometry, IcosahedronGeometry, Mesh, PlaneGeometry, SphereGeometry, TorusKnotGeometry,
};

/// Largest accepted distance, in f32 ulps, between a value and three.js's.
const MAX_ULPS: u32 = 0;

fn fixture() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/geometry/threejs_r187.json");
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).expect("fixture is JSON")
}

/// A case's parameters: floats from their exact f64 bits, counts and flags from the numbers.
struct Params<'a>(&'a Value);

impl Params<'_> {
    fn f64(&self, name: &str) -> f64 {
        let hex = self.0["paramBits"][name].as_str().unwrap_or_else(|| panic!("no bits for {name}"));
        f64::from_bits(u64::from_str_radix(hex, 16).expect("hex bits"))
    }

    fn u32(&self, name: &str) -> u32 {
        let n = self.0["params"][name].as_u64().unwrap_or_else(|| panic!("{name} is not a count"));
        u32::try_from(n).expect("count fits u32")
    }

    fn bool(&self, name: &str) -> bool {
        self.0["params"][name].as_bool().unwrap_or_else(|| panic!("{name} is not a bool"))
    }
}

fn build(case: &Value) -> (Mesh, (u64, u64)) {
    let p = Params(case);
    match case["type"].as_str().expect("type") {
        "SphereGeometry" => {
            let g = SphereGeometry {
                radius: p.f64("radius"),
                width_segments: p.u32("widthSegments"),
                height_segments: p.u32("heightSegments"),
                phi_start: p.f64("phiStart"),
                phi_length: p.f64("phiLength"),
                theta_start: p.f64("thetaStart"),
                theta_length: p.f64("thetaLength"),
            };
            (g.build(), g.counts())
        }
        "BoxGeometry" => {
            let g = BoxGeometry {
                width: p.f64("width"),
                height: p.f64("height"),
                depth: p.f64("depth"),
                width_segments: p.u32("widthSegments"),
                height_segments: p.u32("heightSegments"),
                depth_segments: p.u32("depthSegments"),
            };
            (g.build(), g.counts())
        }
        "PlaneGeometry" => {
            let g = PlaneGeometry {
                width: p.f64("width"),
                height: p.f64("height"),
                width_segments: p.u32("widthSegments"),
                height_segments: p.u32("heightSegments"),
            };
            (g.build(), g.counts())
        }
        "CylinderGeometry" => {
            let g = CylinderGeometry {
                radius_top: p.f64("radiusTop"),
                radius_bottom: p.f64("radiusBottom"),
                height: p.f64("height"),
                radial_segments: p.u32("radialSegments"),
                height_segments: p.u32("heightSegments"),
                open_ended: p.bool("openEnded"),
                theta_start: p.f64("thetaStart"),
                theta_length: p.f64("thetaLength"),
            };
            (g.build(), g.counts())
        }
        "TorusKnotGeometry" => {
            let g = TorusKnotGeometry {
                radius: p.f64("radius"),
                tube: p.f64("tube"),
                tubular_segments: p.u32("tubularSegments"),
                radial_segments: p.u32("radialSegments"),
                p: p.f64("p"),
                q: p.f64("q"),
            };
            (g.build(), g.counts())
        }
        "IcosahedronGeometry" => {
            let g = IcosahedronGeometry { radius: p.f64("radius"), detail: p.u32("detail") };
            (g.build(), g.counts())
        }
        other => panic!("unknown geometry type {other}"),
    }
}

fn u32s(v: &Value) -> Vec<u32> {
    v.as_array().expect("array").iter().map(|x| x.as_u64().expect("u32") as u32).collect()
}

/// Distance in ulps between two f32 bit patterns (0 for two NaNs; `u32::MAX` for one NaN).
fn ulps(a: u32, b: u32) -> u32 {
    let (fa, fb) = (f32::from_bits(a), f32::from_bits(b));
    if fa.is_nan() || fb.is_nan() {
        return if fa.is_nan() && fb.is_nan() { 0 } else { u32::MAX };
    }
    // Map the bits onto a line where adjacent floats are adjacent integers (−0 and +0 apart by 1,
    // so a sign-of-zero difference counts as 1 ulp).
    let key = |x: u32| {
        if x & 0x8000_0000 != 0 {
            -((x & 0x7fff_ffff) as i64) - 1
        } else {
            x as i64
        }
    };
    (key(a) - key(b)).unsigned_abs().min(u32::MAX as u64) as u32
}

/// Compares one attribute; returns a description of each value off by more than `MAX_ULPS`,
/// and records every non-zero distance in `histogram`.
fn compare(name: &str, ours: &[f32], theirs: &[u32], histogram: &mut BTreeMap<u32, usize>) -> Vec<String> {
    if ours.len() != theirs.len() {
        return vec![format!("{name}: {} values, three.js has {}", ours.len(), theirs.len())];
    }
    let mut bad = Vec::new();
    for (k, (&a, &b)) in ours.iter().zip(theirs).enumerate() {
        let d = ulps(a.to_bits(), b);
        if d > 0 {
            *histogram.entry(d).or_default() += 1;
        }
        if d > MAX_ULPS {
            bad.push(format!(
                "{name}[{k}] = {a:e} ({:#010x}), three.js {:e} ({b:#010x}), {d} ulp",
                a.to_bits(),
                f32::from_bits(b)
            ));
        }
    }
    bad
}

#[test]
fn generators_match_threejs_r187() {
    let fixture = fixture();
    assert_eq!(fixture["three"], "0.187.0");
    let cases = fixture["cases"].as_array().expect("cases");
    assert!(cases.len() >= 20, "the fixture lost cases");

    let mut failures = Vec::new();
    let mut histogram = BTreeMap::new();
    let mut values = 0usize;
    for (n, case) in cases.iter().enumerate() {
        let what = format!("case {n} {} {}", case["type"], case["params"]);
        let (mesh, counts) = build(case);
        let mut bad = Vec::new();

        let positions: Vec<f32> = mesh.positions.iter().flat_map(|p| p.to_array()).collect();
        let normals: Vec<f32> = mesh.normals.as_ref().expect("normals").iter().flat_map(|p| p.to_array()).collect();
        let uvs: Vec<f32> = mesh.uvs.as_ref().expect("uvs").iter().flat_map(|p| p.to_array()).collect();
        values += positions.len() + normals.len() + uvs.len();
        bad.extend(compare("position", &positions, &u32s(&case["position"]), &mut histogram));
        bad.extend(compare("normal", &normals, &u32s(&case["normal"]), &mut histogram));
        bad.extend(compare("uv", &uvs, &u32s(&case["uv"]), &mut histogram));

        let index = u32s(&case["index"]);
        if mesh.indices != index {
            let at = mesh.indices.iter().zip(&index).position(|(a, b)| a != b);
            bad.push(format!(
                "index differs ({} vs {} entries, first difference at {at:?})",
                mesh.indices.len(),
                index.len()
            ));
        }
        let groups: Vec<[u32; 3]> = mesh.groups.iter().map(|g| [g.start, g.count, g.material_index]).collect();
        let their_groups: Vec<[u32; 3]> = case["groups"]
            .as_array()
            .expect("groups")
            .iter()
            .map(|g| {
                let g = u32s(g);
                [g[0], g[1], g[2]]
            })
            .collect();
        if groups != their_groups {
            bad.push(format!("groups {groups:?}, three.js {their_groups:?}"));
        }
        if counts != (mesh.vertex_count() as u64, mesh.triangle_count() as u64) {
            bad.push(format!("counts() {counts:?} disagrees with the built mesh"));
        }
        if !bad.is_empty() {
            bad.truncate(10);
            failures.push(format!("{what}:\n  {}", bad.join("\n  ")));
        }
    }
    eprintln!("compared {values} values in {} cases; ulp distances > 0: {histogram:?}", cases.len());
    assert!(
        failures.is_empty(),
        "{} of {} cases differ from three.js:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}
