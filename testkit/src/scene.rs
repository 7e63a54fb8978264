//! The paper's classic test scene, shared by `examples/scene.rs` and `tests/suite/scene.rs`: a
//! noise-textured infinite plane receding to the horizon under a perspective camera, with a
//! noise-textured sphere resting on it. Every pixel's footprint comes from the camera (ray
//! differentials transferred to the surface, `Footprint::transfer`).
//!
//! The plane carries 2D noise in its own coordinates; the sphere carries 3D noise projected
//! onto its tangent plane (the surface's normal is known, so the lookup is projected). Both
//! use the same [`BANDS`]-octave texture. Its finest octaves are there for close-ups (a
//! texture does not know how close the camera will come): at 512x512 the nearest pixels of
//! this view show about five of its twelve octaves and the average pixel three, and what
//! culling saves is in proportion to the octaves a pixel cannot show.
#![allow(dead_code)]

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use rand_core::Rng;
use rand_pcg::Pcg32;
use wavelet_noise::{Bands, Eval, FadeWindow, Footprint, FootprintBands, Tile};

/// The number of octaves of the texture.
pub const BANDS: usize = 12;
/// The texture's lowest octave: band `b` has lattice spacing `2^-(FIRST_BAND + b + 1)` world
/// units on the plane, from 1/16 down to 1/32768 (the camera is 1 unit above the plane).
pub const FIRST_BAND: i32 = 3;
/// Amplitude ratio between successive octaves (energy halves per octave).
pub const OCTAVE_GAIN: f32 = std::f32::consts::FRAC_1_SQRT_2;

/// Plane noise: a 2D tile of 256^2 (period 16 world units at the lowest octave).
pub type PlaneTile = Tile<Vec<f32>, 128, 2>;
/// Sphere noise: a 3D tile of 32^3, evaluated projected.
pub type SphereTile = Tile<Vec<f32>, 32, 3>;

/// The texture's bands, `BANDS` octaves with weights `OCTAVE_GAIN^b`.
pub fn bands() -> Bands<BANDS> {
    bands_with_gain(OCTAVE_GAIN)
}

/// The amplitude ratio between successive octaves of the second spectrum, which keeps more
/// energy in the fine bands (the anisotropy tables measure both).
pub const FLAT_GAIN: f32 = 0.8;

/// `BANDS` octaves from `FIRST_BAND` with weights `gain^b`.
pub fn bands_with_gain(gain: f32) -> Bands<BANDS> {
    let mut w = [0.0f32; BANDS];
    for (b, x) in w.iter_mut().enumerate() {
        *x = gain.powi(b as i32);
    }
    Bands::new(FIRST_BAND, w).expect("finite weights in range")
}

/// The two tiles a rendering uses.
pub struct Textures {
    pub plane: PlaneTile,
    pub sphere: SphereTile,
}

impl Textures {
    /// Wavelet noise tiles.
    pub fn wavelet(seed: u64) -> Self {
        Textures {
            plane: Tile::generate(vec![0.0; 128 * 128], seed).expect("buffer length"),
            sphere: Tile::generate(vec![0.0; 32 * 32 * 32], seed).expect("buffer length"),
        }
    }

    /// The non-band-limited baseline: the same B-spline evaluation over tiles of plain
    /// Gaussian values (no downsample/upsample step), i.e. white coefficients.
    pub fn white(seed: u64) -> Self {
        let mut rng = Pcg32::new(seed, 0x7768_6974_6520_6e6f);
        let mut gauss = |len: usize| -> Vec<f32> {
            (0..len)
                .map(|_| {
                    let u1 = ((rng.next_u64() >> 11) + 1) as f64 / (1u64 << 53) as f64;
                    let u2 = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
                    ((-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()) as f32
                })
                .collect()
        };
        Textures {
            plane: Tile::from_coefficients(gauss(128 * 128)).expect("finite values"),
            sphere: Tile::from_coefficients(gauss(32 * 32 * 32)).expect("finite values"),
        }
    }
}

/// Which surface a ray met.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Surface {
    Plane,
    Sphere,
}

/// A ray's hit: where, which way the surface faces, and the ray that found it (from which the
/// pixel's footprint follows, computed only by the lookups that use it).
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    pub surface: Surface,
    pub point: [f64; 3],
    pub normal: [f32; 3],
    direction: [f32; 3],
    d_direction: [[f32; 3]; 2],
    distance: f32,
}

