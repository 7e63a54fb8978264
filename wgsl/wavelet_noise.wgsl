// Wavelet noise (Cook & DeRose 2005, appendix 1: WNoise, WProjectedNoise, WMultibandNoise)
// evaluated from a tile texture: the same quadratic B-spline, periodic wrap and coefficient
// layout as the `wavelet-noise` crate (`Tile::sample`, `Tile::sample_with_gradient`,
// `Tile::sample_projected`, `Tile::multiband`, `Tile::multiband_projected`,
// `Tile::multiband_with_gradient` and `Tile::multiband_projected_with_gradient` for 2D and 3D
// tiles, `Tile::multiband` of aperiodic bands, and
// `Footprint::Differentials { dx, dy }.log2_width()` for the footprint).
//
// Upload the tile's N^D coefficients (the body of the crate's raw export, little-endian f32) as
// an `r32float` texture of N x N texels (2D tiles) or N x N x N texels (3D tiles): the
// coefficient at index x0 + N*(x1 + N*x2) is the texel (x0, x1, x2). Texels are read with
// `textureLoad` only (no sampler, no filtering), so bind the texture with sample type
// "unfilterable-float". N is read from `textureDimensions`.
//
// The arithmetic follows the crate step by step (src/coord.rs `reduce` and `lattice`,
// src/bspline.rs `weights` and `basis`, src/sample.rs, src/projected.rs, src/bands.rs), in f32:
// - The crate reduces a point modulo N exactly and splits the remainder into a cell and a
//   fraction. WGSL has no f64, and `p - floor(p / N) * N` rounds in f32, so this file splits
//   the point itself into `floor(p)` and the fraction (both exact in f32) and reduces the
//   integer cell modulo N in integer arithmetic (`wn_wrap`): the same cell and fraction as the
//   crate for every finite f32 coordinate, and `t = mid - (p - 0.5)` exact and rounded once.
//   (The crate's plain evaluation of f32 points splits them the same way. Its projected
//   evaluation, and f64 points, take the f64 remainder, which rounds first for negative
//   coordinates within N * 2^-29 of zero: one f32 ulp of t at most.)
// - The 3^D plain sum is nested with axis 0 innermost, `(w0*a + w1*b) + w2*c` at every level;
//   the gradient replaces one axis's weights by their derivatives in the same sum; the
//   projected sum runs over the same box in the same order and skips the same zero terms.
// - Multiband noise scales each band's point by 2^exponent exactly (`wn_scaled_split` works on
//   the bits), adds the crate's per-band offset (splitmix64 of the exponent, in 32-bit halves:
//   `wn_band_offset`) and fades the band with the crate's window; the bands are summed in f32
//   where the crate sums in f64, and the fraction plus the offset rounds once in f32 (in f64 in
//   the crate). `Decorrelation::Rotations` is not mirrored: these functions are the default
//   `Decorrelation::Offsets`; `Decorrelation::Aperiodic` bands have their own functions (the
//   last section), which round as the crate does for an f32 point.
// - A NaN or infinite coordinate gives 0.0, like the crate (tested through the bit pattern,
//   since shader compilers may assume that NaN and infinity never occur).
// What a GPU may still do differently: WGSL allows either neighbouring f32 for a rounded
// result, flushing of subnormals, and backends may fuse a*b + c; `sqrt` and `log2` are not
// correctly rounded. See docs/gpu.md for the bounds the GPU test asserts and the measured
// differences.

// One axis of a plain evaluation: the index of the middle coefficient in 0..N and
// t = mid - (p - 0.5) in [0, 1].
struct WnAxis {
    mid: u32,
    t: f32,
}

// Whether `x` is neither NaN nor infinite, from its bits.
fn wn_is_finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

// `m mod n` in 0..n for an integer-valued finite `m`, exact at every magnitude.
fn wn_wrap(m: f32, n: u32) -> u32 {
    let a = abs(m);
    var r: u32;
    if (a < 16777216.0) {
        // Below 2^24 the integer converts exactly.
        r = u32(a) % n;
    } else {
        // a = s * 2^e with a 24-bit integer significand s and 1 <= e <= 104.
        let bits = bitcast<u32>(a);
        let e = (bits >> 23u) - 150u;
        r = ((bits & 0x7fffffu) | 0x800000u) % n;
        for (var i = 0u; i < e; i = i + 1u) {
            r = (r * 2u) % n;
        }
    }
    if (m < 0.0 && r != 0u) {
        r = n - r;
    }
    return r;
}

// (cell + k) mod n for a cell in 0..n and a small offset k (|k| < 16).
fn wn_offset(cell: u32, k: i32, n: u32) -> u32 {
    let ni = i32(n);
    return u32(((i32(cell) + k) % ni + ni) % ni);
}

// The crate's `lattice`: mid = ceil(p - 0.5) and t = mid - (p - 0.5), from the cell floor(p)
// and its fraction. Below 2^22, c + 0.5 and c + 1.5 are exact, so t is the exact value rounded
// once; from 2^22 on p is a multiple of 0.5 and its fraction (0 or 0.5) is exact.
fn wn_lattice(p: f32, n: u32) -> WnAxis {
    let c = floor(p);
    var mid = c;
    var t: f32;
    if (abs(p) < 4194304.0) {
        let h = c + 0.5;
        if (p > h) {
            mid = c + 1.0;
            t = (c + 1.5) - p;
        } else {
            t = h - p;
        }
    } else {
        t = 0.5 - (p - c);
    }
    return WnAxis(wn_wrap(mid, n), t);
}

// mid - 1, mid, mid + 1 modulo n.
fn wn_neighbours(mid: u32, n: u32) -> vec3<u32> {
    return vec3<u32>((mid + n - 1u) % n, mid, (mid + 1u) % n);
}

// The weights of mid - 1, mid, mid + 1: t^2/2, 1 - t^2/2 - (1-t)^2/2, (1-t)^2/2.
fn wn_weights(t: f32) -> vec3<f32> {
    let w0 = t * t * 0.5;
    let u = 1.0 - t;
    let w2 = u * u * 0.5;
    return vec3<f32>(w0, 1.0 - w0 - w2, w2);
}

// The derivatives of the weights with respect to the point (dt/dp = -1): -t, 2t - 1, 1 - t.
fn wn_derivative_weights(t: f32) -> vec3<f32> {
    return vec3<f32>(-t, 2.0 * t - 1.0, 1.0 - t);
}

// The quadratic B-spline B(t), support (0, 3).
fn wn_basis(t: f32) -> f32 {
    if (t > 0.0 && t < 1.0) {
        return t * t * 0.5;
    }
    if (t >= 1.0 && t < 2.0) {
        let a = t - 1.0;
        let b = 2.0 - t;
        return 1.0 - (a * a + b * b) * 0.5;
    }
    if (t >= 2.0 && t < 3.0) {
        let c = 3.0 - t;
        return c * c * 0.5;
    }
    return 0.0;
}

fn wn_row_2d(tile: texture_2d<f32>, x: vec3<u32>, y: u32, w: vec3<f32>) -> f32 {
    return w.x * textureLoad(tile, vec2<u32>(x.x, y), 0).r
        + w.y * textureLoad(tile, vec2<u32>(x.y, y), 0).r
        + w.z * textureLoad(tile, vec2<u32>(x.z, y), 0).r;
}

