//! The importer's tests: every refusal with its message and place, the unit conversions, the
//! exact grid's passthrough, the hash, and the interpolation's accuracy, order and error
//! estimate on smooth data.

use std::io::Read as _;
use std::path::Path;

use super::resample::{Knots, resample};
use super::*;

fn request<'a>(path: &'a Path, time: TimeVar, angles: Angles, omega: f64) -> Request<'a> {
    Request {
        path,
        shown: "runs/x.csv",
        key: "solvers.imported.lab",
        time,
        columns: Columns::defaults(time),
        angles,
        omega,
    }
}

/// Loads `text` as a file in rad and s onto the grid 0, 1, 2, 3.
fn load_text(text: &str) -> Result<Imported, ImportError> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("x.csv");
    std::fs::write(&path, text).unwrap();
    load(
        &request(&path, TimeVar::T, Angles::Rad, 1.0),
        |k| k as f64,
        4,
    )
}

/// The refusal of `text`, checked for its line, column and a fragment of its message.
fn refused(text: &str, line: Option<u64>, column: Option<u64>, fragment: &str) -> ImportError {
    let e = load_text(text).expect_err("refused");
    assert_eq!((e.line, e.column), (line, column), "{e}");
    assert!(e.message.contains(fragment), "{e}\nlacks: {fragment}");
    assert_eq!(e.file, "runs/x.csv");
    e
}

const GOOD: &str = "t,theta,phi\n0,0,0\n1,1,1\n2,4,8\n3,9,27\n";

#[test]
fn a_bad_value_is_named_by_line_column_and_name() {
    let text = "t,theta,phi\n0,0,0\n1,1,abc\n2,4,8\n3,9,27\n";
    let e = refused(
        text,
        Some(3),
        Some(3),
        "column `phi`: `abc` is not a number",
    );
    assert_eq!(
        e.to_string(),
        "runs/x.csv:3:3: column `phi`: `abc` is not a number"
    );
    refused(
        "t,theta,phi\n0,0,0\n1,inf,1\n2,4,8\n3,9,27\n",
        Some(3),
        Some(2),
        "column `theta`: `inf` is not a finite number",
    );
    refused(
        "t,theta,phi\n0,0,0\n1,1,NaN\n",
        Some(3),
        Some(3),
        "`NaN` is not a finite number",
    );
    refused(
        "t,theta,phi\n0,,0\n",
        Some(2),
        Some(2),
        "column `theta`: empty",
    );
    // A long or hostile field is quoted short and escaped.
    let e = refused(
        &format!("t,theta,phi\n0,0,\x1b[2J{}\n", "x".repeat(100)),
        Some(2),
        Some(3),
        "`\\u{1b}[2J",
    );
    assert!(
        e.message.contains("...` is not a number") && e.message.len() < 120,
        "{e}"
    );
}

#[test]
fn the_header_is_required_whole_and_unambiguous() {
    refused("", None, None, "empty: no header line");
    refused(
        "0,0,0\n1,1,1\n",
        Some(1),
        None,
        "the first line holds numbers (`0,0,0`), not a header",
    );
    let e = refused(
        "t,theta,psi\n0,0,0\n",
        Some(1),
        None,
        "no column `phi` (phi; `solvers.imported.lab.columns.phi` names it)",
    );
    assert!(
        e.message
            .ends_with("the header's columns are `t`, `theta`, `psi`"),
        "{e}"
    );
    refused(
        "t,theta,phi,theta_dot\n0,0,0,0\n",
        Some(1),
        None,
        "the header has the rate column `theta_dot` but not `phi_dot`: give both",
    );
    refused(
        "t,theta,phi,phi_dot\n0,0,0,0\n",
        Some(1),
        None,
        "the rate column `phi_dot` but not `theta_dot`",
    );
    refused(
        "t,theta,phi,t\n0,0,0,0\n",
        Some(1),
        Some(4),
        "column `t` (the time t) appears twice in the header, as fields 1 and 4",
    );
}

