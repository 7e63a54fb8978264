//! The WGSL evaluator, wgsl/wavelet_noise.wgsl, validated by naga: alone, called from entry
//! points with bound textures and band uniforms, and with every WGSL snippet of docs/gpu.md.
//! (The arithmetic is checked on a GPU by tests/gpu.rs, and against a Rust transcription by the
//! core's tests/wgsl.rs.)

use wavelet_noise_gpu::{validate, SHADER};

const GUIDE: &str = include_str!("../../docs/gpu.md");

/// The public functions: name, argument count, and the number of `f32` components returned.
const PUBLIC: [(&str, usize, u32); 18] = [
    ("wavelet_noise_2d", 2, 1),
    ("wavelet_noise_3d", 2, 1),
    ("wavelet_noise_projected", 3, 1),
    ("wavelet_noise_gradient_2d", 2, 3),
    ("wavelet_noise_gradient_3d", 2, 4),
    ("wavelet_noise_multiband_2d", 4, 1),
    ("wavelet_noise_multiband_3d", 4, 1),
    ("wavelet_noise_multiband_projected", 5, 1),
    ("wavelet_noise_multiband_gradient_2d", 4, 3),
    ("wavelet_noise_multiband_gradient_3d", 4, 4),
    ("wavelet_noise_multiband_projected_gradient", 5, 4),
    ("wavelet_noise_multiband_aperiodic_2d", 4, 1),
    ("wavelet_noise_multiband_aperiodic_3d", 4, 1),
    ("wavelet_noise_log2_footprint", 2, 1),
    ("wavelet_noise_log2_footprint_2d", 2, 1),
    ("wavelet_noise_footprint_2d", 1, 1),
    ("wavelet_noise_footprint_3d", 1, 1),
    // Not a function: the band uniform's struct (checked below).
    ("WnBands", 0, 0),
];

#[test]
fn shader_validates_and_defines_the_documented_functions() {
    let (module, _) = validate(SHADER).unwrap_or_else(|e| panic!("{e}"));
    let functions: Vec<_> = module.functions.iter().map(|(_, f)| f).collect();
    for (name, args, components) in PUBLIC {
        if components == 0 {
            let ty = module
                .types
                .iter()
                .find(|(_, t)| t.name.as_deref() == Some(name));
            let (_, ty) = ty.unwrap_or_else(|| panic!("struct {name} missing"));
            // The uniform layout the host writes (gpu/src/lib.rs `bands_uniform`): 96 bytes.
            assert!(
                matches!(ty.inner, naga::TypeInner::Struct { span: 96, .. }),
                "{ty:?}"
            );
            continue;
        }
        let f = functions
            .iter()
            .find(|f| f.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("{name} missing"));
        assert_eq!(f.arguments.len(), args, "{name}");
        let ty = &module.types[f.result.as_ref().expect("returns a value").ty].inner;
        let returned = match ty {
            naga::TypeInner::Scalar(naga::Scalar::F32) => 1,
            naga::TypeInner::Vector {
                size,
                scalar: naga::Scalar::F32,
            } => *size as u32,
            other => panic!("{name} returns {other:?}"),
        };
        assert_eq!(returned, components, "{name}");
    }
    // Every helper is prefixed, so the file can be pasted into any shader without clashes.
    for f in &functions {
        let name = f.name.as_deref().unwrap_or_default();
        assert!(
            name.starts_with("wn_") || name.starts_with("wavelet_noise_"),
            "{name}"
        );
    }
    for (_, ty) in module.types.iter() {
        if let Some(name) = ty.name.as_deref() {
            assert!(name.starts_with("Wn"), "type {name}");
        }
    }
    assert!(module.entry_points.is_empty());
}

/// A compute shader that binds both texture kinds and a band uniform and calls every public
/// function that a compute stage may call.
const ENTRY_POINTS: &str = r#"
@group(0) @binding(0) var tile2: texture_2d<f32>;
@group(0) @binding(1) var tile3: texture_3d<f32>;
@group(0) @binding(2) var<uniform> bands: WnBands;
@group(0) @binding(3) var<storage, read_write> out: array<f32>;

