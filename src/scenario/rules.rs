//! The rules every validator shares: one [`Check`] per file, whose helpers turn a value that
//! breaks a rule into an [`InputError::Invalid`] naming the file, the key path, the value and
//! the rule.

use std::fmt::Display;

use crate::error::InputError;

/// How close to an integer sample/dt and duration/sample must be, relative.
pub const MULTIPLE_TOL: f64 = 1e-9;

/// A number as a message shows it: as written for everyday sizes, in exponent form for very
/// small or large ones (`1e-300`, not three hundred zeros).
pub fn num(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e15).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

pub struct Check<'a> {
    pub file: &'a str,
}

impl Check<'_> {
    pub fn invalid(&self, key: &str, value: impl Display, rule: impl Into<String>) -> InputError {
        InputError::Invalid {
            file: self.file.to_string(),
            key: key.to_string(),
            value: value.to_string(),
            rule: rule.into(),
        }
    }

    pub fn finite(&self, key: &str, v: f64) -> Result<f64, InputError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.invalid(key, num(v), "must be a finite number"))
        }
    }

    pub fn positive(&self, key: &str, v: f64) -> Result<f64, InputError> {
        if self.finite(key, v)? > 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(key, num(v), "must be > 0"))
        }
    }

    pub fn non_negative(&self, key: &str, v: f64) -> Result<f64, InputError> {
        if self.finite(key, v)? >= 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(key, num(v), "must be >= 0"))
        }
    }

    pub fn point(&self, key: &str, p: [f64; 2]) -> Result<[f64; 2], InputError> {
        for v in p {
            if !v.is_finite() {
                return Err(self.invalid(key, format!("[{}, {}]", p[0], p[1]), "must be finite"));
            }
        }
        Ok(p)
    }

    /// `n` when `numerator / denominator` is a whole number n >= 1 to MULTIPLE_TOL.
    pub fn whole_ratio(&self, numerator: f64, denominator: f64) -> Option<f64> {
        let r = numerator / denominator;
        let n = r.round();
        (n >= 1.0 && (r - n).abs() <= MULTIPLE_TOL * r).then_some(n)
    }

    /// A non-empty list without repeats.
    pub fn distinct<T: PartialEq + Display>(
        &self,
        key: &str,
        items: &[T],
    ) -> Result<(), InputError> {
        if items.is_empty() {
            return Err(self.invalid(key, "[]", "must name at least one"));
        }
        for (i, item) in items.iter().enumerate() {
            if items[..i].contains(item) {
                return Err(self.invalid(
                    &format!("{key}[{i}]"),
                    format!("\"{item}\""),
                    "is listed twice",
                ));
            }
        }
        Ok(())
    }
}
