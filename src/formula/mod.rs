//! STUB (replaced by the formula branch).
use crate::model::Params;
pub struct Source<'a> {
    pub key: &'a str,
    pub theta: &'a str,
    pub phi: &'a str,
    pub theta_dot: Option<&'a str>,
    pub phi_dot: Option<&'a str>,
    pub lets: &'a [(String, String)],
}
#[derive(Clone, Debug)]
pub struct Formula;
#[derive(Clone, Debug, PartialEq)]
pub struct FormulaError {
    pub key: String,
    pub column: Option<usize>,
    pub message: String,
}
pub struct Bound;
#[derive(Clone, Debug, PartialEq)]
pub struct NonFinite {
    pub quantity: String,
    pub value: f64,
}
impl Formula {
    pub fn compile(_s: &Source) -> Result<Formula, FormulaError> {
        todo!()
    }
    pub fn bind(&self, _p: &Params) -> Bound {
        todo!()
    }
    pub fn variables() -> &'static [&'static str] {
        &[]
    }
}
impl Bound {
    pub fn state(&mut self, _t: f64) -> Result<[f64; 4], NonFinite> {
        todo!()
    }
}
