//! Power spectral density of a sampled signal by Welch's method (Hann window, half-overlap
//! segments), evaluated by a direct DFT on the bins up to a chosen frequency.

use std::f64::consts::PI;

/// One-sided PSD of `x` sampled at `fs` Hz: `(frequencies Hz, density units²/Hz)` for the
/// bins `0 < f <= max_freq`, with segments of `segment` samples (shortened to the signal).
///
/// ```
/// use stewart_suspension::spectrum::welch;
/// let fs = 20.0;
/// let x: Vec<f64> = (0..8192).map(|k| (2.0 * std::f64::consts::PI * 0.25 * k as f64 / fs).sin()).collect();
/// let (f, p) = welch(&x, fs, 2048, 1.0);
/// let peak = f[p.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).unwrap().0];
/// assert!((peak - 0.25).abs() < fs / 2048.0);
/// // Parseval: the density integrates to the variance 1/2.
/// let df = f[1] - f[0];
/// let var: f64 = p.iter().sum::<f64>() * df;
/// assert!((var - 0.5).abs() < 0.02, "{var}");
/// ```
pub fn welch(x: &[f64], fs: f64, segment: usize, max_freq: f64) -> (Vec<f64>, Vec<f64>) {
    let n = segment.min(x.len());
    if n < 4 || fs.is_nan() || fs <= 0.0 {
        return (Vec::new(), Vec::new());
    }
    let window: Vec<f64> = (0..n)
        .map(|k| 0.5 - 0.5 * (2.0 * PI * k as f64 / n as f64).cos())
        .collect();
    let wsum: f64 = window.iter().map(|w| w * w).sum();
    let bins = ((max_freq * n as f64 / fs).floor() as usize).min(n / 2);
    let mut psd = vec![0.0; bins];
    let hop = n / 2;
    let mut segments = 0;
    let mut start = 0;
    let mut buf = vec![0.0; n];
    while start + n <= x.len() {
        let seg = &x[start..start + n];
        let mean = seg.iter().sum::<f64>() / n as f64;
        for k in 0..n {
            buf[k] = (seg[k] - mean) * window[k];
        }
        for (b, p) in psd.iter_mut().enumerate() {
            let w = 2.0 * PI * (b + 1) as f64 / n as f64;
            let (step_s, step_c) = w.sin_cos();
            let (mut c, mut s) = (1.0, 0.0);
            let (mut re, mut im) = (0.0, 0.0);
            for v in &buf {
                re += v * c;
                im -= v * s;
                let nc = c * step_c - s * step_s;
                s = s * step_c + c * step_s;
                c = nc;
            }
            *p += 2.0 * (re * re + im * im) / (fs * wsum);
        }
        segments += 1;
        start += hop;
    }
    let freqs = (1..=bins).map(|b| b as f64 * fs / n as f64).collect();
    for p in &mut psd {
        *p /= segments.max(1) as f64;
    }
    (freqs, psd)
}