#[test]
fn rows_must_have_the_header_s_fields_and_increasing_times() {
    refused(
        "t,theta,phi\n0,0,0\n1,1\n",
        Some(3),
        None,
        "2 fields, but the header (line 1) has 3",
    );
    refused(
        "t,theta,phi\n0,0,0\n1,1,1,1\n",
        Some(3),
        None,
        "4 fields, but the header (line 1) has 3",
    );
    refused(
        "t,theta,phi\n0,0,0\n1,1,1\n1,1,1\n",
        Some(4),
        Some(1),
        "column `t`: 1 does not follow 1 (line 3): times must increase strictly",
    );
    refused(
        "t,theta,phi\n0,0,0\n1.5,1,1\n0.5,1,1\n",
        Some(4),
        Some(1),
        "0.5 does not follow 1.5 (line 3)",
    );
}

#[test]
fn comments_and_blank_lines_keep_the_line_numbers() {
    let text = "# from the lab\nt,theta,phi\n\n0,0,0\n# a note\n1,x,1\n";
    refused(
        text,
        Some(6),
        Some(2),
        "column `theta`: `x` is not a number",
    );
    // Spaces around fields and CRLF line ends are read too.
    let r = load_text("t, theta ,phi\r\n0, 0,0\r\n1,1 ,1\r\n2,4,8\r\n3,9,27\r\n").unwrap();
    assert_eq!(r.rows, 4);
    assert_eq!(r.states[2][0], 4.0);
}

#[test]
fn too_few_rows_or_a_short_file_are_refused() {
    refused(
        "t,theta,phi\n0,0,0\n1,1,1\n2,4,8\n",
        None,
        None,
        "3 data rows; at least 4 are needed",
    );
    refused("t,theta,phi\n", None, None, "0 data rows");
    // The run is 0..3 s: a file from 0.5 s or to 2.5 s does not cover it.
    refused(
        "t,theta,phi\n0.5,0,0\n1,1,1\n2,4,8\n3,9,27\n",
        Some(2),
        None,
        "the file starts at t = 0.5 s, after the run's start: the run needs t = 0 s to 3 s",
    );
    refused(
        "t,theta,phi\n0,0,0\n1,1,1\n2,4,8\n2.5,9,27\n",
        Some(5),
        None,
        "the file ends at t = 2.5 s, before the run's end",
    );
    // Within 1e-9 of the duration at the ends is enough.
    load_text("t,theta,phi\n2e-9,0,0\n1,1,1\n2,4,8\n2.999999998,9,27\n").unwrap();
    load_text("t,theta,phi\n4e-9,0,0\n1,1,1\n2,4,8\n3,9,27\n").unwrap_err();
}

#[test]
fn anything_but_a_regular_file_is_refused_without_blocking() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo.csv");
    let c = std::ffi::CString::new(fifo.as_os_str().as_encoded_bytes()).unwrap();
    // SAFETY: a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    let socket = dir.path().join("socket.csv");
    let _listener = std::os::unix::net::UnixListener::bind(&socket).unwrap();
    for path in [dir.path(), &fifo, &socket, Path::new("/dev/null")] {
        let e = load(
            &request(path, TimeVar::T, Angles::Rad, 1.0),
            |k| k as f64,
            4,
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "runs/x.csv: not a regular file (a folder, device, FIFO or socket); give a CSV file"
        );
    }
    let e = load(
        &request(&dir.path().join("none.csv"), TimeVar::T, Angles::Rad, 1.0),
        |k| k as f64,
        4,
    )
    .unwrap_err();
    assert!(e.message.starts_with("cannot open it: No such file"), "{e}");
}

#[test]
fn a_file_over_the_limit_is_refused_by_its_size() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("big.csv");
    // Sparse: no disk used.
    std::fs::File::create(&path)
        .unwrap()
        .set_len(MAX_BYTES + 1)
        .unwrap();
    let e = load(
        &request(&path, TimeVar::T, Angles::Rad, 1.0),
        |k| k as f64,
        4,
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "runs/x.csv: 536870913 bytes or more; an imported trajectory may hold at most \
         536870912 bytes (512 MiB)"
    );
}

