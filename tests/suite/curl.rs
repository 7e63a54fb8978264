//! Curl noise: divergence-free by finite differences, equal to the curl assembled from the
//! public gradients, decorrelated components, per-band chain rule, culling.

use crate::common;

use common::Points;
use wavelet_noise::{curl_offset, Bands, Footprint, FootprintBands, Tile};

type T3 = Tile<Vec<f32>, 16, 3>;

fn tile() -> T3 {
    Tile::generate(vec![0.0f32; 4096], 31).unwrap()
}

/// RMS of the finite-difference divergence and of the Frobenius norm of the finite-difference
/// Jacobian of `field` over `count` points in `[0, extent)^3`.
fn divergence_and_jacobian(
    count: usize,
    extent: f64,
    h: f64,
    field: impl Fn([f64; 3]) -> [f32; 3],
) -> (f64, f64) {
    let mut pts = Points(0x5eed);
    let (mut div2, mut jac2) = (0.0f64, 0.0f64);
    for _ in 0..count {
        let p = [
            pts.unit() * extent,
            pts.unit() * extent,
            pts.unit() * extent,
        ];
        let mut div = 0.0f64;
        for axis in 0..3 {
            let mut a = p;
            let mut b = p;
            a[axis] += h;
            b[axis] -= h;
            let (fa, fb) = (field(a), field(b));
            for i in 0..3 {
                let d = (f64::from(fa[i]) - f64::from(fb[i])) / (2.0 * h);
                jac2 += d * d;
                if i == axis {
                    div += d;
                }
            }
        }
        div2 += div * div;
    }
    ((div2 / count as f64).sqrt(), (jac2 / count as f64).sqrt())
}

#[test]
fn curl_is_divergence_free_and_a_gradient_field_is_not() {
    let t = tile();
    let (div, jac) = divergence_and_jacobian(3000, 16.0, 1e-3, |p| t.curl(p));
    // The control: the gradient of one potential component has divergence = its Laplacian.
    let (gdiv, gjac) = divergence_and_jacobian(3000, 16.0, 1e-3, |p| t.sample_with_gradient(p).1);
    println!("curl: |div| {div:.2e} vs |J| {jac:.3}; gradient: |div| {gdiv:.3} vs |J| {gjac:.3}");
    assert!(div < 1e-3 * jac, "{div} vs {jac}");
    assert!(
        gdiv > 0.2 * gjac,
        "the test must be able to fail: {gdiv} vs {gjac}"
    );
}

#[test]
fn multiband_curl_is_divergence_free_also_while_a_band_fades() {
    let t = tile();
    let fb = FootprintBands::new(Bands::new(-3, [1.0, 0.35, 0.125]).unwrap());
    // s = -6: every band whole. s = 2: j = -1, 0, 1, so with the default window (-1..1) band 1
    // keeps half its weight and band 2 is culled.
    for (s, visible) in [(-6.0f32, 3), (2.0, 2)] {
        assert_eq!(fb.visible(s).len(), visible);
        let fp = Footprint::Width(s.exp2());
        let (div, jac) =
            divergence_and_jacobian(2000, 64.0, 1e-3, |p| t.curl_footprint(p, &fp, &fb));
        println!("s = {s}: |div| {div:.2e} vs |J| {jac:.3}");
        assert!(div < 1e-3 * jac, "s={s}: {div} vs {jac}");
    }
}

#[test]
fn curl_equals_the_curl_of_the_public_gradients_bit_for_bit() {
    let t = tile();
    let mut pts = Points(12);
    for _ in 0..5000 {
        // Dyadic points, so that p + offset is exact whichever way it is computed.
        let p = [0, 1, 2].map(|_| (pts.unit() * 16384.0).floor() / 1024.0);
        let g = |c: usize| {
            let o = curl_offset(16, c);
            t.sample_with_gradient([p[0] + o[0], p[1] + o[1], p[2] + o[2]])
                .1
        };
        let (g0, g1, g2) = (g(0), g(1), g(2));
        let expected = [g2[1] - g1[2], g0[2] - g2[0], g1[0] - g0[1]];
        let got = t.curl(p);
        assert_eq!(got.map(f32::to_bits), expected.map(f32::to_bits), "{p:?}");
    }
    assert_eq!(t.curl([f64::NAN, 0.0, 0.0]), [0.0; 3]);
}

