//! The WGSL evaluator, wgsl/wavelet_noise.wgsl, single-band functions: a line-by-line `f32`
//! transcription of their arithmetic gives the crate's values, with every `a * b + c` rounded
//! as written and fused.
//!
//! Each function below mirrors the WGSL function of the same name, statement by statement, in
//! `f32` and `u32` like WGSL (Rust never fuses a multiply and an add, and rounds to nearest,
//! which is one of the roundings WGSL allows). This needs neither naga nor a GPU, so it runs
//! with the crate's `cargo test`; the standalone `gpu/` crate validates the shader with naga and
//! runs every function, the multiband ones included, on a Vulkan driver.

use rand_core::Rng;
use rand_pcg::Pcg32;
use wavelet_noise::Tile;

// ---------------------------------------------------------------------------------------------
// Transcription of the shader

/// A bound `r32float` texture: `textureLoad(tile, (x, y, z), 0).r` is `c[x + n*(y + n*z)]`, and
/// `textureDimensions(tile).x` is `n`.
#[derive(Clone, Copy)]
struct Texture<'a> {
    c: &'a [f32],
    n: u32,
}

impl Texture<'_> {
    fn load(&self, x: u32, y: u32, z: u32) -> f32 {
        let n = self.n as usize;
        self.c[x as usize + n * (y as usize + n * z as usize)]
    }
}

/// How `a * b + c` is rounded: twice (as written, what Rust and the crate do) or once (a fused
/// multiply-add, which GPU compilers may emit).
#[derive(Clone, Copy, PartialEq)]
enum Rounding {
    Separate,
    Fused,
}

impl Rounding {
    fn mul_add(self, a: f32, b: f32, c: f32) -> f32 {
        match self {
            Rounding::Separate => a * b + c,
            Rounding::Fused => a.mul_add(b, c),
        }
    }

    /// `w.x * a + w.y * b + w.z * c`, left to right.
    fn dot3(self, w: [f32; 3], a: f32, b: f32, c: f32) -> f32 {
        self.mul_add(w[2], c, self.mul_add(w[1], b, w[0] * a))
    }
}

struct WnAxis {
    mid: u32,
    t: f32,
}

fn wn_is_finite(x: f32) -> bool {
    (x.to_bits() & 0x7f80_0000) != 0x7f80_0000
}

fn wn_wrap(m: f32, n: u32) -> u32 {
    let a = m.abs();
    let mut r: u32;
    if a < 16777216.0 {
        r = (a as u32) % n;
    } else {
        let bits = a.to_bits();
        let e = (bits >> 23) - 150;
        r = ((bits & 0x7f_ffff) | 0x80_0000) % n;
        for _ in 0..e {
            r = (r * 2) % n;
        }
    }
    if m < 0.0 && r != 0 {
        r = n - r;
    }
    r
}

fn wn_offset(cell: u32, k: i32, n: u32) -> u32 {
    let ni = n as i32;
    (((cell as i32 + k) % ni + ni) % ni) as u32
}

fn wn_lattice(p: f32, n: u32) -> WnAxis {
    let c = p.floor();
    let mut mid = c;
    let t: f32;
    if p.abs() < 4194304.0 {
        let h = c + 0.5;
        if p > h {
            mid = c + 1.0;
            t = (c + 1.5) - p;
        } else {
            t = h - p;
        }
    } else {
        t = 0.5 - (p - c);
    }
    WnAxis {
        mid: wn_wrap(mid, n),
        t,
    }
}

fn wn_neighbours(mid: u32, n: u32) -> [u32; 3] {
    [(mid + n - 1) % n, mid, (mid + 1) % n]
}

fn wn_weights(t: f32) -> [f32; 3] {
    let w0 = t * t * 0.5;
    let u = 1.0 - t;
    let w2 = u * u * 0.5;
    [w0, 1.0 - w0 - w2, w2]
}

