//! The harness the GPU tests share (gpu/tests/gpu.rs, gradient.rs, aperiodic.rs): a wgpu
//! device on the first Vulkan adapter with the tiles bound, compute entry points run over
//! points, the points and normals they are run at, and the comparison with the CPU and its
//! rounding bounds (docs/gpu.md, "How exact it is"). Each test binary uses a part of it.
#![allow(dead_code)]

use std::sync::mpsc;

use wavelet_noise::{Bands, Decorrelation, FadeWindow, FootprintBands, Tile};
use wavelet_noise_gpu::SHADER;
use wgpu::util::DeviceExt as _;

/// Points per function (per band set for the multiband functions).
pub const POINTS: usize = 100_000;

/// `f32` rounding as WGSL allows it: either neighbour of the exact result, one ulp of 1.
pub const ULP: f64 = f32::EPSILON as f64;

// ---------------------------------------------------------------------------------------------
// The device

/// The tiles' sizes: 64 x 64 in 2D, 32^3 in 3D.
pub const N2: usize = 64;
pub const N3: usize = 32;

pub type Tile2 = Tile<Vec<f32>, N2, 2>;
pub type Tile3 = Tile<Vec<f32>, N3, 3>;

/// The two tiles every GPU test evaluates (seed 2005), and the device with the entry points
/// `harness`, or `None` after printing a line starting with `SKIP` when there is no adapter
/// (.ci/gpu.sh fails on that line); `what` names what was not run.
pub fn start(harness: &str, what: &str) -> Option<(Tile2, Tile3, Gpu)> {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        // Silences a harmless warning of the Vulkan loader.
        std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    let t2 = Tile::<_, N2, 2>::generate(vec![0.0f32; N2 * N2], 2005).unwrap();
    let t3 = Tile::<_, N3, 3>::generate(vec![0.0f32; N3 * N3 * N3], 2005).unwrap();
    match Gpu::new(
        t2.coefficients(),
        N2 as u32,
        t3.coefficients(),
        N3 as u32,
        harness,
    ) {
        Ok((gpu, adapter)) => {
            println!("gpu: adapter {adapter}");
            Some((t2, t3, gpu))
        }
        Err(why) => {
            println!("SKIP: no GPU adapter ({why}); {what} were not run");
            None
        }
    }
}

/// The bindings every harness's entry points use, put between the shader and the harness: the
/// two tiles, the bands, each point's inputs `a` and `b` and its results `out`.
pub const BINDINGS: &str = r#"
@group(0) @binding(0) var tile2: texture_2d<f32>;
@group(0) @binding(1) var tile3: texture_3d<f32>;
@group(0) @binding(2) var<uniform> bands: WnBands;
@group(0) @binding(3) var<storage, read> a: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> b: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> out: array<vec4<f32>>;
"#;

/// A wgpu device with a harness's compute entry points, their bind group layout and the two
/// tiles as textures.
pub struct Gpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub layout: wgpu::BindGroupLayout,
    pub module: wgpu::ShaderModule,
    pub tile2: wgpu::TextureView,
    pub tile3: wgpu::TextureView,
}

/// The tile's coefficients as an `r32float` texture of `n` texels per axis (2D or 3D).
pub fn texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    coefficients: &[f32],
    n: u32,
    d: u32,
) -> wgpu::TextureView {
    let size = wgpu::Extent3d {
        width: n,
        height: n,
        depth_or_array_layers: if d == 3 { n } else { 1 },
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("tile"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: if d == 3 {
            wgpu::TextureDimension::D3
        } else {
            wgpu::TextureDimension::D2
        },
        format: wgpu::TextureFormat::R32Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
        texture_binding_view_dimension: None,
    });
    let bytes: Vec<u8> = coefficients.iter().flat_map(|c| c.to_le_bytes()).collect();
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: &texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        &bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(4 * n),
            rows_per_image: Some(n),
        },
        size,
    );
    texture.create_view(&wgpu::TextureViewDescriptor::default())
}