// The nested 3 x 3 sum of a 2D tile with weights `wx` along axis 0 and `wy` along axis 1.
fn wn_sum_2d(
    tile: texture_2d<f32>,
    x: vec3<u32>,
    y: vec3<u32>,
    wx: vec3<f32>,
    wy: vec3<f32>,
) -> f32 {
    return wy.x * wn_row_2d(tile, x, y.x, wx)
        + wy.y * wn_row_2d(tile, x, y.y, wx)
        + wy.z * wn_row_2d(tile, x, y.z, wx);
}

// Plain wavelet noise of a 2D tile (N x N r32float texture) at `p`: `Tile::<_, N, 2>::sample`.
fn wavelet_noise_2d(tile: texture_2d<f32>, p: vec2<f32>) -> f32 {
    if (!(wn_is_finite(p.x) && wn_is_finite(p.y))) {
        return 0.0;
    }
    let n = textureDimensions(tile).x;
    let ax = wn_lattice(p.x, n);
    let ay = wn_lattice(p.y, n);
    let x = wn_neighbours(ax.mid, n);
    let y = wn_neighbours(ay.mid, n);
    return wn_sum_2d(tile, x, y, wn_weights(ax.t), wn_weights(ay.t));
}

// Plain noise of a 2D tile and its analytic gradient (per unit of `p`) as
// (value, d/dx, d/dy): `Tile::<_, N, 2>::sample_with_gradient`. A NaN or infinite coordinate
// gives zero.
fn wavelet_noise_gradient_2d(tile: texture_2d<f32>, p: vec2<f32>) -> vec3<f32> {
    if (!(wn_is_finite(p.x) && wn_is_finite(p.y))) {
        return vec3<f32>(0.0);
    }
    let n = textureDimensions(tile).x;
    let ax = wn_lattice(p.x, n);
    let ay = wn_lattice(p.y, n);
    let x = wn_neighbours(ax.mid, n);
    let y = wn_neighbours(ay.mid, n);
    let wx = wn_weights(ax.t);
    let wy = wn_weights(ay.t);
    return vec3<f32>(
        wn_sum_2d(tile, x, y, wx, wy),
        wn_sum_2d(tile, x, y, wn_derivative_weights(ax.t), wy),
        wn_sum_2d(tile, x, y, wx, wn_derivative_weights(ay.t)),
    );
}

fn wn_row_3d(tile: texture_3d<f32>, x: vec3<u32>, y: u32, z: u32, w: vec3<f32>) -> f32 {
    return w.x * textureLoad(tile, vec3<u32>(x.x, y, z), 0).r
        + w.y * textureLoad(tile, vec3<u32>(x.y, y, z), 0).r
        + w.z * textureLoad(tile, vec3<u32>(x.z, y, z), 0).r;
}

fn wn_plane_3d(
    tile: texture_3d<f32>,
    x: vec3<u32>,
    y: vec3<u32>,
    z: u32,
    wx: vec3<f32>,
    wy: vec3<f32>,
) -> f32 {
    return wy.x * wn_row_3d(tile, x, y.x, z, wx)
        + wy.y * wn_row_3d(tile, x, y.y, z, wx)
        + wy.z * wn_row_3d(tile, x, y.z, z, wx);
}

// The nested 3 x 3 x 3 sum of a 3D tile with weights `wx`, `wy`, `wz` along axes 0, 1, 2.
fn wn_sum_3d(
    tile: texture_3d<f32>,
    x: vec3<u32>,
    y: vec3<u32>,
    z: vec3<u32>,
    wx: vec3<f32>,
    wy: vec3<f32>,
    wz: vec3<f32>,
) -> f32 {
    return wz.x * wn_plane_3d(tile, x, y, z.x, wx, wy)
        + wz.y * wn_plane_3d(tile, x, y, z.y, wx, wy)
        + wz.z * wn_plane_3d(tile, x, y, z.z, wx, wy);
}

// Plain wavelet noise of a 3D tile (N x N x N r32float texture) at `p`:
// `Tile::<_, N, 3>::sample`.
fn wavelet_noise_3d(tile: texture_3d<f32>, p: vec3<f32>) -> f32 {
    if (!(wn_is_finite(p.x) && wn_is_finite(p.y) && wn_is_finite(p.z))) {
        return 0.0;
    }
    let n = textureDimensions(tile).x;
    let ax = wn_lattice(p.x, n);
    let ay = wn_lattice(p.y, n);
    let az = wn_lattice(p.z, n);
    let x = wn_neighbours(ax.mid, n);
    let y = wn_neighbours(ay.mid, n);
    let z = wn_neighbours(az.mid, n);
    return wn_sum_3d(tile, x, y, z, wn_weights(ax.t), wn_weights(ay.t), wn_weights(az.t));
}

// Plain noise of a 3D tile and its analytic gradient (per unit of `p`) as
// (value, d/dx, d/dy, d/dz): `Tile::<_, N, 3>::sample_with_gradient`. A NaN or infinite
// coordinate gives zero.
fn wavelet_noise_gradient_3d(tile: texture_3d<f32>, p: vec3<f32>) -> vec4<f32> {
    if (!(wn_is_finite(p.x) && wn_is_finite(p.y) && wn_is_finite(p.z))) {
        return vec4<f32>(0.0);
    }
    let n = textureDimensions(tile).x;
    let ax = wn_lattice(p.x, n);
    let ay = wn_lattice(p.y, n);
    let az = wn_lattice(p.z, n);
    let x = wn_neighbours(ax.mid, n);
    let y = wn_neighbours(ay.mid, n);
    let z = wn_neighbours(az.mid, n);
    let wx = wn_weights(ax.t);
    let wy = wn_weights(ay.t);
    let wz = wn_weights(az.t);
    return vec4<f32>(
        wn_sum_3d(tile, x, y, z, wx, wy, wz),
        wn_sum_3d(tile, x, y, z, wn_derivative_weights(ax.t), wy, wz),
        wn_sum_3d(tile, x, y, z, wx, wn_derivative_weights(ay.t), wz),
        wn_sum_3d(tile, x, y, z, wx, wy, wn_derivative_weights(az.t)),
    );
}

// `normal` scaled to unit length after dividing by its largest component (so tiny and huge
// normals give the same direction); infinite components dominate; the zero vector when there
// is no direction (all zero, or a NaN component).
fn wn_unit_normal(normal: vec3<f32>) -> vec3<f32> {
    let magnitude = bitcast<vec3<u32>>(normal) & vec3<u32>(0x7fffffffu);
    if (any(magnitude > vec3<u32>(0x7f800000u))) {
        return vec3<f32>(0.0);
    }
    let infinite = magnitude == vec3<u32>(0x7f800000u);
    var v = normal;
    if (any(infinite)) {
        v = select(vec3<f32>(0.0), sign(normal), infinite);
    }
    let largest = max(abs(v.x), max(abs(v.y), abs(v.z)));
    if (largest == 0.0) {
        return vec3<f32>(0.0);
    }
    let s = v / largest;
    return s / sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
}

