//! The top level of a native scene, its camera and its lights (DESIGN.md §4).
//!
//! Fields are read in an order that lets later checks depend on earlier ones: `model` first
//! (tone mapping is a threejs-model feature), `size` through
//! [`Limits::check_image_size`](crate::io::Limits::check_image_size), then
//! the camera, lights, the material map and finally the object tree, which refers to the
//! materials by name. Angles stay in degrees where the scene model keeps degrees (the camera's
//! `fov`, a spot light's `angle`).

use super::materials::{self, Materials};
use super::objects;
use super::Ctx;
use crate::color::Rgb;
use crate::io::json_reader::{orthographic_extents, At, Obj, Res};
use crate::io::threejs::transform;
use crate::scene::{look_at_matrix, Camera, Light, LightKind, LightingModel, Projection, Scene, ToneMapping};
use glam::{DMat4, DVec3};

const TOP_KEYS: &[&str] =
    &["model", "background", "size", "toneMapping", "toneMappingExposure", "camera", "lights", "materials", "objects"];

const TONE_MAPPINGS: &[&str] = &["none", "linear", "reinhard", "cineon", "aces", "agx", "neutral"];

pub(super) fn parse_scene(root: &At, ctx: &mut Ctx) -> Res<Scene> {
    let top = root.object()?;
    top.only(TOP_KEYS)?;
    let mut scene = Scene::new();

    scene.model = match top.one_of_or("model", &["threejs", "textbook"], "threejs")? {
        "textbook" => LightingModel::Textbook,
        _ => LightingModel::ThreeJs,
    };
    scene.background = top.color_or("background", Rgb::ZERO)?;
    if let Some(at) = top.get("size") {
        scene.size = parse_size(&at, ctx)?;
    }
    if let Some(at) = top.get("toneMapping") {
        scene.tone_mapping = parse_tone_mapping(&at, scene.model)?;
    }
    scene.tone_mapping_exposure =
        top.opt("toneMappingExposure", |at| at.f32_where(|v| v >= 0.0, "a number ≥ 0"))?.unwrap_or(1.0);
    scene.camera = top.opt("camera", parse_camera)?;
    if let Some(at) = top.get("lights") {
        scene.lights = parse_lights(&at, ctx)?;
    }
    let mut mats = match top.get("materials") {
        Some(at) => materials::parse_material_map(&at)?,
        None => Materials::default(),
    };
    if let Some(at) = top.get("objects") {
        scene.objects = objects::parse_objects(&at, ctx, &mut mats, &mut scene.geometries)?;
    }
    scene.materials = mats.into_list();
    Ok(scene)
}

fn parse_size(at: &At, ctx: &Ctx) -> Res<[u32; 2]> {
    let items = at.array()?;
    if items.len() != 2 {
        return Err(at.err(format!("expected [width, height], found {} elements", items.len())));
    }
    let width = at.element(0).positive_integer()?;
    let height = at.element(1).positive_integer()?;
    ctx.limits.check_image_size(width, height).map_err(|m| at.err(m))?;
    match (u32::try_from(width), u32::try_from(height)) {
        (Ok(w), Ok(h)) => Ok([w, h]),
        _ => Err(at.err(format!("image size {width}x{height} is too large"))),
    }
}

fn parse_tone_mapping(at: &At, model: LightingModel) -> Res<ToneMapping> {
    let name = at.one_of(TONE_MAPPINGS)?;
    if model == LightingModel::Textbook && name != "none" {
        return Err(at.err(format!(
            "tone mapping belongs to the threejs model: a \"textbook\" scene must have toneMapping \"none\", found \"{name}\""
        )));
    }
    match name {
        "none" => Ok(ToneMapping::None),
        "linear" => Ok(ToneMapping::Linear),
        other => Err(at.err(format!("toneMapping \"{other}\" is not supported yet (supported: \"none\", \"linear\")"))),
    }
}

const PERSPECTIVE_KEYS: &[&str] = &["type", "fov", "near", "far", "aspect", "zoom", "position", "up", "lookAt"];
const ORTHOGRAPHIC_KEYS: &[&str] =
    &["type", "left", "right", "top", "bottom", "near", "far", "zoom", "position", "up", "lookAt"];

fn parse_camera(at: &At) -> Res<Camera> {
    let o = at.object()?;
    let kind = o.kind(&["PerspectiveCamera", "OrthographicCamera"])?;
    let perspective = kind == "PerspectiveCamera";
    o.only(if perspective { PERSPECTIVE_KEYS } else { ORTHOGRAPHIC_KEYS })?;

    let near = o.opt("near", |at| at.f64_where(|v| v > 0.0, "a number > 0"))?.unwrap_or(0.1);
    let far = match o.get("far") {
        Some(at) => at.f64_where(|v| v > near, &format!("a number > near ({near})"))?,
        None if 2000.0 > near => 2000.0,
        None => return Err(o.err(format!("near ({near}) must be less than far (default 2000)"))),
    };
    let zoom = o.opt("zoom", |at| at.f64_where(|v| v > 0.0, "a number > 0"))?.unwrap_or(1.0);
    let projection = if perspective {
        let fov = o.opt("fov", |at| at.f64_where(|v| v > 0.0 && v < 180.0, "in (0, 180) degrees"))?.unwrap_or(50.0);
        let aspect = o.opt("aspect", |at| at.f64_where(|v| v > 0.0, "a number > 0"))?;
        Projection::Perspective { fov, near, far, aspect, zoom }
    } else {
        let (left, right, top, bottom) = orthographic_extents(&o)?;
        Projection::Orthographic { left, right, top, bottom, near, far, zoom }
    };

    let position = o.vec3_or("position", DVec3::ZERO)?;
    let up = match o.get("up") {
        Some(at) => {
            let up = at.vec3()?;
            if up.length_squared() == 0.0 {
                return Err(at.err("up must not be [0, 0, 0]"));
            }
            up
        }
        None => DVec3::Y,
    };
    let world = match o.get("lookAt") {
        Some(at) => {
            let target = at.vec3()?;
            if target == position {
                return Err(at.err("lookAt must differ from the camera's position"));
            }
            // three.js's Object3D.lookAt for a camera: the look-at rotation becomes the
            // quaternion, and the matrix is composed from position and quaternion, so a native
            // camera and a three.js-built one agree to the bit.
            let rotation = look_at_matrix(position, target, up);
            let m = transform::compose(position, transform::quaternion_from_rotation_matrix(&rotation), DVec3::ONE);
            if !m.is_finite() {
                return Err(at.err("the camera orientation from position, up and lookAt is not finite"));
            }
            m
        }
        None => DMat4::from_translation(position),
    };
    Ok(Camera { projection, world })
}