#[test]
fn potential_components_are_decorrelated_and_the_field_isotropic() {
    let t = tile();
    let mut pts = Points(4);
    let count = 20_000;
    let (mut cross, mut sq) = ([0.0f64; 3], [0.0f64; 3]);
    let mut field_sq = [0.0f64; 3];
    for _ in 0..count {
        let p = [0, 1, 2].map(|_| pts.unit() * 16.0);
        let psi = [0, 1, 2].map(|c| {
            let o = curl_offset(16, c);
            f64::from(t.sample([p[0] + o[0], p[1] + o[1], p[2] + o[2]]))
        });
        for c in 0..3 {
            sq[c] += psi[c] * psi[c];
            cross[c] += psi[c] * psi[(c + 1) % 3];
        }
        let f = t.curl(p);
        for c in 0..3 {
            field_sq[c] += f64::from(f[c]).powi(2);
        }
    }
    for c in 0..3 {
        let corr = cross[c] / (sq[c] * sq[(c + 1) % 3]).sqrt();
        println!("corr(psi{c}, psi{}) = {corr:.4}", (c + 1) % 3);
        assert!(corr.abs() < 0.05, "{c}: {corr}");
    }
    let mean = field_sq.iter().sum::<f64>() / 3.0;
    for (c, v) in field_sq.iter().enumerate() {
        assert!(
            (v / mean - 1.0).abs() < 0.1,
            "component {c}: {v} vs mean {mean}"
        );
    }
}

#[test]
fn each_band_of_the_field_scales_with_its_frequency() {
    let t = tile();
    let mut pts = Points(8);
    let count = 20_000;
    let everything = Footprint::Width(0.0f32);
    // One band at exponent 0 and one at exponent 1, each of unit weight.
    let e0 = FootprintBands::new(Bands::new(-1, [1.0]).unwrap());
    let e1 = FootprintBands::new(Bands::new(0, [1.0]).unwrap());
    let (mut m0, mut m1, mut single) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..count {
        let p = [0, 1, 2].map(|_| pts.unit() * 64.0);
        let sq = |v: [f32; 3]| v.iter().map(|&x| f64::from(x).powi(2)).sum::<f64>();
        m0 += sq(t.curl_footprint(p, &everything, &e0));
        m1 += sq(t.curl_footprint(p, &everything, &e1));
        single += sq(t.curl(p));
    }
    // d/dp of noise(2p) is twice the gradient: four times the energy.
    let ratio = m1 / m0;
    // The potential is normalised by the tile's standard deviation.
    let normalised = m0 / (single / f64::from(t.variance()));
    println!("energy ratio exponent 1 / 0: {ratio:.3}; normalised single band: {normalised:.3}");
    assert!((ratio - 4.0).abs() < 0.2, "{ratio}");
    assert!((normalised - 1.0).abs() < 0.05, "{normalised}");
}

#[test]
fn culled_curl_is_zero_and_costs_nothing() {
    let t = tile();
    let fb = FootprintBands::new(Bands::new(-3, [1.0, 0.35, 0.125]).unwrap());
    // The default window ends at j = s - 3 + b = 1: nothing is visible from s = 4 on.
    assert_eq!(fb.visible(4.0), 0..0);
    let mut pts = Points(2);
    for _ in 0..100 {
        let p = [0, 1, 2].map(|_| pts.unit() * 64.0);
        assert_eq!(t.curl_footprint(p, &Footprint::Width(16.01), &fb), [0.0; 3]);
        assert!(t.curl_footprint(p, &Footprint::Width(15.9), &fb) != [0.0; 3]);
    }
    assert_eq!(
        t.curl_footprint([0.0, f64::INFINITY, 0.0], &Footprint::Width(0.0), &fb),
        [0.0; 3]
    );
    // Huge exponents saturate instead of overflowing.
    let high = FootprintBands::new(Bands::new(990, [1.0]).unwrap());
    let v = t.curl_footprint([0.1, 0.2, 0.3], &Footprint::Width(0.0), &high);
    assert!(v.iter().all(|c| c.is_finite()), "{v:?}");
}
