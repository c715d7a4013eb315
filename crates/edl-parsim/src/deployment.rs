//! Deployment on elastic lines: the case-file description of a stage's pack ejection, line
//! extraction and elastic riser, its validation, and the riser's parameters derived from it.
//! The two-mass equations of motion it feeds are in the crate's `elastic.rs`.
//!
//! A stage with `deployment: Some(..)` is flown as two point masses from its deployment to a
//! time after it is fully open: the canopy pack (canopy, and half the lines: mass m_c) and the
//! body with everything else (mass m_b = m − m_c, m the run's mass), joined by the riser and
//! suspension lines of unstretched length L = the stage's `line_length_m`. Without it the stage
//! keeps the instantaneous line stretch of the paper (the default).
//!
//! ## Sequence
//! 1. **Ejection** (`ejection: Some(..)`), at the stage's trigger + `delay_s`: the pack leaves
//!    the body at the speed s relative to it, backwards along the body's air-relative velocity
//!    (v̂ = v_air/|v_air|), momentum conserved (the mortar's recoil, or the pilot chute's pull,
//!    on the body): v_c = v − m_b/(m_b + m_c)·s·v̂, v_b = v + m_c/(m_b + m_c)·s·v̂, both at the
//!    body's position. The pack flies with its own drag area (`pack_drag_area_m2`, the pilot
//!    chute's or the bag's) and gravity while the lines pay out: no tension while the
//!    separation d = |r_c − r_b| is below L (the extraction force of the lines leaving the bag
//!    is not modelled; it is small against the snatch).
//! 2. **Line stretch** is the event d = L (located on the dense output). The opening of the
//!    stage's `inflation` model ([`crate::opening`]) and its reefing steps start there, as in
//!    the instantaneous model, but the canopy's drag acts on the canopy mass.
//!    Without an ejection phase (`ejection: None`) line stretch happens at the trigger +
//!    `delay_s`, as in the instantaneous model, with the canopy placed L behind the body
//!    (r_c = r_b − L·v̂) at the body's velocity: the lines taut, not yet stretched.
//! 3. **Elastic phase**: the line tension ([`Lines`]) joins the two masses until
//!    `rigid_after_s` after the stage's last transition ends (its full open, or the end of its
//!    over-inflation), or until the next stage's deployment, whichever comes first. Then the
//!    two masses are joined into one at the body's position with the velocity of their centre
//!    of mass (momentum conserved; the kinetic energy of their relative motion, small once the
//!    oscillation has damped, is given in the `lines_rigid` event's speed difference) and the
//!    run goes on with the rigid model.
//!
//! ## The lines: a tension-only Kelvin–Voigt element
//! With x = d − L the stretch and ẋ its rate, the tension is
//!
//! T = max(0, k·x + c·ẋ) for x > 0, T = 0 for x ≤ 0,
//!
//! along the line, pulling the body towards the canopy and the canopy towards the body. The
//! stiffness k = EA/L is given directly (`Stiffness::Axial`) or from the lines
//! (`Stiffness::FromLines`): n lines each of rated strength F_r reaching the elongation ε_r
//! at F_r (a linear fit of the load–elongation curve up to the rated load),
//! k = n·F_r/(ε_r·L). Typical ε_r at break: 20–30 % for nylon cord, 3–5 % for aramid (Kevlar)
//! (T. W. Knacke, *Parachute Recovery Systems Design Manual*, NWC TP 6575, 1992, the chapter
//! on parachute materials; the values belong to the case file, with their source). The damping
//! c = 2ζ·√(k·μ), μ = m_c·m_b/(m_c + m_b) the reduced mass, so that ζ (`damping_ratio`) is the
//! damping ratio of the line's axial oscillation between the two masses: its logarithmic
//! decrement is δ = 2πζ/√(1 − ζ²). The damping force jumps to c·ẋ at the line's first
//! stretch (the Kelvin–Voigt element's nature); the tension never pushes.
//!
//! Closed form (no drag, no gravity, ζ = 0): two masses meeting line stretch at the relative
//! speed ΔV reach the peak tension T_max = ΔV·√(k·μ) after a quarter period π/2·√(μ/k), and
//! part again at ΔV when the line goes slack (tests/elastic_lines.rs).
//!
//! ## Rigid limit
//! With ever stiffer lines and no ejection phase the opening tends to the rigid model, in
//! which the canopy's drag D acts on the one mass m. On stiff lines the canopy's own mass
//! decelerates with the body, so the lines carry T = (D·m_b − F·m_c)/m, F the other drag on
//! the body (its own, the other canopies'). Stratos III (`examples/stratos3_alpha0.ron` with
//! C_k = 1, the main on lines of 3.5 m with m_c = 0.5 kg, ζ = 0.5, `ejection: None`; both
//! models at rtol 1e-10; tests/elastic_lines.rs), against the rigid model's main peak turned
//! into that tension (1523.301 N at 247.8977 s):
//!
//! | k \[N/m\] | main peak | difference | time of the peak | landing time |
//! |---|---|---|---|---|
//! | 1e4 | 1527.346 N | +2.7e-3 | +1.7 ms | +4.4e-3 s |
//! | 1e5 | 1523.857 N | +3.7e-4 | +0.4 ms | −1.4e-4 s |
//! | 1e6 | 1523.146 N | −1.0e-4 | +0.1 ms | −6.4e-4 s |
//! | 1e7 | 1523.030 N | −1.8e-4 | < 0.1 ms | −7.0e-4 s |
//!
//! What remains at large k is not the lines': the canopy flies L = 3.5 m above the body, in
//! air about 3.7e-4 thinner, and the join keeps the body's position (the centre of mass is
//! m_c·L/m = 0.11 m above it).
//!
//! ## Added (apparent) mass, optional
//! The air the canopy carries along: m_a = k_a·ρ·(4/3)·π·r³, r = √(a·S0/π) the radius of the
//! canopy's current area a(t)·S0 (a the drag-area fraction of [`crate::opening`]), k_a the
//! apparent-mass coefficient (`added_mass_coefficient`; of order 1 for a hemispherical canopy,
//! J. A. Cockrell, *The Aerodynamics of Parachutes*, AGARDograph 295, 1987). It enters
//! the canopy's momentum, not its weight: (m_c + m_a)·v̇_c = m_c·g + D + T − ṁ_a·v_air,c,
//! with ṁ_a from the area's growth (ρ's change along the path is neglected).
//!
//! ## Lumped line mass
//! `line_mass_kg` (default 0) is split equally between the two ends: half with the canopy,
//! half with the body (m_c = `canopy_mass_kg` + m_l/2).

