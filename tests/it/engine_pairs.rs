//! Engines against each other: which engine solvers are paired, and the verdict on a pair,
//! property-tested over a grid of generated numbers (each engine's error against the
//! reference, the pair's difference, precision, convergence finding, energy) and checked on a
//! real fixed-anchor run. The verdict must name an engine as out of line exactly when it
//! crosses a threshold its partner stays below while the two do not agree, never blame an
//! engine that agrees with the reference, never call an f32 engine's floor a defect, name
//! both engines, and quote the inputs' numbers as they are formatted.

use solidpend::analysis::engines::{
    EnergyBudget, EnginePair, EngineRun, Engines, partnered, partners,
};
use solidpend::analysis::verdict::{AGREES, DISAGREES};
use solidpend::analysis::{self, ErrorMetrics, Finding, QuantityError};
use solidpend::render::report::engines::{Judgement, judge, pair_sentence, worst};
use solidpend::render::sig;
use solidpend::spec::{Precision, Quantity, SolverId, StringModel};

use crate::helpers::shipped;

/// The reference's amplitude every synthetic error is relative to (rad, rad/s).
const AMPLITUDE: f64 = 0.3;

/// Errors whose worst relative value is `rel`, in quantity `worst_q`, the others a quarter
/// of it: so that the sentence must pick the right quantity.
fn errors(rel: f64, worst_q: usize) -> ErrorMetrics {
    ErrorMetrics(std::array::from_fn(|q| {
        let r = if q == worst_q { rel } else { rel / 4.0 };
        QuantityError {
            max_abs: r * AMPLITUDE,
            rms: r * AMPLITUDE / 2.0,
            relative: r,
        }
    }))
}

fn run(id: SolverId, rel: f64, q: usize, finding: Option<Finding>) -> EngineRun {
    EngineRun {
        id,
        model: id.engine_model().unwrap(),
        error: errors(rel, q),
        finding,
        energy: None,
        slack_fraction: None,
    }
}

fn budget(final_relative: f64, max_relative: f64) -> EnergyBudget {
    // A 0.5 J oscillation energy; the absolute values follow.
    EnergyBudget {
        final_j: 0.5 * final_relative,
        max_abs_j: 0.5 * max_relative,
        final_relative,
        max_relative,
    }
}

fn engines(solvers: Vec<EngineRun>, pairs: Vec<EnginePair>, anchor_fixed: bool) -> Engines {
    Engines {
        anchor_fixed,
        energy_scale_j: 0.5,
        duration_s: 60.0,
        reference_taut: true,
        model_slack_s: None,
        solvers,
        pairs,
    }
}

/// The class rank the verdict's thresholds give a relative error.
fn rank(rel: f64) -> u8 {
    u8::from(rel >= AGREES) + u8::from(rel >= DISAGREES)
}

#[test]
fn only_different_engines_with_one_string_model_are_partners() {
    use SolverId::*;
    // Every engine id against every other: the rule, stated independently of the code's.
    let all: Vec<SolverId> = SolverId::all()
        .filter(|id| id.engine_model().is_some())
        .collect();
    for &a in &all {
        for &b in &all {
            let (x, y) = (a.engine_model().unwrap(), b.engine_model().unwrap());
            assert_eq!(
                partners(a, b),
                x.engine != y.engine && x.string == y.string,
                "{a} {b}"
            );
        }
    }
    // The pairs the report is built for, and ones it must never make.
    for (a, b) in [
        (RapierDistance, Box2dDistance),
        (RapierRope, Box2dRope),
        (RapierRopeF32, Box2dRope),
        (RapierMultibody, MujocoRk4),
        (RapierMultibodyF32, MujocoEuler),
    ] {
        assert!(partners(a, b) && partners(b, a), "{a} {b}");
    }
    for (a, b) in [
        (RapierRope, RapierDistance),
        (RapierRope, RapierRopeF32),
        (MujocoRk4, MujocoEuler),
        (Box2dRope, Box2dDistance),
        (Box2dRope, MujocoRk4),
        (Rk4, RapierRope),
        (Reference, MujocoRk4),
    ] {
        assert!(!partners(a, b), "{a} {b}");
    }
    assert_eq!(
        partnered(&[Rk4, RapierDistance, RapierRope, RapierMultibody, Box2dRope]),
        vec![RapierRope, Box2dRope]
    );
    assert!(partnered(&[RapierDistance, RapierRope, RapierMultibody]).is_empty());
}