#[test]
fn the_hash_is_sha256_of_the_bytes() {
    // FIPS 180-2's example, through the reader that hashes on the way.
    let mut r = super::read::hashing(&b"abc"[..]);
    let mut sink = Vec::new();
    r.read_to_end(&mut sink).unwrap();
    assert_eq!(
        super::read::digest(r),
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    );
    // And of a whole file as `load` streams it (sha256sum's digest of GOOD).
    let r = load_text(GOOD).unwrap();
    assert_eq!(
        r.sha256,
        "749cc8a614326122e5f6ce97f691cfe92ebe09c8f3a66ea093672ce3ae2c974b"
    );
    assert_eq!((r.bytes, r.rows), (GOOD.len() as u64, 4));
}

/// The smooth test motion: theta = sin(3t) + 0.2 cos(7t), phi = 0.8 sin(2t + 0.5) - 0.3 cos(5t),
/// with their rates.
fn motion(t: f64) -> [f64; 4] {
    [
        (3.0 * t).sin() + 0.2 * (7.0 * t).cos(),
        0.8 * (2.0 * t + 0.5).sin() - 0.3 * (5.0 * t).cos(),
        3.0 * (3.0 * t).cos() - 1.4 * (7.0 * t).sin(),
        1.6 * (2.0 * t + 0.5).cos() + 1.5 * (5.0 * t).sin(),
    ]
}

/// `motion` sampled at `rows` times `k h` as a CSV, in the given units, with rates or not.
fn csv_of(h: f64, rows: usize, time: TimeVar, angles: Angles, omega: f64, rates: bool) -> String {
    let a = if angles == Angles::Deg {
        180.0 / std::f64::consts::PI
    } else {
        1.0
    };
    let (tmul, rmul) = match time {
        TimeVar::T => (1.0, a),
        TimeVar::Tau => (omega, a / omega),
    };
    let mut out = format!(
        "{},theta,phi{}\n",
        if time == TimeVar::T { "t" } else { "tau" },
        if rates { ",theta_dot,phi_dot" } else { "" }
    );
    for k in 0..rows {
        let t = k as f64 * h;
        let s = motion(t);
        out += &format!("{},{},{}", t * tmul, s[0] * a, s[1] * a);
        if rates {
            out += &format!(",{},{}", s[2] * rmul, s[3] * rmul);
        }
        out.push('\n');
    }
    out
}

fn load_csv(
    text: &str,
    time: TimeVar,
    angles: Angles,
    omega: f64,
    grid: impl Fn(usize) -> f64,
    n: usize,
) -> Imported {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("x.csv");
    std::fs::write(&path, text).unwrap();
    load(&request(&path, time, angles, omega), grid, n).unwrap()
}

#[test]
fn an_exact_grid_passes_the_values_through_bit_for_bit() {
    // File every 0.01 s, grid every 0.02 s and every 0.01 s: every grid time is a file time.
    let text = csv_of(0.01, 1001, TimeVar::T, Angles::Rad, 1.0, true);
    for step in [1, 2] {
        let r = load_csv(
            &text,
            TimeVar::T,
            Angles::Rad,
            1.0,
            |k| (k * step) as f64 * 0.01,
            1000 / step + 1,
        );
        assert_eq!(r.method, Method::Exact);
        assert_eq!(r.estimate, [0.0; 4]);
        for (k, s) in r.states.iter().enumerate() {
            let want = motion((k * step) as f64 * 0.01);
            // The file holds `{}` of each value, which parses back to the same bits.
            for q in 0..4 {
                assert_eq!(s[q].to_bits(), want[q].to_bits(), "sample {k} quantity {q}");
            }
        }
    }
    // Without rates: the values still pass through; the rates are the spline's slopes.
    let text = csv_of(0.01, 1001, TimeVar::T, Angles::Rad, 1.0, false);
    let r = load_csv(
        &text,
        TimeVar::T,
        Angles::Rad,
        1.0,
        |k| k as f64 * 0.02,
        501,
    );
    assert_eq!((r.method, r.rates_given), (Method::Exact, false));
    assert_eq!(&r.estimate[..2], &[0.0, 0.0]);
    for (k, s) in r.states.iter().enumerate() {
        let want = motion(k as f64 * 0.02);
        assert_eq!(
            (s[0].to_bits(), s[1].to_bits()),
            (want[0].to_bits(), want[1].to_bits())
        );
        for q in 2..4 {
            assert!((s[q] - want[q]).abs() <= r.estimate[q], "rate {q} at {k}");
        }
    }
}

