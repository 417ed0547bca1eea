//! The `shadekit` command line: `render` a scene to PNG (and AOVs, EXR), `info` about a scene.
//!
//! Exit codes: 0 success; 2 bad input or usage (one line on stderr naming the file and the
//! place); 1 any other failure. What a loader ignored is printed on stderr as `warning: ...`
//! lines, one per item; warnings never change the exit code. Every output file is written to a
//! temporary name and renamed, so a failure never leaves a half-written file behind.

mod args;
mod bench;

use args::{Cli, Command, InfoArgs, RenderArgs};
use clap::Parser;
use shadekit::image::{write_png, Aov};
use shadekit::io::{load_with, Limits, LoadOptions, Loaded};
use shadekit::render::{RenderError, RenderOptions, Renderer};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// A failure and the exit code it maps to.
pub(crate) enum Failure {
    BadInput(String),
    Other(anyhow::Error),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version: print as clap formats them, exit 0.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            // Usage errors: clap's message folded onto one line (without the usage hint), exit 2.
            let text = e.render().to_string();
            let message: Vec<&str> = text
                .lines()
                .map(str::trim)
                .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
                .filter(|l| !l.is_empty())
                .collect();
            eprintln!("{}", message.join(" "));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Render(args) => run_render(args),
        Command::Info(args) => run_info(args),
        Command::Bench(args) => bench::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::BadInput(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
        Err(Failure::Other(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}

/// Loads `input` and prints the loader's warnings.
pub(crate) fn load_scene(input: &Path, options: &LoadOptions) -> Result<Loaded, Failure> {
    let loaded = load_with(input, options).map_err(|e| Failure::BadInput(e.to_string()))?;
    for warning in &loaded.warnings {
        eprintln!("warning: {warning}");
    }
    Ok(loaded)
}

fn run_render(args: RenderArgs) -> Result<(), Failure> {
    let limits = Limits::default();
    if let Some([w, h]) = args.size {
        limits.check_image_size(w as u64, h as u64).map_err(|e| Failure::BadInput(format!("--size {w}x{h}: {e}")))?;
    }
    let options = LoadOptions { limits, camera: args.camera.clone(), size: args.size };
    let mut scene = load_scene(&args.input, &options)?.scene;
    if let Some(model) = args.model {
        scene.model = model.into();
    }
    let options = RenderOptions {
        size: args.size,
        threads: args.threads,
        aovs: args.aov.clone(),
        float_layers: args.exr.is_some(),
        ..Default::default()
    };
    let renderer = Renderer::new(&scene, options).map_err(|e| match e {
        RenderError::Threads { .. } => Failure::Other(e.into()),
        other => Failure::BadInput(format!("{}: {other}", args.input.display())),
    })?;
    let frame = renderer.render();
    if frame.report.non_finite_pixels > 0 {
        eprintln!(
            "warning: {} pixel(s) shaded to a non-finite value and were written black (first at {:?})",
            frame.report.non_finite_pixels, frame.report.non_finite_examples[0]
        );
    }
    frame.write_png(&args.output).map_err(|e| Failure::Other(e.into()))?;
    for (aov, pixels) in &frame.aovs {
        let path = aov_path(&args.output, *aov);
        write_png(&path, frame.width, frame.height, pixels).map_err(|e| Failure::Other(e.into()))?;
    }
    if let Some(exr) = &args.exr {
        frame.write_exr(exr).map_err(|e| Failure::Other(e.into()))?;
    }
    Ok(())
}

/// `out/frame.png` + `diffuse` → `out/frame.diffuse.png`.
fn aov_path(output: &Path, aov: Aov) -> PathBuf {
    let stem = output.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    output.with_file_name(format!("{stem}.{}.png", aov.name()))
}

fn run_info(args: InfoArgs) -> Result<(), Failure> {
    let loaded = load_scene(&args.input, &LoadOptions::new(Limits::default()))?;
    let scene = &loaded.scene;
    let (mut objects, mut meshes, mut triangles, mut vertices) = (0usize, 0usize, 0u64, 0u64);
    scene.visit(|node, _| {
        objects += 1;
        if let Some(mesh) = node.geometry.and_then(|g| scene.geometries.get(g)) {
            meshes += 1;
            triangles += mesh.triangle_count() as u64;
            vertices += mesh.vertex_count() as u64;
        }
    });
    let model = match scene.model {
        shadekit::scene::LightingModel::Textbook => "textbook",
        shadekit::scene::LightingModel::ThreeJs => "threejs",
    };
    println!("file:      {}", args.input.display());
    println!("model:     {model}");
    println!("size:      {}x{}", scene.size[0], scene.size[1]);
    println!(
        "camera:    {}",
        scene
            .camera
            .map(|c| if c.is_orthographic() { "OrthographicCamera" } else { "PerspectiveCamera" })
            .unwrap_or("automatic")
    );
    if !loaded.cameras.is_empty() {
        println!("cameras:   {} (* = used; pick another with render --camera NAME)", loaded.cameras.len());
        for c in &loaded.cameras {
            let mark = if c.selected { "*" } else { " " };
            let name = c.name.as_deref().map_or_else(|| "(unnamed)".to_string(), |n| format!("\"{n}\""));
            println!("  {mark} {name} {} at {}", c.kind, c.pointer);
        }
    }
    println!("objects:   {objects} ({meshes} meshes)");
    println!("triangles: {triangles}");
    println!("vertices:  {vertices}");
    println!("lights:    {}", scene.lights.len());
    for light in &scene.lights {
        println!("  {}", light_name(&light.kind));
    }
    println!("materials: {}", scene.materials.len());
    for m in &scene.materials {
        let three_js = scene.draw_order == shadekit::scene::DrawOrder::ThreeJs;
        let unnamed = if three_js { "(unnamed)" } else { "(inline)" };
        println!("  {} {:?}", m.name.as_deref().unwrap_or(unnamed), m.kind);
    }
    Ok(())
}

fn light_name(kind: &shadekit::scene::LightKind) -> &'static str {
    use shadekit::scene::LightKind::*;
    match kind {
        Ambient => "AmbientLight",
        Hemisphere { .. } => "HemisphereLight",
        Directional { .. } => "DirectionalLight",
        Point { .. } => "PointLight",
        Spot { .. } => "SpotLight",
    }
}