// Written as the WGSL is, comparison by comparison.
#[allow(clippy::manual_range_contains)]
fn wn_basis(t: f32) -> f32 {
    if t > 0.0 && t < 1.0 {
        return t * t * 0.5;
    }
    if t >= 1.0 && t < 2.0 {
        let a = t - 1.0;
        let b = 2.0 - t;
        return 1.0 - (a * a + b * b) * 0.5;
    }
    if t >= 2.0 && t < 3.0 {
        let c = 3.0 - t;
        return c * c * 0.5;
    }
    0.0
}

fn wn_row_2d(r: Rounding, tile: Texture, x: [u32; 3], y: u32, w: [f32; 3]) -> f32 {
    r.dot3(
        w,
        tile.load(x[0], y, 0),
        tile.load(x[1], y, 0),
        tile.load(x[2], y, 0),
    )
}

fn wavelet_noise_2d(r: Rounding, tile: Texture, p: [f32; 2]) -> f32 {
    if !(wn_is_finite(p[0]) && wn_is_finite(p[1])) {
        return 0.0;
    }
    let n = tile.n;
    let ax = wn_lattice(p[0], n);
    let ay = wn_lattice(p[1], n);
    let x = wn_neighbours(ax.mid, n);
    let y = wn_neighbours(ay.mid, n);
    let wx = wn_weights(ax.t);
    let wy = wn_weights(ay.t);
    r.dot3(
        wy,
        wn_row_2d(r, tile, x, y[0], wx),
        wn_row_2d(r, tile, x, y[1], wx),
        wn_row_2d(r, tile, x, y[2], wx),
    )
}

fn wn_row_3d(r: Rounding, tile: Texture, x: [u32; 3], y: u32, z: u32, w: [f32; 3]) -> f32 {
    r.dot3(
        w,
        tile.load(x[0], y, z),
        tile.load(x[1], y, z),
        tile.load(x[2], y, z),
    )
}

fn wn_plane_3d(
    r: Rounding,
    tile: Texture,
    x: [u32; 3],
    y: [u32; 3],
    z: u32,
    wx: [f32; 3],
    wy: [f32; 3],
) -> f32 {
    r.dot3(
        wy,
        wn_row_3d(r, tile, x, y[0], z, wx),
        wn_row_3d(r, tile, x, y[1], z, wx),
        wn_row_3d(r, tile, x, y[2], z, wx),
    )
}

fn wavelet_noise_3d(r: Rounding, tile: Texture, p: [f32; 3]) -> f32 {
    if !(wn_is_finite(p[0]) && wn_is_finite(p[1]) && wn_is_finite(p[2])) {
        return 0.0;
    }
    let n = tile.n;
    let ax = wn_lattice(p[0], n);
    let ay = wn_lattice(p[1], n);
    let az = wn_lattice(p[2], n);
    let x = wn_neighbours(ax.mid, n);
    let y = wn_neighbours(ay.mid, n);
    let z = wn_neighbours(az.mid, n);
    let wx = wn_weights(ax.t);
    let wy = wn_weights(ay.t);
    let wz = wn_weights(az.t);
    r.dot3(
        wz,
        wn_plane_3d(r, tile, x, y, z[0], wx, wy),
        wn_plane_3d(r, tile, x, y, z[1], wx, wy),
        wn_plane_3d(r, tile, x, y, z[2], wx, wy),
    )
}

fn wn_unit_normal(normal: [f32; 3]) -> [f32; 3] {
    let magnitude = normal.map(|c| c.to_bits() & 0x7fff_ffff);
    if magnitude.iter().any(|&m| m > 0x7f80_0000) {
        return [0.0; 3];
    }
    let infinite = magnitude.map(|m| m == 0x7f80_0000);
    let mut v = normal;
    if infinite.iter().any(|&i| i) {
        // WGSL sign(): -1, 0 or 1.
        let sign = |c: f32| {
            if c > 0.0 {
                1.0
            } else if c < 0.0 {
                -1.0
            } else {
                0.0
            }
        };
        v = [0, 1, 2].map(|i| if infinite[i] { sign(normal[i]) } else { 0.0 });
    }
    let largest = v[0].abs().max(v[1].abs().max(v[2].abs()));
    if largest == 0.0 {
        return [0.0; 3];
    }
    let s = v.map(|c| c / largest);
    let len = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
    s.map(|c| c / len)
}