impl Gpu {
    /// The first adapter wgpu finds (Vulkan only in this build), with the compute entry points
    /// `harness` (WGSL after the shader and [`BINDINGS`]), or why
    /// there is none.
    pub fn new(
        tile2: &[f32],
        n2: u32,
        tile3: &[f32],
        n3: u32,
        harness: &str,
    ) -> Result<(Gpu, String), String> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        }))
        .map_err(|e| e.to_string())?;
        let info = adapter.get_info();
        let name = format!("{} ({:?})", info.name, info.backend);
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("wavelet-noise test"),
            required_limits: adapter.limits(),
            ..Default::default()
        }))
        .map_err(|e| e.to_string())?;
        let source = format!("{SHADER}\n{BINDINGS}\n{harness}");
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("wavelet_noise.wgsl + harness"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let texture_entry = |binding, view_dimension| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension,
                multisampled: false,
            },
            count: None,
        };
        let buffer_entry = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("tile, bands, points"),
            entries: &[
                texture_entry(0, wgpu::TextureViewDimension::D2),
                texture_entry(1, wgpu::TextureViewDimension::D3),
                buffer_entry(2, wgpu::BufferBindingType::Uniform),
                buffer_entry(3, wgpu::BufferBindingType::Storage { read_only: true }),
                buffer_entry(4, wgpu::BufferBindingType::Storage { read_only: true }),
                buffer_entry(5, wgpu::BufferBindingType::Storage { read_only: false }),
            ],
        });
        let tile2 = texture(&device, &queue, tile2, n2, 2);
        let tile3 = texture(&device, &queue, tile3, n3, 3);
        Ok((
            Gpu {
                device,
                queue,
                layout,
                module,
                tile2,
                tile3,
            },
            name,
        ))
    }

    /// Run entry point `entry` over the points `a` (and `b`, one per point) with the band
    /// uniform `bands`, and read back one `vec4` per point.
    pub fn run(
        &self,
        entry: &str,
        bands: &[u32; 24],
        a: &[[f32; 4]],
        b: &[[f32; 4]],
    ) -> Vec<[f32; 4]> {
        assert_eq!(a.len(), b.len());
        let device = &self.device;
        let words = |v: &[[f32; 4]]| -> Vec<u8> {
            v.iter().flatten().flat_map(|x| x.to_le_bytes()).collect()
        };
        let storage = |label, contents: &[u8]| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage: wgpu::BufferUsages::STORAGE,
            })
        };
        let a_buf = storage("a", &words(a));
        let b_buf = storage("b", &words(b));
        let uniform_bytes: Vec<u8> = bands.iter().flat_map(|w| w.to_le_bytes()).collect();
        let bands_buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("bands"),
            contents: &uniform_bytes,
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let size = (a.len() * 16) as u64;
        let out = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("out"),
            size,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&self.tile2),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&self.tile3),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: bands_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: a_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: b_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 5,
                    resource: out.as_entire_binding(),
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: None,
            bind_group_layouts: &[Some(&self.layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(entry),
            layout: Some(&pipeline_layout),
            module: &self.module,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            cache: None,
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &bind_group, &[]);
            pass.dispatch_workgroups(a.len().div_ceil(64) as u32, 1, 1);
        }
        encoder.copy_buffer_to_buffer(&out, 0, &readback, 0, size);
        self.queue.submit([encoder.finish()]);
        read_back(device, &readback)
    }
}

