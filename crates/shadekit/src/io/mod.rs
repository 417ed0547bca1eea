//! Loaders: the only code that reads bytes from outside and turns them into a [`Scene`].
//!
//! [`load`] (and [`load_with`], which also takes a camera choice and returns warnings) reads a
//! file (size-checked against [`Limits::max_input_bytes`] before it is read) and picks the loader
//! from the extension, or from the content when the extension says nothing: `.json` files are
//! native scenes (DESIGN.md §4) or, when `metadata.type` is `"Object"`, three.js JSON scenes
//! (`Object3D.toJSON()`; the doc of `io/threejs` lists how every field is treated); glTF/GLB and
//! OBJ are recognised and refused with a clear "not supported yet" error until their loaders
//! land. A `.json` file is parsed as it is read (`io/file.rs`) into the compact tree of
//! `io/json`, and both JSON loaders walk that tree with the pointer-tracking reader of
//! `io/json_reader.rs`. Everything a loader returns is validated (finite numbers, indices in
//! range, references resolved, limits respected), and every failure is a [`LoadError`] naming the
//! file and the place; a warning (something ignored) is one line in the same
//! `FILE: at /pointer: message` form. No input makes this code panic.

pub mod error;
mod file;
pub(crate) mod json;
pub(crate) mod json_reader;
pub mod limits;
mod native;
pub mod paths;
pub(crate) mod primitives;
mod threejs;

pub use error::LoadError;
pub use limits::Limits;

use crate::scene::Scene;
use json::parse::Earlier;
use json::{Json, Value};
use std::path::Path;

/// The formats [`load`] tells apart.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Json,
    Gltf,
    Glb,
    Obj,
}

/// How to load: the limits, (three.js JSON scenes) which camera to view from, and the image
/// size the scene will be rendered at where it is not its own.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LoadOptions {
    pub limits: Limits,
    /// The `name` of the camera to use; `None`: the first camera in the tree (depth-first,
    /// pre-order). Only three.js JSON scenes have several; for other files it is an error.
    pub camera: Option<String>,
    /// The image size the scene will be rendered at instead of its own (the CLI's `--size`,
    /// checked against the limits by the caller). A three.js scene, whose size otherwise
    /// follows its camera's aspect at 800 pixels wide, takes it as its size, so an aspect that
    /// gives no valid size there is an error only when that size would be used. Other formats
    /// keep the size they give (the renderer's `RenderOptions::size` replaces it).
    pub size: Option<[u32; 2]>,
}

impl LoadOptions {
    pub fn new(limits: Limits) -> Self {
        LoadOptions { limits, camera: None, size: None }
    }
}

/// A loaded scene and what the loader ignored.
#[derive(Clone, Debug)]
pub struct Loaded {
    pub scene: Scene,
    /// One line each, `FILE: at /json/pointer: what was ignored and why`.
    pub warnings: Vec<String>,
    /// The cameras of a three.js scene, in tree order (empty for other files).
    pub cameras: Vec<CameraInfo>,
}

/// A camera of a three.js scene.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CameraInfo {
    pub name: Option<String>,
    /// `PerspectiveCamera` or `OrthographicCamera`.
    pub kind: String,
    /// Its JSON pointer.
    pub pointer: String,
    /// The one the scene views from.
    pub selected: bool,
}

/// Loads a scene or model file.
pub fn load(path: &Path, limits: &Limits) -> Result<Scene, LoadError> {
    load_with(path, &LoadOptions::new(*limits)).map(|l| l.scene)
}

