//! Spectra of periodic images and tiles, in `f64`: how much energy lies below, inside and
//! above a band. What the spectrum tests assert and the pictures and tradeoff tables report.

/// Energy fractions of a periodic `w × h` image (row-major): below the band (every |k| < lo),
/// inside, and above it (some |k| >= hi), with k in cycles per image.
#[derive(Clone, Copy, Debug)]
pub struct BandEnergy {
    pub below: f64,
    pub inside: f64,
    pub above: f64,
}

/// The power spectrum of a periodic image by a separable DFT (f64; the mean is removed).
pub fn power_spectrum(img: &[f32], w: usize, h: usize) -> Vec<f64> {
    let mean = img.iter().map(|&v| f64::from(v)).sum::<f64>() / img.len() as f64;
    let mut re: Vec<f64> = img.iter().map(|&v| f64::from(v) - mean).collect();
    let mut im = vec![0.0; img.len()];
    dft_axis(&mut re, &mut im, w, h, true);
    dft_axis(&mut re, &mut im, w, h, false);
    re.iter().zip(&im).map(|(r, i)| r * r + i * i).collect()
}

fn dft_axis(re: &mut [f64], im: &mut [f64], w: usize, h: usize, rows: bool) {
    let (len, count) = if rows { (w, h) } else { (h, w) };
    let twiddle: Vec<(f64, f64)> = (0..len)
        .map(|j| {
            let a = -2.0 * std::f64::consts::PI * j as f64 / len as f64;
            (libm::cos(a), libm::sin(a))
        })
        .collect();
    let (mut out_re, mut out_im) = (vec![0.0; len], vec![0.0; len]);
    for line in 0..count {
        let at = |j: usize| if rows { line * w + j } else { j * w + line };
        for k in 0..len {
            let (mut sr, mut si) = (0.0, 0.0);
            for j in 0..len {
                let (c, s) = twiddle[(j * k) % len];
                let (r, i) = (re[at(j)], im[at(j)]);
                sr += r * c - i * s;
                si += r * s + i * c;
            }
            out_re[k] = sr;
            out_im[k] = si;
        }
        for k in 0..len {
            re[at(k)] = out_re[k];
            im[at(k)] = out_im[k];
        }
    }
}

/// Split the spectrum of a periodic image at frequencies `lo` and `hi` (cycles per image).
pub fn band_energy(img: &[f32], w: usize, h: usize, lo: usize, hi: usize) -> BandEnergy {
    let power = power_spectrum(img, w, h);
    let signed = |k: usize, n: usize| if k > n / 2 { n - k } else { k };
    let (mut below, mut above, mut total) = (0.0, 0.0, 0.0);
    for y in 0..h {
        for x in 0..w {
            let e = power[y * w + x];
            let (kx, ky) = (signed(x, w), signed(y, h));
            total += e;
            if kx < lo && ky < lo {
                below += e;
            } else if kx >= hi || ky >= hi {
                above += e;
            }
        }
    }
    BandEnergy {
        below: below / total,
        inside: (total - below - above) / total,
        above: above / total,
    }
}

/// Standard deviation of a slice.
pub fn std_dev(v: &[f32]) -> f32 {
    let n = v.len() as f64;
    let mean = v.iter().map(|&x| f64::from(x)).sum::<f64>() / n;
    (v.iter()
        .map(|&x| (f64::from(x) - mean).powi(2))
        .sum::<f64>()
        / n)
        .sqrt() as f32
}

