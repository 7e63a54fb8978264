//! The committed GLSL and HLSL ports (glsl/wavelet_noise.glsl, hlsl/wavelet_noise.hlsl) are
//! exactly what naga generates from wgsl/wavelet_noise.wgsl now, so they cannot drift from it,
//! and they keep every public function under its WGSL name.
//! `WN_BLESS_PORTS=1 cargo test --manifest-path gpu/Cargo.toml --test ports` rewrites them.

use std::path::Path;

fn check(generated: &str, relative: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(relative);
    if std::env::var_os("WN_BLESS_PORTS").is_some() {
        std::fs::write(&path, generated).expect("write the port");
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "{relative} is out of date with wgsl/wavelet_noise.wgsl: run `WN_BLESS_PORTS=1 cargo \
         test --manifest-path gpu/Cargo.toml --test ports` and commit the result"
    );
}

/// The public functions of the WGSL, which a port must define under the same names.
fn public_functions() -> Vec<String> {
    let (module, _) = wavelet_noise_gpu::validate(wavelet_noise_gpu::SHADER).unwrap();
    let names: Vec<String> = module
        .functions
        .iter()
        .filter_map(|(_, f)| f.name.clone())
        .filter(|n| n.starts_with("wavelet_noise_"))
        .collect();
    assert!(names.len() >= 12, "{names:?}");
    names
}

fn defines_every_function(source: &str, port: &str) {
    for name in public_functions() {
        assert!(
            source.contains(&format!(" {name}(")),
            "{port} has no function {name}"
        );
    }
}

#[test]
fn glsl_port_is_up_to_date() {
    let glsl = wavelet_noise_gpu::glsl().unwrap_or_else(|e| panic!("{e}"));
    assert!(glsl.starts_with("#version 450 core\n"));
    // Explicit bindings for every resource (what glslangValidator -V needs for SPIR-V).
    for binding in 0..4 {
        assert!(
            glsl.contains(&format!("binding = {binding})")),
            "binding {binding}"
        );
    }
    defines_every_function(&glsl, "GLSL");
    check(&glsl, "glsl/wavelet_noise.glsl");
}

#[test]
fn hlsl_port_is_up_to_date() {
    let hlsl = wavelet_noise_gpu::hlsl().unwrap_or_else(|e| panic!("{e}"));
    // A library: no resources and no entry point of its own.
    assert!(!hlsl.contains("register("));
    assert!(!hlsl.contains("SV_Target"));
    defines_every_function(&hlsl, "HLSL");
    check(&hlsl, "hlsl/wavelet_noise.hlsl");
}