// Projected noise at the point whose cell modulo n is `cell` and whose offset in the cell is
// `frac` (in [0, 1]), for a unit normal `nrm`.
fn wn_projected_at(
    tile: texture_3d<f32>,
    cell: vec3<u32>,
    frac: vec3<f32>,
    nrm: vec3<f32>,
    n: u32,
) -> f32 {
    // The support of the weight along each axis: 3|n_i| + 3 sqrt((1 - n_i^2) / 2).
    let support = 3.0 * abs(nrm) + 3.0 * sqrt(max(1.0 - nrm * nrm, vec3<f32>(0.0)) * 0.5);
    let lo = vec3<i32>(ceil(frac - support));
    let hi = vec3<i32>(floor(frac + support));
    var sum = 0.0;
    for (var k2 = lo.z; k2 <= hi.z; k2 = k2 + 1) {
        let d2 = frac.z - f32(k2);
        let z = wn_offset(cell.z, k2, n);
        for (var k1 = lo.y; k1 <= hi.y; k1 = k1 + 1) {
            let d1 = frac.y - f32(k1);
            let y = wn_offset(cell.y, k1, n);
            for (var k0 = lo.x; k0 <= hi.x; k0 = k0 + 1) {
                let d0 = frac.x - f32(k0);
                let along = nrm.x * d0 + nrm.y * d1 + nrm.z * d2;
                let half_along = along * 0.5;
                let w0 = wn_basis(1.5 - d0 + nrm.x * half_along);
                if (w0 == 0.0) {
                    continue;
                }
                let w1 = wn_basis(1.5 - d1 + nrm.y * half_along);
                if (w1 == 0.0) {
                    continue;
                }
                let w2 = wn_basis(1.5 - d2 + nrm.z * half_along);
                if (w2 == 0.0) {
                    continue;
                }
                let x = wn_offset(cell.x, k0, n);
                sum = sum + w0 * w1 * w2 * textureLoad(tile, vec3<u32>(x, y, z), 0).r;
            }
        }
    }
    return sum;
}

// Projected wavelet noise of a 3D tile at `p` on a surface with normal `normal` (any length):
// `Tile::<_, N, 3>::sample_projected`. A zero or NaN normal gives 0.0.
fn wavelet_noise_projected(tile: texture_3d<f32>, p: vec3<f32>, normal: vec3<f32>) -> f32 {
    if (!(wn_is_finite(p.x) && wn_is_finite(p.y) && wn_is_finite(p.z))) {
        return 0.0;
    }
    let nrm = wn_unit_normal(normal);
    if (all(nrm == vec3<f32>(0.0))) {
        return 0.0;
    }
    let n = textureDimensions(tile).x;
    let c = floor(p);
    let cell = vec3<u32>(wn_wrap(c.x, n), wn_wrap(c.y, n), wn_wrap(c.z, n));
    return wn_projected_at(tile, cell, p - c, nrm, n);
}

// ---------------------------------------------------------------------------------------------
// Multiband noise

// The bands of a multiband evaluation, laid out for a uniform buffer (96 bytes). Fill it from
// the crate: `weights` are `Bands::unit_weights()` (four per vec4, zero past `count`),
// `first_band` is `Bands::first_band()`, `fade_start` and `fade_end` are the window's
// `FadeWindow::start()` and `end()` (`FadeWindow::PAPER`, -1 and 0, for a plain `Bands`), and
// `scale` is `1 / sqrt(Tile::variance())` (`Tile::projected_variance()` for projected noise).
struct WnBands {
    weights: array<vec4<f32>, 4>,
    first_band: i32,
    count: u32,
    fade_start: f32,
    fade_end: f32,
    scale: f32,
}

// A coordinate on the lattice: its cell modulo N and its offset in the cell, in [0, 1].
struct WnSplit {
    cell: u32,
    frac: f32,
}

// Whether `x` is a NaN, from its bits.
fn wn_is_nan(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7fffffffu) > 0x7f800000u;
}

// `x * 2^e` split into its cell modulo n and its fraction, exactly, for every finite `x` and
// every band exponent (the crate's `reduce_scaled`): |x| = m * 2^k with an integer m below
// 2^24, so the integer part is m shifted and the fraction is the bits shifted out.
fn wn_scaled_split(x: f32, e: i32, n: u32) -> WnSplit {
    let bits = bitcast<u32>(x);
    let biased = i32((bits >> 23u) & 0xffu);
    var m = bits & 0x7fffffu;
    var k = -149;
    if (biased != 0) {
        m = m | 0x800000u;
        k = biased - 150;
    }
    let shift = k + e;
    var whole = 0u;
    var part = 0.0;
    if (shift >= 0) {
        // An integer: (m mod n) doubled `shift` times modulo n (zero soon for a power of two).
        whole = m % n;
        for (var i = 0; i < shift && whole != 0u; i = i + 1) {
            whole = (whole * 2u) % n;
        }
    } else if (shift > -24) {
        let s = u32(-shift);
        whole = (m >> s) % n;
        part = ldexp(f32(m & ((1u << s) - 1u)), shift);
    } else {
        part = ldexp(f32(m), shift);
    }
    if ((bits >> 31u) == 0u) {
        return WnSplit(whole, part);
    }
    // -(whole + part): floor is -whole - 1 and the fraction 1 - part (rounded) when part > 0.
    if (part > 0.0) {
        return WnSplit(n - 1u - whole, 1.0 - part);
    }
    return WnSplit((n - whole) % n, 0.0);
}

// 64-bit integers as (low, high) 32-bit halves, for the band offsets' splitmix64.
fn wn_add64(a: vec2<u32>, b: vec2<u32>) -> vec2<u32> {
    let lo = a.x + b.x;
    return vec2<u32>(lo, a.y + b.y + select(0u, 1u, lo < a.x));
}

// `a >> s` for 0 < s < 32.
fn wn_shr64(a: vec2<u32>, s: u32) -> vec2<u32> {
    return vec2<u32>((a.x >> s) | (a.y << (32u - s)), a.y >> s);
}

// The full 64-bit product of two 32-bit integers, from 16-bit halves.
fn wn_mul32(a: u32, b: u32) -> vec2<u32> {
    let a0 = a & 0xffffu;
    let a1 = a >> 16u;
    let b0 = b & 0xffffu;
    let b1 = b >> 16u;
    let p00 = a0 * b0;
    let p01 = a0 * b1;
    let p10 = a1 * b0;
    let mid = (p00 >> 16u) + (p01 & 0xffffu) + (p10 & 0xffffu);
    let hi = a1 * b1 + (p01 >> 16u) + (p10 >> 16u) + (mid >> 16u);
    return vec2<u32>((p00 & 0xffffu) | (mid << 16u), hi);
}

// The low 64 bits of a 64-bit product.
fn wn_mul64(a: vec2<u32>, b: vec2<u32>) -> vec2<u32> {
    let p = wn_mul32(a.x, b.x);
    return vec2<u32>(p.x, p.y + a.x * b.y + a.y * b.x);
}

// `a mod m` for m below 2^24, a byte at a time from the top.
fn wn_mod64(a: vec2<u32>, m: u32) -> u32 {
    var r = 0u;
    for (var i = 0u; i < 8u; i = i + 1u) {
        let word = select(a.x, a.y, i < 4u);
        r = ((r << 8u) | ((word >> (24u - 8u * (i % 4u))) & 0xffu)) % m;
    }
    return r;
}

