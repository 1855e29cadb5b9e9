//! Parameters and state layout: paper defaults, name-based access, validation messages.

use stickslip::model::{
    param_doc, state_index, ParamKind, Params, N_PARAMS, N_STATES, PARAM_DOCS, PARAM_NAMES,
    STATE_NAMES,
};

#[test]
fn defaults_are_the_papers_section_2_values() {
    let p = Params::default();
    let expected = [
        ("M1", 1.0),
        ("M2", 1.0),
        ("m1", 0.4),
        ("m2", 0.4),
        ("B1", 0.1),
        ("B2", 0.1),
        ("k", 100.0),
        ("c", 10.0),
        ("k1x", 100.0),
        ("k2x", 100.0),
        ("c1x", 10.0),
        ("c2x", 10.0),
        ("k1y", 100.0),
        ("k2y", 100.0),
        ("c1y", 10.0),
        ("c2y", 10.0),
        ("k1", 10.0),
        ("k2", 10.0),
        ("c1", 1.0),
        ("c2", 1.0),
        ("l1x", 0.5),
        ("l2x", 0.5),
        ("l1y", 0.5),
        ("l2y", 0.5),
        ("l10", 0.5),
        ("l20", 0.5),
        ("kp1", 100.0),
        ("kp2", 100.0),
        ("cp1", 10.0),
        ("cp2", 10.0),
        ("L1", 0.8),
        ("L2", 0.8),
        ("L", 2.0),
        ("kappa1", 1.0),
        ("kappa2", 1.0),
        ("mu1_st", 0.4),
        ("mu2_st", 0.4),
        ("delta1", 3.0),
        ("delta2", 3.0),
        ("eps", 1e-4),
        ("v_dr", 0.5),
        ("g", 9.81),
    ];
    assert_eq!(expected.len(), N_PARAMS);
    for (i, (name, value)) in expected.iter().enumerate() {
        assert_eq!(PARAM_NAMES[i], *name, "order of PARAM_NAMES");
        assert_eq!(p.get(name), Some(*value), "default of {name}");
    }
    assert_eq!(p.M1, 1.0);
    assert_eq!(p.v_dr, 0.5);
    assert_eq!(p.eps, 1e-4);
    assert!(p.validate().is_ok());
}

#[test]
fn docs_cover_every_parameter_with_the_right_rule() {
    let positive = [
        "M1", "M2", "m1", "m2", "B1", "B2", "l1x", "l2x", "l1y", "l2y", "l10", "l20", "L1", "L2",
        "L", "eps", "g",
    ];
    for (doc, name) in PARAM_DOCS.iter().zip(PARAM_NAMES) {
        assert_eq!(doc.name, name);
        assert!(!doc.symbol.is_empty() && !doc.unit.is_empty() && !doc.doc.is_empty());
        let expected = if name == "v_dr" {
            ParamKind::Any
        } else if positive.contains(&name) {
            ParamKind::Positive
        } else {
            ParamKind::NonNegative
        };
        assert_eq!(doc.kind, expected, "rule of {name}");
        assert_eq!(param_doc(name), Some(doc));
    }
    assert_eq!(param_doc("kappa"), None);
}

#[test]
fn values_round_trip_in_name_order() {
    let mut p = Params::default();
    for (i, name) in PARAM_NAMES.iter().enumerate() {
        p.set(name, 1.0 + i as f64).unwrap();
    }
    let values = p.values();
    for (i, name) in PARAM_NAMES.iter().enumerate() {
        assert_eq!(values[i], 1.0 + i as f64);
        assert_eq!(p.get(name), Some(values[i]));
    }
    assert_eq!(Params::from_values(values), p);
    assert_eq!(p.k1x, 9.0);
    assert_eq!(p.g, 42.0);
}

#[test]
fn set_rejects_unknown_names_and_invalid_values_naming_the_field() {
    let mut p = Params::default();
    let err = p.set("mass", 1.0).unwrap_err();
    assert_eq!(err.field, "mass");
    assert!(
        err.to_string().starts_with("parameter 'mass' is unknown"),
        "{err}"
    );
    assert_eq!(p.get("mass"), None);

    let err = p.set("m1", -1.0).unwrap_err();
    assert_eq!(err.field, "m1");
    assert_eq!(err.to_string(), "parameter 'm1' must be positive, got -1");
    assert_eq!(p.m1, 0.4, "a rejected value leaves the field unchanged");

    let err = p.set("kappa2", -0.5).unwrap_err();
    assert_eq!(
        err.to_string(),
        "parameter 'kappa2' must be non-negative, got -0.5"
    );
    let err = p.set("v_dr", f64::NAN).unwrap_err();
    assert_eq!(err.to_string(), "parameter 'v_dr' must be finite, got NaN");
    let err = p.set("eps", 0.0).unwrap_err();
    assert_eq!(err.field, "eps");

    p.set("kappa2", 0.0).unwrap();
    p.set("v_dr", -3.0).unwrap();
    assert_eq!((p.kappa2, p.v_dr), (0.0, -3.0));
}

#[test]
fn validate_names_the_offending_field() {
    let p = Params {
        l20: 0.0,
        ..Params::default()
    };
    let err = p.validate().unwrap_err();
    assert_eq!(err.field, "l20");
    assert_eq!(err.to_string(), "parameter 'l20' must be positive, got 0");

    let p = Params {
        cp1: -2.0,
        ..Params::default()
    };
    assert_eq!(p.validate().unwrap_err().field, "cp1");

    let p = Params {
        g: f64::INFINITY,
        ..Params::default()
    };
    assert_eq!(
        p.validate().unwrap_err().to_string(),
        "parameter 'g' must be finite, got inf"
    );

    let p = Params {
        mu1_st: 0.0,
        kappa1: 0.0,
        k: 0.0,
        v_dr: -1.0,
        ..Params::default()
    };
    assert!(p.validate().is_ok());
}

#[test]
fn state_layout() {
    assert_eq!(N_STATES, 16);
    for (i, name) in STATE_NAMES.iter().enumerate() {
        assert_eq!(state_index(name), Some(i));
    }
    for i in 0..8 {
        assert_eq!(STATE_NAMES[i + 8], format!("{}_dot", STATE_NAMES[i]));
    }
    assert_eq!(state_index("phi2"), Some(6));
    assert_eq!(state_index("dx2_dot"), Some(15));
    assert_eq!(state_index("y1"), None);
}