use edl_core::limits::Bounds;
use serde::{Deserialize, Serialize};

use crate::error::CaseError;
use crate::validate::within;

/// `canopy_mass_kg`, `line_mass_kg`.
pub(crate) const PACK_MASS: Bounds = Bounds::closed(0.0, 1e4, "kg");
/// `ejection.speed_m_s`.
pub(crate) const EJECTION_SPEED: Bounds = Bounds::above(0.0, 1e3, "m/s");
/// `ejection.pack_drag_area_m2`.
pub(crate) const PACK_DRAG_AREA: Bounds = Bounds::closed(0.0, 1e3, "m^2");
/// `Axial(ea_over_l_N_m:)`.
pub(crate) const AXIAL_STIFFNESS: Bounds = Bounds::closed(1.0, 1e12, "N/m");
/// `FromLines(count:)`.
pub(crate) const LINE_COUNT: Bounds = Bounds::closed(1.0, 1e4, "");
/// `FromLines(rated_strength_N:)`.
pub(crate) const RATED_STRENGTH: Bounds = Bounds::above(0.0, 1e8, "N");
/// `FromLines(elongation_at_rated:)`.
pub(crate) const ELONGATION: Bounds = Bounds::above(0.0, 1.0, "");
/// `lines.damping_ratio`.
pub(crate) const DAMPING_RATIO: Bounds = Bounds::closed(0.0, 0.99, "");
/// `added_mass_coefficient`.
pub(crate) const ADDED_MASS: Bounds = Bounds::closed(0.0, 10.0, "");
/// `rigid_after_s`.
pub(crate) const RIGID_AFTER: Bounds = Bounds::closed(0.0, 1e4, "s");
/// The largest share of the run's mass the pack may take (the body keeps at least a tenth).
pub(crate) const MAX_PACK_SHARE: f64 = 0.9;

