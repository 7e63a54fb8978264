//! The GPU side of `wavelet-noise`, for its tests and for hosts that fill the shaders'
//! uniforms: the WGSL evaluator (`wgsl/wavelet_noise.wgsl`), its validation with naga, the
//! `WnBands` uniform built from the crate's bands, and the GLSL and HLSL ports generated from
//! the WGSL with naga (committed as `glsl/wavelet_noise.glsl` and `hlsl/wavelet_noise.hlsl`).
//!
//! ```
//! use wavelet_noise::{Bands, Decorrelation, FootprintBands};
//! let bands = FootprintBands::new(Bands::new(-3, [1.0, 0.5, 0.25])?);
//! let uniform = wavelet_noise_gpu::bands_uniform(&bands, 0.19).unwrap();
//! // Four vec4 of weights, then first_band, count, the window and the scale.
//! assert_eq!(uniform.len(), 24);
//! assert_eq!(uniform[16], (-3i32) as u32);
//! assert_eq!(uniform[17], 3);
//! // The periodic functions decorrelate bands by offsets; rotated bands have no shader.
//! let rotated = bands.bands().with_decorrelation(Decorrelation::Rotations);
//! assert!(wavelet_noise_gpu::bands_uniform(&rotated, 0.19).is_none());
//! // Aperiodic bands fill the same uniform for the `_aperiodic_` functions.
//! let aperiodic = bands.bands().with_decorrelation(Decorrelation::Aperiodic);
//! let aperiodic = FootprintBands::with_window(aperiodic, bands.window());
//! let same = wavelet_noise_gpu::aperiodic_bands_uniform(&aperiodic, 0.19).unwrap();
//! assert_eq!(same, uniform);
//! assert!(wavelet_noise_gpu::bands_uniform(&aperiodic, 0.19).is_none());
//! assert!(wavelet_noise_gpu::aperiodic_bands_uniform(&bands, 0.19).is_none());
//! # Ok::<(), wavelet_noise::Error>(())
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]

use std::fmt::Write as _;

use wavelet_noise::{BandSet, Decorrelation};

/// The WGSL evaluator: paste it in front of a shader (it declares no bindings).
pub const SHADER: &str = include_str!("../../wgsl/wavelet_noise.wgsl");

/// The largest band count of the shaders' `WnBands` (four `vec4` of weights).
pub const MAX_SHADER_BANDS: usize = 16;

/// The `WnBands` uniform of `bands` as 24 little-endian 32-bit words (96 bytes, the WGSL
/// uniform layout): the unit weights, `first_band`, the count, the fade window's start and end,
/// and `scale = 1 / sqrt(variance)`, where `variance` is `Tile::variance()` for plain multiband
/// noise and `Tile::projected_variance()` for projected noise (0 gives a scale of 0, as the
/// crate's flat tiles do).
///
/// A `Bands` (rather than `FootprintBands`) has the paper's window. `None` for bands that the
/// periodic multiband functions do not reproduce: they mirror the default
/// [`Decorrelation::Offsets`] only, not `Decorrelation::Rotations`, and
/// `Decorrelation::Aperiodic` bands go to the `_aperiodic_` functions
/// ([`aperiodic_bands_uniform`]). More than [`MAX_SHADER_BANDS`] bands do not fit the uniform:
/// a compile-time error.
pub fn bands_uniform<const K: usize>(bands: &impl BandSet<K>, variance: f32) -> Option<[u32; 24]> {
    uniform_of(bands, variance, Decorrelation::Offsets)
}

/// The `WnBands` uniform of [`Decorrelation::Aperiodic`] bands, for
/// `wavelet_noise_multiband_aperiodic_2d` and `_3d` (`Tile::multiband` of these bands): the
/// same layout and values as [`bands_uniform`] (`variance` is `Tile::variance()`). `None` for
/// bands with another decorrelation, which these functions would not reproduce.
pub fn aperiodic_bands_uniform<const K: usize>(
    bands: &impl BandSet<K>,
    variance: f32,
) -> Option<[u32; 24]> {
    uniform_of(bands, variance, Decorrelation::Aperiodic)
}