@compute @workgroup_size(64)
fn fill(@builtin(global_invocation_id) id: vec3<u32>) {
    let p = vec3<f32>(f32(id.x) * 0.25, f32(id.y) * 0.5 - 3.0, 7.0);
    let s = wavelet_noise_log2_footprint(vec3<f32>(0.25, 0.0, 0.0), vec3<f32>(0.0, 0.5, 0.0))
        + wavelet_noise_log2_footprint_2d(vec2<f32>(0.25, 0.0), vec2<f32>(0.0, 0.5));
    out[id.x * 8u] = wavelet_noise_2d(tile2, p.xy);
    out[id.x * 8u + 1u] = wavelet_noise_3d(tile3, p);
    out[id.x * 8u + 2u] = wavelet_noise_projected(tile3, p, vec3<f32>(0.0, 0.6, 0.8));
    out[id.x * 8u + 3u] = wavelet_noise_gradient_2d(tile2, p.xy).y;
    out[id.x * 8u + 4u] = wavelet_noise_gradient_3d(tile3, p).w;
    out[id.x * 8u + 5u] = wavelet_noise_multiband_2d(tile2, p.xy, bands, s);
    out[id.x * 8u + 6u] = wavelet_noise_multiband_3d(tile3, p, bands, s);
    out[id.x * 8u + 7u] =
        wavelet_noise_multiband_projected(tile3, p, vec3<f32>(0.0, 0.6, 0.8), bands, s)
        + wavelet_noise_multiband_gradient_2d(tile2, p.xy, bands, s).y
        + wavelet_noise_multiband_gradient_3d(tile3, p, bands, s).w
        + wavelet_noise_multiband_projected_gradient(tile3, p, vec3<f32>(0.0, 0.6, 0.8), bands, s).z
        + wavelet_noise_multiband_aperiodic_2d(tile2, p.xy, bands, s)
        + wavelet_noise_multiband_aperiodic_3d(tile3, p, bands, s);
}
"#;

#[test]
fn shader_validates_when_called_from_an_entry_point() {
    let (module, _) =
        validate(&format!("{SHADER}\n{ENTRY_POINTS}")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(module.entry_points.len(), 1);
    // The fragment helpers validate where they belong.
    let (module, _) = validate(&format!(
        "{SHADER}\n{}",
        wavelet_noise_gpu::PORT_ENTRY_POINT
    ))
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(module.entry_points[0].stage, naga::ShaderStage::Fragment);
}

#[test]
fn the_validator_rejects_misuse() {
    // The checks above can fail: a 3D function called on a 2D texture, a wrong type, a
    // function without its return, and a fragment-only helper (screen-space derivatives) in a
    // compute shader.
    let with = |entry: &str| validate(&format!("{SHADER}\n{entry}"));
    let wrong_texture = ENTRY_POINTS.replace("wavelet_noise_3d(tile3", "wavelet_noise_3d(tile2");
    assert!(with(&wrong_texture).is_err());
    let wrong_type = ENTRY_POINTS.replace(
        "wavelet_noise_2d(tile2, p.xy)",
        "wavelet_noise_2d(tile2, p)",
    );
    assert!(with(&wrong_type).is_err());
    assert!(
        validate(&SHADER.replace("return 0.0;\n}\n\nfn wn_row_2d", "}\n\nfn wn_row_2d")).is_err()
    );
    let derivatives_in_compute = ENTRY_POINTS.replace(
        "let s = wavelet_noise_log2_footprint(",
        "let s = wavelet_noise_footprint_3d(p) + wavelet_noise_log2_footprint(",
    );
    assert_ne!(derivatives_in_compute, ENTRY_POINTS);
    assert!(with(&derivatives_in_compute).is_err());
}

/// The ```wgsl blocks of a Markdown text.
fn wgsl_blocks(markdown: &str) -> Vec<String> {
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in markdown.lines() {
        match current.as_mut() {
            None if line.trim_start().starts_with("```wgsl") => current = Some(String::new()),
            Some(block) if line.trim_start().starts_with("```") => {
                blocks.push(std::mem::take(block));
                current = None;
            }
            Some(block) => {
                block.push_str(line);
                block.push('\n');
            }
            None => {}
        }
    }
    blocks
}

#[test]
fn the_guides_snippets_validate_with_the_shader() {
    let blocks = wgsl_blocks(GUIDE);
    assert!(!blocks.is_empty(), "docs/gpu.md has no ```wgsl block");
    for block in blocks {
        let (module, _) =
            validate(&format!("{SHADER}\n{block}")).unwrap_or_else(|e| panic!("{e}\n{block}"));
        assert!(
            !module.entry_points.is_empty(),
            "snippet without entry point:\n{block}"
        );
    }
}