/// A stage's deployment on elastic lines (module documentation).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Deployment {
    /// Mass of the canopy (with its bag and pilot chute) \[kg\], taken out of the body's mass.
    pub canopy_mass_kg: f64,
    /// Mass of the riser and suspension lines \[kg\], half at each end (default 0).
    #[serde(default)]
    pub line_mass_kg: f64,
    /// The pack's ejection; `None`: line stretch at the trigger + `delay_s`, lines taut.
    #[serde(default)]
    pub ejection: Option<Ejection>,
    /// The riser and suspension lines.
    pub lines: Lines,
    /// Apparent-mass coefficient k_a of the canopy (default none: no added mass).
    #[serde(default)]
    pub added_mass_coefficient: Option<f64>,
    /// Time from the end of the stage's last transition to the rigid model \[s\] (default 2).
    #[serde(default = "default_rigid_after")]
    pub rigid_after_s: f64,
}

fn default_rigid_after() -> f64 {
    2.0
}

/// The pack's ejection from the body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ejection {
    /// Speed of the pack relative to the body at ejection \[m/s\] (a mortar's muzzle speed).
    pub speed_m_s: f64,
    /// Drag area C_D·S of the pack until line stretch \[m²\] (default 0).
    #[serde(default)]
    pub pack_drag_area_m2: f64,
}

/// The riser and suspension lines as one tension-only spring–damper.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lines {
    /// The axial stiffness k = EA/L.
    pub stiffness: Stiffness,
    /// Damping ratio ζ of the axial oscillation between the two masses \[-\] (default 0).
    #[serde(default)]
    pub damping_ratio: f64,
}

/// The lines' axial stiffness.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub enum Stiffness {
    /// k = EA/L given \[N/m\].
    Axial {
        /// EA/L \[N/m\].
        #[serde(rename = "ea_over_l_N_m")]
        ea_over_l_n_m: f64,
    },
    /// k = n·F_r/(ε_r·L) from the line count, the rated strength and the elongation at it.
    FromLines {
        /// Number of lines n (the load path: all lines in parallel).
        count: f64,
        /// Rated strength of one line F_r \[N\].
        #[serde(rename = "rated_strength_N")]
        rated_strength_n: f64,
        /// Elongation at the rated strength ε_r \[-\] (0.25 = 25 %).
        elongation_at_rated: f64,
    },
}

/// The riser's parameters of one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Riser {
    /// Unstretched length L \[m\].
    pub length_m: f64,
    /// Stiffness k \[N/m\].
    pub stiffness_n_m: f64,
    /// Damping c \[N·s/m\].
    pub damping_n_s_m: f64,
    /// Canopy-end mass m_c \[kg\].
    pub canopy_mass_kg: f64,
    /// Body-end mass m_b \[kg\].
    pub body_mass_kg: f64,
}

