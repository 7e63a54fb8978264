//! Every public function of wgsl/wavelet_noise.wgsl, run through wgpu on a real Vulkan
//! implementation (Mesa's lavapipe in CI) at 100,000 points or more each, against the crate's
//! CPU functions, with a bound per function from a rounding analysis (docs/gpu.md, "How exact
//! it is"): as compute shaders, and the two fragment-only footprint helpers in a render pass.
//!
//! Without an adapter the test prints a line starting with `SKIP` and passes; .ci/gpu.sh fails
//! on that line, so CI cannot skip it silently.

mod common;

use common::*;
use wavelet_noise::{Decorrelation, Footprint};
use wavelet_noise_gpu::{bands_uniform, SHADER};
use wgpu::util::DeviceExt as _;

/// The compute entry points: one per shader function. `a` and `b` hold each point's inputs,
/// `out` its results.
const HARNESS: &str = r#"
@compute @workgroup_size(64)
fn plain_2d(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&a)) { return; }
    out[i] = vec4<f32>(wavelet_noise_2d(tile2, a[i].xy), 0.0, 0.0, 0.0);
}

@compute @workgroup_size(64)
fn plain_3d(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&a)) { return; }
    out[i] = vec4<f32>(wavelet_noise_3d(tile3, a[i].xyz), 0.0, 0.0, 0.0);
}

@compute @workgroup_size(64)
fn gradient_2d(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&a)) { return; }
    out[i] = vec4<f32>(wavelet_noise_gradient_2d(tile2, a[i].xy), 0.0);
}

@compute @workgroup_size(64)
fn gradient_3d(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&a)) { return; }
    out[i] = wavelet_noise_gradient_3d(tile3, a[i].xyz);
}

@compute @workgroup_size(64)
fn projected(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&a)) { return; }
    out[i] = vec4<f32>(wavelet_noise_projected(tile3, a[i].xyz, b[i].xyz), 0.0, 0.0, 0.0);
}

@compute @workgroup_size(64)
fn multiband_2d(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&a)) { return; }
    out[i] = vec4<f32>(wavelet_noise_multiband_2d(tile2, a[i].xy, bands, a[i].w), 0.0, 0.0, 0.0);
}

@compute @workgroup_size(64)
fn multiband_3d(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&a)) { return; }
    out[i] = vec4<f32>(wavelet_noise_multiband_3d(tile3, a[i].xyz, bands, a[i].w), 0.0, 0.0, 0.0);
}

@compute @workgroup_size(64)
fn multiband_projected(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&a)) { return; }
    let v = wavelet_noise_multiband_projected(tile3, a[i].xyz, b[i].xyz, bands, a[i].w);
    out[i] = vec4<f32>(v, 0.0, 0.0, 0.0);
}

@compute @workgroup_size(64)
fn log2_footprint(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&a)) { return; }
    out[i] = vec4<f32>(wavelet_noise_log2_footprint(a[i].xyz, b[i].xyz), 0.0, 0.0, 0.0);
}

@compute @workgroup_size(64)
fn log2_footprint_2d(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&a)) { return; }
    out[i] = vec4<f32>(wavelet_noise_log2_footprint_2d(a[i].xy, a[i].zw), 0.0, 0.0, 0.0);
}
"#;

// ---------------------------------------------------------------------------------------------
// The fragment-stage helpers

/// A triangle covering the target whose fragments call the fragment-only footprint helpers on a
/// coordinate that is affine within each 16 x 16 block of pixels, `p = dx u + dy v` (`u`, `v`
/// the pixel centre's offset in its block), with the block's `dx` and `dy` from `derivatives`.
/// The entries are small integers times powers of two, so every `p` and every difference of
/// neighbouring `p` is exact in `f32`: `dpdx(p)` and `dpdy(p)` are `dx` and `dy` exactly,
/// whether the GPU takes coarse or fine derivatives. The pairs are in a uniform buffer: from a
/// storage buffer, lavapipe's derivatives came out wrong along a diagonal of the target (where
/// the rasteriser splits the clipped triangle, so that 2 x 2 quads hold helper invocations),
/// as if helper invocations read storage as zero.
const FRAGMENT_HARNESS: &str = r#"
@group(0) @binding(0) var<uniform> derivatives: array<vec4<f32>, 1024>;

const BLOCKS_PER_ROW: u32 = 32u;

