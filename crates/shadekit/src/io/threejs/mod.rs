//! three.js JSON scenes (`Object3D.toJSON()`, read as `ObjectLoader.parse` reads them; format
//! 4.x, `metadata.type == "Object"`, SHADING.md §T7) → [`Scene`].
//!
//! The aim is the image three.js r187's WebGLRenderer draws with its defaults (no tone mapping,
//! no shadows, no stencil buffer, no MSAA, `localClippingEnabled` off). Everything that cannot
//! change those pixels is accepted silently; what three.js would draw and we cannot draw the
//! same is an error when the difference would be large, and a warning (one line, with the JSON
//! pointer) when it is at most a rounding step or confined to exact depth ties. Keys that neither
//! three.js nor we read are warned about, never errors. A problem only counts where three.js
//! would draw it: a material, geometry or field used only by invisible nodes (or by nodes that
//! the camera's `layers` exclude) is never checked.
//!
//! The output: [`LightingModel::ThreeJs`], [`DrawOrder::ThreeJs`] (renderOrder, then material in
//! file order, then depth), no tone mapping, `size` = 800 × round(800 / aspect) of the chosen
//! camera. Pass 1 ([`tree`]) reads the whole node tree and its matrices ([`transform`]: three.js
//! decomposes and recomposes a loaded `matrix`); pass 2 ([`objects`]) builds nodes, lights and
//! the camera, building [`geometry`] and checking [`materials`] only as drawn meshes use them.
//!
//! | where | field | decision |
//! |---|---|---|
//! | top level | `textures`, `images`, `shapes`, `skeletons`, `animations`, `nodes` | silent (only references to them matter) |
//! | top level | `metadata.version` not 4.x | warning |
//! | Scene (root) | `background` integer | the background colour (sRGB hex) |
//! | Scene (root) | `background` texture uuid | **error** |
//! | Scene (root) | `fog` while a drawn material has `fog: true` (the default) | **error** |
//! | Scene (root) | `environment` | warning (only MeshStandard/Physical read it) |
//! | Scene | `backgroundBlurriness/Intensity/Rotation`, `environmentIntensity/Rotation` | silent |
//! | every node | `visible: false` | the node and its subtree are skipped |
//! | every node | `layers` sharing no bit with the camera's | not drawn / light unused; children still visited |
//! | every node | `matrix` (+ `matrixAutoUpdate`, `pivot`), else `position`/`rotation`/`quaternion`/`scale` | as three.js composes them ([`transform`]); a singular `matrix` → warning (three.js makes it scale 1) |
//! | every node | `renderOrder` (and a Group's, as `groupOrder`) | `Node::render_order` |
//! | every node | `castShadow`, `receiveShadow`, `shadow`, `frustumCulled`, `static`, `up`, `userData`, `animations`, `morphTargetDictionary` | silent |
//! | node types | Line, LineLoop, LineSegments, Points, Sprite, SkinnedMesh, InstancedMesh, BatchedMesh | warning; not drawn, children kept |
//! | node types | LOD | warning; skipped with its subtree |
//! | node types | RectAreaLight | warning (lights only MeshStandard/Physical) |
//! | node types | LightProbe | warning; its light is left out |
//! | node types | Bone | silent container |
//! | node types | unknown type | warning; a container (ObjectLoader makes it an Object3D) |
//! | Mesh | `geometry` missing | warning; draws nothing (as three.js's empty default geometry) |
//! | Mesh | `material` missing | a new white MeshBasicMaterial, ordered after the file's materials |
//! | Mesh | unknown geometry or material uuid | **error** at the field |
//! | Mesh | `morphTargetInfluences` ≠ 0 with morph targets | **error** |
//! | cameras | `view` enabled, `filmOffset` ≠ 0 | **error** |
//! | cameras | `zoom` | honoured (DESIGN.md §4) |
//! | cameras | `focus`, `filmGauge` | silent |
//! | lights | `color`, `intensity`, `distance`, `decay`, `angle`, `penumbra`, `groundColor`, `target` | three.js's defaults; a target uuid not in the tree is the origin |
//! | SpotLight | `map` | **error** |
//! | materials | MeshBasic/Lambert/Phong | read |
//! | materials | MeshStandard/Physical | **error** "not supported yet" |
//! | materials | any other type | **error** naming it |
//! | materials | any texture (`map`, `envMap`, `normalMap`, `alphaMap`, …) | **error** |
//! | materials | `wireframe: true`, `depthTest: false`, `colorWrite: false` | **error** |
//! | materials | `blending` Additive/Subtractive/Multiply/Custom; NoBlending when transparent | **error** (blending applies even to opaque materials) |
//! | materials | `depthFunc` other than LessEqual; LessDepth | **error**; LessDepth → warning (differs only on exact ties) |
//! | materials | `depthWrite: false` | opaque: **error** (later draws show through); transparent: warning |
//! | materials | `alphaTest > 0` | exact: opacity < alphaTest draws nothing, else no effect; with `alphaToCoverage` **error** |
//! | materials | `alphaHash` with opacity < 1 | **error** (random discard) |
//! | materials | `polygonOffset` with a non-zero factor or units | warning (changes only near-coincident surfaces) |
//! | materials | `dithering: true` | warning (±0.25/255) |
//! | materials | `clippingPlanes` | warning (ignored, as with `localClippingEnabled` off) |
//! | materials | `toneMapped`, `premultipliedAlpha`, `shadowSide`, stencil, blend factors, `forceSinglePass`, envMap/other-material fields | silent |
//! | materials | `vertexColors` with per-vertex alpha ≠ 1 and `transparent`/`alphaTest`/`alphaHash` | **error**; otherwise the alpha is ignored as three.js ignores it |
//! | geometries | Box, Sphere, Plane, Cylinder, Cone, TorusKnot, Icosahedron | built by our generators (radians) |
//! | geometries | any other parametric type, InstancedBufferGeometry | **error** "not supported yet" |
//! | BufferGeometry | `interleavedBuffers`, `arrayBuffers`, interleaved/instanced attributes | **error** |
//! | BufferGeometry | `Float64Array` attribute | warning (rounded to f32; WebGLRenderer refuses to draw it) |
//! | BufferGeometry | `morphAttributes` | warning (base shape drawn) |
//! | BufferGeometry | `drawRange` | warning (BufferGeometryLoader does not read it either) |
//! | BufferGeometry | `boundingSphere`, `boundingBox`, `morphTargetsRelative`, attributes other than position/normal/uv/color | silent |
//! | BufferGeometry | a zero normal | warning |
//!
//! [`Scene`]: crate::scene::Scene
//! [`LightingModel::ThreeJs`]: crate::scene::LightingModel::ThreeJs
//! [`DrawOrder::ThreeJs`]: crate::scene::DrawOrder::ThreeJs