impl Hit {
    /// The pixel's footprint on the surface (world units, in the tangent plane).
    pub fn footprint(&self) -> Footprint<3> {
        Footprint::transfer(self.direction, self.d_direction, self.distance, self.normal)
    }
}

/// How a pixel's lookup uses its footprint. All go through the crate's footprint entry points.
#[derive(Clone, Copy, Debug)]
pub enum Lookup {
    /// Every band, whatever the footprint.
    FullBand,
    /// Footprint-culled with the crate's rule (the longer axis of the differentials).
    Culled(FadeWindow),
    /// Footprint-culled with `log2_width` from another reading of the anisotropic footprint.
    CulledBy(FadeWindow, Anisotropy),
    /// Footprint-culled with up to this many probes along an anisotropic footprint
    /// (`FootprintBands::with_max_anisotropy`).
    Probed(FadeWindow, u32),
}

/// The most lookups per band the anisotropic rendering allows.
pub const PROBES: u32 = 16;

/// Ways to reduce an anisotropic footprint to one width (for the measurement that chose the
/// crate's rule).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anisotropy {
    /// The longer semi-axis (largest singular value): the crate's `log2_width`.
    LongerAxis,
    /// `max(|dx|, |dy|)`, OpenGL's mipmap rule.
    LongerDifferential,
    /// `sqrt(area)`: the geometric mean of the axes.
    GeometricMean,
    /// The shorter semi-axis.
    ShorterAxis,
}