#[test]
fn degrees_and_tau_are_converted_with_their_rates() {
    let omega = 7.5;
    let grid = |k: usize| k as f64 * 0.013;
    let base = load_csv(
        &csv_of(0.01, 1001, TimeVar::T, Angles::Rad, 1.0, true),
        TimeVar::T,
        Angles::Rad,
        1.0,
        grid,
        700,
    );
    assert_eq!(base.method, Method::Hermite);
    for (time, angles) in [
        (TimeVar::T, Angles::Deg),
        (TimeVar::Tau, Angles::Rad),
        (TimeVar::Tau, Angles::Deg),
    ] {
        let text = csv_of(0.01, 1001, time, angles, omega, true);
        let r = load_csv(&text, time, angles, omega, grid, 700);
        assert_eq!(r.method, Method::Hermite);
        for (a, b) in r.states.iter().zip(&base.states) {
            for q in 0..4 {
                assert!(
                    (a[q] - b[q]).abs() < 1e-12 * (1.0 + b[q].abs()),
                    "{time:?} {angles:?} {q}: {a:?} vs {b:?}"
                );
            }
        }
        for q in 0..4 {
            assert!((r.estimate[q] - base.estimate[q]).abs() <= 1e-6 * base.estimate[q] + 1e-15);
        }
    }
    // And against the motion itself: theta in degrees per tau read back in rad/s.
    let text = csv_of(0.01, 1001, TimeVar::Tau, Angles::Deg, omega, true);
    let r = load_csv(
        &text,
        TimeVar::Tau,
        Angles::Deg,
        omega,
        |k| k as f64 * 0.01,
        1001,
    );
    assert_eq!(r.method, Method::Exact);
    for (k, s) in r.states.iter().enumerate() {
        let want = motion(k as f64 * 0.01);
        for q in 0..4 {
            assert!((s[q] - want[q]).abs() < 1e-13, "{k} {q}");
        }
    }
}

/// The largest actual error and the estimate of each quantity, `motion` sampled every `h` on
/// 0..10 s and resampled onto `grid`.
fn trial(
    h: f64,
    rates: bool,
    grid: &dyn Fn(usize) -> f64,
    n: usize,
) -> (Method, [f64; 4], [f64; 4]) {
    let rows = (10.0 / h).round() as usize + 1;
    let t: Vec<f64> = (0..rows).map(|k| k as f64 * h).collect();
    let col = |q: usize| t.iter().map(|&t| motion(t)[q]).collect::<Vec<f64>>();
    let cols: Vec<Vec<f64>> = (0..4).map(col).collect();
    let knots = Knots {
        t: &t,
        angles: [&cols[0], &cols[1]],
        rates: rates.then(|| [cols[2].as_slice(), cols[3].as_slice()]),
    };
    let r = resample(&knots, grid, n, 1e-8);
    let mut actual = [0.0f64; 4];
    for (k, s) in r.states.iter().enumerate() {
        let want = motion(grid(k));
        for q in 0..4 {
            actual[q] = actual[q].max((s[q] - want[q]).abs());
        }
    }
    (r.method, actual, r.estimate)
}

/// A grid's times.
type Grid = Box<dyn Fn(usize) -> f64>;