// The crate's `band_offset` in units of 1/256: splitmix64 of (exponent << 8 | axis), modulo
// 256 n. It depends only on the exponent, so a band is the same in every set of bands.
fn wn_band_offset(exponent: i32, axis: u32, n: u32) -> u32 {
    let e = bitcast<u32>(exponent);
    var z = vec2<u32>((e << 8u) | axis, e >> 24u);
    z = wn_add64(z, vec2<u32>(0x7f4a7c15u, 0x9e3779b9u));
    z = wn_mul64(z ^ wn_shr64(z, 30u), vec2<u32>(0x1ce4e5b9u, 0xbf58476du));
    z = wn_mul64(z ^ wn_shr64(z, 27u), vec2<u32>(0x133111ebu, 0x94d049bbu));
    z = z ^ wn_shr64(z, 31u);
    return wn_mod64(z, n * 256u);
}

// One coordinate of band `exponent`'s point: `x * 2^exponent` plus the band's offset along
// `axis`, modulo n (the crate's `band_coordinate`; here the fraction plus the offset's
// fraction rounds once in f32).
fn wn_band_split(x: f32, exponent: i32, axis: u32, n: u32) -> WnSplit {
    let s = wn_scaled_split(x, exponent, n);
    let o = wn_band_offset(exponent, axis, n);
    var frac = s.frac + f32(o & 255u) * (1.0 / 256.0);
    var cell = s.cell + (o >> 8u);
    if (frac >= 1.0) {
        frac = frac - 1.0;
        cell = cell + 1u;
    }
    return WnSplit(cell % n, frac);
}

// The crate's `lattice` for a split coordinate.
fn wn_lattice_split(a: WnSplit, n: u32) -> WnAxis {
    if (a.frac > 0.5) {
        return WnAxis((a.cell + 1u) % n, 1.5 - a.frac);
    }
    return WnAxis(a.cell, 0.5 - a.frac);
}

// How much of band `b` a footprint 2^s keeps (`FootprintBands::fade`): the window's fade at
// j = s + first_band + b; a NaN s keeps every band.
fn wn_band_fade(bands: WnBands, b: u32, s: f32) -> f32 {
    if (wn_is_nan(s)) {
        return 1.0;
    }
    let j = s + f32(bands.first_band + i32(b));
    if (j >= bands.fade_end) {
        return 0.0;
    }
    if (j <= bands.fade_start) {
        return 1.0;
    }
    return (bands.fade_end - j) / (bands.fade_end - bands.fade_start);
}

// Multiband noise of a 2D tile at `p` with the footprint 2^s (s from
// `wavelet_noise_footprint_2d`, or -inf for every band): `Tile::<_, N, 2>::multiband` with
// `FootprintBands` (or `Bands`, with the paper's window). Bands that the footprint culls are not
// evaluated.
fn wavelet_noise_multiband_2d(
    tile: texture_2d<f32>,
    p: vec2<f32>,
    bands: WnBands,
    s: f32,
) -> f32 {
    if (!(wn_is_finite(p.x) && wn_is_finite(p.y))) {
        return 0.0;
    }
    let n = textureDimensions(tile).x;
    var sum = 0.0;
    for (var b = 0u; b < min(bands.count, 16u); b = b + 1u) {
        let fade = wn_band_fade(bands, b, s);
        if (fade == 0.0) {
            break;
        }
        let weight = bands.weights[b >> 2u][b & 3u] * fade;
        if (weight == 0.0) {
            continue;
        }
        let e = bands.first_band + i32(b) + 1;
        let ax = wn_lattice_split(wn_band_split(p.x, e, 0u, n), n);
        let ay = wn_lattice_split(wn_band_split(p.y, e, 1u, n), n);
        let x = wn_neighbours(ax.mid, n);
        let y = wn_neighbours(ay.mid, n);
        sum = sum + weight * wn_sum_2d(tile, x, y, wn_weights(ax.t), wn_weights(ay.t));
    }
    return sum * bands.scale;
}

// Multiband noise of a 3D tile: `Tile::<_, N, 3>::multiband`, as `wavelet_noise_multiband_2d`.
fn wavelet_noise_multiband_3d(
    tile: texture_3d<f32>,
    p: vec3<f32>,
    bands: WnBands,
    s: f32,
) -> f32 {
    if (!(wn_is_finite(p.x) && wn_is_finite(p.y) && wn_is_finite(p.z))) {
        return 0.0;
    }
    let n = textureDimensions(tile).x;
    var sum = 0.0;
    for (var b = 0u; b < min(bands.count, 16u); b = b + 1u) {
        let fade = wn_band_fade(bands, b, s);
        if (fade == 0.0) {
            break;
        }
        let weight = bands.weights[b >> 2u][b & 3u] * fade;
        if (weight == 0.0) {
            continue;
        }
        let e = bands.first_band + i32(b) + 1;
        let ax = wn_lattice_split(wn_band_split(p.x, e, 0u, n), n);
        let ay = wn_lattice_split(wn_band_split(p.y, e, 1u, n), n);
        let az = wn_lattice_split(wn_band_split(p.z, e, 2u, n), n);
        let x = wn_neighbours(ax.mid, n);
        let y = wn_neighbours(ay.mid, n);
        let z = wn_neighbours(az.mid, n);
        let wx = wn_weights(ax.t);
        let wy = wn_weights(ay.t);
        let wz = wn_weights(az.t);
        sum = sum + weight * wn_sum_3d(tile, x, y, z, wx, wy, wz);
    }
    return sum * bands.scale;
}

// Multiband projected noise of a 3D tile on a surface with normal `normal` (any length):
// `Tile::<_, N, 3>::multiband_projected`, each band evaluated as `wavelet_noise_projected`;
// `bands.scale` is `1 / sqrt(Tile::projected_variance())`. For a pixel, take s from the
// footprint in the surface's plane (`wavelet_noise_footprint_3d` of a point on the surface).
fn wavelet_noise_multiband_projected(
    tile: texture_3d<f32>,
    p: vec3<f32>,
    normal: vec3<f32>,
    bands: WnBands,
    s: f32,
) -> f32 {
    if (!(wn_is_finite(p.x) && wn_is_finite(p.y) && wn_is_finite(p.z))) {
        return 0.0;
    }
    let nrm = wn_unit_normal(normal);
    if (all(nrm == vec3<f32>(0.0))) {
        return 0.0;
    }
    let n = textureDimensions(tile).x;
    var sum = 0.0;
    for (var b = 0u; b < min(bands.count, 16u); b = b + 1u) {
        let fade = wn_band_fade(bands, b, s);
        if (fade == 0.0) {
            break;
        }
        let weight = bands.weights[b >> 2u][b & 3u] * fade;
        if (weight == 0.0) {
            continue;
        }
        let e = bands.first_band + i32(b) + 1;
        let ax = wn_band_split(p.x, e, 0u, n);
        let ay = wn_band_split(p.y, e, 1u, n);
        let az = wn_band_split(p.z, e, 2u, n);
        let cell = vec3<u32>(ax.cell, ay.cell, az.cell);
        let frac = vec3<f32>(ax.frac, ay.frac, az.frac);
        sum = sum + weight * wn_projected_at(tile, cell, frac, nrm, n);
    }
    return sum * bands.scale;
}

