//! The measures of a claim, on one quantity's values over a run, and the trend rule: pure
//! functions, tested against closed forms.

use super::spec::Trend;

/// max |x|.
pub fn amplitude(x: &[f64]) -> f64 {
    x.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

/// The number of oscillations: the zero crossings of x minus its mean over the run, halved. A
/// sample exactly at the mean belongs to neither side: a crossing is counted between the
/// samples on either side of it.
pub fn waves(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let mut crossings = 0usize;
    let mut side = 0.0_f64;
    for v in x {
        let s = (v - mean).signum() * f64::from(u8::from(*v != mean));
        if s != 0.0 {
            if side != 0.0 && s != side {
                crossings += 1;
            }
            side = s;
        }
    }
    crossings as f64 / 2.0
}

/// max |x - y| / max |y|: the relative max-abs difference of `x` from `y` (NaN when y is
/// identically zero).
pub fn relative_error(x: &[f64], y: &[f64]) -> f64 {
    let d = x
        .iter()
        .zip(y)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    d / amplitude(y)
}

/// Whether `values` (in the scenarios' order) follow `trend`: strictly rising or falling from
/// each value to the next, or for `constant` a spread (max - min) of at most `tolerance` of the
/// largest magnitude.
pub fn trend_holds(trend: Trend, tolerance: f64, values: &[f64]) -> bool {
    match trend {
        Trend::Increasing => values.windows(2).all(|w| w[1] > w[0]),
        Trend::Decreasing => values.windows(2).all(|w| w[1] < w[0]),
        Trend::Constant => {
            let (lo, hi) = values
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                    (l.min(v), h.max(v))
                });
            hi - lo <= tolerance * amplitude(values)
        }
    }
}

/// How `values` move, in words: "stays the same", "rises by 214 %", "falls by 4.9 %", "stays
/// within 10 %" (`tolerance`) or "goes up and down". A strict trend is named before a small
/// spread, as the trend rule judges it, with its size from the first value to the last, so
/// that a rise of 1.9e-5 % does not read like one of 200 %.
pub fn describe(values: &[f64], tolerance: f64) -> String {
    let by = || {
        let (first, last) = (values[0], values[values.len() - 1]);
        let p = 100.0 * ((last - first) / first).abs();
        if p >= 0.1 {
            format!("{p:.1} %")
        } else {
            format!("{p:.1e} %")
        }
    };
    if values.windows(2).all(|w| w[0] == w[1]) {
        "stays the same".into()
    } else if trend_holds(Trend::Increasing, 0.0, values) {
        format!("rises by {}", by())
    } else if trend_holds(Trend::Decreasing, 0.0, values) {
        format!("falls by {}", by())
    } else if trend_holds(Trend::Constant, tolerance, values) {
        format!("stays within {:.0} %", 100.0 * tolerance)
    } else {
        "goes up and down".into()
    }
}