// One triangle covering the target.
@vertex
fn full_screen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let x = f32(i & 1u) * 4.0 - 1.0;
    let y = f32(i >> 1u) * 4.0 - 1.0;
    return vec4<f32>(x, y, 0.0, 1.0);
}

@fragment
fn footprints(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let pixel = vec2<u32>(position.xy);
    let block = pixel / 16u;
    let k = block.y * BLOCKS_PER_ROW + block.x;
    let uv = position.xy - vec2<f32>(block * 16u);
    let p = derivatives[2u * k].xyz * uv.x + derivatives[2u * k + 1u].xyz * uv.y;
    return vec4<f32>(wavelet_noise_footprint_3d(p), wavelet_noise_footprint_2d(p.xy), 0.0, 0.0);
}
"#;

/// Blocks of the render target: 32 x 16 blocks of 16 x 16 pixels, 131,072 pixels.
const BLOCKS: (u32, u32) = (32, 16);

/// Render [`FRAGMENT_HARNESS`] with one `(dx, dy)` pair per block and read back each pixel's
/// `(footprint_3d, footprint_2d)`.
fn render_footprints(gpu: &Gpu, derivatives: &[[f32; 4]]) -> Vec<[f32; 4]> {
    let device = &gpu.device;
    let (width, height) = (BLOCKS.0 * 16, BLOCKS.1 * 16);
    assert_eq!(derivatives.len(), 2 * (BLOCKS.0 * BLOCKS.1) as usize);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("wavelet_noise.wgsl + fragment harness"),
        source: wgpu::ShaderSource::Wgsl(format!("{SHADER}\n{FRAGMENT_HARNESS}").into()),
    });
    let bytes: Vec<u8> = derivatives
        .iter()
        .flatten()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("derivatives"),
        contents: &bytes,
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: None,
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }],
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: buffer.as_entire_binding(),
        }],
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: None,
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    let format = wgpu::TextureFormat::Rgba32Float;
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("footprints"),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("full_screen"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("footprints"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    });
    let size = wgpu::Extent3d {
        width,
        height,
        depth_or_array_layers: 1,
    };
    let target = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("footprints"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
        texture_binding_view_dimension: None,
    });
    let view = target.create_view(&wgpu::TextureViewDescriptor::default());
    let bytes_per_row = 16 * width;
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: u64::from(bytes_per_row * height),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: None,
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture: &target,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &readback,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(bytes_per_row),
                rows_per_image: Some(height),
            },
        },
        size,
    );
    gpu.queue.submit([encoder.finish()]);
    read_back(device, &readback)
}

/// Differentials whose entries are small integers times powers of two (see
/// [`FRAGMENT_HARNESS`]), some with zero entries, one block all zero (footprint `-inf`).
fn exact_derivatives(rng: &mut Rng) -> Vec<[f32; 4]> {
    let blocks = (BLOCKS.0 * BLOCKS.1) as usize;
    let mut v = Vec::with_capacity(2 * blocks);
    for k in 0..blocks {
        for _ in 0..2 {
            let e = (rng.next() % 7) as i32;
            let entry = |rng: &mut Rng| -> f32 {
                let m = (rng.next() % 129) as i32 - 64;
                if k == 0 || rng.next().is_multiple_of(6) {
                    0.0
                } else {
                    m as f32 * 2f32.powi(-e)
                }
            };
            v.push([entry(rng), entry(rng), entry(rng), 0.0]);
        }
    }
    v
}

