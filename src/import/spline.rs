//! The not-a-knot cubic spline and the cubic Hermite evaluation it is written in, done here in
//! a few lines rather than taken from a crate: the formulation is MATLAB's `spline.m` (the
//! slopes at the knots solve one tridiagonal system whose first and last rows are the
//! not-a-knot conditions), solved by the Thomas algorithm, and the spline is then evaluated as
//! the cubic Hermite interpolant with those slopes. The same evaluation serves the Hermite
//! interpolation with the file's own rates: only the slopes differ. Knots must increase
//! strictly (the reader checks it).

/// The slopes at the knots `x` of the not-a-knot cubic spline through `(x, y)`, as MATLAB's
/// `spline.m` computes them: with 2 knots the line, with 3 the parabola through them, with 4
/// or more the tridiagonal system
///
/// - row 0: `h1 m0 + (h0 + h1) m1 = ((3 h0 + 2 h1) h1 d0 + h0^2 d1) / (h0 + h1)`
/// - row i: `h_i m_{i-1} + 2 (h_{i-1} + h_i) m_i + h_{i-1} m_{i+1} = 3 (h_i d_{i-1} + h_{i-1} d_i)`
/// - row n-1: its mirror image,
///
/// (`h_i` the knot spacings, `d_i` the divided differences; the end rows are the continuity
/// of the third derivative at the second and the last-but-one knot, with the neighbouring
/// interior row eliminated), solved by the Thomas algorithm. The end rows are not diagonally
/// dominant, but the first elimination leaves `h0 + h1 > 0` on the diagonal and the interior
/// rows are, so no pivoting is needed. Uses one scratch vector of `n` besides the result.
pub fn not_a_knot_slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    assert!(n >= 2 && y.len() == n, "a spline needs two knots or more");
    let h = |i: usize| x[i + 1] - x[i];
    let d = |i: usize| (y[i + 1] - y[i]) / h(i);
    if n == 2 {
        return vec![d(0); 2];
    }
    if n == 3 {
        let c = (d(1) - d(0)) / (h(0) + h(1));
        return vec![d(0) - c * h(0), d(0) + c * h(0), d(1) + c * h(1)];
    }
    // Row i as (sub, diag, sup, rhs).
    let row = |i: usize| -> (f64, f64, f64, f64) {
        if i == 0 {
            let (h0, h1) = (h(0), h(1));
            let rhs = ((3.0 * h0 + 2.0 * h1) * h1 * d(0) + h0 * h0 * d(1)) / (h0 + h1);
            (0.0, h1, h0 + h1, rhs)
        } else if i == n - 1 {
            let (ha, hb) = (h(n - 3), h(n - 2));
            let rhs = (hb * hb * d(n - 3) + (2.0 * ha + 3.0 * hb) * ha * d(n - 2)) / (ha + hb);
            (ha + hb, ha, 0.0, rhs)
        } else {
            let (ha, hb) = (h(i - 1), h(i));
            (hb, 2.0 * (ha + hb), ha, 3.0 * (hb * d(i - 1) + ha * d(i)))
        }
    };
    // Thomas: forward sweep into (c', d'), d' kept in `m`, then back substitution.
    let mut c = vec![0.0; n];
    let mut m = vec![0.0; n];
    let (_, b0, c0, r0) = row(0);
    c[0] = c0 / b0;
    m[0] = r0 / b0;
    for i in 1..n {
        let (a, b, sup, r) = row(i);
        let w = b - a * c[i - 1];
        c[i] = sup / w;
        m[i] = (r - a * m[i - 1]) / w;
    }
    for i in (0..n - 1).rev() {
        m[i] -= c[i] * m[i + 1];
    }
    m
}

/// A piecewise cubic in Hermite form: values `y` and slopes `m` at the knots `x`. Between two
/// knots it is the cubic with those end values and slopes; before the first and after the last
/// knot it continues the end cubics.
#[derive(Clone, Copy)]
pub struct Cubic<'a> {
    pub x: &'a [f64],
    pub y: &'a [f64],
    pub m: &'a [f64],
}

impl Cubic<'_> {
    /// The value and the slope at `t` on interval `i` (`x[i]..x[i+1]`), in the local power
    /// form `y_i + u (m_i + u (c2 + u c3))`, `u = t - x_i`, which is exact at `u = 0`.
    pub fn eval(&self, i: usize, t: f64) -> (f64, f64) {
        let h = self.x[i + 1] - self.x[i];
        let d = (self.y[i + 1] - self.y[i]) / h;
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let c2 = (3.0 * d - 2.0 * m0 - m1) / h;
        let c3 = (m0 + m1 - 2.0 * d) / (h * h);
        let u = t - self.x[i];
        (
            self.y[i] + u * (m0 + u * (c2 + u * c3)),
            m0 + u * (2.0 * c2 + 3.0 * u * c3),
        )
    }
}