fn wavelet_noise_projected(tile: Texture, p: [f32; 3], normal: [f32; 3]) -> f32 {
    if !(wn_is_finite(p[0]) && wn_is_finite(p[1]) && wn_is_finite(p[2])) {
        return 0.0;
    }
    let nrm = wn_unit_normal(normal);
    if nrm == [0.0; 3] {
        return 0.0;
    }
    let n = tile.n;
    let c = p.map(f32::floor);
    let cell = c.map(|ci| wn_wrap(ci, n));
    let frac = [0, 1, 2].map(|i| p[i] - c[i]);
    let support = nrm.map(|ni| 3.0 * ni.abs() + 3.0 * ((1.0 - ni * ni).max(0.0) * 0.5).sqrt());
    // WGSL's f32 -> i32 conversion of these small integers is exact.
    let lo = [0, 1, 2].map(|i| (frac[i] - support[i]).ceil() as i32);
    let hi = [0, 1, 2].map(|i| (frac[i] + support[i]).floor() as i32);
    let mut sum = 0.0f32;
    for k2 in lo[2]..=hi[2] {
        let d2 = frac[2] - k2 as f32;
        let z = wn_offset(cell[2], k2, n);
        for k1 in lo[1]..=hi[1] {
            let d1 = frac[1] - k1 as f32;
            let y = wn_offset(cell[1], k1, n);
            for k0 in lo[0]..=hi[0] {
                let d0 = frac[0] - k0 as f32;
                let along = nrm[0] * d0 + nrm[1] * d1 + nrm[2] * d2;
                let half_along = along * 0.5;
                let w0 = wn_basis(1.5 - d0 + nrm[0] * half_along);
                if w0 == 0.0 {
                    continue;
                }
                let w1 = wn_basis(1.5 - d1 + nrm[1] * half_along);
                if w1 == 0.0 {
                    continue;
                }
                let w2 = wn_basis(1.5 - d2 + nrm[2] * half_along);
                if w2 == 0.0 {
                    continue;
                }
                let x = wn_offset(cell[0], k0, n);
                sum += w0 * w1 * w2 * tile.load(x, y, z);
            }
        }
    }
    sum
}

// ---------------------------------------------------------------------------------------------
// The transcription against the crate

/// Coordinates that probe every branch of the shader's lattice code: ordinary values, lattice
/// and half-lattice points and their neighbouring floats, tiny and huge magnitudes of both
/// signs, and the non-finite values.
fn probe_coordinates(rng: &mut Pcg32, count: usize, n: u32) -> Vec<f32> {
    let mut v = vec![
        0.0,
        -0.0,
        f32::MIN_POSITIVE,
        -f32::MIN_POSITIVE,
        f32::from_bits(1),
        -f32::from_bits(1),
        f32::MAX,
        f32::MIN,
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        4194304.0,
        -4194304.0,
        4194303.5,
        16777216.0,
        -16777216.0,
        16777215.0,
    ];
    let uniform = |rng: &mut Pcg32| (rng.next_u32() >> 8) as f32 / 16777216.0;
    while v.len() < count {
        let x = match rng.next_u32() % 6 {
            // Ordinary points over a few periods.
            0 | 1 => (uniform(rng) * 2.0 - 1.0) * 3.0 * n as f32,
            // Lattice and half-lattice points, and the floats next to them.
            2 => {
                let k = (rng.next_u32() % (8 * n)) as f32 * 0.5 - 2.0 * n as f32;
                let step = rng.next_u32() % 3;
                match step {
                    0 => k,
                    1 => f32::from_bits(k.to_bits() + 1),
                    _ => f32::from_bits(k.to_bits().saturating_sub(1)),
                }
            }
            // Any magnitude from 2^-40 to 2^40.
            3 | 4 => {
                let e = (rng.next_u32() % 81) as i32 - 40;
                let sign = if rng.next_u32() & 1 == 0 { 1.0 } else { -1.0 };
                sign * (1.0 + uniform(rng)) * 2f32.powi(e)
            }
            // Huge: every bit pattern of a finite float above 2^22.
            _ => {
                let bits = 0x4a80_0000 + rng.next_u32() % (0x7f80_0000 - 0x4a80_0000);
                let sign = if rng.next_u32() & 1 == 0 {
                    0
                } else {
                    0x8000_0000
                };
                f32::from_bits(bits | sign)
            }
        };
        v.push(x);
    }
    v
}