#[test]
fn every_estimate_bounds_the_actual_error() {
    // Files every h and (the same data at every second point) every 2h; grids at quarter,
    // half and tenth phases of the file's step, at an unrelated step, and on every second row.
    let mut worst: std::collections::BTreeMap<String, f64> = Default::default();
    for h in [0.1, 0.05, 0.025] {
        let grids: Vec<(&str, Grid, usize)> = vec![
            (
                "phase 1/2",
                Box::new(move |k| (k as f64 + 0.5) * h),
                (10.0 / h) as usize - 1,
            ),
            (
                "phase 1/4",
                Box::new(move |k| (k as f64 + 0.25) * h),
                (10.0 / h) as usize - 1,
            ),
            (
                "phase 1/10",
                Box::new(move |k| (k as f64 + 0.1) * h),
                (10.0 / h) as usize - 1,
            ),
            (
                "step 0.37h",
                Box::new(move |k| k as f64 * 0.37 * h),
                (10.0 / (0.37 * h)) as usize,
            ),
            (
                "every 2nd row",
                Box::new(move |k| k as f64 * 2.0 * h),
                (5.0 / h) as usize + 1,
            ),
        ];
        for rates in [false, true] {
            for (name, grid, n) in &grids {
                let (method, actual, estimate) = trial(h, rates, grid, *n);
                for q in 0..4 {
                    if estimate[q] == 0.0 {
                        // Exact with the file's own values: no error to estimate.
                        assert_eq!(actual[q], 0.0);
                        continue;
                    }
                    let ratio = actual[q] / estimate[q];
                    assert!(
                        ratio <= 1.0,
                        "h {h}, {name}, {method}, quantity {q}: actual {:e} > estimate {:e}",
                        actual[q],
                        estimate[q]
                    );
                    let key = format!("{method} q{q}");
                    let w = worst.entry(key).or_default();
                    *w = w.max(ratio);
                }
            }
        }
    }
    // `cargo test --release --lib import -- --nocapture` shows them.
    for (k, r) in &worst {
        println!("largest actual/estimate, {k}: {r:.3}");
    }
}

#[test]
fn the_errors_fall_at_the_expected_orders() {
    // A dense grid at no particular phase; h halved from 0.05 to 0.025.
    let grid = |k: usize| k as f64 * 0.00731;
    let n = (10.0 / 0.00731) as usize;
    let order = |rates: bool| {
        let (_, coarse, _) = trial(0.05, rates, &grid, n);
        let (_, fine, _) = trial(0.025, rates, &grid, n);
        let p: Vec<f64> = (0..4).map(|q| (coarse[q] / fine[q]).log2()).collect();
        println!("orders (theta, phi, theta_dot, phi_dot), rates given {rates}: {p:.2?}");
        p
    };
    let spline = order(false);
    for q in 0..2 {
        assert!((3.6..4.4).contains(&spline[q]), "spline values: {spline:?}");
        assert!(
            (2.6..3.4).contains(&spline[q + 2]),
            "spline derivative: {spline:?}"
        );
    }
    let hermite = order(true);
    for q in 0..2 {
        assert!(
            (3.6..4.4).contains(&hermite[q]),
            "Hermite values: {hermite:?}"
        );
        // The rate spline's phi_dot error falls faster than h^4 at these steps (4.6): not
        // yet asymptotic, and never slower.
        assert!(
            (3.6..5.0).contains(&hermite[q + 2]),
            "rate spline: {hermite:?}"
        );
    }
}

#[test]
fn a_file_through_load_is_interpolated_within_its_estimate() {
    // 0.05 s rows, the grid every 0.013 s: end to end, with and without rates.
    for rates in [false, true] {
        let text = csv_of(0.05, 201, TimeVar::T, Angles::Rad, 1.0, rates);
        let r = load_csv(
            &text,
            TimeVar::T,
            Angles::Rad,
            1.0,
            |k| k as f64 * 0.013,
            770,
        );
        assert_eq!(
            r.method,
            if rates {
                Method::Hermite
            } else {
                Method::Spline
            }
        );
        assert_eq!((r.rows, r.rates_given), (201, rates));
        for (k, s) in r.states.iter().enumerate() {
            let want = motion(k as f64 * 0.013);
            for q in 0..4 {
                assert!((s[q] - want[q]).abs() <= r.estimate[q], "{rates} {k} {q}");
            }
        }
        assert!(!r.estimate_method.is_empty());
    }
}