pub(crate) mod geometry;
mod materials;
mod objects;
pub(crate) mod transform;
mod tree;

use crate::color::{from_hex_u32, Rgb};
use crate::io::json::{Json, Value};
use crate::io::json_reader::{At, Invalid, Res};
use crate::io::primitives::Totals;
use crate::io::{CameraInfo, LoadOptions};
use crate::scene::{Camera, DrawOrder, LightingModel, Scene, ToneMapping};
use geometry::Geometries;
use materials::Materials;
use objects::Builder;

/// Warnings of one load, each at a JSON pointer.
#[derive(Default)]
pub(crate) struct Warnings {
    pub list: Vec<Invalid>,
}

impl Warnings {
    pub fn push(&mut self, at: &At, message: impl Into<String>) {
        self.list.push(at.err(message));
    }

    pub fn push_invalid(&mut self, warning: Invalid) {
        self.list.push(warning);
    }
}

/// What a three.js file gave.
pub(crate) struct Parsed {
    pub scene: Scene,
    pub warnings: Vec<Invalid>,
    pub cameras: Vec<CameraInfo>,
}

/// A three.js JSON colour: an sRGB hex integer (`Color.getHex()`).
pub(crate) fn hex_color(at: &At) -> Res<Rgb> {
    let v = at.f64()?;
    if v.fract() != 0.0 || !(0.0..=16_777_215.0).contains(&v) {
        return Err(at.err(format!("expected a colour as an integer from 0 to 0xffffff, found {v}")));
    }
    Ok(from_hex_u32(v as u32))
}

const TOP_KEYS: &[&str] = &[
    "metadata",
    "geometries",
    "materials",
    "textures",
    "images",
    "shapes",
    "skeletons",
    "animations",
    "nodes",
    "object",
];

/// The output image width for three.js scenes (DESIGN.md §4); the height follows the camera.
pub(crate) const WIDTH: u32 = 800;