/// Whether the crate's `f64` remainder of `x` may round: `x + N` for a negative `x` in
/// `(-N * 2^-29, 0)` has bits below the `f64` grid at `N` (see docs/gpu.md). The crate's plain
/// evaluation of an `f32` point does not take that remainder (its `t` is rounded once, as the
/// shader's), but its projected evaluation does, and rounds `t` twice.
fn crate_remainder_rounds(x: f32, n: usize) -> bool {
    x < 0.0 && f64::from(x) > -(n as f64) * 2f64.powi(-29)
}

/// `Σ |W_j c_j|` over the 3^D terms of a plain evaluation, in f64: the scale of the rounding
/// error of any order of summing them.
fn absolute_terms(tile: Texture, p: &[f32]) -> f64 {
    let axes: Vec<([u32; 3], [f32; 3])> = p
        .iter()
        .map(|&x| {
            let a = wn_lattice(x, tile.n);
            (wn_neighbours(a.mid, tile.n), wn_weights(a.t))
        })
        .collect();
    let mut sum = 0.0;
    for j in 0..3usize.pow(p.len() as u32) {
        let (mut rest, mut w, mut at) = (j, 1.0f64, [0u32; 3]);
        for (axis, (idx, wt)) in axes.iter().enumerate() {
            w *= f64::from(wt[rest % 3]).abs();
            at[axis] = idx[rest % 3];
            rest /= 3;
        }
        sum += w * f64::from(tile.load(at[0], at[1], at[2])).abs();
    }
    sum
}

/// The largest difference between a fused and a separately rounded evaluation that rounding
/// analysis allows: each of the `3D` roundings on the path of a term (a product and two sums
/// per level) changes it by at most a factor `1 ± 2^-24`, in both evaluations.
fn fused_bound(dims: usize, terms: f64) -> f64 {
    let gamma = |k: f64| k * 2f64.powi(-24) / (1.0 - k * 2f64.powi(-24));
    2.0 * gamma(3.0 * dims as f64) * terms
}

struct Agreement {
    points: usize,
    equal_bits: usize,
    max_diff: f32,
    max_fused_diff: f32,
}

