//! STUB (replaced by the import branch).
use crate::spec::TimeGrid;
use std::path::Path;
pub enum TimeVar {
    T,
    Tau,
}
pub enum Angles {
    Rad,
    Deg,
}
pub struct Columns<'a> {
    pub time: &'a str,
    pub theta: &'a str,
    pub phi: &'a str,
    pub theta_dot: &'a str,
    pub phi_dot: &'a str,
}
pub struct Request<'a> {
    pub path: &'a Path,
    pub shown: &'a str,
    pub key: &'a str,
    pub time: TimeVar,
    pub columns: Columns<'a>,
    pub angles: Angles,
    pub omega: f64,
}
pub struct ImportError {
    pub file: String,
    pub line: Option<u64>,
    pub column: Option<u64>,
    pub message: String,
}
pub enum Method {
    Exact,
    Hermite,
    Spline,
}
pub struct Imported {
    pub sha256: String,
    pub bytes: u64,
    pub rows: u64,
    pub rates_given: bool,
    pub method: Method,
    pub states: Vec<[f64; 4]>,
    pub estimate: [f64; 4],
    pub estimate_method: &'static str,
}
pub fn load(_r: &Request, _g: &TimeGrid) -> Result<Imported, ImportError> {
    todo!()
}