impl Riser {
    /// The riser of a deployment on lines of length `length_m`, in a run of mass `mass_kg`.
    pub(crate) fn of(d: &Deployment, length_m: f64, mass_kg: f64) -> Self {
        let m_c = d.canopy_mass_kg + 0.5 * d.line_mass_kg;
        let m_b = mass_kg - m_c;
        let k = match d.lines.stiffness {
            Stiffness::Axial { ea_over_l_n_m } => ea_over_l_n_m,
            Stiffness::FromLines {
                count,
                rated_strength_n,
                elongation_at_rated,
            } => count * rated_strength_n / (elongation_at_rated * length_m),
        };
        let mu = m_c * m_b / (m_c + m_b);
        Riser {
            length_m,
            stiffness_n_m: k,
            damping_n_s_m: 2.0 * d.lines.damping_ratio * (k * mu).sqrt(),
            canopy_mass_kg: m_c,
            body_mass_kg: m_b,
        }
    }

    /// The tension at the separation `d` and its rate `d_rate` (module documentation).
    #[inline]
    pub(crate) fn tension(&self, d: f64, d_rate: f64) -> f64 {
        let x = d - self.length_m;
        if x <= 0.0 {
            0.0
        } else {
            (self.stiffness_n_m * x + self.damping_n_s_m * d_rate).max(0.0)
        }
    }
}