fn compare_plain<const N: usize, const D: usize>(seed: u64, count: usize) -> Agreement {
    let tile = Tile::<_, N, D>::generate(vec![0.0f32; N.pow(D as u32)], seed).unwrap();
    let tex = Texture {
        c: tile.coefficients(),
        n: N as u32,
    };
    let mut rng = Pcg32::new(seed, 7);
    let xs = probe_coordinates(&mut rng, count * D, N as u32);
    let mut a = Agreement {
        points: 0,
        equal_bits: 0,
        max_diff: 0.0,
        max_fused_diff: 0.0,
    };
    for p in xs.chunks_exact(D) {
        let p: [f32; D] = p.try_into().unwrap();
        let want = tile.sample(p);
        let eval = |r: Rounding| match D {
            2 => wavelet_noise_2d(r, tex, [p[0], p[1]]),
            3 => wavelet_noise_3d(r, tex, [p[0], p[1], p[2]]),
            _ => unreachable!(),
        };
        let got = eval(Rounding::Separate);
        let fused = eval(Rounding::Fused);
        let diff = (got - want).abs();
        a.points += 1;
        a.max_diff = a.max_diff.max(diff);
        if got.to_bits() == want.to_bits() {
            a.equal_bits += 1;
        } else {
            assert!(
                p.iter().any(|&x| crate_remainder_rounds(x, N)),
                "N = {N}, D = {D}, p = {p:?}: shader {got} != crate {want}"
            );
            assert!(diff <= 1e-6, "N = {N}, D = {D}, p = {p:?}: {got} vs {want}");
        }
        if p.iter().all(|x| x.is_finite()) {
            let bound = fused_bound(D, absolute_terms(tex, &p));
            assert!(
                f64::from((fused - got).abs()) <= bound,
                "N = {N}, D = {D}, p = {p:?}: fused {fused} vs {got}, bound {bound:e}"
            );
            a.max_fused_diff = a.max_fused_diff.max((fused - want).abs());
        } else {
            assert_eq!((want, got, fused), (0.0, 0.0, 0.0));
        }
    }
    a
}

#[test]
fn plain_transcription_gives_the_crates_bits() {
    let results = [
        ("2D N=8", compare_plain::<8, 2>(1, 40_000)),
        ("2D N=30", compare_plain::<30, 2>(2, 40_000)),
        ("2D N=256", compare_plain::<256, 2>(3, 40_000)),
        ("3D N=6", compare_plain::<6, 3>(4, 40_000)),
        ("3D N=16", compare_plain::<16, 3>(5, 40_000)),
        ("3D N=64", compare_plain::<64, 3>(6, 40_000)),
    ];
    for (name, a) in &results {
        println!(
            "{name}: {} of {} points bit-equal, max |shader - crate| = {:e}, \
             max |fused shader - crate| = {:e}",
            a.equal_bits, a.points, a.max_diff, a.max_fused_diff
        );
        assert!(a.max_diff <= 1e-6);
    }
}

#[test]
fn tiny_negative_f32_points_round_t_once_in_the_crate_and_the_shader() {
    // p = -(2^-25 + 2^-48) on a 64-wide tile: t = 0.5 + 2^-25 + 2^-48 exactly, rounded once to
    // 0.5 + 2^-24 by the shader and by the crate's f32 path. Carried by an f64 the point goes
    // through the crate's f64 remainder 64 + p, which rounds to the f64 grid (2^-47), and t is
    // then rounded a second time, to 0.5.
    let p = -f32::from_bits(2f32.powi(-25).to_bits() + 1);
    assert_eq!(f64::from(p), -(2f64.powi(-25) + 2f64.powi(-48)));
    assert!(crate_remainder_rounds(p, 64));
    let exact_t = 0.5 - f64::from(p); // exact in f64
    assert_eq!(wn_lattice(p, 64).t, exact_t as f32);
    assert_eq!(exact_t as f32, 0.5 + 2f32.powi(-24));
    let tile = Tile::<_, 64, 1>::generate(vec![0.0f32; 64], 1).unwrap();
    let c = tile.coefficients();
    let row = |t: f32| {
        let w = wn_weights(t);
        w[0] * c[63] + w[1] * c[0] + w[2] * c[1]
    };
    assert_eq!(tile.sample([p]), row(exact_t as f32));
    assert_eq!(tile.sample([f64::from(p)]), row(0.5));
    assert_ne!(row(0.5), row(exact_t as f32));
    assert!((row(0.5) - row(exact_t as f32)).abs() <= 1e-6);
}

/// The crate's normalisation of a normal for `f64` points (src/projected.rs `unit_normal`, in
/// f64), to tell which differences come from the shader normalising in f32. `f32` points
/// normalise in f32, as the shader does.
fn crate_unit_normal_f64(n: [f32; 3]) -> [f32; 3] {
    let largest = n.iter().fold(0.0f32, |m, c| m.max(c.abs()));
    let s = n.map(|c| f64::from(c) / f64::from(largest));
    let len = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
    s.map(|c| (c / len) as f32)
}

