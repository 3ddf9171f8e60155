//! The default mass distribution over the base body and the sixteen links.
//!
//! The seed gives only totals: 10 kg, 0.5 kg·m² about the centre of mass, the
//! centre of mass at 12 % chord. A hull of uniform density would put it at the
//! section's area centroid, 42 % chord, so most of the mass must be concentrated
//! forward: batteries, electronics and ballast in the head. The distribution is:
//!
//! - **links** carry the structure and skin: a fixed fraction
//!   [`LINK_MASS_FRACTION`] = 20 % of the mass, shared in proportion to the NACA 0012
//!   section area over each link's chord segment; each link's centre of mass and
//!   inertia are those of its segment of that area (uniform density). With the
//!   default chain this gives the ten tail links 0.48 kg together;
//! - the **base body** takes the remaining 80 % and whatever first and second mass
//!   moments make the totals exact: its centre of mass on the centre line at
//!   `x_b = (m c_x − Σ m_i x_i) / m_b` and its inertia
//!   `I_b = I + m c_x² − m_b x_b² − Σ (I_i + m_i x_i²)` (parallel-axis theorem about
//!   the nose, straight body). Defaults: m_b = 8 kg at x_b = 45.5 mm,
//!   I_b = 0.169 kg·m² (radius of gyration 0.146 m: payload spread over the head).
//!
//! A larger link fraction is impossible: at 30 % the links alone put the centre of
//! mass behind 12 % chord. [`scaled_distribution`] keeps the shares and scales
//! them to other totals; it fails when the base body's centre of mass would leave
//! the hull or its inertia would not be positive.

use nalgebra::Vector2;

use super::link::{BaseBody, Link};
use super::BodyError;
use crate::check::{self, InvalidParameter};
use crate::geometry::{LinkChain, NacaSection};

/// Share of the vehicle mass carried by the links (the rest is the base body).
pub const LINK_MASS_FRACTION: f64 = 0.2;

/// Section area, area centroid and centroidal second moment (per unit area) of
/// the NACA section between chord fractions `a` and `b`, by the midpoint rule in
/// `u = √x`, which removes the leading edge's square-root singularity.
fn segment(section: &NacaSection, a: f64, b: f64) -> (f64, f64, f64) {
    const N: usize = 400;
    let (ua, ub) = (a.sqrt(), b.sqrt());
    let du = (ub - ua) / N as f64;
    let (mut area, mut first, mut second) = (0.0, 0.0, 0.0);
    for k in 0..N {
        let u = ua + (k as f64 + 0.5) * du;
        let x = u * u;
        // dA = 2 y_t(x) dx, dx = 2u du.
        let da = 2.0 * section.half_thickness(x) * 2.0 * u * du;
        area += da;
        first += da * x;
        second += da * x * x;
    }
    let xc = first / area;
    (area, xc, second / area - xc * xc)
}

/// The links and base body for the given chain and totals (straight body,
/// centre of mass on the centre line at `com_fraction · chord`).
pub fn scaled_distribution(
    chain: &LinkChain,
    mass: f64,
    inertia: f64,
    com_fraction: f64,
) -> Result<(BaseBody, Vec<Link>), BodyError> {
    for (name, v) in [("mass", mass), ("inertia", inertia)] {
        check::positive(name, v)?;
    }
    check::between("com_fraction", com_fraction, 0.0, 1.0)?;
    let chord = chain.total_length();
    let section = NacaSection::naca0012();
    let s = chain.joint_arc_lengths();
    let segments: Vec<_> = (0..chain.n_links())
        .map(|i| segment(&section, s[i] / chord, s[i + 1] / chord))
        .collect();
    let total_area: f64 = segments.iter().map(|g| g.0).sum();
    let link_mass = LINK_MASS_FRACTION * mass;
    let links: Vec<Link> = segments
        .iter()
        .zip(&chain.lengths)
        .zip(&s)
        .map(|(((area, xc, j), &length), &s0)| {
            let m = link_mass * area / total_area;
            Link {
                length,
                mass: m,
                com: xc * chord - s0,
                inertia: m * j * chord * chord,
            }
        })
        .collect();
    let (mut first, mut second) = (0.0, 0.0);
    for (l, &s0) in links.iter().zip(&s) {
        let x = s0 + l.com;
        first += l.mass * x;
        second += l.inertia + l.mass * x * x;
    }
    let base_mass = mass - link_mass;
    let cx = com_fraction * chord;
    let xb = (mass * cx - first) / base_mass;
    if !(0.0..=chord).contains(&xb) {
        return Err(InvalidParameter::new(
            "com_fraction",
            com_fraction,
            &format!(
                "the links alone put the centre of mass at {:.4} chord; the base body \
                 would need its centre of mass at {xb:.4} m, outside the hull",
                first / link_mass / chord
            ),
        )
        .into());
    }
    let ib = inertia + mass * cx * cx - base_mass * xb * xb - second;
    if ib <= 0.0 {
        return Err(InvalidParameter::new(
            "inertia",
            inertia,
            &format!(
                "must exceed {:.6} kg·m², what the links and a point-mass base body \
                 already give about the centre of mass",
                inertia - ib
            ),
        )
        .into());
    }
    let base = BaseBody {
        mass: base_mass,
        com: Vector2::new(xb, 0.0),
        inertia: ib,
    };
    Ok((base, links))
}
