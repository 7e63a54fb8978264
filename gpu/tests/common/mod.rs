//! The harness of the GPU tests: a Vulkan device with the two tile textures, compute entry
//! points run over points with a band uniform, the point generator and the agreement record
//! (the pieces of gpu.rs's harness that aperiodic.rs shares, with the entry points passed in).
#![allow(dead_code)]

use std::sync::mpsc;

use wavelet_noise_gpu::SHADER;
use wgpu::util::DeviceExt as _;

/// `f32` rounding as WGSL allows it: either neighbour of the exact result, one ulp of 1.
pub const ULP: f64 = f32::EPSILON as f64;

pub struct Gpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    layout: wgpu::BindGroupLayout,
    module: wgpu::ShaderModule,
    tile2: wgpu::TextureView,
    tile3: wgpu::TextureView,
}

fn texture(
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
    /// The first adapter wgpu finds (Vulkan only in this build), or why there is none, with the
    /// shader module of the evaluator followed by `harness` (its compute entry points).
    pub fn new(
        harness: &str,
        tile2: &[f32],
        n2: u32,
        tile3: &[f32],
        n3: u32,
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
        let source = format!("{SHADER}\n{harness}");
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

pub fn largest(c: &[f32]) -> f64 {
    c.iter().fold(0.0f64, |m, &x| m.max(f64::from(x.abs())))
}
