//! Samples as CSV, written as they arrive: `t,theta,phi,theta_dot,phi_dot` (s, rad, rad,
//! rad/s, rad/s) then the solver's diagnostics (`tension` N, `energy_residual` J, `drift` m,
//! `slack` 0/1, whichever it provides). Numbers are written in ryu's shortest round-trip form
//! (`0.05`, `2.0914661524395018e-16`), so each parses back to the same f64.

use std::io::Write;

use crate::solvers::{Sample, Samples};
use crate::spec::Quantity;

/// A [`Samples`] sink writing one CSV row per sample into `W`; the header (which diagnostic
/// columns) follows the first sample. The first write error stops the writing and is kept for
/// [`Csv::finish`].
pub struct Csv<W: Write> {
    out: W,
    started: bool,
    line: Vec<u8>,
    error: Option<std::io::Error>,
}

impl<W: Write> Csv<W> {
    pub fn new(out: W) -> Csv<W> {
        Csv {
            out,
            started: false,
            line: Vec::with_capacity(256),
            error: None,
        }
    }

    /// Flushes and hands back the writer, or the first error.
    pub fn finish(mut self) -> std::io::Result<W> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.out.flush()?;
        Ok(self.out)
    }

    fn write(&mut self, s: &Sample) -> std::io::Result<()> {
        let line = &mut self.line;
        line.clear();
        if !self.started {
            self.started = true;
            line.extend_from_slice(b"t");
            for q in Quantity::ALL {
                line.push(b',');
                line.extend_from_slice(q.name().as_bytes());
            }
            for (name, present) in [
                ("tension", s.tension.is_some()),
                ("energy_residual", s.energy_residual.is_some()),
                ("drift", s.drift.is_some()),
                ("slack", s.slack.is_some()),
            ] {
                if present {
                    line.push(b',');
                    line.extend_from_slice(name.as_bytes());
                }
            }
            line.push(b'\n');
        }
        let mut buf = ryu::Buffer::new();
        line.extend_from_slice(buf.format(s.t).as_bytes());
        let slack = s.slack.map(|b| f64::from(u8::from(b)));
        for v in s
            .state
            .iter()
            .copied()
            .chain(s.tension)
            .chain(s.energy_residual)
            .chain(s.drift)
            .chain(slack)
        {
            line.push(b',');
            line.extend_from_slice(buf.format(v).as_bytes());
        }
        line.push(b'\n');
        self.out.write_all(line)
    }
}

impl<W: Write> Samples for Csv<W> {
    fn push(&mut self, s: &Sample) {
        if self.error.is_none()
            && let Err(e) = self.write(s)
        {
            self.error = Some(e);
        }
    }
}
