//! Distribution control: quantile tables, sorted-sample checks and the documented
//! transforms of the value distribution, on fuzzed samples and values.

use super::*;

/// The documented error of `check_sorted` over `values` named `which`, if any.
fn expected_sorted_error(which: &'static str, values: &[f32]) -> Option<Error> {
    if let Some(index) = values.iter().position(|v| !v.is_finite()) {
        return Some(Error::NonFiniteValue { which, index });
    }
    values
        .windows(2)
        .position(|w| w[1] < w[0])
        .map(|i| Error::Unsorted {
            which,
            index: i + 1,
        })
}

/// A table's promises: sorted nodes; `apply` within the end nodes, monotone, NaN the median;
/// `remap` is `apply` of `to_uniform`.
fn check_table<const K: usize>(q: &Quantiles<K>, input: &mut Bytes<'_>) {
    let v = q.values();
    assert!(v.iter().all(|x| x.is_finite()), "table {v:?}");
    assert!(
        v.windows(2).all(|w| w[0] <= w[1]),
        "table not sorted: {v:?}"
    );
    let mut us = [
        input.f32_edgy(),
        input.f32_edgy(),
        input.f32_edgy(),
        0.0,
        1.0,
    ];
    us.sort_by(f32::total_cmp);
    let mut last = f32::NEG_INFINITY;
    for &u in us.iter().filter(|u| !u.is_nan()) {
        let a = q.apply(u);
        assert!(
            (v[0]..=v[K - 1]).contains(&a),
            "apply({u}) = {a} outside {v:?}"
        );
        assert!(a >= last, "apply not monotone at {u}: {a} < {last}");
        last = a;
    }
    assert_eq!(
        q.apply(f32::NAN).to_bits(),
        q.apply(0.5).to_bits(),
        "apply(NaN)"
    );
    // As values: interpolation can turn a -0.0 node into 0.0.
    assert!(
        same_value(q.apply(0.0), v[0]),
        "apply(0) = {} vs {}",
        q.apply(0.0),
        v[0]
    );
    assert!(
        same_value(q.apply(1.0), v[K - 1]),
        "apply(1) = {} vs {}",
        q.apply(1.0),
        v[K - 1]
    );
    let noise = input.f32_edgy();
    assert_eq!(
        q.remap(noise).to_bits(),
        q.apply(to_uniform(noise)).to_bits(),
        "remap({noise})"
    );
}

/// Samples: a fuzzed count of values, usually small multiples of 1/4 so that ties and order
/// come up, sometimes special.
fn fuzzed_samples(input: &mut Bytes<'_>) -> Vec<f32> {
    let len = usize::from(input.u8() % 48);
    (0..len)
        .map(|_| {
            let b = input.u8();
            if b < 224 {
                f32::from(b as i8) * 0.25
            } else {
                input.f32_edgy()
            }
        })
        .collect()
}

fn check_quantiles_k<const K: usize>(input: &mut Bytes<'_>, which: u8) {
    match which % 4 {
        0 => {
            let values: [f32; K] = core::array::from_fn(|_| input.f32_edgy());
            let want = expected_sorted_error("values", &values);
            match (Quantiles::<K>::from_values(values), want) {
                (Ok(q), None) => {
                    assert_eq!(q.values(), &values);
                    check_table(&q, input);
                }
                (Err(e), Some(w)) => assert_eq!(e, w, "from_values({values:?})"),
                (got, want) => panic!("from_values({values:?}): {got:?}, expected {want:?}"),
            }
        }
        1 => {
            let mut samples = fuzzed_samples(input);
            if input.u8().is_multiple_of(2) {
                // Mostly sorted input, so that the success path is fuzzed too.
                samples.sort_by(f32::total_cmp);
            }
            let want = if samples.is_empty() {
                Some(Error::EmptyDistribution)
            } else {
                expected_sorted_error("samples", &samples)
            };
            match (Quantiles::<K>::from_sorted_samples(&samples), want) {
                (Ok(q), None) => {
                    let v = q.values();
                    let last = samples.len() - 1;
                    assert!(
                        same_value(v[0], samples[0]),
                        "first node {} vs {}",
                        v[0],
                        samples[0]
                    );
                    assert!(
                        same_value(v[K - 1], samples[last]),
                        "last node {} vs {}",
                        v[K - 1],
                        samples[last]
                    );
                    for (i, &x) in v.iter().enumerate() {
                        // Node i lies between the order statistics around i·last/(K-1).
                        let lo = i * last / (K - 1);
                        let hi = (lo + 1).min(last);
                        let exact = (i * last).is_multiple_of(K - 1);
                        if exact {
                            assert!(
                                same_value(x, samples[lo]),
                                "node {i}: {x} vs {}",
                                samples[lo]
                            );
                        } else {
                            assert!(
                                (samples[lo]..=samples[hi]).contains(&x),
                                "node {i} = {x} outside samples[{lo}..={hi}]"
                            );
                        }
                    }
                    check_table(&q, input);
                }
                (Err(e), Some(w)) => assert_eq!(e, w, "from_sorted_samples"),
                (got, want) => {
                    panic!("from_sorted_samples({samples:?}): {got:?}, expected {want:?}")
                }
            }
        }
        2 => {
            let samples = fuzzed_samples(input);
            let mut sorted = samples.clone();
            sorted.sort_by(f32::total_cmp);
            let mut work = samples.clone();
            let got = Quantiles::<K>::from_samples(&mut work);
            if let Some(index) = samples.iter().position(|v| !v.is_finite()) {
                assert_eq!(
                    got,
                    Err(Error::NonFiniteValue {
                        which: "samples",
                        index
                    })
                );
                assert_eq!(
                    work.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                    samples.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                    "from_samples reordered its input before refusing it"
                );
            } else {
                assert_eq!(
                    got,
                    Quantiles::<K>::from_sorted_samples(&sorted),
                    "from_samples"
                );
                if let Ok(q) = got {
                    check_table(&q, input);
                }
            }
        }
        _ => {
            let bins = usize::from(input.u8() % 12);
            let edge_count = match input.u8() % 8 {
                0 => bins,
                1 => bins + 2,
                _ => bins + 1,
            };
            let mut edges: Vec<f32> = fuzzed_samples(input);
            edges.resize(edge_count, 1.0);
            if !input.u8().is_multiple_of(4) {
                edges.sort_by(f32::total_cmp);
            }
            let weights: Vec<f32> = (0..bins)
                .map(|_| match input.u8() {
                    0..=31 => 0.0,
                    32..=39 => input.f32_edgy(),
                    b => f32::from(b - 39),
                })
                .collect();
            let got = Quantiles::<K>::from_histogram(&edges, &weights);
            let total: f64 = weights.iter().map(|&w| f64::from(w)).sum();
            let want = if edges.len() != weights.len() + 1 {
                Some(Error::HistogramShape {
                    edges: edges.len(),
                    weights: weights.len(),
                })
            } else if let Some(e) = expected_sorted_error("edges", &edges) {
                Some(e)
            } else if let Some(index) = weights.iter().position(|w| !w.is_finite()) {
                Some(Error::NonFiniteValue {
                    which: "weights",
                    index,
                })
            } else if let Some(index) = weights.iter().position(|&w| w < 0.0) {
                Some(Error::NegativeWeight { index })
            } else if total <= 0.0 {
                Some(Error::EmptyDistribution)
            } else {
                None
            };
            match (got, want) {
                (Ok(q), None) => {
                    let first = weights.iter().position(|&w| w > 0.0).expect("some mass");
                    let last = weights.iter().rposition(|&w| w > 0.0).expect("some mass");
                    let v = q.values();
                    assert!(
                        same_value(v[0], edges[first]),
                        "first node {} vs {}",
                        v[0],
                        edges[first]
                    );
                    assert!(
                        same_value(v[K - 1], edges[last + 1]),
                        "last node {} vs {}",
                        v[K - 1],
                        edges[last + 1]
                    );
                    check_table(&q, input);
                }
                (Err(e), Some(w)) => assert_eq!(e, w, "from_histogram({edges:?}, {weights:?})"),
                (got, want) => {
                    panic!("from_histogram({edges:?}, {weights:?}): {got:?}, expected {want:?}")
                }
            }
        }
    }
}

