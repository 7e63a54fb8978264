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

/// The ```lang blocks of docs/gpu.md.
fn snippets(lang: &str) -> Vec<String> {
    let guide = include_str!("../../docs/gpu.md");
    let fence = format!("```{lang}");
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in guide.lines() {
        match current.as_mut() {
            None if line == fence => current = Some(String::new()),
            Some(_) if line == "```" => blocks.push(current.take().unwrap_or_default()),
            Some(block) => {
                block.push_str(line);
                block.push('\n');
            }
            None => {}
        }
    }
    assert!(!blocks.is_empty(), "docs/gpu.md has no {fence} block");
    blocks
}

/// Run glslangValidator with `args`; `None` when it is not installed (the caller then says so
/// and checks nothing: .ci/gpu.sh installs it, so CI always runs it).
fn glslang(args: &[&std::ffi::OsStr]) -> Option<std::process::Output> {
    match std::process::Command::new("glslangValidator")
        .args(args)
        .output()
    {
        Ok(out) => Some(out),
        Err(e) => {
            println!("note: glslangValidator not run ({e}); the snippets were not compiled");
            None
        }
    }
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("wn-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The ```glsl blocks of docs/gpu.md, each compiled by glslangValidator after the GLSL port's
/// functions (the port minus its resources and `main`, as the guide says to copy it), for
/// OpenGL and for Vulkan.
#[test]
fn the_guides_glsl_snippets_compile_after_the_ports_functions() {
    let glsl = wavelet_noise_gpu::glsl().unwrap();
    let functions: String = glsl[..glsl.find("void main()").expect("main")]
        .lines()
        .filter(|l| !l.starts_with("layout("))
        .map(|l| format!("{l}\n"))
        .collect();
    let dir = scratch("glsl");
    for (i, snippet) in snippets("glsl").iter().enumerate() {
        let path = dir.join(format!("snippet_{i}.frag"));
        std::fs::write(&path, format!("{functions}{snippet}")).unwrap();
        let spirv = dir.join(format!("snippet_{i}.spv"));
        for args in [
            vec![path.as_os_str()],
            vec![
                "-V".as_ref(),
                "-o".as_ref(),
                spirv.as_os_str(),
                path.as_os_str(),
            ],
        ] {
            let Some(out) = glslang(&args) else { return };
            assert!(
                out.status.success(),
                "snippet {i} ({args:?}):\n{}\n{snippet}",
                String::from_utf8_lossy(&out.stdout)
            );
        }
    }
}

/// The ```hlsl blocks of docs/gpu.md, each (with its `#include "wavelet_noise.hlsl"` of the
/// HLSL port) compiled by glslangValidator's HLSL front end to SPIR-V, entry point `frag`.
#[test]
fn the_guides_hlsl_snippets_compile_with_the_port() {
    let dir = scratch("hlsl");
    std::fs::write(
        dir.join("wavelet_noise.hlsl"),
        wavelet_noise_gpu::hlsl().unwrap(),
    )
    .unwrap();
    for (i, snippet) in snippets("hlsl").iter().enumerate() {
        assert!(snippet.contains("#include \"wavelet_noise.hlsl\""));
        let path = dir.join(format!("snippet_{i}.hlsl"));
        std::fs::write(&path, snippet).unwrap();
        let spirv = dir.join(format!("snippet_{i}.spv"));
        let args = ["-D", "-V", "-e", "frag", "-S", "frag", "-o"].map(std::ffi::OsStr::new);
        let mut args = args.to_vec();
        args.extend([spirv.as_os_str(), path.as_os_str()]);
        let Some(out) = glslang(&args) else { return };
        assert!(
            out.status.success(),
            "snippet {i}:\n{}\n{snippet}",
            String::from_utf8_lossy(&out.stdout)
        );
    }
}