#[test]
fn the_verdict_blames_exactly_the_engine_that_crosses_a_threshold_alone() {
    let values = [1e-5, 5e-4, 2e-3, 1e-2, 0.1, 1.0];
    let findings = [
        None,
        Some(Finding::NoConvergence),
        Some(Finding::ToExact { order: 1.0 }),
    ];
    let pairs = [
        (SolverId::RapierRope, SolverId::Box2dRope),
        (SolverId::RapierDistanceF32, SolverId::Box2dDistance),
        (SolverId::RapierMultibody, SolverId::MujocoRk4),
    ];
    let mut cases = 0;
    let mut blamed = 0;
    for (a_id, b_id) in pairs {
        for &ea in &values {
            for &eb in &values {
                for &d in &values {
                    for &fa in &findings {
                        for &fb in &findings {
                            let k = cases % 4;
                            let a = run(a_id, ea, k, fa);
                            let b = run(b_id, eb, (k + 1) % 4, fb);
                            let pair = EnginePair {
                                a: a_id,
                                b: b_id,
                                string: a.model.string,
                                difference: errors(d, (k + 2) % 4),
                            };
                            let e = engines(vec![a.clone(), b.clone()], vec![pair.clone()], false);
                            let s = pair_sentence(&e, &pair);
                            let j = judge(&e, &pair);
                            blamed += usize::from(check_one(&s, j, &a, &b, d));
                            cases += 1;
                        }
                    }
                }
            }
        }
    }
    assert_eq!(cases, 3 * 6 * 6 * 6 * 9);
    // The grid reaches every branch that blames, not only the ones that do not.
    assert!(blamed > 1000, "{blamed}");
}

/// Checks one generated case; returns whether an engine was named out of line.
fn check_one(s: &str, j: Judgement, a: &EngineRun, b: &EngineRun, d: f64) -> bool {
    let ctx = format!("{j:?}: {s}");
    // Both engines named, and the numbers quoted as the inputs formatted.
    for r in [a, b] {
        assert!(s.contains(r.id.as_str()), "{ctx}");
        let (rel, q) = worst(&r.error);
        assert!(
            s.contains(&format!("{} off the model in {q}", sig(rel)))
                || s.contains(&format!("{} is {} in {q}", r.id, sig(rel))),
            "{ctx}"
        );
    }
    assert!(s.contains(&format!("they differ by {}", sig(d))), "{ctx}");
    // A moving anchor: the energy is never cited.
    assert!(!s.contains("energy"), "{ctx}");
    let mut named = false;
    for (x, p) in [(a, b), (b, a)] {
        let (ex, ep) = (worst(&x.error).0, worst(&p.error).0);
        let crosses = [AGREES, DISAGREES].iter().any(|&t| ex >= t && ep < t);
        let floor =
            x.model.precision == Precision::F32 && x.finding == Some(Finding::NoConvergence);
        let converges = matches!(x.finding, Some(Finding::ToExact { .. }));
        let expected = crosses && d >= AGREES && !floor && !converges;
        // One that converges to the exact equations is discretisation error, said so.
        if crosses && d >= AGREES && converges {
            assert!(
                s.contains(&format!("{} is further from the model", x.id))
                    && s.contains("discretisation error, which a smaller dt closes"),
                "{ctx}"
            );
        }
        let out = s.contains(&format!("{} is out of line", x.id));
        assert_eq!(out, expected, "{}: {ctx}", x.id);
        named |= out;
        let defect = s.contains(&format!("a defect of {}'s", x.model.engine));
        // A defect only of the out-of-line engine, and not of an f32 one no study measured.
        let undetermined = (x.model.precision == Precision::F32 && x.finding.is_none())
            || (x.model.precision == Precision::F64 && x.finding == Some(Finding::NoConvergence));
        assert_eq!(defect, expected && !undetermined, "{}: {ctx}", x.id);
        // Never blames an engine that agrees with the reference.
        if ex < AGREES {
            assert!(!out && !defect, "{}: {ctx}", x.id);
        }
        // An f32 floor is said to be one, and is never a defect.
        if floor && crosses && d >= AGREES {
            assert!(s.contains("precision floor") && !defect, "{ctx}");
        }
    }
    let (ea, eb) = (worst(&a.error).0, worst(&b.error).0);
    assert_eq!(
        s.contains("the model holds"),
        ea < AGREES && eb < AGREES && d < AGREES,
        "{ctx}"
    );
    assert_eq!(
        s.contains("physics the model leaves out"),
        ea >= AGREES && eb >= AGREES && d < AGREES,
        "{ctx}"
    );
    assert_eq!(
        s.contains("neither is singled out"),
        d >= AGREES && rank(ea) == rank(eb),
        "{ctx}"
    );
    named
}

