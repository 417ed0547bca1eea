//! The rasterization pipeline, stage by stage (DESIGN.md §3):
//!
//! [`vertex`] (object → view and clip space) → [`clip`] (homogeneous near/far and guard-band
//! clipping) → [`setup`] (fixed-point snapping, culling, edge functions) → [`bin`] (triangles
//! into 64×64 tiles, submission order kept) → [`tile`] (coverage with the top-left rule and the
//! LessEqual depth test into a visibility buffer).
//!
//! The stages know nothing about materials or lighting: the render module drives them, shades
//! each visible pixel once and resolves the colour. Work is split by tile and merged in a
//! fixed order, so the result is the same on any number of threads.

pub mod bin;
pub mod clip;
pub mod coverage;
pub mod setup;
pub mod tile;
pub mod triangles;
pub mod vertex;

/// Sub-pixel precision: coordinates snap to 1/256 pixel (8 fractional bits).
pub const SUBPIXEL_BITS: u32 = 8;
/// One pixel in fixed-point units.
pub const SUBPIXEL_ONE: i64 = 1 << SUBPIXEL_BITS;
/// Tile edge length in pixels.
pub const TILE_SIZE: u32 = 64;
