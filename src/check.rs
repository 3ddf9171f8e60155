//! Checked parameters: the one error for a value outside its allowed range, and
//! the checks that produce it.
//!
//! Every subsystem error enum wraps [`InvalidParameter`] in a single
//! `Invalid(#[from] InvalidParameter)` variant, so a bad value reads the same
//! wherever it is caught: "invalid parameter `name` = value: requirement".
//! The checks return the value on success, so a validated field reads
//! `let dt = check::positive("dt", dt)?;`.

use std::fmt::Display;

use thiserror::Error;

/// A parameter outside its allowed range: its name (a path such as
/// `links[3].mass` where it helps), its value as text and the requirement it
/// breaks ("must be finite and > 0").
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("invalid parameter `{name}` = {value}: {requirement}")]
pub struct InvalidParameter {
    /// The parameter's name as the user wrote it.
    pub name: String,
    /// The rejected value, as text (numbers, lengths, names).
    pub value: String,
    /// What the value must satisfy.
    pub requirement: String,
}

impl InvalidParameter {
    /// `name` = `value` breaks `requirement`.
    pub fn new(
        name: impl Into<String>,
        value: impl Display,
        requirement: impl Into<String>,
    ) -> Self {
        InvalidParameter {
            name: name.into(),
            value: value.to_string(),
            requirement: requirement.into(),
        }
    }
}

/// `Ok(())` when `ok`, otherwise `name` = `value` breaks `requirement`.
/// The requirement is formatted only on failure, so a `format_args!` one
/// costs a passing check nothing (no allocation in a time loop's checks).
pub fn ensure(
    ok: bool,
    name: impl Into<String>,
    value: impl Display,
    requirement: impl Display,
) -> Result<(), InvalidParameter> {
    if ok {
        Ok(())
    } else {
        Err(InvalidParameter::new(name, value, requirement.to_string()))
    }
}

/// `x`, which must be finite.
pub fn finite(name: impl Into<String>, x: f64) -> Result<f64, InvalidParameter> {
    ensure(x.is_finite(), name, x, "must be finite").map(|()| x)
}

/// `x`, which must be finite and > 0.
pub fn positive(name: impl Into<String>, x: f64) -> Result<f64, InvalidParameter> {
    ensure(x.is_finite() && x > 0.0, name, x, "must be finite and > 0").map(|()| x)
}

/// `x`, which must be finite and >= 0.
pub fn non_negative(name: impl Into<String>, x: f64) -> Result<f64, InvalidParameter> {
    ensure(
        x.is_finite() && x >= 0.0,
        name,
        x,
        "must be finite and >= 0",
    )
    .map(|()| x)
}

/// `x`, which must be finite and >= `lo`.
pub fn at_least(name: impl Into<String>, x: f64, lo: f64) -> Result<f64, InvalidParameter> {
    ensure(
        x.is_finite() && x >= lo,
        name,
        x,
        format!("must be finite and >= {lo}"),
    )
    .map(|()| x)
}

/// `x`, which must be finite and strictly between `lo` and `hi`.
pub fn between(name: impl Into<String>, x: f64, lo: f64, hi: f64) -> Result<f64, InvalidParameter> {
    ensure(
        x.is_finite() && x > lo && x < hi,
        name,
        x,
        format!("must be finite and in ({lo}, {hi})"),
    )
    .map(|()| x)
}

/// `x`, which must be finite and in `[lo, hi]`.
pub fn in_range(
    name: impl Into<String>,
    x: f64,
    lo: f64,
    hi: f64,
) -> Result<f64, InvalidParameter> {
    ensure(
        x.is_finite() && (lo..=hi).contains(&x),
        name,
        x,
        format!("must be finite and in [{lo}, {hi}]"),
    )
    .map(|()| x)
}

/// Every element of `xs` must be finite; the first that is not is named
/// `name[i]`.
pub fn finite_slice(name: &str, xs: &[f64]) -> Result<(), InvalidParameter> {
    match xs.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(InvalidParameter::new(
            format!("{name}[{i}]"),
            xs[i],
            "must be finite",
        )),
        None => Ok(()),
    }
}

/// Every value of `xs` must be finite; the error names `name` and the first
/// value that is not.
pub fn all_finite<'a>(
    name: impl Into<String>,
    xs: impl IntoIterator<Item = &'a f64>,
) -> Result<(), InvalidParameter> {
    match xs.into_iter().find(|x| !x.is_finite()) {
        Some(x) => Err(InvalidParameter::new(name, x, "every value must be finite")),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_check_accepts_its_boundary_and_rejects_nan() {
        assert_eq!(finite("x", -1.0), Ok(-1.0));
        assert_eq!(non_negative("x", 0.0), Ok(0.0));
        assert!(positive("x", 0.0).is_err());
        assert_eq!(at_least("x", 1.0, 1.0), Ok(1.0));
        assert!(between("x", 1.0, 0.0, 1.0).is_err());
        assert_eq!(in_range("x", 1.0, 0.0, 1.0), Ok(1.0));
        for check in [finite, positive, non_negative] {
            assert!(check("x", f64::NAN).is_err());
            assert!(check("x", f64::INFINITY).is_err());
        }
        assert!(in_range("x", f64::NAN, f64::NEG_INFINITY, f64::INFINITY).is_err());
    }

    #[test]
    fn the_message_names_the_parameter_its_value_and_the_requirement() {
        let e = positive("dt", -0.5).unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid parameter `dt` = -0.5: must be finite and > 0"
        );
        let e = finite_slice("qdot", &[0.0, 1.0, f64::NAN]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid parameter `qdot[2]` = NaN: must be finite"
        );
    }
}