/// Loads a scene or model file with `options`, returning the loader's warnings too.
pub fn load_with(path: &Path, options: &LoadOptions) -> Result<Loaded, LoadError> {
    let limits = &options.limits;
    let ext = extension(path);
    let by_extension = match ext.as_deref() {
        Some("json") => Some(Format::Json),
        Some("gltf") => Some(Format::Gltf),
        Some("glb") => Some(Format::Glb),
        Some("obj") => Some(Format::Obj),
        _ => None,
    };
    // JSON by name streams into its tree; anything else is read whole first.
    let (format, bytes) = match by_extension {
        Some(Format::Json) => (Format::Json, None),
        known => {
            let bytes = file::read_limited(path, limits)?;
            let format = known.or_else(|| sniff(&bytes)).ok_or_else(|| LoadError::File {
                file: path.to_path_buf(),
                message: match &ext {
                    Some(ext) => {
                        format!("unknown file type \".{ext}\" (expected .json, .gltf, .glb or .obj)")
                    }
                    None => "unknown file type (expected .json, .gltf, .glb or .obj)".into(),
                },
            })?;
            (format, Some(bytes))
        }
    };
    let unsupported =
        |what: &str| LoadError::File { file: path.to_path_buf(), message: format!("{what} are not supported yet") };
    match format {
        Format::Gltf | Format::Glb => Err(unsupported("glTF files")),
        Format::Obj => Err(unsupported("OBJ files")),
        Format::Json => {
            let value = match bytes {
                Some(bytes) => file::json_bytes(bytes, path, f32_array)?,
                None => file::json_file(path, limits, f32_array)?,
            };
            if is_three_js_object(&value) {
                return threejs_from_value(&value, path, options);
            }
            if let Some(name) = &options.camera {
                return Err(LoadError::File {
                    file: path.to_path_buf(),
                    message: format!(
                        "cannot choose camera \"{name}\": a native scene has one camera (choosing one by name is for three.js JSON scenes)"
                    ),
                });
            }
            native_from_value(&value, path, limits).map(|scene| Loaded {
                scene,
                warnings: Vec::new(),
                cameras: Vec::new(),
            })
        }
    }
}

/// Parses a three.js JSON scene (`Object3D.toJSON()`) from text; `file` names it in errors and
/// warnings.
pub fn parse_threejs(text: &str, file: &Path, options: &LoadOptions) -> Result<Loaded, LoadError> {
    options
        .limits
        .check_input_bytes(text.len() as u64)
        .map_err(|message| LoadError::File { file: file.to_path_buf(), message })?;
    let value = file::json_text(text, file, f32_array)?;
    threejs_from_value(&value, file, options)
}

fn threejs_from_value(value: &Json, file: &Path, options: &LoadOptions) -> Result<Loaded, LoadError> {
    let parsed = threejs::parse(value, options).map_err(|e| LoadError::Invalid {
        file: file.to_path_buf(),
        pointer: e.pointer,
        message: e.message,
    })?;
    let warnings = parsed
        .warnings
        .into_iter()
        .map(|w| LoadError::Invalid { file: file.to_path_buf(), pointer: w.pointer, message: w.message }.to_string())
        .collect();
    Ok(Loaded { scene: parsed.scene, warnings, cameras: parsed.cameras })
}

/// Parses a native JSON scene (DESIGN.md §4) from text; `file` names it in errors and anchors
/// the paths it refers to.
pub fn parse_native(text: &str, file: &Path, limits: &Limits) -> Result<Scene, LoadError> {
    limits
        .check_input_bytes(text.len() as u64)
        .map_err(|message| LoadError::File { file: file.to_path_buf(), message })?;
    let value = file::json_text(text, file, f32_array)?;
    native_from_value(&value, file, limits)
}

fn native_from_value(value: &Json, file: &Path, limits: &Limits) -> Result<Scene, LoadError> {
    native::parse(value, file, limits).map_err(|e| LoadError::Invalid {
        file: file.to_path_buf(),
        pointer: e.pointer,
        message: e.message,
    })
}

/// The arrays either JSON loader reads only as f32, which the tree may store as f32 (the format
/// is known only once the file is parsed; neither loader reads the other's such arrays at all).
fn f32_array(earlier: &Earlier, key: &str) -> bool {
    threejs::geometry::f32_array(earlier, key) || native::geometry::f32_array(earlier, key)
}

/// three.js's `Object3D.toJSON()` output: `metadata.type == "Object"`.
fn is_three_js_object(value: &Json) -> bool {
    value.value().get("metadata").and_then(|m| m.get("type")).and_then(Value::as_str) == Some("Object")
}

fn extension(path: &Path) -> Option<String> {
    path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase())
}

/// The format from the first bytes: GLB's magic, or JSON's opening brace.
fn sniff(bytes: &[u8]) -> Option<Format> {
    if bytes.starts_with(b"glTF") {
        return Some(Format::Glb);
    }
    let text = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    match text.iter().find(|b| !b.is_ascii_whitespace()) {
        Some(b'{') => Some(Format::Json),
        _ => None,
    }
}
