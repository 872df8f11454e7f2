//! Two sides' [`Item`]s joined by what they state into classed [`Entry`]s: a number within
//! the tolerance or below the resolution on both sides is unchanged, an error that fell
//! improved, one that rose (or became infinite, or null) regressed, a value of no better
//! direction changed; a ranked word moves up or down its ranking, any other word changes.

use std::collections::HashMap;

use super::items::{Better, Item, Val};
use super::{Class, Entry};

/// The rank of `word` in `ranks`, if it has one.
fn rank(ranks: &[&[&str]], word: &str) -> Option<usize> {
    ranks.iter().position(|r| r.contains(&word))
}

/// How `old` compares with `new`.
fn class(old: &Item, new: &Item, tolerance: f64) -> Class {
    match (&old.val, &new.val) {
        (Val::Num(a), Val::Num(b)) => {
            let (a, b) = (*a, *b);
            if a == b || (a.is_nan() && b.is_nan()) {
                return Class::Unchanged;
            }
            // An infinity or a NaN on one side is never within a tolerance: for an error it
            // is the worst value there is (the tolerance test below would pass inf).
            if !(a.is_finite() && b.is_finite()) {
                return match new.better {
                    Better::Lower if b.is_finite() => Class::Improved,
                    Better::Lower => Class::Regressed,
                    _ => Class::Changed,
                };
            }
            if let (Some(ro), Some(rn)) = (old.resolution, new.resolution)
                && a.abs() <= ro
                && b.abs() <= rn
            {
                return Class::Unchanged;
            }
            if (b - a).abs() <= tolerance * a.abs().max(b.abs()) {
                return Class::Unchanged;
            }
            match new.better {
                Better::Lower if b.abs() < a.abs() => Class::Improved,
                Better::Lower => Class::Regressed,
                _ => Class::Changed,
            }
        }
        (Val::Word(a), Val::Word(b)) if a == b => Class::Unchanged,
        (Val::Word(a), Val::Word(b)) => match new.better {
            Better::Ranked(ranks) => match (rank(ranks, a), rank(ranks, b)) {
                (Some(x), Some(y)) if y < x => Class::Improved,
                (Some(x), Some(y)) if y > x => Class::Regressed,
                _ => Class::Changed,
            },
            _ => Class::Changed,
        },
        (Val::Null, Val::Null) => Class::Unchanged,
        // An error that is no longer stated (a NaN serializes as null) is a regression; one
        // that now is, an improvement.
        (Val::Num(_), Val::Null) if new.better == Better::Lower => Class::Regressed,
        (Val::Null, Val::Num(_)) if new.better == Better::Lower => Class::Improved,
        _ => Class::Changed,
    }
}

/// Two sides' items joined by (subject, what): NEW's order, then what only OLD has.
pub fn join(old: &[Item], new: &[Item], tolerance: f64) -> Vec<Entry> {
    let key = |i: &Item| match &i.key {
        Some(k) => (k.clone(), String::new()),
        None => (i.subject.clone(), i.what.clone()),
    };
    // A solver that failed has both a `ran`-less entry and a `failed` one: the last wins.
    let olds: HashMap<(String, String), &Item> = old.iter().map(|i| (key(i), i)).collect();
    let news: HashMap<(String, String), &Item> = new.iter().map(|i| (key(i), i)).collect();
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::new();
    for n in new {
        let k = key(n);
        if !std::ptr::eq(news[&k], n) || !seen.insert(k.clone()) {
            continue;
        }
        let entry = match olds.get(&k) {
            Some(o) => {
                let c = class(o, n, tolerance);
                entry(Some(o), Some(n), c)
            }
            None => entry(None, Some(n), Class::New),
        };
        out.push(entry);
    }
    for o in old {
        let k = key(o);
        if !std::ptr::eq(olds[&k], o) || news.contains_key(&k) {
            continue;
        }
        out.push(entry(Some(o), None, Class::Gone));
    }
    out
}

