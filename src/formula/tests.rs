//! Tests.
use super::*;
#[test]
fn smoke() {
    let lets = vec![
        ("A1".to_string(), "delta*eps/(omega_n^2-1)".to_string()),
        ("B".to_string(), "abs(sin(tau))*A1".to_string()),
    ];
    let src = Source {
        key: "k",
        theta: "A1*sin(tau) + B*cos(tau) - -x^2"
            .replace(" - -x^2", "")
            .as_str()
            .to_owned()
            .leak(),
        phi: "atan2(sin(tau), 2)",
        theta_dot: None,
        phi_dot: None,
        lets: &lets,
    };
    let f = Formula::compile(&src).unwrap();
    println!("{f:#?}");
}