/// Fraction of the energy of a periodic D-dimensional grid (side `n`, axis 0 fastest) at
/// frequencies with every |k_i| < n/4: a tile's energy below its band. Separable transforms in
/// `f64` (a radix-2 FFT for a power-of-two `n`, a plain DFT otherwise); the zero frequency
/// counts as below the band (it is not removed).
pub fn energy_below_band(values: &[f32], n: usize, d: usize) -> f64 {
    assert_eq!(
        values.len(),
        n.pow(d as u32),
        "a grid of side n in d dimensions"
    );
    if !n.is_power_of_two() {
        return energy_below_band_dft(values, n, d);
    }
    let mut re: Vec<f64> = values.iter().map(|&v| f64::from(v)).collect();
    let mut im = vec![0.0f64; re.len()];
    let twiddles: Vec<(f64, f64)> = (0..n / 2)
        .map(|k| {
            let a = -2.0 * std::f64::consts::PI * k as f64 / n as f64;
            (libm::cos(a), libm::sin(a))
        })
        .collect();
    let (mut row_re, mut row_im) = (vec![0.0; n], vec![0.0; n]);
    let mut stride = 1;
    for _ in 0..d {
        for start in 0..re.len() {
            if (start / stride) % n != 0 {
                continue;
            }
            for j in 0..n {
                row_re[j] = re[start + j * stride];
                row_im[j] = im[start + j * stride];
            }
            fft_in_place(&mut row_re, &mut row_im, &twiddles);
            for j in 0..n {
                re[start + j * stride] = row_re[j];
                im[start + j * stride] = row_im[j];
            }
        }
        stride *= n;
    }
    let (mut below, mut total) = (0.0, 0.0);
    for idx in 0..re.len() {
        let e = re[idx] * re[idx] + im[idx] * im[idx];
        total += e;
        let (mut rest, mut inside) = (idx, true);
        for _ in 0..d {
            let k = rest % n;
            rest /= n;
            inside &= k.min(n - k) < n / 4;
        }
        if inside {
            below += e;
        }
    }
    below / total
}

/// Iterative radix-2 forward DFT of a power-of-two row; `twiddles[k] = exp(-2 pi i k / n)`.
fn fft_in_place(re: &mut [f64], im: &mut [f64], twiddles: &[(f64, f64)]) {
    let n = re.len();
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let step = n / len;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let (c, s) = twiddles[k * step];
                let (a, b) = (start + k, start + k + len / 2);
                let (vr, vi) = (re[b] * c - im[b] * s, re[b] * s + im[b] * c);
                re[b] = re[a] - vr;
                im[b] = im[a] - vi;
                re[a] += vr;
                im[a] += vi;
            }
        }
        len <<= 1;
    }
}

/// [`energy_below_band`] by a plain separable DFT, for any side `n`.
fn energy_below_band_dft(values: &[f32], n: usize, d: usize) -> f64 {
    let mut re: Vec<f64> = values.iter().map(|&v| f64::from(v)).collect();
    let mut im = vec![0.0f64; re.len()];
    let (cos, sin): (Vec<f64>, Vec<f64>) = (0..n)
        .map(|j| {
            let a = -2.0 * std::f64::consts::PI * j as f64 / n as f64;
            (libm::cos(a), libm::sin(a))
        })
        .unzip();
    let mut stride = 1;
    for _ in 0..d {
        let mut row_re = vec![0.0; n];
        let mut row_im = vec![0.0; n];
        for start in 0..re.len() {
            if (start / stride) % n != 0 {
                continue;
            }
            for k in 0..n {
                let (mut sr, mut si) = (0.0, 0.0);
                for j in 0..n {
                    let idx = start + j * stride;
                    let w = (j * k) % n;
                    sr += re[idx] * cos[w] - im[idx] * sin[w];
                    si += re[idx] * sin[w] + im[idx] * cos[w];
                }
                row_re[k] = sr;
                row_im[k] = si;
            }
            for k in 0..n {
                re[start + k * stride] = row_re[k];
                im[start + k * stride] = row_im[k];
            }
        }
        stride *= n;
    }
    let (mut below, mut total) = (0.0, 0.0);
    for idx in 0..re.len() {
        let e = re[idx] * re[idx] + im[idx] * im[idx];
        total += e;
        let mut rest = idx;
        let mut inside = true;
        for _ in 0..d {
            let k = rest % n;
            rest /= n;
            let signed = if k > n / 2 { n - k } else { k };
            inside &= signed < n / 4;
        }
        if inside {
            below += e;
        }
    }
    below / total
}
