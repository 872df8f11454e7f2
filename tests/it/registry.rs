//! The solver registry is consistent with itself: every id's text round-trips through
//! `Display`, `FromStr` and serde; every engine (string, precision) pair and every series
//! variant has exactly one id; and the `[solvers]` keys a scenario accepts are the registry's
//! fixed-step ids plus the three family tables.

use std::str::FromStr;

use solidpend::scenario::Scenario;
use solidpend::spec::{
    EngineModel, EngineName, Integrator, Precision, SeriesVariant, SolverId, SolverKind,
    StringModel,
};
use strum::IntoEnumIterator;

#[test]
fn every_id_round_trips_through_display_fromstr_and_serde() {
    for id in SolverId::all() {
        let text = id.to_string();
        assert_eq!(text, id.as_str());
        assert_eq!(SolverId::from_str(&text).unwrap(), id);
        assert_eq!(serde_json::to_value(id).unwrap(), text);
        assert_eq!(
            serde_json::from_value::<SolverId>(text.clone().into()).unwrap(),
            id
        );
    }
    assert_eq!(SolverId::all().next(), Some(SolverId::Reference));
    assert!(SolverId::from_str("rk5").is_err());
}

#[test]
fn every_engine_and_series_kind_has_exactly_one_id() {
    for string in StringModel::iter() {
        for precision in Precision::iter() {
            let model = EngineModel {
                engine: EngineName::Rapier,
                string,
                precision,
                integrator: Integrator::Euler,
            };
            let kind = SolverKind::Engine(model);
            let ids: Vec<_> = SolverId::all().filter(|id| id.kind() == kind).collect();
            assert_eq!(ids.len(), 1, "{kind:?}: {ids:?}");
            assert_eq!(SolverId::engine(model), Some(ids[0]));
            // f32 is part of the id; f64 is the default and unmarked.
            assert_eq!(
                ids[0].as_str().ends_with("-f32"),
                precision == Precision::F32
            );
            assert!(ids[0].as_str().starts_with(&format!("rapier-{string}")));
        }
    }
    // Every engine id names its engine first, and its formulation is unique.
    for id in SolverId::all() {
        if let Some(model) = id.engine_model() {
            assert!(
                id.as_str().starts_with(&format!("{}-", model.engine)),
                "{id}"
            );
            assert_eq!(SolverId::engine(model), Some(id));
        }
    }
    for variant in SeriesVariant::iter() {
        let id = SolverId::series(variant);
        assert_eq!(id.kind(), SolverKind::Series(variant));
        assert_eq!(id.as_str(), format!("series-{variant}"));
    }
}

#[test]
fn every_fixed_step_id_is_a_solvers_key() {
    let base = |solvers: &str| {
        format!(
            "[string]\nlength = 1.0\n[body]\nmass = 1.0\ninertia = 1.0\ncom_distance = 1.0\n\
             [anchor]\na = 0.1\nb = 0.1\nomega = 1.0\n[time]\nduration = 1.0\nsample = 0.1\n\
             [solvers]\n{solvers}\n"
        )
    };
    for id in SolverId::all().filter(|id| id.kind() == SolverKind::FixedStep) {
        let sc = Scenario::parse(
            &base(&format!("{id} = {{ dt = 1e-2 }}")),
            "t.toml",
            Some("t"),
        )
        .unwrap_or_else(|e| panic!("{id}: {e}"));
        assert!(sc.find_solver(id).is_some(), "{id}");
    }
    let e = Scenario::parse(
        &base("rapier-distance = { dt = 1e-2 }"),
        "t.toml",
        Some("t"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("unknown field `rapier-distance`") && e.contains("`rk4`, `paper-ode`"),
        "{e}"
    );
}

#[test]
fn user_ids_round_trip_and_run_after_every_builtin_in_name_order() {
    let a = SolverId::from_str("formula-first-harmonic").unwrap();
    assert_eq!(a, SolverId::formula("first-harmonic"));
    assert_eq!(a.kind(), SolverKind::Formula);
    assert_eq!(a.user_name(), Some("first-harmonic"));
    assert_eq!(a.to_string(), "formula-first-harmonic");
    assert_eq!(serde_json::to_value(a).unwrap(), "formula-first-harmonic");
    assert_eq!(
        serde_json::from_value::<SolverId>("formula-first-harmonic".into()).unwrap(),
        a
    );
    // Interned: the same text is the same pointer.
    assert!(std::ptr::eq(
        a.as_str(),
        SolverId::formula("first-harmonic").as_str()
    ));
    let i = SolverId::from_str("imported-mujoco_rk4").unwrap();
    assert_eq!(i.kind(), SolverKind::Imported);
    assert_eq!(i, SolverId::imported("mujoco_rk4"));
    // Run order: every built-in, then formulas by name, then imports by name.
    let b = SolverId::formula("a-later-name-sorts-first");
    let mut ids = vec![i, a, SolverId::SeriesSmallForcing, b, SolverId::Reference];
    ids.sort();
    assert_eq!(
        ids,
        [SolverId::Reference, SolverId::SeriesSmallForcing, b, a, i]
    );
    // Not ids: an empty name, a character outside [A-Za-z0-9_-], a name too long, no prefix.
    for bad in [
        "formula-",
        "formula-a b",
        "imported-x.csv",
        &format!("formula-{}", "x".repeat(solidpend::spec::MAX_USER_NAME + 1)),
        "first-harmonic",
    ] {
        assert!(SolverId::from_str(bad).is_err(), "{bad}");
    }
    assert!(SolverId::all().all(|id| !id.is_user()));
}

#[test]
fn user_ids_have_distinct_styles_from_every_builtin() {
    use solidpend::render::style;
    let builtin: Vec<_> = SolverId::all().map(|id| style::of(id).rgb).collect();
    for name in [
        "first-harmonic",
        "printed",
        "mine",
        "rk4-every-second",
        "a",
        "b",
    ] {
        for id in [SolverId::formula(name), SolverId::imported(name)] {
            let st = style::of(id);
            assert!(!builtin.contains(&st.rgb), "{id}: {:?}", st.rgb);
            // Dark enough to read on white: no channel above 0.72 of full scale.
            assert!(st.rgb.0.max(st.rgb.1).max(st.rgb.2) <= 184, "{id}");
            assert_eq!(style::of(id), st, "a style is a function of the id");
        }
    }
}