/// The headline case with the energies measured on fixed-anchor (rapier's, see the real-run
/// test below) and partners as the notes measured them (box2d-rope conserves its energy to
/// about 3e-8): the sentence in full, and its witnesses as the slack rule admits them.
#[test]
fn an_out_of_line_rope_is_quoted_with_its_energy_and_its_witnesses() {
    let mut rope = run(SolverId::RapierRope, 1.62, 1, None);
    rope.energy = Some(budget(-0.147, 0.148));
    let mut box2d = run(SolverId::Box2dRope, 3.3e-3, 0, None);
    box2d.energy = Some(budget(3e-8, 3e-8));
    let mut distance = run(SolverId::RapierDistance, 1.3e-3, 1, None);
    distance.energy = Some(budget(-5.01e-4, 8.1e-4));
    let mut multibody = run(SolverId::RapierMultibody, 4.3e-2, 1, None);
    multibody.energy = Some(budget(-8.94e-3, 9.73e-3));
    let mut mujoco = run(SolverId::MujocoRk4, 1e-9, 0, None);
    mujoco.energy = Some(budget(1e-10, 2e-10));
    let pair = EnginePair {
        a: SolverId::RapierRope,
        b: SolverId::Box2dRope,
        string: StringModel::Rope,
        difference: errors(1.6, 1),
    };
    let mut e = engines(
        vec![rope, distance, multibody, box2d, mujoco],
        vec![pair.clone()],
        true,
    );
    assert_eq!(
        pair_sentence(&e, &pair),
        "rapier-rope is out of line: rapier-rope is 1.62 off the model in phi where box2d-rope \
         is 3.30e-3 in theta, and they differ by 1.60 in phi; rapier-rope loses 0.147 of its \
         oscillation energy over 60.0 s on this fixed anchor (at most 0.148 on the way), where \
         box2d-rope, rapier-distance and mujoco-rk4 keep theirs to 3.00e-8, 8.10e-4 and \
         2.00e-10: a defect of rapier's rope, not of the model."
    );
    // Where the model's rope goes slack, a rigid string is other physics: only the rope
    // witnesses.
    e.reference_taut = false;
    let s = pair_sentence(&e, &pair);
    assert!(
        s.contains(", where box2d-rope keeps its energy to 3.00e-8: a defect"),
        "{s}"
    );
    // The same rule the other way: a rope does not witness for a rigid string then.
    let rigid = EnginePair {
        a: SolverId::RapierMultibody,
        b: SolverId::MujocoRk4,
        string: StringModel::Multibody,
        difference: errors(4.3e-2, 1),
    };
    let s = pair_sentence(&e, &rigid);
    assert!(
        s.contains("where mujoco-rk4 and rapier-distance keep theirs to 2.00e-10 and 8.10e-4:"),
        "{s}"
    );
    e.reference_taut = true;
    let s = pair_sentence(&e, &rigid);
    assert!(
        s.contains("where mujoco-rk4, rapier-distance and box2d-rope keep theirs"),
        "{s}"
    );
    // On a moving anchor the residual holds the work estimate's error: not cited.
    e.anchor_fixed = false;
    let s = pair_sentence(&e, &pair);
    assert!(
        !s.contains("energy") && s.contains("a defect of rapier's rope"),
        "{s}"
    );
}