fn entry(old: Option<&Item>, new: Option<&Item>, class: Class) -> Entry {
    let any = new.or(old).expect("an entry has a side");
    let relative = match (old.map(|i| &i.val), new.map(|i| &i.val)) {
        (Some(Val::Num(a)), Some(Val::Num(b))) if *a != 0.0 => Some((b - a) / a.abs()),
        _ => None,
    };
    Entry {
        subject: any.subject.clone(),
        what: any.what.clone(),
        unit: any.unit,
        old: old.map(|i| i.val.clone()),
        new: new.map(|i| i.val.clone()),
        class,
        relative,
        word: matches!(any.val, Val::Word(_)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diff::items::{CHECKS, STATUSES, VERDICTS};

    fn item(val: Val, better: Better, resolution: Option<f64>) -> Item {
        Item {
            subject: "s".into(),
            what: "w".into(),
            unit: "rad",
            val,
            better,
            resolution,
            key: None,
        }
    }

    fn n(v: f64) -> Item {
        item(Val::Num(v), Better::Lower, Some(1e-14))
    }

    #[test]
    fn a_relative_change_at_the_tolerance_is_unchanged_and_just_above_it_is_not() {
        // 1 -> 1 + 1e-6 is a relative change of 1e-6 of the larger value: within 1e-6.
        assert_eq!(class(&n(1.0), &n(1.0 + 0.999e-6), 1e-6), Class::Unchanged);
        assert_eq!(class(&n(1.0), &n(1.0 + 1.001e-6), 1e-6), Class::Regressed);
        assert_eq!(class(&n(1.0), &n(1.0 - 1.001e-6), 1e-6), Class::Improved);
    }

    #[test]
    fn values_both_below_their_resolution_are_unchanged_however_far_apart() {
        // A factor 100 between two round-off-level errors is noise, not a regression.
        assert_eq!(class(&n(1e-17), &n(1e-15), 1e-6), Class::Unchanged);
        // One side above its resolution: compared.
        assert_eq!(class(&n(1e-17), &n(1e-13), 1e-6), Class::Regressed);
        // No resolution stated: compared.
        let (a, b) = (
            item(Val::Num(1e-17), Better::Lower, None),
            item(Val::Num(1e-15), Better::Lower, None),
        );
        assert_eq!(class(&a, &b, 1e-6), Class::Regressed);
    }

    #[test]
    fn a_value_with_no_better_direction_only_changes() {
        let a = item(Val::Num(18.18), Better::Neither, None);
        let b = item(Val::Num(17.80), Better::Neither, None);
        assert_eq!(class(&a, &b, 1e-6), Class::Changed);
        assert_eq!(class(&b, &a, 1e-6), Class::Changed);
    }

    #[test]
    fn ranked_words_improve_or_regress_and_others_change_whatever_the_tolerance() {
        let w = |s: &str, r| item(Val::Word(s.into()), r, None);
        let v = Better::Ranked(VERDICTS);
        // A word is never within a tolerance: even an infinite one reports it.
        assert_eq!(
            class(&w("agrees", v), &w("approximates", v), f64::MAX),
            Class::Regressed
        );
        assert_eq!(
            class(&w("disagrees", v), &w("agrees", v), 0.0),
            Class::Improved
        );
        let c = Better::Ranked(CHECKS);
        assert_eq!(class(&w("pass", c), &w("fail", c), 1.0), Class::Regressed);
        // Two failing outcomes of one rank: changed, not improved.
        assert_eq!(
            class(&w("fail", c), &w("cannot-fail", c), 1.0),
            Class::Changed
        );
        let s = Better::Ranked(STATUSES);
        assert_eq!(class(&w("ok", s), &w("refused", s), 1.0), Class::Changed);
        assert_eq!(class(&w("ok", s), &w("failed", s), 1.0), Class::Regressed);
        let claim = Better::Neither;
        assert_eq!(
            class(&w("holds", claim), &w("fails", claim), 1.0),
            Class::Changed
        );
    }

    #[test]
    fn join_keeps_new_order_then_what_only_old_has() {
        let mk = |s: &str, v: f64| Item {
            subject: s.into(),
            ..n(v)
        };
        let old = [mk("a", 1.0), mk("b", 1.0), mk("gone", 1.0)];
        let new = [mk("new", 1.0), mk("b", 2.0), mk("a", 1.0)];
        let e = join(&old, &new, 1e-6);
        let got: Vec<(&str, Class)> = e.iter().map(|e| (e.subject.as_str(), e.class)).collect();
        assert_eq!(
            got,
            [
                ("new", Class::New),
                ("b", Class::Regressed),
                ("a", Class::Unchanged),
                ("gone", Class::Gone),
            ]
        );
        // (2 - 1) / 1.
        assert_eq!(e[1].relative, Some(1.0));
    }
}