pub(crate) fn parse(value: &Json, options: &LoadOptions) -> Res<Parsed> {
    let root = At::root(value);
    let top = root.object()?;
    let mut warnings = Warnings::default();
    for key in top.map.keys() {
        if !TOP_KEYS.contains(&key) {
            let at = top.get(key).unwrap_or_else(|| root.clone());
            warnings.push(&at, format!("unknown top-level field \"{key}\" is ignored"));
        }
    }
    let metadata = top.req("metadata")?.object()?;
    let kind = metadata.req("type")?;
    if kind.str()? != "Object" {
        return Err(
            kind.err(format!("expected \"Object\" (a scene from Object3D.toJSON()), found \"{}\"", kind.str()?))
        );
    }
    if let Some(at) = metadata.get("version") {
        let v = at.f64()?;
        if !(4.0..5.0).contains(&v) {
            warnings.push(&at, format!("format version {v}: this loader reads version 4.x"));
        }
    }
    let geometries = Geometries::read(top.get("geometries"))?;
    let materials = Materials::read(top.get("materials"))?;
    let object_at = top.req("object")?;
    let tree = tree::read_tree(&object_at, &options.limits, &mut warnings)?;

    // The camera: the first in pre-order, or the one named.
    let cameras: Vec<usize> = (0..tree.nodes.len())
        .filter(|&i| matches!(tree.nodes[i].kind, "PerspectiveCamera" | "OrthographicCamera"))
        .collect();
    let chosen = match &options.camera {
        Some(name) => match cameras.iter().copied().find(|&i| tree.nodes[i].name == Some(name.as_str())) {
            Some(i) => Some(i),
            None => {
                let names: Vec<String> =
                    cameras.iter().filter_map(|&i| tree.nodes[i].name).map(|n| format!("\"{n}\"")).collect();
                let unnamed = cameras.len() - names.len();
                let mut known = if names.is_empty() { "no named cameras".to_string() } else { names.join(", ") };
                if unnamed > 0 {
                    known.push_str(&format!(" and {unnamed} unnamed"));
                }
                if cameras.is_empty() {
                    known = "the file has no camera".into();
                }
                return Err(object_at.err(format!("no camera named \"{name}\" (cameras: {known})")));
            }
        },
        None => cameras.first().copied(),
    };
    let mut scene = Scene::new();
    scene.model = LightingModel::ThreeJs;
    scene.draw_order = DrawOrder::ThreeJs;
    scene.tone_mapping = ToneMapping::None;
    let camera_layers = match chosen {
        Some(i) => {
            let n = &tree.nodes[i];
            let (projection, aspect, blame) = objects::projection(&n.obj, &n.at)?;
            scene.camera = Some(Camera { projection, world: n.world });
            scene.size = match options.size {
                Some(size) => size,
                None => {
                    let height = (WIDTH as f64 / aspect).round();
                    options.limits.check_image_size(WIDTH as u64, height as u64).map_err(|m| {
                        blame.err(format!(
                            "the camera's aspect {aspect} at the default width of {WIDTH} pixels gives {m}"
                        ))
                    })?;
                    [WIDTH, height as u32]
                }
            };
            n.layers
        }
        None => {
            warnings.push(&object_at, "the scene has no camera: the automatic view is used");
            1
        }
    };
    let root_node = &tree.nodes[0];
    if root_node.kind == "Scene" {
        if let Some(at) = root_node.obj.get("background") {
            match at.value {
                Value::Null => {}
                Value::Number(_) => scene.background = hex_color(&at)?,
                _ => return Err(at.err("a texture background is not supported yet (only a colour)")),
            }
        }
        if let Some(at) = root_node.obj.get("environment") {
            if !at.value.is_null() {
                warnings
                    .push(&at, "scene.environment is ignored (it lights only MeshStandard and MeshPhysical materials)");
            }
        }
    }

    let mut builder = Builder {
        tree: &tree,
        camera_layers,
        geometries,
        materials,
        meshes: Vec::new(),
        lights: Vec::new(),
        limits: &options.limits,
        totals: Totals::default(),
        warnings: &mut warnings,
        order_keys: Vec::new(),
        fogged: None,
    };
    let mut objects: Vec<_> = builder.node(0, 0.0)?.into_iter().collect();
    builder.finish_render_order(&mut objects);
    if root_node.kind == "Scene" {
        if let (Some(fog), Some((material, mesh))) = (root_node.obj.get("fog"), &builder.fogged) {
            if !fog.value.is_null() {
                return Err(fog.err(format!(
                    "fog is not supported yet (it would apply to the material at {material}, drawn by the mesh at {mesh})"
                )));
            }
        }
    }
    scene.objects = objects;
    scene.lights = builder.lights;
    scene.geometries = builder.meshes;
    scene.materials = builder.materials.list;

    let cameras = cameras
        .iter()
        .map(|&i| CameraInfo {
            name: tree.nodes[i].name.map(str::to_owned),
            kind: tree.nodes[i].kind.to_owned(),
            pointer: tree.nodes[i].at.pointer.clone(),
            selected: chosen == Some(i),
        })
        .collect();
    Ok(Parsed { scene, warnings: warnings.list, cameras })
}