/// The uniform of `bands` if their decorrelation is `decorrelation`.
fn uniform_of<const K: usize>(
    bands: &impl BandSet<K>,
    variance: f32,
    decorrelation: Decorrelation,
) -> Option<[u32; 24]> {
    const { assert!(K <= MAX_SHADER_BANDS, "WnBands holds at most 16 bands") };
    let bands = bands.footprint_bands();
    if bands.bands().decorrelation() != decorrelation {
        return None;
    }
    let mut words = [0u32; 24];
    for (word, w) in words.iter_mut().zip(bands.bands().unit_weights()) {
        *word = w.to_bits();
    }
    words[16] = bands.bands().first_band() as u32;
    words[17] = K as u32;
    words[18] = bands.window().start().to_bits();
    words[19] = bands.window().end().to_bits();
    let scale = if variance > 0.0 {
        (1.0 / f64::from(variance).sqrt()) as f32
    } else {
        0.0
    };
    words[20] = scale.to_bits();
    Some(words)
}

/// Parse and validate WGSL with every validation naga has.
///
/// # Errors
/// The parse or validation error, rendered against `source`.
pub fn validate(source: &str) -> Result<(naga::Module, naga::valid::ModuleInfo), String> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| e.emit_to_string(source))?;
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .map_err(|e| e.emit_to_string(source))?;
    Ok((module, info))
}

/// The example fragment shader that the GLSL port is generated from (naga's GLSL writer needs
/// an entry point): it binds the two tile textures and the two band uniforms and calls every
/// public function, so that the generated file contains all of them.
pub const PORT_ENTRY_POINT: &str = r#"
@group(0) @binding(0) var wn_tile_2d: texture_2d<f32>;
@group(0) @binding(1) var wn_tile_3d: texture_3d<f32>;
@group(0) @binding(2) var<uniform> wn_bands: WnBands;
@group(0) @binding(3) var<uniform> wn_bands_projected: WnBands;

@fragment
fn wavelet_noise_example(
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
) -> @location(0) vec4<f32> {
    let s2 = wavelet_noise_footprint_2d(world.xy);
    let s3 = wavelet_noise_footprint_3d(world);
    let single = wavelet_noise_2d(wn_tile_2d, world.xy) + wavelet_noise_3d(wn_tile_3d, world)
        + wavelet_noise_projected(wn_tile_3d, world, normal);
    let gradients = wavelet_noise_gradient_2d(wn_tile_2d, world.xy).yz
        + wavelet_noise_gradient_3d(wn_tile_3d, world).yz;
    let multiband = wavelet_noise_multiband_2d(wn_tile_2d, world.xy, wn_bands, s2)
        + wavelet_noise_multiband_3d(wn_tile_3d, world, wn_bands, s3)
        + wavelet_noise_multiband_projected(wn_tile_3d, world, normal, wn_bands_projected, s3);
    let aperiodic = wavelet_noise_multiband_aperiodic_2d(wn_tile_2d, world.xy, wn_bands, s2)
        + wavelet_noise_multiband_aperiodic_3d(wn_tile_3d, world, wn_bands, s3);
    let multiband_gradients = wavelet_noise_multiband_gradient_2d(wn_tile_2d, world.xy, wn_bands, s2).yz
        + wavelet_noise_multiband_gradient_3d(wn_tile_3d, world, wn_bands, s3).yz
        + wavelet_noise_multiband_projected_gradient(wn_tile_3d, world, normal, wn_bands_projected, s3).yz;
    return vec4<f32>(single, multiband + aperiodic, gradients + multiband_gradients);
}
"#;

/// The name of [`PORT_ENTRY_POINT`]'s entry point.
pub const PORT_ENTRY_NAME: &str = "wavelet_noise_example";