impl Deployment {
    /// Rejects a parameter outside its range; `p` is the stage's path (`stages[1]`), `line`
    /// its `line_length_m`, `mass_kg` the body's mass (with the mass margin's lower factor).
    pub(crate) fn validate(
        &self,
        p: &str,
        line: Option<f64>,
        mass_kg: f64,
    ) -> Result<(), CaseError> {
        let q = format!("{p}.deployment");
        if line.is_none() {
            return Err(CaseError::invalid(
                format!("{p}.line_length_m"),
                "none",
                "is required with a deployment on elastic lines (the unstretched length L)",
            ));
        }
        within(
            &format!("{q}.canopy_mass_kg"),
            self.canopy_mass_kg,
            PACK_MASS,
        )?;
        within(&format!("{q}.line_mass_kg"), self.line_mass_kg, PACK_MASS)?;
        let m_c = self.canopy_mass_kg + 0.5 * self.line_mass_kg;
        if m_c <= 0.0 {
            return Err(CaseError::invalid(
                format!("{q}.canopy_mass_kg"),
                self.canopy_mass_kg,
                "the canopy end must have a mass: canopy_mass_kg + line_mass_kg/2 > 0",
            ));
        }
        if m_c > MAX_PACK_SHARE * mass_kg {
            return Err(CaseError::invalid(
                format!("{q}.canopy_mass_kg"),
                self.canopy_mass_kg,
                &format!(
                    "with half the line mass, at most {} of body.mass_kg ({} kg, with the mass \
                     margin): the body keeps the rest",
                    MAX_PACK_SHARE,
                    edl_core::limits::format_number(mass_kg)
                ),
            ));
        }
        if let Some(e) = &self.ejection {
            within(
                &format!("{q}.ejection.speed_m_s"),
                e.speed_m_s,
                EJECTION_SPEED,
            )?;
            within(
                &format!("{q}.ejection.pack_drag_area_m2"),
                e.pack_drag_area_m2,
                PACK_DRAG_AREA,
            )?;
        }
        let s = format!("{q}.lines.stiffness");
        match &self.lines.stiffness {
            Stiffness::Axial { ea_over_l_n_m } => {
                within(
                    &format!("{s}.ea_over_l_N_m"),
                    *ea_over_l_n_m,
                    AXIAL_STIFFNESS,
                )?;
            }
            Stiffness::FromLines {
                count,
                rated_strength_n,
                elongation_at_rated,
            } => {
                within(&format!("{s}.count"), *count, LINE_COUNT)?;
                within(
                    &format!("{s}.rated_strength_N"),
                    *rated_strength_n,
                    RATED_STRENGTH,
                )?;
                within(
                    &format!("{s}.elongation_at_rated"),
                    *elongation_at_rated,
                    ELONGATION,
                )?;
                let k = Riser::of(self, line.unwrap_or(1.0), mass_kg).stiffness_n_m;
                if !AXIAL_STIFFNESS.contains(k) {
                    return Err(CaseError::invalid(
                        s,
                        edl_core::limits::format_number(k),
                        &format!("gives k = n·F_r/(ε_r·L) outside {AXIAL_STIFFNESS}"),
                    ));
                }
            }
        }
        within(
            &format!("{q}.lines.damping_ratio"),
            self.lines.damping_ratio,
            DAMPING_RATIO,
        )?;
        if let Some(k_a) = self.added_mass_coefficient {
            within(&format!("{q}.added_mass_coefficient"), k_a, ADDED_MASS)?;
        }
        within(
            &format!("{q}.rigid_after_s"),
            self.rigid_after_s,
            RIGID_AFTER,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn deployment(stiffness: Stiffness, zeta: f64) -> Deployment {
        Deployment {
            canopy_mass_kg: 1.0,
            line_mass_kg: 0.5,
            ejection: None,
            lines: Lines {
                stiffness,
                damping_ratio: zeta,
            },
            added_mass_coefficient: None,
            rigid_after_s: 2.0,
        }
    }

    /// k = n·F_r/(ε_r·L): 12 lines of 2 kN at 25 % over 8 m: 12·2000/(0.25·8) = 12 000 N/m;
    /// c = 2ζ√(kμ) with m_c = 1 + 0.25 = 1.25 kg, m_b = 10 − 1.25 = 8.75 kg.
    #[test]
    fn the_stiffness_from_lines_and_the_damping_follow_their_formulas() {
        let d = deployment(
            Stiffness::FromLines {
                count: 12.0,
                rated_strength_n: 2000.0,
                elongation_at_rated: 0.25,
            },
            0.1,
        );
        let r = Riser::of(&d, 8.0, 10.0);
        assert_eq!(r.stiffness_n_m, 12_000.0);
        assert_eq!(r.canopy_mass_kg, 1.25);
        assert_eq!(r.body_mass_kg, 8.75);
        let mu = 1.25 * 8.75 / 10.0;
        assert!((r.damping_n_s_m - 0.2 * (12_000.0_f64 * mu).sqrt()).abs() < 1e-12);
    }

    /// Tension only: nothing while slack, k·x + c·ẋ when stretched, never a push.
    #[test]
    fn the_lines_pull_and_never_push() {
        let d = deployment(Stiffness::Axial { ea_over_l_n_m: 1e4 }, 0.5);
        let r = Riser::of(&d, 10.0, 10.0);
        assert_eq!(r.tension(9.0, 5.0), 0.0);
        assert_eq!(r.tension(10.0, 5.0), 0.0);
        let t = r.tension(10.1, 0.2);
        assert!((t - (1e3 + r.damping_n_s_m * 0.2)).abs() < 1e-9, "{t}");
        // contracting fast: the damping would push; the line goes slack instead
        assert_eq!(r.tension(10.001, -100.0), 0.0);
    }

    #[test]
    fn validation_names_the_field_and_the_range() {
        let mut d = deployment(Stiffness::Axial { ea_over_l_n_m: 1e4 }, 1.5);
        let e = d.validate("stages[0]", Some(5.0), 10.0).unwrap_err();
        assert!(
            e.to_string()
                .contains("stages[0].deployment.lines.damping_ratio"),
            "{e}"
        );
        d.lines.damping_ratio = 0.1;
        assert!(d.validate("stages[0]", Some(5.0), 10.0).is_ok());
        let e = d.validate("stages[0]", None, 10.0).unwrap_err();
        assert!(e.to_string().contains("stages[0].line_length_m"), "{e}");
        d.canopy_mass_kg = 9.5;
        let e = d.validate("stages[0]", Some(5.0), 10.0).unwrap_err();
        assert!(
            e.to_string()
                .contains("stages[0].deployment.canopy_mass_kg"),
            "{e}"
        );
    }
}