/// Map `readback` once the submitted work is done and read it as `vec4<f32>`s.
pub fn read_back(device: &wgpu::Device, readback: &wgpu::Buffer) -> Vec<[f32; 4]> {
    let (tx, rx) = mpsc::channel();
    readback.map_async(wgpu::MapMode::Read, .., move |r| {
        let _ = tx.send(r);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .expect("poll");
    rx.recv().expect("map callback").expect("map the readback");
    let view = readback.get_mapped_range(..).expect("mapped range");
    view.chunks_exact(16)
        .map(|c| {
            core::array::from_fn(|k| f32::from_le_bytes(c[4 * k..4 * k + 4].try_into().unwrap()))
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Points

/// splitmix64: the points do not need a better generator than this.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    pub fn sign(&mut self) -> f64 {
        if self.next() & 1 == 0 {
            1.0
        } else {
            -1.0
        }
    }

    /// A coordinate: mostly ordinary values across a few periods, and lattice and half-lattice
    /// points with their neighbouring floats, and magnitudes from 2^-30 to 2^40.
    pub fn coordinate(&mut self, n: f64) -> f32 {
        match self.next() % 10 {
            0 => {
                let k = (self.range(-4.0 * n, 4.0 * n) * 2.0).round() as f32 / 2.0;
                let bits = k.to_bits() as i64 + (self.next() % 5) as i64 - 2;
                f32::from_bits(bits.max(0) as u32)
            }
            1 => (self.sign() * self.range(-30.0, 40.0).exp2()) as f32,
            _ => self.range(-4.0 * n, 4.0 * n) as f32,
        }
    }

    /// A normal of any length: random directions, axes, and tiny and huge scales.
    pub fn normal(&mut self) -> [f32; 3] {
        let v = [0; 3].map(|_| self.range(-1.0, 1.0) as f32);
        match self.next() % 8 {
            0 => {
                let mut axis = [0.0f32; 3];
                axis[(self.next() % 3) as usize] = self.sign() as f32;
                axis
            }
            1 => v.map(|c| c * 1e-30),
            2 => v.map(|c| c * 1e30),
            _ => v,
        }
    }

    /// A log2 footprint: mostly across the band range, some integers and the specials.
    pub fn s(&mut self) -> f32 {
        match self.next() % 40 {
            0 => f32::NEG_INFINITY,
            1 => f32::INFINITY,
            2 => f32::NAN,
            3..=6 => self.range(-10.0, 5.0).round() as f32,
            _ => self.range(-10.0, 5.0) as f32,
        }
    }
}

/// The band sets of the multiband checks, with `decorrelation`: the paper's window with 5 bands
/// (exponents -2 to 2, `Bands`), the default `FootprintBands` window with all 16 weights (one of
/// them zero; exponents -7 to 8), and a centred window with 3.
pub fn band_sets(
    decorrelation: Decorrelation,
) -> (Bands<5>, FootprintBands<16>, FootprintBands<3>) {
    let paper = Bands::new(-3, [1.0, 0.5, 0.25, 0.125, 0.0625])
        .unwrap()
        .with_decorrelation(decorrelation);
    let mut sixteen = [0.0f32; 16];
    for (b, w) in sixteen.iter_mut().enumerate() {
        *w = 0.8f32.powi(b as i32) * if b == 5 { 0.0 } else { 1.0 };
    }
    let wide = FootprintBands::new(
        Bands::new(-8, sixteen)
            .unwrap()
            .with_decorrelation(decorrelation),
    );
    let centred = FootprintBands::with_window(
        Bands::new(-2, [1.0, -0.7, 0.4])
            .unwrap()
            .with_decorrelation(decorrelation),
        FadeWindow::CENTRED,
    );
    (paper, wide, centred)
}

/// Special points every function sees: non-finite coordinates, zero and signed zero.
pub fn specials() -> Vec<[f32; 4]> {
    let mut v = Vec::new();
    for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        v.push([x, 1.5, 2.5, f32::NEG_INFINITY]);
        v.push([0.5, x, 2.5, f32::NEG_INFINITY]);
        v.push([0.5, 1.5, x, f32::NEG_INFINITY]);
    }
    v.push([0.0, -0.0, 0.0, f32::NEG_INFINITY]);
    v.push([-0.0, -0.0, -0.0, f32::NEG_INFINITY]);
    v
}

/// `count` points, [`specials`] first, with coordinates drawn by [`Rng::coordinate`] and, with
/// `with_s`, a footprint by [`Rng::s`] (else 0).
pub fn points(rng: &mut Rng, n: f64, count: usize, with_s: bool) -> Vec<[f32; 4]> {
    points_drawn(rng, count, with_s, |rng| rng.coordinate(n))
}

/// [`points`] with the coordinates drawn by `coordinate`.
pub fn points_drawn(
    rng: &mut Rng,
    count: usize,
    with_s: bool,
    mut coordinate: impl FnMut(&mut Rng) -> f32,
) -> Vec<[f32; 4]> {
    let mut v = specials();
    while v.len() < count {
        let p = [0; 3].map(|_| coordinate(rng));
        let s = if with_s { rng.s() } else { 0.0 };
        v.push([p[0], p[1], p[2], s]);
    }
    v
}

pub fn normals(rng: &mut Rng, count: usize) -> Vec<[f32; 4]> {
    (0..count)
        .map(|i| {
            let n = match i % 997 {
                0 => [0.0; 3],
                1 => [f32::NAN, 0.0, 1.0],
                2 => [f32::INFINITY, 1.0, 0.0],
                _ => rng.normal(),
            };
            [n[0], n[1], n[2], 0.0]
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Comparison

/// The worst difference of one function over its points.
pub struct Agreement {
    pub name: String,
    pub points: usize,
    pub worst: f64,
    pub worst_bound: f64,
    /// The largest difference relative to its point's bound.
    pub worst_ratio: f64,
    pub bit_equal: usize,
}

impl Agreement {
    pub fn new(name: &str) -> Self {
        Agreement {
            name: name.to_string(),
            points: 0,
            worst: 0.0,
            worst_bound: 0.0,
            worst_ratio: 0.0,
            bit_equal: 0,
        }
    }

    /// Record `gpu` against `cpu` at point `i`, which must agree within `bound`; non-finite
    /// values must agree exactly (as bit classes: both NaN, or equal).
    pub fn check(&mut self, i: usize, input: &[f32; 4], gpu: f32, cpu: f32, bound: f64) {
        self.points += 1;
        if gpu.to_bits() == cpu.to_bits() || (gpu.is_nan() && cpu.is_nan()) {
            self.bit_equal += 1;
            return;
        }
        assert!(
            gpu.is_finite() && cpu.is_finite(),
            "{}: point {i} {input:?}: GPU {gpu} vs CPU {cpu}",
            self.name
        );
        let d = (f64::from(gpu) - f64::from(cpu)).abs();
        assert!(
            d <= bound,
            "{}: point {i} {input:?}: GPU {gpu:e} vs CPU {cpu:e}: |difference| {d:e} above the \
             bound {bound:e}",
            self.name
        );
        if d > self.worst {
            self.worst = d;
            self.worst_bound = bound;
        }
        self.worst_ratio = self.worst_ratio.max(d / bound);
    }

    pub fn report(&self) {
        println!(
            "gpu: {:<34} worst |GPU - CPU| = {:.3e} (bound there {:.3e}; at most {:.4} of a \
             point's bound); {} values, {:.1}% bit-equal",
            self.name,
            self.worst,
            self.worst_bound,
            self.worst_ratio,
            self.points,
            100.0 * self.bit_equal as f64 / self.points as f64
        );
    }
}

/// The bound on a nested 3^D sum with non-negative weights summing to one, per unit of the
/// largest coefficient magnitude: each of the two results (GPU, CPU) is within
/// `(3D + 5)` roundings of the exact sum of the same inputs (three per nesting level: a product
/// and two additions, and five in the weights), each rounding at most one ulp on the GPU.
pub fn plain_bound(d: usize) -> f64 {
    2.0 * (3 * d + 5) as f64 * ULP
}

/// The same for the projected sum: the unit normal is normalised in `f32` on the GPU and in
/// `f64` on the CPU, and a GPU's `sqrt` and division are within 3 ulp, which moves every
/// weight's argument `t = 1.5 - d + n (n·d) / 2` (`|d| < 5`) by up to `16 ulp`; the weights of
/// the box, with derivatives at most 1 and products of three, then move by at most that times
/// the number of terms of a row through the support (at most 4 along each axis): `3 · 16 · 4`
/// ulp of the largest coefficient, plus the rounding of the `f32` sum of up to 250 terms.
pub fn projected_bound() -> f64 {
    (3.0 * 16.0 * 4.0 + 2.0 * 40.0) * ULP
}

/// The bound on multiband noise per unit of `scale · Σ_b |w_b| · max|c|` at footprint `s`, for
/// a tile of `n` lattice points per axis: each band's value as `plain_bound` (or
/// `projected_bound`), plus the band point ([`band_point_bound`] per axis, which moves the value
/// by at most its gradient, 2 per axis and unit coefficient: the B-spline's derivative weights
/// sum to at most 2 in magnitude), plus [`sum_and_fade_bound`]. The projected bands take the
/// same slope, which is not derived for them: their weights are stretched along the normal, and
/// sampled over unit normals and cell offsets the sum over the box and the axes of
/// `|∂w/∂p_b|` reaches about 9.5, above the `2D = 6` taken here.
pub fn multiband_bound(
    d: usize,
    n: usize,
    k: usize,
    value: f64,
    s: f32,
    first_band: i32,
    width: f32,
) -> f64 {
    let point = 2.0 * d as f64 * band_point_bound(n);
    value + point + sum_and_fade_bound(k, s, first_band, width)
}

/// How far the GPU's and the CPU's band points of one `f32` coordinate may lie apart, in units
/// of the band's lattice, for a tile of `n` lattice points per axis. With `P` the power of two
/// at or above `n`, an `f32` below `N` has an ulp of at most `P 2^-24 = P u / 2`, one below `2N`
/// at most `P u`, one below 1 at most `u / 2` and one below 2 at most `u`:
/// - the CPU (src/bands/geometry.rs `band_lane`, `band_coordinate`; docs/numerical-guarantees.md)
///   reduces `x 2^e` modulo `N` exactly but for a negative one above `-N / 2`, whose `x + N`
///   rounds to nearest below `N` (`P u / 4`), then adds the band's offset (in `[0, N)`) and
///   rounds to nearest below `2N` (`P u / 2`); the final `- N` is exact;
/// - the shader splits `x 2^e` into its cell and fraction exactly but for a negative one, whose
///   `1 - part` rounds below 1 (either neighbour: `u / 2`), then adds the offset's fraction and
///   rounds below 2 (`u`); the final `- 1` is exact;
/// - a scaling `x 2^e` with `e < 0` that lands among the subnormals rounds (the CPU) or may be
///   flushed to zero (a GPU): below `2^-126` on either side.
///
/// So they differ by at most `(3P / 4 + 3 / 2) u + 2^-125`, a difference that the rounding at
/// the ulp of `2N` dominates for every tile of more than 2 points.
pub fn band_point_bound(n: usize) -> f64 {
    let p = n.next_power_of_two() as f64;
    (0.75 * p + 1.5) * ULP + 2f64.powi(-125)
}

/// The band sum's and the fade's part of [`multiband_bound`]: the `f32` sum of `K` bands and
/// the scale, `(K + 4) u`, and `j = s + first_band + b` rounded once in `f32` (absolute
/// `ulp(|j|)`, at most `(|s| + |first_band| + K) u`), which moves a fade by that over the
/// window's width.
pub fn sum_and_fade_bound(k: usize, s: f32, first_band: i32, width: f32) -> f64 {
    let sum = (k + 4) as f64 * ULP;
    let j = if s.is_finite() {
        (f64::from(s.abs()) + f64::from(first_band.unsigned_abs()) + k as f64) * ULP
    } else {
        0.0
    };
    sum + j / f64::from(width.max(f32::MIN_POSITIVE))
}

pub fn largest(c: &[f32]) -> f64 {
    c.iter().fold(0.0f64, |m, &x| m.max(f64::from(x.abs())))
}