const LIGHT_TYPES: &[&str] = &["AmbientLight", "HemisphereLight", "DirectionalLight", "PointLight", "SpotLight"];

fn parse_lights(at: &At, ctx: &Ctx) -> Res<Vec<Light>> {
    let count = at.array()?.len();
    if count > ctx.limits.max_lights {
        return Err(at.err(format!("{count} lights, over the limit of {}", ctx.limits.max_lights)));
    }
    at.items()?.iter().map(parse_light).collect()
}

fn parse_light(at: &At) -> Res<Light> {
    let o = at.object()?;
    let kind = o.kind(LIGHT_TYPES)?;
    let allowed: &[&str] = match kind {
        "AmbientLight" => &["type", "color", "intensity"],
        "HemisphereLight" => &["type", "color", "intensity", "groundColor", "position"],
        "DirectionalLight" => &["type", "color", "intensity", "position", "target"],
        "PointLight" => &["type", "color", "intensity", "position", "distance", "decay", "attenuation"],
        _ => &[
            "type",
            "color",
            "intensity",
            "position",
            "target",
            "angle",
            "penumbra",
            "distance",
            "decay",
            "attenuation",
        ],
    };
    o.only(allowed)?;
    let color = o.color_or("color", Rgb::ONE)?;
    let intensity = o.opt("intensity", |at| at.f32_where(|v| v >= 0.0, "a number ≥ 0"))?.unwrap_or(1.0);
    let kind = match kind {
        "AmbientLight" => LightKind::Ambient,
        "HemisphereLight" => {
            let ground = o.color_or("groundColor", Rgb::ONE)?;
            let position = o.vec3_or("position", DVec3::Y)?;
            if position == DVec3::ZERO {
                return Err(o
                    .req("position")?
                    .err("only the direction of position matters, so it must not be [0, 0, 0]"));
            }
            LightKind::Hemisphere { ground, position }
        }
        "DirectionalLight" => {
            let (position, target) = position_target(&o)?;
            LightKind::Directional { position, target }
        }
        "PointLight" => {
            let position = o.vec3_or("position", DVec3::ZERO)?;
            let (distance, decay, attenuation) = falloff(&o)?;
            LightKind::Point { position, distance, decay, attenuation }
        }
        _ => {
            let (position, target) = position_target(&o)?;
            let degrees =
                o.opt("angle", |at| at.f64_where(|v| v > 0.0 && v <= 90.0, "in (0, 90] degrees"))?.unwrap_or(60.0);
            let angle = degrees / 180.0 * std::f64::consts::PI;
            let penumbra =
                o.opt("penumbra", |at| at.f32_where(|v| (0.0..=1.0).contains(&v), "in [0, 1]"))?.unwrap_or(0.0);
            let (distance, decay, attenuation) = falloff(&o)?;
            LightKind::Spot { position, target, angle, penumbra, distance, decay, attenuation }
        }
    };
    Ok(Light { color, intensity, kind })
}

/// `position` (default [0, 1, 0]) and `target` (default origin) of a directional or spot light.
fn position_target(o: &Obj) -> Res<(DVec3, DVec3)> {
    let position = o.vec3_or("position", DVec3::Y)?;
    let target = o.vec3_or("target", DVec3::ZERO)?;
    if position == target {
        let message = "the light's position and target must differ (they give its direction)";
        return Err(match o.get("target").or_else(|| o.get("position")) {
            Some(at) => at.err(message),
            None => o.err(message),
        });
    }
    Ok((position, target))
}

/// `distance`, `decay` (threejs model) and `attenuation` (textbook model).
fn falloff(o: &Obj) -> Res<(f32, f32, [f32; 3])> {
    let distance = o.opt("distance", |at| at.f32_where(|v| v >= 0.0, "a number ≥ 0"))?.unwrap_or(0.0);
    let decay = o.opt("decay", |at| at.f32_where(|v| v >= 0.0, "a number ≥ 0"))?.unwrap_or(2.0);
    let attenuation = match o.get("attenuation") {
        Some(at) => {
            let k = at.triple_f32()?;
            if let Some(i) = k.iter().position(|&c| c < 0.0) {
                return Err(at.element(i).err(format!("must be a number ≥ 0, found {}", k[i])));
            }
            if k == [0.0; 3] {
                return Err(at.err("attenuation [k_c, k_l, k_q] must not be all 0"));
            }
            k
        }
        None => [1.0, 0.0, 0.0],
    };
    Ok((distance, decay, attenuation))
}