// ---------------------------------------------------------------------------------------------
// Multiband gradients
//
// The gradients of the multiband functions above, per unit of `p`, as the crate's
// src/gradient.rs computes them: a band's fade depends on the footprint and not on the point,
// so the gradient of `scale * Σ_b weight_b * fade_b * band_b(p * 2^e_b)` is
// `scale * Σ_b weight_b * fade_b * 2^e_b * ∇band_b`, each band's analytic gradient in band
// coordinates times the chain-rule factor of its scaling (`ldexp`, exact). The culling, the
// fade and the value are the value function's, operation by operation.

// A gradient component as the crate returns it: a NaN (a band sum that overflowed both ways) is
// 0.0, and beyond the f32 range it saturates to ±f32::MAX (band exponents above about 120).
// WGSL leaves overflow indeterminate, and `ldexp` beyond the exponent 128, so this holds where
// the GPU's overflow gives an infinity, for band exponents up to 128.
fn wn_saturate(x: f32) -> f32 {
    if (wn_is_nan(x)) {
        return 0.0;
    }
    let largest = bitcast<f32>(0x7f7fffffu);
    return clamp(x, -largest, largest);
}

// Multiband noise of a 2D tile and its gradient (per unit of `p`) as (value, d/dx, d/dy):
// `Tile::<_, N, 2>::multiband_with_gradient` with `FootprintBands` (or `Bands`), the footprint
// 2^s as for `wavelet_noise_multiband_2d`, whose value this is. A NaN or infinite coordinate
// gives zero.
fn wavelet_noise_multiband_gradient_2d(
    tile: texture_2d<f32>,
    p: vec2<f32>,
    bands: WnBands,
    s: f32,
) -> vec3<f32> {
    if (!(wn_is_finite(p.x) && wn_is_finite(p.y))) {
        return vec3<f32>(0.0);
    }
    let n = textureDimensions(tile).x;
    var sum = 0.0;
    var grad = vec2<f32>(0.0);
    for (var b = 0u; b < min(bands.count, 16u); b = b + 1u) {
        let fade = wn_band_fade(bands, b, s);
        if (fade == 0.0) {
            break;
        }
        let weight = bands.weights[b >> 2u][b & 3u] * fade;
        if (weight == 0.0) {
            continue;
        }
        let e = bands.first_band + i32(b) + 1;
        let ax = wn_lattice_split(wn_band_split(p.x, e, 0u, n), n);
        let ay = wn_lattice_split(wn_band_split(p.y, e, 1u, n), n);
        let x = wn_neighbours(ax.mid, n);
        let y = wn_neighbours(ay.mid, n);
        let wx = wn_weights(ax.t);
        let wy = wn_weights(ay.t);
        sum = sum + weight * wn_sum_2d(tile, x, y, wx, wy);
        let band = vec2<f32>(
            wn_sum_2d(tile, x, y, wn_derivative_weights(ax.t), wy),
            wn_sum_2d(tile, x, y, wx, wn_derivative_weights(ay.t)),
        );
        grad = grad + ldexp(weight, e) * band;
    }
    let g = grad * bands.scale;
    return vec3<f32>(sum * bands.scale, wn_saturate(g.x), wn_saturate(g.y));
}

// Multiband noise of a 3D tile and its gradient as (value, d/dx, d/dy, d/dz):
// `Tile::<_, N, 3>::multiband_with_gradient`, as `wavelet_noise_multiband_gradient_2d`.
fn wavelet_noise_multiband_gradient_3d(
    tile: texture_3d<f32>,
    p: vec3<f32>,
    bands: WnBands,
    s: f32,
) -> vec4<f32> {
    if (!(wn_is_finite(p.x) && wn_is_finite(p.y) && wn_is_finite(p.z))) {
        return vec4<f32>(0.0);
    }
    let n = textureDimensions(tile).x;
    var sum = 0.0;
    var grad = vec3<f32>(0.0);
    for (var b = 0u; b < min(bands.count, 16u); b = b + 1u) {
        let fade = wn_band_fade(bands, b, s);
        if (fade == 0.0) {
            break;
        }
        let weight = bands.weights[b >> 2u][b & 3u] * fade;
        if (weight == 0.0) {
            continue;
        }
        let e = bands.first_band + i32(b) + 1;
        let ax = wn_lattice_split(wn_band_split(p.x, e, 0u, n), n);
        let ay = wn_lattice_split(wn_band_split(p.y, e, 1u, n), n);
        let az = wn_lattice_split(wn_band_split(p.z, e, 2u, n), n);
        let x = wn_neighbours(ax.mid, n);
        let y = wn_neighbours(ay.mid, n);
        let z = wn_neighbours(az.mid, n);
        let wx = wn_weights(ax.t);
        let wy = wn_weights(ay.t);
        let wz = wn_weights(az.t);
        sum = sum + weight * wn_sum_3d(tile, x, y, z, wx, wy, wz);
        let band = vec3<f32>(
            wn_sum_3d(tile, x, y, z, wn_derivative_weights(ax.t), wy, wz),
            wn_sum_3d(tile, x, y, z, wx, wn_derivative_weights(ay.t), wz),
            wn_sum_3d(tile, x, y, z, wx, wy, wn_derivative_weights(az.t)),
        );
        grad = grad + ldexp(weight, e) * band;
    }
    let g = grad * bands.scale;
    return vec4<f32>(sum * bands.scale, wn_saturate(g.x), wn_saturate(g.y), wn_saturate(g.z));
}

// B'(t), the derivative of `wn_basis`: t on (0, 1), 3 - 2t on [1, 2), t - 3 on [2, 3).
fn wn_basis_derivative(t: f32) -> f32 {
    if (t > 0.0 && t < 1.0) {
        return t;
    }
    if (t >= 1.0 && t < 2.0) {
        return 3.0 - 2.0 * t;
    }
    if (t >= 2.0 && t < 3.0) {
        return t - 3.0;
    }
    return 0.0;
}