/// Finds the interval of each of a nondecreasing run of times by moving a pointer forward: the
/// grid's times increase, so locating all of them costs one pass over the knots. A time
/// earlier than the last one found starts a binary search instead, so any order is correct.
pub struct Cursor {
    i: usize,
}

impl Cursor {
    pub fn new() -> Self {
        Cursor { i: 0 }
    }

    /// The interval `i` (`0..x.len() - 1`) with `x[i] <= t < x[i+1]`, the first interval for
    /// `t < x[0]` and the last for `t >= x[n-1]`.
    pub fn locate(&mut self, x: &[f64], t: f64) -> usize {
        let last = x.len() - 2;
        if t < x[self.i] {
            self.i = x.partition_point(|&k| k <= t).saturating_sub(1).min(last);
            return self.i;
        }
        while self.i < last && x[self.i + 1] <= t {
            self.i += 1;
        }
        self.i
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval_at(x: &[f64], y: &[f64], m: &[f64], t: f64) -> (f64, f64) {
        let mut c = Cursor::new();
        Cubic { x, y, m }.eval(c.locate(x, t), t)
    }

    #[test]
    fn a_cubic_is_reproduced_exactly_on_uneven_knots() {
        // Not-a-knot is exact for cubics: the whole spline is the one cubic.
        let p = |t: f64| 1.0 - 2.0 * t + 0.5 * t * t - 0.3 * t * t * t;
        let dp = |t: f64| -2.0 + t - 0.9 * t * t;
        let x = [0.0, 0.3, 1.1, 1.5, 2.6, 3.0];
        let y: Vec<f64> = x.iter().map(|&t| p(t)).collect();
        let m = not_a_knot_slopes(&x, &y);
        for (&t, &mi) in x.iter().zip(&m) {
            assert!(
                (mi - dp(t)).abs() < 1e-12,
                "slope at {t}: {mi} vs {}",
                dp(t)
            );
        }
        for t in [0.05, 0.7, 1.3, 2.0, 2.9] {
            let (v, s) = eval_at(&x, &y, &m, t);
            assert!((v - p(t)).abs() < 1e-12 && (s - dp(t)).abs() < 1e-12);
        }
    }

    #[test]
    fn few_knots_give_the_line_and_the_parabola() {
        let m = not_a_knot_slopes(&[0.0, 2.0], &[1.0, 5.0]);
        assert_eq!(m, vec![2.0, 2.0]);
        // y = t^2 through 0, 1, 3: slopes 2t.
        let m = not_a_knot_slopes(&[0.0, 1.0, 3.0], &[0.0, 1.0, 9.0]);
        for (mi, want) in m.iter().zip([0.0, 2.0, 6.0]) {
            assert!((mi - want).abs() < 1e-14);
        }
    }

    #[test]
    fn the_slopes_make_a_c2_spline_with_no_knot_at_the_second_and_last_but_one() {
        // What spline.m's system states: the second derivative is continuous at every interior
        // knot, and the third at x1 and x_{n-2} (there the two cubics are one).
        let x = [0.0, 0.4, 1.0, 1.7, 2.0, 3.1, 3.5];
        let y = [0.0, 1.0, -0.5, 2.0, 1.0, 0.3, -1.0];
        let m = not_a_knot_slopes(&x, &y);
        // On interval i: second derivative at its ends, third derivative.
        let parts = |i: usize| {
            let h = x[i + 1] - x[i];
            let d = (y[i + 1] - y[i]) / h;
            let c2 = (3.0 * d - 2.0 * m[i] - m[i + 1]) / h;
            let c3 = (m[i] + m[i + 1] - 2.0 * d) / (h * h);
            (2.0 * c2, 2.0 * c2 + 6.0 * c3 * h, 6.0 * c3)
        };
        for i in 1..x.len() - 1 {
            let (left, right) = (parts(i - 1).1, parts(i).0);
            assert!(
                (left - right).abs() < 1e-11,
                "y'' jumps at x{i}: {left} vs {right}"
            );
        }
        let n = x.len();
        assert!((parts(0).2 - parts(1).2).abs() < 1e-10);
        assert!((parts(n - 3).2 - parts(n - 2).2).abs() < 1e-10);
    }

    #[test]
    fn the_cursor_finds_every_interval_forwards_and_back() {
        let x = [0.0, 1.0, 2.0, 4.0];
        let mut c = Cursor::new();
        let got: Vec<usize> = [-1.0, 0.0, 0.5, 1.0, 3.9, 4.0, 9.0, 0.2, 2.5]
            .iter()
            .map(|&t| c.locate(&x, t))
            .collect();
        assert_eq!(got, vec![0, 0, 0, 1, 2, 2, 2, 0, 2]);
    }
}