/// Arrays from memory go through the same checks and resampling as a file of the same
/// numbers: the file's parser is the independent path (every number written in Rust's
/// shortest round-trip form, so both hold the same f64s).
#[test]
fn arrays_and_a_file_of_the_same_numbers_import_alike() {
    let n = 40;
    let t: Vec<f64> = (0..n).map(|k| 0.37 * k as f64 / 3.0).collect();
    let theta: Vec<f64> = t.iter().map(|t| (1.3 * t).sin()).collect();
    let phi: Vec<f64> = t.iter().map(|t| 0.2 * (0.7 * t).cos()).collect();
    let td: Vec<f64> = t.iter().map(|t| 1.3 * (1.3 * t).cos()).collect();
    let pd: Vec<f64> = t.iter().map(|t| -0.14 * (0.7 * t).sin()).collect();
    let grid = |k: usize| 0.1 * k as f64;
    let samples = 40;
    for (time, angles, rates) in [
        (TimeVar::T, Angles::Rad, false),
        (TimeVar::T, Angles::Rad, true),
        (TimeVar::Tau, Angles::Deg, true),
    ] {
        let omega = 2.0;
        let head = match time {
            TimeVar::T => "t",
            TimeVar::Tau => "tau",
        };
        let mut text = format!(
            "{head},theta,phi{}\n",
            if rates { ",theta_dot,phi_dot" } else { "" }
        );
        for k in 0..n {
            text += &format!("{:?},{:?},{:?}", t[k], theta[k], phi[k]);
            if rates {
                text += &format!(",{:?},{:?}", td[k], pd[k]);
            }
            text += "\n";
        }
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.csv");
        std::fs::write(&path, &text).unwrap();
        // In tau, the file's times are w t: the grid must be inside w t's span.
        let scale = if time == TimeVar::Tau {
            1.0 / omega
        } else {
            1.0
        };
        let on = |k: usize| grid(k) * scale;
        let file = load(&request(&path, time, angles, omega), on, samples).unwrap();
        let arrays = Arrays {
            time: &t,
            theta: &theta,
            phi: &phi,
            rates: rates.then_some([td.as_slice(), pd.as_slice()]),
        };
        let got = from_arrays(&arrays, "<arrays>", time, angles, omega, on, samples).unwrap();
        assert_eq!(got.states, file.states, "{time:?} {angles:?} {rates}");
        assert_eq!(got.estimate, file.estimate);
        assert_eq!(got.method, file.method);
        assert_eq!((got.rows, got.rates_given), (file.rows, file.rates_given));
        assert_eq!(got.bytes, 8 * n as u64 * if rates { 5 } else { 3 });
        assert_eq!(got.sha256.len(), 64);
    }
}

#[test]
fn arrays_are_refused_naming_the_column_and_index() {
    let t = [0.0, 1.0, 2.0, 3.0];
    let ok = [0.0, 1.0, 4.0, 9.0];
    let refuse = |time: &[f64], theta: &[f64], rates: Option<[&[f64]; 2]>| {
        let a = Arrays {
            time,
            theta,
            phi: &ok[..theta.len()],
            rates,
        };
        from_arrays(
            &a,
            "<arrays>",
            TimeVar::T,
            Angles::Rad,
            1.0,
            |k| k as f64,
            4,
        )
        .expect_err("refused")
        .message
    };
    assert_eq!(
        refuse(&[0.0, 1.0, 1.0, 3.0], &ok, None),
        "`t[2]` = 1 does not follow `t[1]` = 1: times must increase strictly"
    );
    assert_eq!(
        refuse(&t, &[0.0, f64::INFINITY, 4.0, 9.0], None),
        "`theta[1]` = inf is not a finite number"
    );
    assert_eq!(
        refuse(&t, &ok[..3], None),
        "`theta` has 3 values but `t` has 4: every column needs one value a sample"
    );
    assert!(refuse(&t[..3], &ok[..3], Some([&ok[..3], &ok[..3]])).contains("3 data rows"));
    assert!(refuse(&[0.0, 1.0, 2.0, 2.5], &ok, None).contains("before the run's end"));
}