// `wn_projected_at` and its gradient in the plane of the unit normal `nrm`, per unit of the
// point, as (value, gradient): the crate's `projected_gradient`, `-(I - n n^T) h` with h_i the
// coefficients of the same box weighted by B'(t_i) and the other two axes' B (the weights'
// arguments move by `-(I - n n^T / 2)` per unit of the point, whose part in the plane is
// `-(I - n n^T)`). The value is `wn_projected_at`'s: the same terms in the same order.
fn wn_projected_gradient_at(
    tile: texture_3d<f32>,
    cell: vec3<u32>,
    frac: vec3<f32>,
    nrm: vec3<f32>,
    n: u32,
) -> vec4<f32> {
    let support = 3.0 * abs(nrm) + 3.0 * sqrt(max(1.0 - nrm * nrm, vec3<f32>(0.0)) * 0.5);
    let lo = vec3<i32>(ceil(frac - support));
    let hi = vec3<i32>(floor(frac + support));
    var sum = 0.0;
    var h = vec3<f32>(0.0);
    for (var k2 = lo.z; k2 <= hi.z; k2 = k2 + 1) {
        let d2 = frac.z - f32(k2);
        let z = wn_offset(cell.z, k2, n);
        for (var k1 = lo.y; k1 <= hi.y; k1 = k1 + 1) {
            let d1 = frac.y - f32(k1);
            let y = wn_offset(cell.y, k1, n);
            for (var k0 = lo.x; k0 <= hi.x; k0 = k0 + 1) {
                let d0 = frac.x - f32(k0);
                let along = nrm.x * d0 + nrm.y * d1 + nrm.z * d2;
                let half_along = along * 0.5;
                let t0 = 1.5 - d0 + nrm.x * half_along;
                let t1 = 1.5 - d1 + nrm.y * half_along;
                let t2 = 1.5 - d2 + nrm.z * half_along;
                let w0 = wn_basis(t0);
                let w1 = wn_basis(t1);
                let w2 = wn_basis(t2);
                if (w0 == 0.0 && w1 == 0.0 && w2 == 0.0) {
                    continue;
                }
                let x = wn_offset(cell.x, k0, n);
                let c = textureLoad(tile, vec3<u32>(x, y, z), 0).r;
                if (w0 != 0.0 && w1 != 0.0 && w2 != 0.0) {
                    sum = sum + w0 * w1 * w2 * c;
                }
                let dw0 = wn_basis_derivative(t0);
                let dw1 = wn_basis_derivative(t1);
                let dw2 = wn_basis_derivative(t2);
                h = h + c * vec3<f32>(dw0 * w1 * w2, w0 * dw1 * w2, w0 * w1 * dw2);
            }
        }
    }
    let along = nrm.x * h.x + nrm.y * h.y + nrm.z * h.z;
    return vec4<f32>(sum, nrm * along - h);
}

// Multiband projected noise of a 3D tile and its gradient in the surface's plane (per unit of
// `p`; no component along the normal) as (value, d/dx, d/dy, d/dz):
// `Tile::<_, N, 3>::multiband_projected_with_gradient`, the value and the footprint 2^s as for
// `wavelet_noise_multiband_projected` (`bands.scale` is `1 / sqrt(Tile::projected_variance())`).
// A NaN or infinite coordinate, or a zero or NaN normal, gives zero.
fn wavelet_noise_multiband_projected_gradient(
    tile: texture_3d<f32>,
    p: vec3<f32>,
    normal: vec3<f32>,
    bands: WnBands,
    s: f32,
) -> vec4<f32> {
    if (!(wn_is_finite(p.x) && wn_is_finite(p.y) && wn_is_finite(p.z))) {
        return vec4<f32>(0.0);
    }
    let nrm = wn_unit_normal(normal);
    if (all(nrm == vec3<f32>(0.0))) {
        return vec4<f32>(0.0);
    }
    let n = textureDimensions(tile).x;
    var sum = 0.0;
    var grad = vec3<f32>(0.0);
    for (var b = 0u; b < min(bands.count, 16u); b = b + 1u) {
        let fade = wn_band_fade(bands, b, s);
        if (fade == 0.0) {
            break;
        }
        let weight = bands.weights[b >> 2u][b & 3u] * fade;
        if (weight == 0.0) {
            continue;
        }
        let e = bands.first_band + i32(b) + 1;
        let ax = wn_band_split(p.x, e, 0u, n);
        let ay = wn_band_split(p.y, e, 1u, n);
        let az = wn_band_split(p.z, e, 2u, n);
        let cell = vec3<u32>(ax.cell, ay.cell, az.cell);
        let frac = vec3<f32>(ax.frac, ay.frac, az.frac);
        let band = wn_projected_gradient_at(tile, cell, frac, nrm, n);
        sum = sum + weight * band.x;
        grad = grad + ldexp(weight, e) * band.yzw;
    }
    let g = grad * bands.scale;
    return vec4<f32>(sum * bands.scale, wn_saturate(g.x), wn_saturate(g.y), wn_saturate(g.z));
}

// ---------------------------------------------------------------------------------------------
// Footprints

// log2 of the footprint of a pixel whose noise coordinate moves by `dx` and `dy` per pixel
// step along the image's axes: `Footprint::Differentials { dx, dy }.log2_width()`, the log2 of
// the largest singular value of [dx dy] (scaled by the largest component first, so nothing
// overflows in f32). Zero gives -inf (every band), an infinite or NaN component +inf (none,
// as in the crate: a footprint that cannot be measured shows no detail).
fn wavelet_noise_log2_footprint(dx: vec3<f32>, dy: vec3<f32>) -> f32 {
    let mx = bitcast<vec3<u32>>(dx) & vec3<u32>(0x7fffffffu);
    let my = bitcast<vec3<u32>>(dy) & vec3<u32>(0x7fffffffu);
    if (any(mx > vec3<u32>(0x7f800000u)) || any(my > vec3<u32>(0x7f800000u))) {
        return bitcast<f32>(0x7f800000u);
    }
    if (any(mx == vec3<u32>(0x7f800000u)) || any(my == vec3<u32>(0x7f800000u))) {
        return bitcast<f32>(0x7f800000u);
    }
    let a = abs(dx);
    let b = abs(dy);
    let largest = max(max(a.x, max(a.y, a.z)), max(b.x, max(b.y, b.z)));
    if (largest == 0.0) {
        return bitcast<f32>(0xff800000u);
    }
    let u = dx / largest;
    let v = dy / largest;
    let uu = dot(u, u);
    let vv = dot(v, v);
    let uv = dot(u, v);
    let half_diff = 0.5 * (uu - vv);
    let sigma2 = 0.5 * (uu + vv) + sqrt(half_diff * half_diff + uv * uv);
    return log2(largest) + 0.5 * log2(sigma2);
}

// `wavelet_noise_log2_footprint` of a 2D coordinate's differentials.
fn wavelet_noise_log2_footprint_2d(dx: vec2<f32>, dy: vec2<f32>) -> f32 {
    return wavelet_noise_log2_footprint(vec3<f32>(dx, 0.0), vec3<f32>(dy, 0.0));
}

// Fragment stage only: the log2 footprint of the pixel at the 2D noise coordinate `p`, from the
// screen-space derivatives of `p` (pass the coordinate the noise is evaluated at, after any
// scaling, so that s is in its units).
fn wavelet_noise_footprint_2d(p: vec2<f32>) -> f32 {
    return wavelet_noise_log2_footprint_2d(dpdx(p), dpdy(p));
}

// Fragment stage only: `wavelet_noise_footprint_2d` for a 3D noise coordinate.
fn wavelet_noise_footprint_3d(p: vec3<f32>) -> f32 {
    return wavelet_noise_log2_footprint(dpdx(p), dpdy(p));
}

// ---------------------------------------------------------------------------------------------
// Aperiodic multiband noise