/// The header of a generated file: what it is, where it comes from, how to regenerate it, and
/// `notes`.
fn banner(what: &str, source: &str, notes: &[&str]) -> String {
    let mut s = String::new();
    let lines = [
        format!("Wavelet noise (Cook & DeRose 2005) in {what}, generated by naga from"),
        format!("{source}; do not edit: regenerate with"),
        "  WN_BLESS_PORTS=1 cargo test --manifest-path gpu/Cargo.toml --test ports".to_string(),
        "The functions, their arguments and the WnBands layout: docs/gpu.md.".to_string(),
    ];
    for line in lines
        .iter()
        .map(String::as_str)
        .chain(notes.iter().copied())
    {
        let _ = writeln!(s, "// {line}");
    }
    s.push('\n');
    s
}

fn port_module() -> Result<(naga::Module, naga::valid::ModuleInfo), String> {
    validate(&format!("{SHADER}\n{PORT_ENTRY_POINT}"))
}

/// The GLSL port: the example fragment shader as GLSL 4.50 (core), with explicit bindings
/// (`layout(binding = ...)`), so that it compiles for OpenGL and, with `glslangValidator -V`,
/// for Vulkan.
///
/// # Errors
/// naga's error, if the shader cannot be translated.
pub fn glsl() -> Result<String, String> {
    use naga::back::glsl;
    let (module, info) = port_module()?;
    let mut binding_map = glsl::BindingMap::default();
    for binding in 0..4 {
        binding_map.insert(naga::ResourceBinding { group: 0, binding }, binding as u8);
    }
    let options = glsl::Options {
        version: glsl::Version::Desktop(450),
        writer_flags: glsl::WriterFlags::empty(),
        binding_map,
        zero_initialize_workgroup_memory: false,
    };
    let pipeline = glsl::PipelineOptions {
        shader_stage: naga::ShaderStage::Fragment,
        entry_point: PORT_ENTRY_NAME.to_string(),
        multiview: None,
    };
    let mut out = String::new();
    let mut writer = glsl::Writer::new(
        &mut out,
        &module,
        &info,
        &options,
        &pipeline,
        naga::proc::BoundsCheckPolicies::default(),
    )
    .map_err(|e| e.to_string())?;
    writer.write().map_err(|e| e.to_string())?;
    // `#version` must stay the first line for GLSL compilers; the banner follows it.
    let (version, body) = out.split_once('\n').unwrap_or((&out, ""));
    let notes = [
        "A complete fragment shader (GLSL 4.50): copy the functions above `main` into your own",
        "shader. Bindings: 0 = the 2D tile (sampler2D), 1 = the 3D tile (sampler3D), 2 and 3 =",
        "the WnBands uniform blocks (plain and projected multiband noise).",
    ];
    let source = "wgsl/wavelet_noise.wgsl and PORT_ENTRY_POINT (gpu/src/lib.rs)";
    Ok(format!(
        "{version}\n{}{body}",
        banner("GLSL", source, &notes)
    ))
}

/// The HLSL port: the functions of the WGSL alone (shader model 5.1), without resources or an
/// entry point, to `#include` in a Unity or Unreal shader that declares its own textures.
///
/// # Errors
/// naga's error, if the shader cannot be translated.
pub fn hlsl() -> Result<String, String> {
    use naga::back::hlsl;
    let (module, info) = validate(SHADER)?;
    let options = hlsl::Options::default();
    let pipeline = hlsl::PipelineOptions {
        entry_point: None,
        multisampled: false,
    };
    let mut out = String::new();
    hlsl::Writer::new(&mut out, &options, &pipeline)
        .write(&module, &info, None)
        .map_err(|e| e.to_string())?;
    let notes = [
        "Functions only (no resources, no entry point): #include it and pass your own",
        "Texture2D<float4> / Texture3D<float4> of the tile (r32float) and WnBands values.",
    ];
    Ok(format!(
        "{}{out}",
        banner("HLSL", "wgsl/wavelet_noise.wgsl", &notes)
    ))
}