/// Fuzz the distribution control: `Quantiles` built from values, sorted and unsorted samples
/// and histograms (the exact documented error, or a table whose nodes are where the docs say),
/// every table's `apply` / `remap`, and the scalar maps `to_uniform`, `normal_cdf`,
/// `inverse_normal_cdf` and `threshold_for_coverage` (in range, finite, monotone, and their
/// documented values at NaN and at the ends).
pub fn check_distribution(data: &[u8]) {
    let mut input = Bytes::new(data);
    let tag = input.u8();
    match tag % 4 {
        0 => check_quantiles_k::<2>(&mut input, tag >> 2),
        1 => check_quantiles_k::<3>(&mut input, tag >> 2),
        2 => check_quantiles_k::<17>(&mut input, tag >> 2),
        _ => {
            let (a, b) = (input.f32_edgy(), input.f32_edgy());
            let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
            let (ua, ub) = (to_uniform(lo), to_uniform(hi));
            for (x, u) in [(lo, ua), (hi, ub)] {
                assert!((0.0..=1.0).contains(&u), "to_uniform({x}) = {u}");
            }
            if lo <= hi {
                assert!(
                    ua <= ub,
                    "to_uniform not monotone: {lo} -> {ua}, {hi} -> {ub}"
                );
            }
            assert_eq!(to_uniform(f32::NAN), 0.5);
            let x = input.f64_edgy();
            let c = normal_cdf(x);
            if x.is_nan() {
                assert_eq!(c, 0.5);
            } else {
                assert!((0.0..=1.0).contains(&c), "normal_cdf({x}) = {c}");
            }
            let (pa, pb) = (input.f64_edgy(), input.f64_edgy());
            let (plo, phi) = if pa <= pb { (pa, pb) } else { (pb, pa) };
            let (za, zb) = (inverse_normal_cdf(plo), inverse_normal_cdf(phi));
            for (p, z) in [(plo, za), (phi, zb)] {
                assert!(z.is_finite(), "inverse_normal_cdf({p}) = {z}");
                if p <= 0.0 {
                    assert_eq!(z, -f64::MAX, "inverse_normal_cdf({p})");
                } else if p >= 1.0 {
                    assert_eq!(z, f64::MAX, "inverse_normal_cdf({p})");
                }
            }
            if plo <= phi {
                assert!(
                    za <= zb,
                    "inverse_normal_cdf not monotone: {plo} -> {za}, {phi} -> {zb}"
                );
            }
            assert_eq!(inverse_normal_cdf(f64::NAN), 0.0);
            let coverage = input.f32_edgy();
            let t = threshold_for_coverage(coverage);
            assert!(t.is_finite(), "threshold_for_coverage({coverage}) = {t}");
            if coverage.is_nan() || coverage <= 0.0 {
                assert_eq!(t, f32::MAX, "threshold_for_coverage({coverage})");
            } else if coverage >= 1.0 {
                assert_eq!(t, -f32::MAX, "threshold_for_coverage({coverage})");
            }
        }
    }
}
