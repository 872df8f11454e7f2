//! One style per solver, fixed for the whole project: colour, dash pattern, line width and
//! drawing order. Every figure, every legend and the animation take a solver's look from
//! here, so a colour means the same solver everywhere. The reference is drawn last, thin and
//! black, on top of whatever coincides with it; solvers expected to coincide with it (rk4,
//! the f64 engine formulations) are drawn wider and dashed beneath it, so that they stay
//! visible where they agree.

use crate::spec::SolverId;

/// How one curve is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Style {
    /// Stroke colour (r, g, b); unique per solver, so that a figure's dashes can be attached
    /// by colour (`plot::svg`).
    pub rgb: (u8, u8, u8),
    /// SVG `stroke-dasharray` (px on, px off, ...); `None` draws solid.
    pub dash: Option<&'static str>,
    /// Stroke width, px.
    pub width: u32,
    /// Curves are drawn in increasing `layer`: the reference has the highest.
    pub layer: u8,
}

impl Style {
    /// The `rgb(r,g,b)` CSS colour.
    pub fn css(&self) -> String {
        format!("rgb({},{},{})", self.rgb.0, self.rgb.1, self.rgb.2)
    }

    /// The `#RRGGBB` form plotters writes into SVG strokes.
    pub fn hex(&self) -> String {
        format!("#{:02X}{:02X}{:02X}", self.rgb.0, self.rgb.1, self.rgb.2)
    }
}

/// The style of `id`. The registry is matched exhaustively, so a new solver must be given one.
pub fn of(id: SolverId) -> Style {
    let s = |rgb, dash, width, layer| Style {
        rgb,
        dash,
        width,
        layer,
    };
    match id {
        SolverId::Reference => s((0, 0, 0), None, 1, 9),
        SolverId::Rk4 => s((31, 119, 180), Some("9 5"), 4, 1),
        SolverId::PaperOde => s((214, 39, 40), None, 2, 5),
        SolverId::PaperOdeConsistent => s((227, 119, 194), Some("6 4"), 3, 2),
        SolverId::RapierDistance => s((44, 160, 44), None, 4, 0),
        SolverId::RapierRope => s((255, 127, 14), Some("12 6"), 3, 3),
        SolverId::RapierMultibody => s((148, 103, 189), Some("3 3"), 3, 3),
        SolverId::RapierDistanceF32 => s((110, 130, 20), Some("2 4"), 2, 4),
        SolverId::RapierRopeF32 => s((23, 170, 190), Some("8 3 2 3"), 2, 4),
        SolverId::RapierMultibodyF32 => s((140, 86, 75), Some("1 3"), 2, 4),
        SolverId::Box2dDistance => s((0, 90, 50), Some("5 2"), 3, 3),
        SolverId::Box2dRope => s((180, 80, 0), Some("2 2"), 3, 3),
        SolverId::MujocoRk4 => s((90, 40, 140), Some("7 3 1 3"), 3, 3),
        SolverId::MujocoEuler => s((170, 60, 120), Some("4 4"), 2, 4),
        SolverId::SeriesPrinted => s((120, 120, 120), None, 2, 6),
        SolverId::SeriesCorrected => s((200, 150, 0), Some("10 4"), 2, 7),
        SolverId::SeriesSmallForcing => s((0, 110, 120), Some("4 2 1 2"), 2, 8),
        SolverId::Formula(_) => s(user_rgb(id), Some("6 2 1 2"), 3, 8),
        SolverId::Imported(_) => s(user_rgb(id), Some("1 2"), 3, 3),
    }
}

/// A user-named solver's colour: its hue from an FNV-1a hash of its id (so the same id has
/// the same colour in every figure, run and build), saturated and dark enough to read on
/// white. Two ids share a colour only if their hashes agree in 16 bits.
fn user_rgb(id: SolverId) -> (u8, u8, u8) {
    let hash = id.as_str().bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    let hue = (hash & 0xffff) as f64 / 65536.0 * 6.0;
    let (value, saturation) = (0.72, 0.85);
    let chroma = value * saturation;
    let x = chroma * (1.0 - (hue % 2.0 - 1.0).abs());
    let (r, g, b) = match hue as u32 {
        0 => (chroma, x, 0.0),
        1 => (x, chroma, 0.0),
        2 => (0.0, chroma, x),
        3 => (0.0, x, chroma),
        4 => (x, 0.0, chroma),
        _ => (chroma, 0.0, x),
    };
    let m = value - chroma;
    let byte = |c: f64| ((c + m) * 255.0).round() as u8;
    (byte(r), byte(g), byte(b))
}

/// Styles for curves that are not solvers (the setup drawing, study plots), distinct from
/// every solver colour.
pub fn plain(i: usize) -> Style {
    const RGB: [(u8, u8, u8); 5] = [
        (60, 60, 60),
        (30, 90, 200),
        (200, 40, 100),
        (20, 140, 90),
        (150, 90, 10),
    ];
    Style {
        rgb: RGB[i % RGB.len()],
        dash: None,
        width: 2,
        layer: 0,
    }
}
