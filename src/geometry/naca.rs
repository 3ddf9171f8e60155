//! Symmetric NACA 4-digit thickness.

use serde::{Deserialize, Serialize};

use super::GeometryError;
use crate::check::{self, InvalidParameter};

/// A symmetric NACA 00TT section with a closed trailing edge.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct NacaSection {
    /// Maximum thickness as a fraction of chord (0.12 for NACA 0012).
    pub thickness: f64,
}

impl NacaSection {
    /// A section of `thickness` (fraction of chord, in (0, 0.4]).
    pub fn new(thickness: f64) -> Result<Self, GeometryError> {
        check::ensure(
            thickness.is_finite() && thickness > 0.0 && thickness <= 0.4,
            "thickness",
            thickness,
            "must lie in (0, 0.4]",
        )?;
        Ok(Self { thickness })
    }

    /// From a designation such as `"0012"`.
    pub fn from_designation(digits: &str) -> Result<Self, GeometryError> {
        let bad = || -> GeometryError {
            InvalidParameter::new(
                "naca",
                digits,
                "a symmetric 4-digit designation 00TT with TT in 01..=40",
            )
            .into()
        };
        if digits.len() != 4 || !digits.starts_with("00") {
            return Err(bad());
        }
        let tt: u32 = digits[2..].parse().map_err(|_| bad())?;
        if tt == 0 || tt > 40 {
            return Err(bad());
        }
        Self::new(tt as f64 / 100.0)
    }

    /// NACA 0012, the vehicle's section.
    pub fn naca0012() -> Self {
        Self { thickness: 0.12 }
    }

    /// Half-thickness y_t at chord fraction `x` ∈ [0, 1], as a fraction of chord.
    /// The last coefficient is −0.1036 (not −0.1015) so the trailing edge closes.
    pub fn half_thickness(&self, x: f64) -> f64 {
        let x = x.clamp(0.0, 1.0);
        5.0 * self.thickness
            * (0.2969 * x.sqrt() - 0.1260 * x - 0.3516 * x * x + 0.2843 * x.powi(3)
                - 0.1036 * x.powi(4))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_trailing_edge_and_maximum_thickness_at_thirty_percent() {
        let s = NacaSection::naca0012();
        assert!(s.half_thickness(1.0).abs() < 1e-15);
        let ymax = (0..=1000)
            .map(|i| s.half_thickness(i as f64 / 1000.0))
            .fold(0.0, f64::max);
        // The closed-TE variant peaks within 0.3 % of the nominal 6 % half-thickness.
        assert!((ymax - 0.06).abs() < 0.06 * 0.003, "{ymax}");
    }

    #[test]
    fn designation_parsing() {
        assert_eq!(
            NacaSection::from_designation("0004").unwrap().thickness,
            0.04
        );
        assert!(NacaSection::from_designation("2412").is_err());
        assert!(NacaSection::from_designation("00x2").is_err());
    }
}