// `Decorrelation::Aperiodic` bands (src/bands/aperiodic.rs `blend`), step by step in f32 and,
// for the hashes, in 32-bit halves: each band's point lies in a cell of a grid of cubes of side
// C = 2^cell_log2 lattice units (the largest power of two at most N / 2), split into the D!
// Kuhn simplices; each vertex of the point's simplex draws an offset into the tile from
// splitmix64 hashes of the band exponent and its 46-bit cell coordinates, and the band is
// `sum_j w_j v(band point + offset_j) / sqrt(sum_j w_j^2)` with `w_j = max(0, 1/2 - |y_j|^2)^2`.
// The band point, the lookup points and the weights round as the crate's do for an f32 point,
// operation by operation. A one-band WnBands is the crate's single aperiodic band (a one-band
// `Bands` with `Decorrelation::Aperiodic`: the crate has no other single-band aperiodic call).

// A cell coordinate of the aperiodic grid: 46 bits as (low, high) 32-bit halves, and the
// fraction of the point in the cell, in [0, 1].
struct WnCell {
    cell: vec2<u32>,
    frac: f32,
}

// The crate's `mix`: the splitmix64 finaliser with its increment, in 32-bit halves.
fn wn_mix64(v: vec2<u32>) -> vec2<u32> {
    var z = wn_add64(v, vec2<u32>(0x7f4a7c15u, 0x9e3779b9u));
    z = wn_mul64(z ^ wn_shr64(z, 30u), vec2<u32>(0x1ce4e5b9u, 0xbf58476du));
    z = wn_mul64(z ^ wn_shr64(z, 27u), vec2<u32>(0x133111ebu, 0x94d049bbu));
    return z ^ wn_shr64(z, 31u);
}

// The crate's `band_seed`: the hash of a band exponent, the seed of its vertices' hashes.
fn wn_band_seed(exponent: i32) -> vec2<u32> {
    return wn_mix64(vec2<u32>(bitcast<u32>(exponent), 0xa5e10d1cu));
}

// The crate's `cell_log2` for a tile of n (even) lattice points: log2 of the largest power of
// two at most n / 2.
fn wn_cell_log2(n: u32) -> i32 {
    return i32(firstLeadingBit(max(n / 2u, 1u)));
}

// The crate's `cell_split`: the cell of `x * 2^e` on the grid of unit cells modulo 2^46 and the
// fraction, exactly, for every finite `x` (|x| = m * 2^k with an integer m below 2^24, so the
// integer part is m shifted and the fraction is the bits shifted out); the floor of a negative
// coordinate is minus the ceiling of its magnitude, and its fraction `(low + 1) - r` rounds
// once, as in the crate (`r` the magnitude's remainder modulo 2^23, `low` its floor).
fn wn_cell_split(x: f32, e: i32) -> WnCell {
    let bits = bitcast<u32>(x);
    let biased = i32((bits >> 23u) & 0xffu);
    var m = bits & 0x7fffffu;
    var k = -149;
    if (biased != 0) {
        m = m | 0x800000u;
        k = biased - 150;
    }
    let shift = k + e;
    var whole = vec2<u32>(0u, 0u);
    var part = 0.0;
    if (shift >= 46) {
        // Every bit of the integer part is at 2^46 or above: zero modulo 2^46.
    } else if (shift >= 32) {
        whole = vec2<u32>(0u, m << u32(shift - 32));
    } else if (shift > 0) {
        whole = vec2<u32>(m << u32(shift), m >> u32(32 - shift));
    } else if (shift == 0) {
        whole = vec2<u32>(m, 0u);
    } else if (shift > -24) {
        let s = u32(-shift);
        whole = vec2<u32>(m >> s, 0u);
        part = ldexp(f32(m & ((1u << s) - 1u)), shift);
    } else {
        part = ldexp(f32(m), shift);
    }
    whole.y = whole.y & 0x3fffu;
    if ((bits >> 31u) == 0u) {
        return WnCell(whole, part);
    }
    if (part == 0.0) {
        // -whole modulo 2^46.
        var neg = wn_add64(~whole, vec2<u32>(1u, 0u));
        neg.y = neg.y & 0x3fffu;
        return WnCell(neg, 0.0);
    }
    // -(whole + 1) modulo 2^46; a fraction means the magnitude is below 2^23, so its floor is
    // `whole.x` and r = whole.x + part exactly.
    let low = f32(whole.x);
    return WnCell(vec2<u32>(~whole.x, (~whole.y) & 0x3fffu), (low + 1.0) - (low + part));
}

// The crate's `band_coordinate` of an f32 point: `x * 2^e` reduced modulo n (exact, except
// that a negative coordinate within n / 2 of zero rounds once, to nearest, as the crate's
// `reduce` does), plus the band's offset, rounded once, and reduced by n.
fn wn_band_coordinate(x: f32, e: i32, axis: u32, n: u32) -> f32 {
    let nf = f32(n);
    let s = wn_scaled_split(abs(x), e, n);
    var r = f32(s.cell) + s.frac;
    if ((bitcast<u32>(x) >> 31u) != 0u) {
        r = f32(n - s.cell) - s.frac;
        if (r >= nf) {
            r = 0.0;
        }
    }
    let z = r + f32(wn_band_offset(e, axis, n)) * (1.0 / 256.0);
    return select(z - nf, z, z < nf);
}

// The crate's `vertex_offset` along `axis` (0..=2) from the vertex hash `h`: 16 bits of the
// hash scaled to 256 n steps of 1/256.
fn wn_vertex_offset(h: vec2<u32>, axis: u32, n: u32) -> f32 {
    let word = select(h.x, h.y, axis >= 2u);
    let bits = (word >> (16u * (axis & 1u))) & 0xffffu;
    return f32((bits * n) >> 8u) * (1.0 / 256.0);
}

// A lookup point: the band point plus a vertex's offset, reduced by n (as the crate's `blend`).
fn wn_offset_point(base: f32, offset: f32, n: u32) -> f32 {
    let nf = f32(n);
    let z = base + offset;
    var x = select(z - nf, z, z < nf);
    if (!(x < nf)) {
        x = 0.0;
    }
    return x;
}

// The crate's aperiodic blend of band `e` of a 2D tile at the finite point `p`.
fn wn_aperiodic_band_2d(tile: texture_2d<f32>, p: vec2<f32>, e: i32, n: u32) -> f32 {
    let base = vec2<f32>(wn_band_coordinate(p.x, e, 0u, n), wn_band_coordinate(p.y, e, 1u, n));
    let ce = e - wn_cell_log2(n);
    let sx = wn_cell_split(p.x, ce);
    let sy = wn_cell_split(p.y, ce);
    // The cells' low and high halves, one component per axis.
    var lo = vec2<u32>(sx.cell.x, sy.cell.x);
    var hi = vec2<u32>(sx.cell.y, sy.cell.y);
    var d = vec2<f32>(sx.frac, sy.frac);
    // The axes by decreasing fraction (ties by axis): the path of the Kuhn simplex.
    var order = vec2<u32>(0u, 1u);
    if (d.y > d.x) {
        order = vec2<u32>(1u, 0u);
    }
    let seed = wn_band_seed(e);
    var acc = 0.0;
    var weight_sq = 0.0;
    for (var j = 0u; j <= 2u; j = j + 1u) {
        if (j > 0u) {
            let axis = order[j - 1u];
            let c = wn_add64(vec2<u32>(lo[axis], hi[axis]), vec2<u32>(1u, 0u));
            lo[axis] = c.x;
            hi[axis] = c.y & 0x3fffu;
            d[axis] = d[axis] - 1.0;
        }
        var len_sq = 0.0;
        var sum = 0.0;
        len_sq = len_sq + d.x * d.x;
        sum = sum + d.x;
        len_sq = len_sq + d.y * d.y;
        sum = sum + d.y;
        let y_sq = len_sq - sum * sum / 3.0;
        let k = 0.5 - y_sq;
        if (!(k > 0.0)) {
            continue;
        }
        let w = k * k;
        let h = wn_mix64(wn_mix64(seed ^ vec2<u32>(lo.x, hi.x)) ^ vec2<u32>(lo.y, hi.y));
        let q = vec2<f32>(
            wn_offset_point(base.x, wn_vertex_offset(h, 0u, n), n),
            wn_offset_point(base.y, wn_vertex_offset(h, 1u, n), n),
        );
        let ax = wn_lattice(q.x, n);
        let ay = wn_lattice(q.y, n);
        let x = wn_neighbours(ax.mid, n);
        let y = wn_neighbours(ay.mid, n);
        let v = wn_sum_2d(tile, x, y, wn_weights(ax.t), wn_weights(ay.t));
        acc = acc + w * v;
        weight_sq = weight_sq + w * w;
    }
    if (weight_sq > 0.0) {
        return acc / sqrt(weight_sq);
    }
    return 0.0;
}