/// The crate's normalisation of a normal for `f32` points, in f32.
fn tile_unit_normal_f32(n: [f32; 3]) -> [f32; 3] {
    let largest = n.iter().fold(0.0f32, |m, c| m.max(c.abs()));
    let s = n.map(|c| c / largest);
    let len = libm::sqrtf(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    s.map(|c| c / len)
}

#[test]
fn projected_transcription_matches_the_crate() {
    let tile = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 9).unwrap();
    let tex = Texture {
        c: tile.coefficients(),
        n: 16,
    };
    let mut rng = Pcg32::new(9, 11);
    let xs = probe_coordinates(&mut rng, 3 * 20_000, 16);
    let uniform = |rng: &mut Pcg32| (rng.next_u32() >> 8) as f32 / 16777216.0 * 2.0 - 1.0;
    let (mut same_normal, mut equal_bits, mut max_diff) = (0usize, 0usize, 0.0f32);
    // The same points evaluated as f64 points (the f32 points widened): how much closer the
    // f32 path brings the crate to the shader.
    let (mut equal_bits_f64, mut max_diff_f64, mut same_normal_f64) = (0usize, 0.0f32, 0usize);
    for (i, p) in xs.chunks_exact(3).enumerate() {
        let p = [p[0], p[1], p[2]];
        let normal = match i % 4 {
            0 => [[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]][i / 4 % 3],
            _ => [uniform(&mut rng), uniform(&mut rng), uniform(&mut rng)],
        };
        if normal == [0.0; 3] {
            continue;
        }
        let want = tile.sample_projected(p, normal);
        let got = wavelet_noise_projected(tex, p, normal);
        let diff = (got - want).abs();
        max_diff = max_diff.max(diff);
        assert!(diff <= 1e-6, "p = {p:?}, n = {normal:?}: {got} vs {want}");
        // The crate's f32 unit normal is the shader's, and so are its cell and offset (the
        // floor of the point and `x - floor(x)`, not a remainder `x + N` that rounds): the same
        // terms in the same order, the same bits.
        assert_eq!(wn_unit_normal(normal), tile_unit_normal_f32(normal));
        same_normal += 1;
        assert_eq!(got.to_bits(), want.to_bits(), "p = {p:?}, n = {normal:?}");
        if got.to_bits() == want.to_bits() {
            equal_bits += 1;
        }
        let wide = tile.sample_projected(p.map(f64::from), normal);
        max_diff_f64 = max_diff_f64.max((got - wide).abs());
        if got.to_bits() == wide.to_bits() {
            equal_bits_f64 += 1;
        }
        if wn_unit_normal(normal) == crate_unit_normal_f64(normal) {
            same_normal_f64 += 1;
        }
    }
    println!(
        "projected: {equal_bits} of {} bit-equal ({same_normal} with the crate's unit normal), \
         max |shader - crate| = {max_diff:e}; the same points as f64 points: {equal_bits_f64} \
         bit-equal ({same_normal_f64} with the crate's unit normal), max |shader - crate| = \
         {max_diff_f64:e}",
        xs.len() / 3
    );
    assert!(
        equal_bits >= equal_bits_f64,
        "{equal_bits} < {equal_bits_f64}"
    );
    // At least the axis-aligned normals (every fourth point) are unit vectors either way.
    assert!(same_normal >= xs.len() / 3 / 4);
    // Special normals: no direction, and infinite components, as the crate treats them.
    let p = [1.25f32, 2.5, 3.75];
    for normal in [
        [0.0; 3],
        [f32::NAN, 0.0, 1.0],
        [f32::INFINITY, 1.0, 0.0],
        [0.0, f32::NEG_INFINITY, 5.0],
    ] {
        assert_eq!(
            wavelet_noise_projected(tex, p, normal).to_bits(),
            tile.sample_projected(p, normal).to_bits(),
            "{normal:?}"
        );
    }
}
