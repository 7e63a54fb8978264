// Wavelet noise (Cook & DeRose 2005, appendix 1: WNoise, WProjectedNoise) evaluated from a tile
// texture: the same quadratic B-spline, periodic wrap and coefficient layout as the
// `wavelet-noise` crate (`Tile::sample` for 2D and 3D tiles, `Tile::sample_projected`).
//
// Upload the tile's N^D coefficients (the body of the crate's raw export, little-endian f32) as
// an `r32float` texture of N x N texels (2D tiles) or N x N x N texels (3D tiles): the
// coefficient at index x0 + N*(x1 + N*x2) is the texel (x0, x1, x2). Texels are read with
// `textureLoad` only (no sampler, no filtering), so bind the texture with sample type
// "unfilterable-float". N is read from `textureDimensions`.
//
// The arithmetic follows the crate step by step (src/coord.rs `reduce` and `lattice`,
// src/bspline.rs `weights` and `basis`, src/sample.rs, src/projected.rs), in f32:
// - The crate reduces a point modulo N exactly and splits the remainder into a cell and a
//   fraction. WGSL has no f64, and `p - floor(p / N) * N` rounds in f32, so this file splits
//   the point itself into `floor(p)` and the fraction (both exact in f32) and reduces the
//   integer cell modulo N in integer arithmetic (`wn_wrap`): the same cell and fraction as the
//   crate for every finite f32 coordinate, and `t = mid - (p - 0.5)` exact and rounded once.
//   (The crate's plain evaluation of f32 points splits them the same way. Its projected
//   evaluation, and f64 points, take the f64 remainder, which rounds first for negative
//   coordinates within N * 2^-29 of zero: one f32 ulp of t at most.)
// - The 3^D plain sum is nested with axis 0 innermost, `(w0*a + w1*b) + w2*c` at every level;
//   the projected sum runs over the same box in the same order and skips the same zero terms.
// - A NaN or infinite coordinate gives 0.0, like the crate (tested through the bit pattern,
//   since shader compilers may assume that NaN and infinity never occur).
// What a GPU may still do differently: WGSL allows either neighbouring f32 for a rounded
// result, flushing of subnormals, and backends may fuse a*b + c; `sqrt` in the projected
// support and normal is not correctly rounded. The differences stay in the last bits (see
// docs/gpu.md for the measured bounds).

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
    let wx = wn_weights(ax.t);
    let wy = wn_weights(ay.t);
    return wy.x * wn_row_2d(tile, x, y.x, wx)
        + wy.y * wn_row_2d(tile, x, y.y, wx)
        + wy.z * wn_row_2d(tile, x, y.z, wx);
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
    let wx = wn_weights(ax.t);
    let wy = wn_weights(ay.t);
    let wz = wn_weights(az.t);
    return wz.x * wn_plane_3d(tile, x, y, z.x, wx, wy)
        + wz.y * wn_plane_3d(tile, x, y, z.y, wx, wy)
        + wz.z * wn_plane_3d(tile, x, y, z.z, wx, wy);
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
    let frac = p - c;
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