// The crate's aperiodic blend of band `e` of a 3D tile at the finite point `p`.
fn wn_aperiodic_band_3d(tile: texture_3d<f32>, p: vec3<f32>, e: i32, n: u32) -> f32 {
    let base = vec3<f32>(
        wn_band_coordinate(p.x, e, 0u, n),
        wn_band_coordinate(p.y, e, 1u, n),
        wn_band_coordinate(p.z, e, 2u, n),
    );
    let ce = e - wn_cell_log2(n);
    let sx = wn_cell_split(p.x, ce);
    let sy = wn_cell_split(p.y, ce);
    let sz = wn_cell_split(p.z, ce);
    // The cells' low and high halves, one component per axis.
    var lo = vec3<u32>(sx.cell.x, sy.cell.x, sz.cell.x);
    var hi = vec3<u32>(sx.cell.y, sy.cell.y, sz.cell.y);
    var d = vec3<f32>(sx.frac, sy.frac, sz.frac);
    // The axes by decreasing fraction (ties by axis), by the crate's insertion sort.
    var order = vec3<u32>(0u, 1u, 2u);
    if (d[order.y] > d[order.x]) {
        order = order.yxz;
    }
    if (d[order.z] > d[order.y]) {
        order = order.xzy;
        if (d[order.y] > d[order.x]) {
            order = order.yxz;
        }
    }
    let seed = wn_band_seed(e);
    var acc = 0.0;
    var weight_sq = 0.0;
    for (var j = 0u; j <= 3u; j = j + 1u) {
        if (j > 0u) {
            let axis = order[j - 1u];
            let c = wn_add64(vec2<u32>(lo[axis], hi[axis]), vec2<u32>(1u, 0u));
            lo[axis] = c.x;
            hi[axis] = c.y & 0x3fffu;
            d[axis] = d[axis] - 1.0;
        }
        var len_sq = 0.0;
        var sum = 0.0;
        len_sq = len_sq + d.x * d.x;
        sum = sum + d.x;
        len_sq = len_sq + d.y * d.y;
        sum = sum + d.y;
        len_sq = len_sq + d.z * d.z;
        sum = sum + d.z;
        let y_sq = len_sq - sum * sum / 4.0;
        let k = 0.5 - y_sq;
        if (!(k > 0.0)) {
            continue;
        }
        let w = k * k;
        let h0 = wn_mix64(seed ^ vec2<u32>(lo.x, hi.x));
        let h = wn_mix64(wn_mix64(h0 ^ vec2<u32>(lo.y, hi.y)) ^ vec2<u32>(lo.z, hi.z));
        let q = vec3<f32>(
            wn_offset_point(base.x, wn_vertex_offset(h, 0u, n), n),
            wn_offset_point(base.y, wn_vertex_offset(h, 1u, n), n),
            wn_offset_point(base.z, wn_vertex_offset(h, 2u, n), n),
        );
        let ax = wn_lattice(q.x, n);
        let ay = wn_lattice(q.y, n);
        let az = wn_lattice(q.z, n);
        let x = wn_neighbours(ax.mid, n);
        let y = wn_neighbours(ay.mid, n);
        let z = wn_neighbours(az.mid, n);
        let v = wn_sum_3d(tile, x, y, z, wn_weights(ax.t), wn_weights(ay.t), wn_weights(az.t));
        acc = acc + w * v;
        weight_sq = weight_sq + w * w;
    }
    if (weight_sq > 0.0) {
        return acc / sqrt(weight_sq);
    }
    return 0.0;
}

// Aperiodic multiband noise of a 2D tile at `p` with the footprint 2^s:
// `Tile::<_, N, 2>::multiband(p, &bands, s)` for `bands` with `Decorrelation::Aperiodic`
// (fill the uniform with `wavelet_noise_gpu::aperiodic_bands_uniform`). The culling, the fade
// and the scale are those of `wavelet_noise_multiband_2d`; each band is the blend of up to 3
// lookups.
fn wavelet_noise_multiband_aperiodic_2d(
    tile: texture_2d<f32>,
    p: vec2<f32>,
    bands: WnBands,
    s: f32,
) -> f32 {
    if (!(wn_is_finite(p.x) && wn_is_finite(p.y))) {
        return 0.0;
    }
    let n = textureDimensions(tile).x;
    var sum = 0.0;
    for (var b = 0u; b < min(bands.count, 16u); b = b + 1u) {
        let fade = wn_band_fade(bands, b, s);
        if (fade == 0.0) {
            break;
        }
        let weight = bands.weights[b >> 2u][b & 3u] * fade;
        if (weight == 0.0) {
            continue;
        }
        let e = bands.first_band + i32(b) + 1;
        sum = sum + weight * wn_aperiodic_band_2d(tile, p, e, n);
    }
    return sum * bands.scale;
}

// Aperiodic multiband noise of a 3D tile: `Tile::<_, N, 3>::multiband(p, &bands, s)` for
// `bands` with `Decorrelation::Aperiodic`, as `wavelet_noise_multiband_aperiodic_2d`; each band
// is the blend of up to 4 lookups.
fn wavelet_noise_multiband_aperiodic_3d(
    tile: texture_3d<f32>,
    p: vec3<f32>,
    bands: WnBands,
    s: f32,
) -> f32 {
    if (!(wn_is_finite(p.x) && wn_is_finite(p.y) && wn_is_finite(p.z))) {
        return 0.0;
    }
    let n = textureDimensions(tile).x;
    var sum = 0.0;
    for (var b = 0u; b < min(bands.count, 16u); b = b + 1u) {
        let fade = wn_band_fade(bands, b, s);
        if (fade == 0.0) {
            break;
        }
        let weight = bands.weights[b >> 2u][b & 3u] * fade;
        if (weight == 0.0) {
            continue;
        }
        let e = bands.first_band + i32(b) + 1;
        sum = sum + weight * wn_aperiodic_band_3d(tile, p, e, n);
    }
    return sum * bands.scale;
}