/// A camera, the plane `y = 0` and a sphere.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The pixels rendered.
    pub width: usize,
    pub height: usize,
    /// The resolution that sets the pixel size (and the footprint): the rendered pixels are
    /// these pixels, or an evenly spread subset of them ([`Scene::sampled`]).
    full_width: usize,
    full_height: usize,
    eye: [f64; 3],
    forward: [f64; 3],
    /// Image x and y axes, scaled so that the direction through pixel coordinates `(x, y)` is
    /// `forward + (2x/w - 1) right - (2y/h - 1) up`.
    right: [f64; 3],
    up: [f64; 3],
    center: [f64; 3],
    radius: f64,
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn scale(a: [f64; 3], k: f64) -> [f64; 3] {
    [a[0] * k, a[1] * k, a[2] * k]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn to_f32(a: [f64; 3]) -> [f32; 3] {
    a.map(|x| x as f32)
}

impl Scene {
    /// The horizon-heavy view: camera 1 unit above the plane looking 3 degrees above the
    /// horizon (which crosses the image at 0.56 of its height), 50 degree vertical field of
    /// view, and a sphere of radius 1.1 resting on the plane 24 units ahead and 3 to the
    /// left, with the plane's texture (one noise unit per world unit).
    pub fn horizon(width: usize, height: usize) -> Self {
        let tan_half = (25.0f64).to_radians().tan();
        let aspect = width as f64 / height as f64;
        let (sin, cos) = (3.0f64).to_radians().sin_cos();
        Scene {
            width,
            height,
            full_width: width,
            full_height: height,
            eye: [0.0, 1.0, 0.0],
            forward: [0.0, sin, cos],
            right: [tan_half * aspect, 0.0, 0.0],
            up: [0.0, tan_half * cos, -tan_half * sin],
            center: [-3.0, 1.1, 24.0],
            radius: 1.1,
        }
    }

    /// `width x height` pixels spread evenly over the image, each the full-resolution pixel
    /// it falls on: the same pixel sizes and footprints as the full rendering, at a fraction
    /// of the cost (what the acceptance test renders).
    pub fn sampled(mut self, width: usize, height: usize) -> Self {
        self.width = width.clamp(1, self.full_width);
        self.height = height.clamp(1, self.full_height);
        self
    }

    /// The corner, in full-resolution image coordinates, of rendered pixel `(i, j)`.
    pub fn corner(&self, i: usize, j: usize) -> (f64, f64) {
        let at = |k: usize, n: usize, full: usize| {
            if n == full {
                k as f64
            } else {
                ((2 * k + 1) * full / (2 * n)) as f64
            }
        };
        (
            at(i, self.width, self.full_width),
            at(j, self.height, self.full_height),
        )
    }

    /// The hit through the centre of rendered pixel `(i, j)`.
    pub fn hit_pixel(&self, i: usize, j: usize) -> Option<Hit> {
        let (x, y) = self.corner(i, j);
        self.hit(x + 0.5, y + 0.5)
    }

    /// The (unnormalised) direction through image coordinates `(x, y)` (pixel `(i, j)` covers
    /// `[i, i+1) x [j, j+1)`) and its derivatives per pixel along x and y.
    pub fn ray(&self, x: f64, y: f64) -> ([f64; 3], [[f32; 3]; 2]) {
        let u = 2.0 * x / self.full_width as f64 - 1.0;
        let v = 1.0 - 2.0 * y / self.full_height as f64;
        let dir = add(self.forward, add(scale(self.right, u), scale(self.up, v)));
        let ddx = scale(self.right, 2.0 / self.full_width as f64);
        let ddy = scale(self.up, -2.0 / self.full_height as f64);
        (dir, [to_f32(ddx), to_f32(ddy)])
    }

    /// The nearest surface along the ray through `(x, y)`.
    pub fn hit(&self, x: f64, y: f64) -> Option<Hit> {
        let (dir, d_dir) = self.ray(x, y);
        let mut best: Option<(f64, Surface)> = None;
        if dir[1] < 0.0 {
            best = Some((-self.eye[1] / dir[1], Surface::Plane));
        }
        let oc = sub(self.eye, self.center);
        let (a, b, c) = (
            dot(dir, dir),
            dot(oc, dir),
            dot(oc, oc) - self.radius * self.radius,
        );
        let disc = b * b - a * c;
        if disc > 0.0 {
            let t = (-b - disc.sqrt()) / a;
            let nearer = match best {
                Some((tp, _)) => t < tp,
                None => true,
            };
            if t > 0.0 && nearer {
                best = Some((t, Surface::Sphere));
            }
        }
        let (t, surface) = best?;
        let point = add(self.eye, scale(dir, t));
        let normal = match surface {
            Surface::Plane => [0.0, 1.0, 0.0],
            Surface::Sphere => to_f32(scale(sub(point, self.center), 1.0 / self.radius)),
        };
        Some(Hit {
            surface,
            point,
            normal,
            direction: to_f32(dir),
            d_direction: d_dir,
            distance: t as f32,
        })
    }

    /// The footprint of a hit in the texture's own units and dimension: `(p, footprint)` for
    /// the plane's 2D noise.
    pub fn plane_lookup(hit: &Hit) -> ([f64; 2], Footprint<2>) {
        let fp = match hit.footprint() {
            Footprint::Differentials { dx, dy } => Footprint::Differentials {
                dx: [dx[0], dx[2]],
                dy: [dy[0], dy[2]],
            },
            Footprint::Width(w) => Footprint::Width(w),
        };
        ([hit.point[0], hit.point[2]], fp)
    }

    /// `(p, footprint)` for the sphere's projected 3D noise: world units, relative to the
    /// centre.
    pub fn sphere_lookup(&self, hit: &Hit) -> ([f64; 3], Footprint<3>) {
        (sub(hit.point, self.center), hit.footprint())
    }

    /// `log2_width` of a hit as the crate's kernel computes it (plane: the 2D footprint; sphere: the
    /// footprint in the tangent plane, in noise units).
    pub fn log2_footprint(&self, hit: &Hit) -> f32 {
        match hit.surface {
            Surface::Plane => Self::plane_lookup(hit).1.log2_width(),
            Surface::Sphere => self.sphere_lookup(hit).1.in_plane(hit.normal).log2_width(),
        }
    }

    /// The bands and the footprint a lookup passes to the crate for a hit (plane: 2D, sphere:
    /// 3D in its tangent plane; a zero width shows every band).
    fn lookup(
        &self,
        bands: &Bands<BANDS>,
        hit: &Hit,
        lookup: Lookup,
    ) -> (FootprintBands<BANDS>, LookupFootprint) {
        let (window, rule, probes) = match lookup {
            Lookup::FullBand => (FadeWindow::PAPER, None, 1),
            Lookup::Culled(w) => (w, Some(Anisotropy::LongerAxis), 1),
            Lookup::CulledBy(w, a) => (w, Some(a), 1),
            Lookup::Probed(w, probes) => (w, Some(Anisotropy::LongerAxis), probes),
        };
        let fb = FootprintBands::with_window(*bands, window).with_max_anisotropy(probes);
        // The full-band lookup needs no footprint (a zero width shows every band), so it does
        // not pay for the ray-differential transfer.
        let fp = match (hit.surface, rule) {
            (Surface::Plane, None) => {
                LookupFootprint::Plane([hit.point[0], hit.point[2]], Footprint::Width(0.0))
            }
            (Surface::Sphere, None) => {
                LookupFootprint::Sphere(sub(hit.point, self.center), Footprint::Width(0.0))
            }
            (Surface::Plane, Some(a)) => {
                let (p, fp) = Self::plane_lookup(hit);
                LookupFootprint::Plane(p, reduce_footprint(fp, a))
            }
            (Surface::Sphere, Some(a)) => {
                let (p, fp) = self.sphere_lookup(hit);
                LookupFootprint::Sphere(p, reduce_footprint(fp.in_plane(hit.normal), a))
            }
        };
        (fb, fp)
    }

    /// The texture at a hit (the sphere through a one-point batch; [`render_row`] fills a
    /// row's sphere points in one batch, with the same bits).
    pub fn shade(&self, tex: &Textures, bands: &Bands<BANDS>, hit: &Hit, lookup: Lookup) -> f32 {
        match self.lookup(bands, hit, lookup) {
            (fb, LookupFootprint::Plane(p, fp)) => tex.plane.multiband_footprint(p, &fp, &fb),
            (fb, LookupFootprint::Sphere(p, fp)) => {
                let mut v = [0.0f32];
                let eval = Eval::footprint_on_surface(fp, hit.normal, &fb);
                tex.sphere
                    .fill(&[p][..], &eval, &mut v)
                    .expect("one point, one footprint, one normal");
                v[0]
            }
        }
    }

    /// The number of bands [`shade`](Self::shade) evaluates for a hit: the sum over the bands of
    /// the points the crate evaluates each at (`FootprintBands::lookups`).
    pub fn bands_evaluated(&self, bands: &Bands<BANDS>, hit: &Hit, lookup: Lookup) -> usize {
        let lookups = match self.lookup(bands, hit, lookup) {
            (fb, LookupFootprint::Plane(_, fp)) => fb.lookups(&fp),
            (fb, LookupFootprint::Sphere(_, fp)) => fb.lookups(&fp.in_plane(hit.normal)),
        };
        lookups.iter().map(|&n| n as usize).sum()
    }

    /// The anisotropy of a hit's footprint as the kernel sees it: the longer semi-axis of the
    /// footprint's ellipse over the shorter one (in the surface's plane on the sphere).
    pub fn anisotropy(&self, hit: &Hit) -> f32 {
        let (dx, dy) = match hit.surface {
            Surface::Plane => match Self::plane_lookup(hit).1 {
                Footprint::Differentials { dx, dy } => (dx.to_vec(), dy.to_vec()),
                Footprint::Width(_) => return 1.0,
            },
            Surface::Sphere => match self.sphere_lookup(hit).1.in_plane(hit.normal) {
                Footprint::Differentials { dx, dy } => (dx.to_vec(), dy.to_vec()),
                Footprint::Width(_) => return 1.0,
            },
        };
        let (major, minor) = axes(&dx, &dy);
        (major / minor) as f32
    }
}

/// The semi-axes `(longer, shorter)` of the ellipse that the differentials `dx`, `dy` map a
/// unit circle of the image to (the singular values of `[dx dy]`).
pub fn axes(dx: &[f32], dy: &[f32]) -> (f64, f64) {
    let (a, b, c) = dx
        .iter()
        .zip(dy)
        .fold((0.0f64, 0.0f64, 0.0f64), |(a, b, c), (&x, &y)| {
            let (x, y) = (f64::from(x), f64::from(y));
            (a + x * x, b + y * y, c + x * y)
        });
    let root = ((0.5 * (a - b)).powi(2) + c * c).sqrt();
    let major = 0.5 * (a + b) + root;
    (major.sqrt(), ((a * b - c * c) / major).max(0.0).sqrt())
}

/// A lookup's point and footprint in the texture's own dimension.
enum LookupFootprint {
    Plane([f64; 2], Footprint<2>),
    Sphere([f64; 3], Footprint<3>),
}

/// The footprint as the crate's rule reads it (`LongerAxis`: unchanged) or as a width from
/// another rule.
fn reduce_footprint<const D: usize>(fp: Footprint<D>, rule: Anisotropy) -> Footprint<D> {
    let Footprint::Differentials { dx, dy } = fp else {
        return fp;
    };
    if rule == Anisotropy::LongerAxis {
        return fp;
    }
    let (major, minor) = axes(&dx, &dy);
    let (a, b) = (
        dx.iter().map(|&x| f64::from(x).powi(2)).sum::<f64>(),
        dy.iter().map(|&y| f64::from(y).powi(2)).sum::<f64>(),
    );
    let width = match rule {
        Anisotropy::LongerAxis => unreachable!("returned above"),
        Anisotropy::LongerDifferential => a.max(b).sqrt(),
        Anisotropy::GeometricMean => (major * minor).sqrt(),
        Anisotropy::ShorterAxis => minor,
    };
    Footprint::Width(width as f32)
}

/// One value per pixel, row-major.
pub struct Render {
    pub values: Vec<f32>,
}

/// Band evaluations of a rendering, on the plane and on the sphere.
#[derive(Clone, Copy, Debug, Default)]
pub struct Evaluations {
    pub plane: u64,
    pub sphere: u64,
}

impl Evaluations {
    pub fn total(&self) -> u64 {
        self.plane + self.sphere
    }
}

/// The centre of each pixel: which surface it shows (if any) and its `log2_width`.
#[derive(Clone, Copy, Debug)]
pub struct PixelInfo {
    pub surface: Option<Surface>,
    pub s: f32,
    /// The footprint's longer semi-axis over its shorter one.
    pub anisotropy: f32,
}

/// Rows handed out to `threads` workers one at a time (near rows cost more than far ones).
fn parallel_rows<T: Send>(
    height: usize,
    threads: usize,
    row: impl Fn(usize) -> T + Sync,
) -> Vec<T> {
    let next = AtomicUsize::new(0);
    let done: Mutex<Vec<(usize, T)>> = Mutex::new(Vec::with_capacity(height));
    std::thread::scope(|s| {
        for _ in 0..threads.max(1) {
            s.spawn(|| loop {
                let y = next.fetch_add(1, Ordering::Relaxed);
                if y >= height {
                    break;
                }
                let r = row(y);
                done.lock().expect("no poisoned lock").push((y, r));
            });
        }
    });
    let mut rows = done.into_inner().expect("no poisoned lock");
    rows.sort_by_key(|(y, _)| *y);
    rows.into_iter().map(|(_, r)| r).collect()
}

/// The number of worker threads: every core the machine offers.
pub fn threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// One row of one sample per pixel, at the pixels' centres.
pub fn render_row(
    scene: &Scene,
    tex: &Textures,
    bands: &Bands<BANDS>,
    lookup: Lookup,
    y: usize,
) -> Vec<f32> {
    let mut row = vec![0.0f32; scene.width];
    // The sphere's points of the row go through one batch with per-point footprints and
    // normals.
    let (mut at, mut points, mut footprints, mut normals) = (vec![], vec![], vec![], vec![]);
    let mut sphere_bands = None;
    for (x, v) in row.iter_mut().enumerate() {
        let Some(hit) = scene.hit_pixel(x, y) else {
            continue;
        };
        match scene.lookup(bands, &hit, lookup) {
            (fb, LookupFootprint::Plane(p, fp)) => *v = tex.plane.multiband_footprint(p, &fp, &fb),
            (fb, LookupFootprint::Sphere(p, fp)) => {
                sphere_bands = Some(fb);
                at.push(x);
                points.push(p);
                footprints.push(fp);
                normals.push(hit.normal);
            }
        }
    }
    if let Some(fb) = sphere_bands {
        let mut values = vec![0.0f32; points.len()];
        let eval = Eval::footprint_on_surface(&footprints[..], &normals[..], &fb);
        tex.sphere
            .fill(&points[..], &eval, &mut values)
            .expect("one footprint and one normal per point");
        for (x, v) in at.into_iter().zip(values) {
            row[x] = v;
        }
    }
    row
}

/// One sample per pixel, at the pixel's centre.
pub fn render(
    scene: &Scene,
    tex: &Textures,
    bands: &Bands<BANDS>,
    lookup: Lookup,
    threads: usize,
) -> Render {
    let rows = parallel_rows(scene.height, threads, |y| {
        render_row(scene, tex, bands, lookup, y)
    });
    Render {
        values: rows.into_iter().flatten().collect(),
    }
}

/// The band evaluations [`render`] does with `lookup` (counted in a separate pass, so that
/// the timed renderings do not pay for the counting).
pub fn evaluations(scene: &Scene, bands: &Bands<BANDS>, lookup: Lookup) -> Evaluations {
    let mut e = Evaluations::default();
    for y in 0..scene.height {
        for x in 0..scene.width {
            if let Some(hit) = scene.hit_pixel(x, y) {
                let n = scene.bands_evaluated(bands, &hit, lookup) as u64;
                match hit.surface {
                    Surface::Plane => e.plane += n,
                    Surface::Sphere => e.sphere += n,
                }
            }
        }
    }
    e
}

/// The truth: full-band noise box-filtered over each pixel by `per_axis^2` jittered samples
/// (one uniformly placed sample in each cell of a `per_axis x per_axis` grid), and a mask of
/// the pixels whose samples all saw the surface their centre sees (edges of the sphere and
/// the pixels the horizon crosses are not).
pub struct Truth {
    pub values: Vec<f32>,
    pub interior: Vec<bool>,
}

pub fn render_truth(
    scene: &Scene,
    tex: &Textures,
    bands: &Bands<BANDS>,
    per_axis: usize,
    threads: usize,
) -> Truth {
    let rows = parallel_rows(scene.height, threads, |y| {
        let mut values = Vec::with_capacity(scene.width);
        let mut interior = Vec::with_capacity(scene.width);
        for x in 0..scene.width {
            let centre = scene.hit_pixel(x, y).map(|h| h.surface);
            let (cx, cy) = scene.corner(x, y);
            // Seeded by the full-resolution pixel: a sampled scene's truth is the full one's.
            let mut jitter = Jitter::new((cy as usize * scene.full_width + cx as usize) as u64);
            let (mut sum, mut same) = (0.0f64, true);
            for j in 0..per_axis {
                for i in 0..per_axis {
                    let sx = cx + (i as f64 + jitter.unit()) / per_axis as f64;
                    let sy = cy + (j as f64 + jitter.unit()) / per_axis as f64;
                    let hit = scene.hit(sx, sy);
                    same &= hit.map(|h| h.surface) == centre;
                    if let Some(hit) = hit {
                        sum += f64::from(scene.shade(tex, bands, &hit, Lookup::FullBand));
                    }
                }
            }
            values.push((sum / (per_axis * per_axis) as f64) as f32);
            interior.push(same && centre.is_some());
        }
        (values, interior)
    });
    let mut truth = Truth {
        values: Vec::with_capacity(scene.width * scene.height),
        interior: Vec::with_capacity(scene.width * scene.height),
    };
    for (v, m) in rows {
        truth.values.extend(v);
        truth.interior.extend(m);
    }
    truth
}

/// Per-pixel centre information.
pub fn pixel_info(scene: &Scene) -> Vec<PixelInfo> {
    let mut out = Vec::with_capacity(scene.width * scene.height);
    for y in 0..scene.height {
        for x in 0..scene.width {
            out.push(match scene.hit_pixel(x, y) {
                Some(hit) => PixelInfo {
                    surface: Some(hit.surface),
                    s: scene.log2_footprint(&hit),
                    anisotropy: scene.anisotropy(&hit),
                },
                None => PixelInfo {
                    surface: None,
                    s: f32::INFINITY,
                    anisotropy: 1.0,
                },
            });
        }
    }
    out
}

/// A per-pixel deterministic stream of uniforms in [0, 1) (splitmix64).
struct Jitter(u64);

impl Jitter {
    fn new(pixel: u64) -> Self {
        Jitter(pixel.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ 0x2545_f491_4f6c_dd1d)
    }
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// RMS difference over the pixels where `mask` holds.
pub fn rms(a: &[f32], truth: &[f32], mask: impl Fn(usize) -> bool) -> (f64, usize) {
    let (mut sum, mut count) = (0.0f64, 0usize);
    for i in 0..a.len() {
        if mask(i) {
            let d = f64::from(a[i]) - f64::from(truth[i]);
            sum += d * d;
            count += 1;
        }
    }
    if count == 0 {
        (0.0, 0)
    } else {
        ((sum / count as f64).sqrt(), count)
    }
}

/// The anisotropy classes of the error tables: `[1, 2)`, `[2, 4)`, `[4, 8)`, `[8, 16)`,
/// `[16, 32)`, `>= 32`, as an index 0..6.
pub fn anisotropy_class(anisotropy: f32) -> usize {
    (anisotropy.max(1.0).log2().floor() as usize).min(5)
}

/// The labels of [`anisotropy_class`].
pub const ANISOTROPY_CLASSES: [&str; 6] = ["1..2", "2..4", "4..8", "8..16", "16..32", ">= 32"];

/// The distance bands of the error table: `floor(log2_width)` from `lo` up, everything at or above
/// `hi` in one bin.
pub fn distance_bin(s: f32, lo: i32, hi: i32) -> i32 {
    (s.floor() as i32).clamp(lo, hi)
}