/// fixed-anchor run for real: rapier's ids are paired with Box2D's only (never with each
/// other), each engine's energy budget is its diagnostics over the closed-form oscillation
/// energy, and the rope pair's verdict blames rapier's rope, with Box2D's rope as the witness.
#[test]
fn fixed_anchor_blames_rapiers_rope_against_box2ds() {
    let a = analysis::execute(
        analysis::prepare(shipped("fixed-anchor"), None).unwrap(),
        &|_| {},
        &analysis::Nowhere,
    )
    .unwrap();
    let e = &a.engines;
    assert!(e.anchor_fixed && e.reference_taut, "{e:?}");
    let pairs: Vec<_> = e.pairs.iter().map(|p| (p.a, p.b)).collect();
    assert_eq!(
        pairs,
        [
            (SolverId::RapierDistance, SolverId::Box2dDistance),
            (SolverId::RapierRope, SolverId::Box2dRope)
        ]
    );
    // E(0) - E_rest = m g (l (1 - cos theta0) + h (1 - cos phi0)): the body starts at rest
    // (theta' = phi' = 0) on a fixed anchor, so only the potential energy above rest counts.
    let p = &a.scenario.params;
    let (t0, f0) = (a.initial[0], a.initial[1]);
    assert_eq!([a.initial[2], a.initial[3]], [0.0, 0.0]);
    let scale = p.m * p.g * (p.l * (1.0 - t0.cos()) + p.h * (1.0 - f0.cos()));
    // Two ways of writing the same energy differ by rounding of a 10 J potential: 1e-12.
    assert!(
        (e.energy_scale_j - scale).abs() < 1e-12,
        "{} {scale}",
        e.energy_scale_j
    );
    for c in &a.compared {
        let Some(r) = e.find(c.run.id()) else {
            assert!(c.run.id().engine_model().is_none());
            continue;
        };
        let d = &c.run.diagnostics;
        let en = r
            .energy
            .expect("every rapier id reports its energy on a fixed anchor");
        assert_eq!(en.max_abs_j, d.max_abs_energy_residual_j.unwrap());
        assert_eq!(
            en.final_relative,
            d.final_energy_residual_j.unwrap() / e.energy_scale_j
        );
        assert!(en.final_j.abs() <= en.max_abs_j);
    }
    let (rope, witness) = (SolverId::RapierRope, SolverId::Box2dRope);
    let pair = e.pairs.iter().find(|p| p.a == rope).unwrap();
    // The pair differs as rapier's rope does from the model: 0.373 rad in theta (measured),
    // since Box2D's rope stays within 9e-4 rad of it.
    assert!(
        pair.difference.get(Quantity::Theta).max_abs > 0.3,
        "{pair:?}"
    );
    assert_eq!(
        judge(e, pair),
        Judgement::OutOfLine {
            out: rope,
            defect: true
        }
    );
    let s = pair_sentence(e, pair);
    let en = e.find(rope).unwrap().energy.unwrap();
    // Measured: rapier's rope loses 0.147 of its oscillation energy (0.0789 J of 0.537 J) over
    // 60 s; Box2D's rope keeps its own to 9.6e-4. The sentence must say both as measured.
    assert!(en.final_relative < -0.1, "{en:?}");
    assert!(
        s.contains(&format!(
            "rapier-rope loses {} of its oscillation energy over 60.0 s",
            sig(-en.final_relative)
        )),
        "{s}"
    );
    let kept = e.find(witness).unwrap().energy.unwrap().max_relative;
    assert!(kept < 1e-3, "{kept}");
    assert!(s.contains("where box2d-rope, "), "{s}");
    assert!(s.contains(&sig(kept)), "{s}");
    assert!(
        s.ends_with("a defect of rapier's rope, not of the model."),
        "{s}"
    );
}