#[test]
fn every_shader_function_matches_the_crate_on_a_gpu() {
    let Some((t2, t3, gpu)) = start(HARNESS, "the GPU functions") else {
        return;
    };
    let (c2, c3) = (largest(t2.coefficients()), largest(t3.coefficients()));
    let mut rng = Rng(0x5eed_0016);
    let none = [0u32; 24];
    let mut results = Vec::new();

    // Plain noise and gradients.
    let pts2 = points(&mut rng, N2 as f64, POINTS, false);
    let pts3 = points(&mut rng, N3 as f64, POINTS, false);
    let zeros = vec![[0.0f32; 4]; POINTS];
    let mut plain2 = Agreement::new("wavelet_noise_2d");
    for (i, (p, g)) in pts2
        .iter()
        .zip(gpu.run("plain_2d", &none, &pts2, &zeros))
        .enumerate()
    {
        plain2.check(i, p, g[0], t2.sample([p[0], p[1]]), plain_bound(2) * c2);
    }
    results.push(plain2);
    let mut plain3 = Agreement::new("wavelet_noise_3d");
    for (i, (p, g)) in pts3
        .iter()
        .zip(gpu.run("plain_3d", &none, &pts3, &zeros))
        .enumerate()
    {
        plain3.check(
            i,
            p,
            g[0],
            t3.sample([p[0], p[1], p[2]]),
            plain_bound(3) * c3,
        );
    }
    results.push(plain3);
    let mut grad2 = Agreement::new("wavelet_noise_gradient_2d");
    for (i, (p, g)) in pts2
        .iter()
        .zip(gpu.run("gradient_2d", &none, &pts2, &zeros))
        .enumerate()
    {
        let (v, dv) = t2.sample_with_gradient([p[0], p[1]]);
        grad2.check(i, p, g[0], v, plain_bound(2) * c2);
        for a in 0..2 {
            // Derivative weights sum to at most 2 in magnitude.
            grad2.check(i, p, g[1 + a], dv[a], 2.0 * plain_bound(2) * c2);
        }
    }
    results.push(grad2);
    let mut grad3 = Agreement::new("wavelet_noise_gradient_3d");
    for (i, (p, g)) in pts3
        .iter()
        .zip(gpu.run("gradient_3d", &none, &pts3, &zeros))
        .enumerate()
    {
        let (v, dv) = t3.sample_with_gradient([p[0], p[1], p[2]]);
        grad3.check(i, p, g[0], v, plain_bound(3) * c3);
        for a in 0..3 {
            grad3.check(i, p, g[1 + a], dv[a], 2.0 * plain_bound(3) * c3);
        }
    }
    results.push(grad3);

    // Projected noise.
    let nrm = normals(&mut rng, POINTS);
    let mut proj = Agreement::new("wavelet_noise_projected");
    for (i, ((p, n), g)) in pts3
        .iter()
        .zip(&nrm)
        .zip(gpu.run("projected", &none, &pts3, &nrm))
        .enumerate()
    {
        let cpu = t3.sample_projected([p[0], p[1], p[2]], [n[0], n[1], n[2]]);
        proj.check(i, p, g[0], cpu, projected_bound() * c3);
    }
    results.push(proj);

    // Multiband noise: the paper's window (`Bands`), the default `FootprintBands` window with
    // all 16 weights, and a centred window.
    let (paper, wide, centred) = band_sets(Decorrelation::Offsets);
    let sum_w = |w: &[f32]| w.iter().map(|x| f64::from(x.abs())).sum::<f64>();
    let scale = |v: f32| 1.0 / f64::from(v).sqrt();

    let mut mb2 = Agreement::new("wavelet_noise_multiband_2d");
    let mut mb3 = Agreement::new("wavelet_noise_multiband_3d");
    let mut mbp = Agreement::new("wavelet_noise_multiband_projected");
    macro_rules! multiband_runs {
        ($bands:expr, $k:expr) => {{
            let fb = wavelet_noise::BandSet::<$k>::footprint_bands(&$bands);
            let width = fb.window().end() - fb.window().start();
            let first = fb.bands().first_band();
            let w = sum_w(fb.bands().unit_weights());
            let pts2 = points(&mut rng, N2 as f64, POINTS, true);
            let pts3 = points(&mut rng, N3 as f64, POINTS, true);
            let uniform2 = bands_uniform(&$bands, t2.variance()).expect("offsets");
            for (i, (p, g)) in pts2
                .iter()
                .zip(gpu.run("multiband_2d", &uniform2, &pts2, &zeros))
                .enumerate()
            {
                let cpu = t2.multiband([p[0], p[1]], &$bands, p[3]);
                let b = multiband_bound(2, N2, $k, plain_bound(2), p[3], first, width);
                mb2.check(i, p, g[0], cpu, b * scale(t2.variance()) * w * c2);
            }
            let uniform3 = bands_uniform(&$bands, t3.variance()).expect("offsets");
            for (i, (p, g)) in pts3
                .iter()
                .zip(gpu.run("multiband_3d", &uniform3, &pts3, &zeros))
                .enumerate()
            {
                let cpu = t3.multiband([p[0], p[1], p[2]], &$bands, p[3]);
                let b = multiband_bound(3, N3, $k, plain_bound(3), p[3], first, width);
                mb3.check(i, p, g[0], cpu, b * scale(t3.variance()) * w * c3);
            }
            let uniformp = bands_uniform(&$bands, t3.projected_variance()).expect("offsets");
            let nrm = normals(&mut rng, POINTS);
            for (i, ((p, n), g)) in pts3
                .iter()
                .zip(&nrm)
                .zip(gpu.run("multiband_projected", &uniformp, &pts3, &nrm))
                .enumerate()
            {
                let cpu =
                    t3.multiband_projected([p[0], p[1], p[2]], [n[0], n[1], n[2]], &$bands, p[3]);
                let b = multiband_bound(3, N3, $k, projected_bound(), p[3], first, width);
                mbp.check(i, p, g[0], cpu, b * scale(t3.projected_variance()) * w * c3);
            }
        }};
    }
    multiband_runs!(paper, 5);
    multiband_runs!(wide, 16);
    multiband_runs!(centred, 3);
    results.extend([mb2, mb3, mbp]);

    // Footprints from differentials.
    let component = |rng: &mut Rng| -> f32 {
        match rng.next() % 10 {
            0 => 0.0,
            _ => (rng.sign() * rng.range(-20.0, 20.0).exp2()) as f32,
        }
    };
    let mut dx: Vec<[f32; 4]> = (0..POINTS)
        .map(|_| [0; 4].map(|_| component(&mut rng)))
        .collect();
    let dy: Vec<[f32; 4]> = (0..POINTS)
        .map(|_| [0; 4].map(|_| component(&mut rng)))
        .collect();
    dx[0] = [0.0; 4];
    dx[1] = [f32::NAN, 1.0, 0.0, 0.0];
    dx[2] = [f32::INFINITY, 1.0, 0.0, 0.0];
    // log2 on a GPU is within 3 ulp of the result outside [0.5, 2] and 2^-21 inside; the
    // largest singular value squared, scaled into [1, 6], carries about 10 roundings.
    let log2_bound = |s: f32| 2.0 * (2f64.powi(-21) + 3.0 * ULP * f64::from(s.abs())) + 8.0 * ULP;
    let mut fp3 = Agreement::new("wavelet_noise_log2_footprint");
    for (i, ((x, y), g)) in dx
        .iter()
        .zip(&dy)
        .zip(gpu.run("log2_footprint", &none, &dx, &dy))
        .enumerate()
    {
        let cpu = Footprint::Differentials {
            dx: [x[0], x[1], x[2]],
            dy: [y[0], y[1], y[2]],
        }
        .log2_width();
        fp3.check(i, x, g[0], cpu, log2_bound(cpu));
    }
    results.push(fp3);
    let mut fp2 = Agreement::new("wavelet_noise_log2_footprint_2d");
    for (i, (x, g)) in dx
        .iter()
        .zip(gpu.run("log2_footprint_2d", &none, &dx, &dy))
        .enumerate()
    {
        let cpu = Footprint::Differentials {
            dx: [x[0], x[1]],
            dy: [x[2], x[3]],
        }
        .log2_width();
        fp2.check(i, x, g[0], cpu, log2_bound(cpu));
    }
    results.push(fp2);

    // The fragment-stage helpers, through screen-space derivatives on a render target.
    let derivatives = exact_derivatives(&mut rng);
    let pixels = render_footprints(&gpu, &derivatives);
    let mut f3 = Agreement::new("wavelet_noise_footprint_3d");
    let mut f2 = Agreement::new("wavelet_noise_footprint_2d");
    let width = BLOCKS.0 * 16;
    for (i, px) in pixels.iter().enumerate() {
        let (x, y) = (i as u32 % width, i as u32 / width);
        let k = ((y / 16) * BLOCKS.0 + x / 16) as usize;
        let (dx, dy) = (derivatives[2 * k], derivatives[2 * k + 1]);
        let cpu = Footprint::Differentials {
            dx: [dx[0], dx[1], dx[2]],
            dy: [dy[0], dy[1], dy[2]],
        }
        .log2_width();
        f3.check(i, &dx, px[0], cpu, log2_bound(cpu));
        let cpu = Footprint::Differentials {
            dx: [dx[0], dx[1]],
            dy: [dy[0], dy[1]],
        }
        .log2_width();
        f2.check(i, &dy, px[1], cpu, log2_bound(cpu));
    }
    results.extend([f3, f2]);

    for r in &results {
        r.report();
        assert!(r.points >= POINTS, "{}: only {} points", r.name, r.points);
    }
}
