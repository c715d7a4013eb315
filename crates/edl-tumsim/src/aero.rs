//! Aerodynamic forces and moments, built from the case's [`AeroModel`].
//!
//! Inputs: the air-relative velocity in body axes (u, v, w) with V = |(u, v, w)|, the body
//! rates relative to the air (p, q, r) \[rad/s\], density ρ and speed of sound a.
//! With q̄ = ½ ρ V² and the aerodynamic angles α_t = atan2(√(v² + w²), u) ∈ \[0, π\],
//! φ_A = atan2(v, w) (edl-core), Mach M = V / a.
//!
//! Axisymmetric body (Stratos III paper, eqs. 10-18; A reference area, d reference diameter):
//! ```text
//! X = −q̄ A C_X
//! Y =  q̄ A [−C_Zα v/V + C_Ypα (p d/2V)(w/V)]
//! Z =  q̄ A [−C_Zα w/V − C_Ypα (p d/2V)(v/V)]
//! L =  q̄ A d [C_l + C_lp p d/2V]
//! M =  q̄ A d [ C_mα w/V + C_mq q d/2V]
//! N =  q̄ A d [−C_mα v/V + C_mq r d/2V]
//! ```
//! Body-axis model (NASA/TM-2015-218675 brick; S area, b span, c̄ chord):
//! ```text
//! F = q̄ S (C_X, C_Y, C_Z)
//! L = q̄ S b [C_l + C_lp p b/2V + C_lr r b/2V]
//! M = q̄ S c̄ [C_m + C_mq q c̄/2V]
//! N = q̄ S b [C_n + C_np p b/2V + C_nr r b/2V]
//! ```
//! Drag-only model: F = −q̄ S C_D (u, v, w)/V.
//!
//! Every product q̄ · (x/V) is evaluated as (½ ρ V) · x and q̄ · (x/V)(y/V) as ½ ρ x y, so a body
//! at rest relative to the air gets exactly zero force and moment, never 0/0.
//! Moments are computed about the moment reference point r_ref (relative to the centre of
//! gravity, body axes) and transferred: M_cg = M_ref + r_ref × F.

use edl_core::table::{Table1D, Table2D};
use nalgebra::Vector3;

use crate::case::{AeroModel, BodyPoint, Coefficient, validate_coefficient};
use crate::error::CaseError;

/// A coefficient ready to evaluate.
#[derive(Clone, Debug)]
pub(crate) enum Coef {
    Zero,
    Constant(f64),
    /// Bilinear table over (Mach, α_t) with the even-symmetry remapping of the end intervals
    /// at α_t = 0 and π (see [`remap_alpha`]).
    Table(Table2D, AlphaEnds),
    /// c0 + c2 ε² + c4 ε⁴, each a Mach table (None: zero).
    Series(Table1D, Option<Table1D>, Option<Table1D>),
}

impl Coef {
    /// Checks the coefficient (the error names `field`) and builds it.
    fn build(field: &str, c: &Coefficient) -> Result<Coef, CaseError> {
        validate_coefficient(field, c)?;
        let err = |e: edl_core::table::TableError| {
            CaseError::invalid(field, format!("{c:?}"), &e.to_string())
        };
        Ok(match c {
            Coefficient::Constant(v) if *v == 0.0 => Coef::Zero,
            Coefficient::Constant(v) => Coef::Constant(*v),
            Coefficient::Table {
                mach,
                alpha_total_deg,
                values,
            } => {
                // Table2D needs the degree axis converted; a single breakpoint on an axis is
                // padded to two identical rows/columns so any shape is accepted.
                let (mut x, mut y, mut z) = (
                    mach.clone(),
                    alpha_total_deg
                        .iter()
                        .map(|a| a.to_radians())
                        .collect::<Vec<_>>(),
                    values.clone(),
                );
                if y.len() == 1 {
                    y.push(y[0] + 1.0);
                    z = z.iter().flat_map(|v| [*v, *v]).collect();
                }
                if x.len() == 1 {
                    x.push(x[0] + 1.0);
                    let row = z.clone();
                    z.extend(row);
                }
                let ends = AlphaEnds::new(&y);
                Coef::Table(Table2D::new(x, y, z).map_err(err)?, ends)
            }
            Coefficient::Series { mach, c0, c2, c4 } => {
                let t0 = Table1D::new(mach.clone(), c0.clone()).map_err(err)?;
                let opt = |v: &Vec<f64>| -> Result<Option<Table1D>, CaseError> {
                    if v.is_empty() || v.iter().all(|x| *x == 0.0) {
                        Ok(None)
                    } else {
                        Ok(Some(Table1D::new(mach.clone(), v.clone()).map_err(err)?))
                    }
                };
                Coef::Series(t0, opt(c2)?, opt(c4)?)
            }
        })
    }

    /// Value at Mach `m` and total angle of attack `alpha_t` \[rad\].
    #[inline]
    pub(crate) fn eval(&self, m: f64, alpha_t: f64) -> f64 {
        match self {
            Coef::Zero => 0.0,
            Coef::Constant(v) => *v,
            Coef::Table(t, ends) => t.eval(m, ends.remap(alpha_t)),
            Coef::Series(c0, c2, c4) => {
                let e2 = alpha_t.sin().powi(2);
                let mut v = c0.eval(m);
                if let Some(c) = c2 {
                    v += c.eval(m) * e2;
                }
                if let Some(c) = c4 {
                    v += c.eval(m) * e2 * e2;
                }
                v
            }
        }
    }

    fn is_zero(&self) -> bool {
        matches!(self, Coef::Zero)
    }
}

/// Smoothness at α_t = 0 and α_t = π.
///
/// A coefficient of an axisymmetric body is an even function of the pitch-plane angle of attack
/// about 0 and about π, but α_t = |α| there, so interpolating linearly in α_t puts a kink (a
/// |α| term) exactly where a stable body oscillates. When the table's first breakpoint is 0 (or
/// its last is 180°), the first (last) interval is therefore interpolated quadratically in α_t
/// with zero slope at the end: α' = α₁ (α_t/α₁)² is looked up linearly, giving
/// c = c₀ + (c₁ − c₀)(α_t/α₁)², the same values at the breakpoints and a smooth even function.
#[derive(Clone, Copy, Debug)]
pub(crate) struct AlphaEnds {
    /// α₁ when the first breakpoint is 0.
    first: Option<f64>,
    /// π − α_{n−2} when the last breakpoint is π.
    last: Option<f64>,
}

impl AlphaEnds {
    fn new(alpha_rad: &[f64]) -> AlphaEnds {
        let n = alpha_rad.len();
        let pi = std::f64::consts::PI;
        AlphaEnds {
            first: (n >= 2 && alpha_rad[0] == 0.0).then(|| alpha_rad[1]),
            last: (n >= 2 && (alpha_rad[n - 1] - pi).abs() < 1e-12).then(|| pi - alpha_rad[n - 2]),
        }
    }

    /// The remapped angle of attack (see the type's documentation).
    #[inline]
    fn remap(&self, alpha_t: f64) -> f64 {
        if let Some(a1) = self.first {
            if alpha_t < a1 {
                let r = alpha_t / a1;
                return a1 * r * r;
            }
        }
        if let Some(d1) = self.last {
            let d = std::f64::consts::PI - alpha_t;
            if d < d1 {
                let r = d / d1;
                return std::f64::consts::PI - d1 * r * r;
            }
        }
        alpha_t
    }
}

/// The aerodynamic model, ready to evaluate.
// Built once per run and evaluated in the hot path: the variants stay inline (no indirection).
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
pub(crate) enum Aero {
    None,
    Drag {
        area: f64,
        cd: Coef,
    },
    Axisymmetric {
        area: f64,
        diameter: f64,
        r_ref: Vector3<f64>,
        cx: Coef,
        cz_alpha: Coef,
        cyp_alpha: Coef,
        cl: Coef,
        clp: Coef,
        cm_alpha: Coef,
        cmq: Coef,
    },
    BodyAxis {
        area: f64,
        span: f64,
        chord: f64,
        r_ref: Vector3<f64>,
        /// cx, cy, cz, cl, cm, cn, clp, clr, cmq, cnp, cnr
        c: Box<[Coef; 11]>,
    },
}

/// Forces, moments and the flow quantities computed with them.
#[derive(Clone, Copy, Debug)]
pub(crate) struct AeroResult {
    /// Aerodynamic force, body axes \[N\].
    pub force: Vector3<f64>,
    /// Aerodynamic moment about the centre of gravity, body axes \[N·m\].
    pub moment: Vector3<f64>,
    /// Total angle of attack α_t \[rad\] (the aerodynamic roll angle is not needed here).
    pub alpha_total: f64,
    pub mach: f64,
    pub dynamic_pressure: f64,
}

fn point(p: &BodyPoint) -> Vector3<f64> {
    Vector3::new(p.x_m, p.y_m, p.z_m)
}

impl Aero {
    /// Builds the evaluator, checking every coefficient (the error names `aero.<name>`).
    pub(crate) fn build(model: &AeroModel) -> Result<Aero, CaseError> {
        Ok(match model {
            AeroModel::None => Aero::None,
            AeroModel::Drag {
                reference_area_m2,
                cd,
            } => Aero::Drag {
                area: *reference_area_m2,
                cd: Coef::build("aero.cd", cd)?,
            },
            AeroModel::Axisymmetric {
                reference_area_m2,
                reference_diameter_m,
                moment_reference_from_cg_m,
                cx,
                cz_alpha,
                cyp_alpha,
                cl,
                clp,
                cm_alpha,
                cmq,
            } => Aero::Axisymmetric {
                area: *reference_area_m2,
                diameter: *reference_diameter_m,
                r_ref: point(moment_reference_from_cg_m),
                cx: Coef::build("aero.cx", cx)?,
                cz_alpha: Coef::build("aero.cz_alpha", cz_alpha)?,
                cyp_alpha: Coef::build("aero.cyp_alpha", cyp_alpha)?,
                cl: Coef::build("aero.cl", cl)?,
                clp: Coef::build("aero.clp", clp)?,
                cm_alpha: Coef::build("aero.cm_alpha", cm_alpha)?,
                cmq: Coef::build("aero.cmq", cmq)?,
            },
            AeroModel::BodyAxis {
                reference_area_m2,
                span_m,
                chord_m,
                moment_reference_from_cg_m,
                cx,
                cy,
                cz,
                cl,
                cm,
                cn,
                clp,
                clr,
                cmq,
                cnp,
                cnr,
            } => {
                let c = [
                    Coef::build("aero.cx", cx)?,
                    Coef::build("aero.cy", cy)?,
                    Coef::build("aero.cz", cz)?,
                    Coef::build("aero.cl", cl)?,
                    Coef::build("aero.cm", cm)?,
                    Coef::build("aero.cn", cn)?,
                    Coef::build("aero.clp", clp)?,
                    Coef::build("aero.clr", clr)?,
                    Coef::build("aero.cmq", cmq)?,
                    Coef::build("aero.cnp", cnp)?,
                    Coef::build("aero.cnr", cnr)?,
                ];
                if c.iter().all(Coef::is_zero) {
                    // No force or moment at all: skip the air data in the hot path.
                    return Ok(Aero::None);
                }
                Aero::BodyAxis {
                    area: *reference_area_m2,
                    span: *span_m,
                    chord: *chord_m,
                    r_ref: point(moment_reference_from_cg_m),
                    c: Box::new(c),
                }
            }
        })
    }

    /// Forces and moments for the air-relative velocity `v_air` (body axes, m/s), air-relative
    /// body rates `w_air` (rad/s), density and speed of sound.
    #[inline]
    pub(crate) fn evaluate(
        &self,
        v_air: &Vector3<f64>,
        w_air: &Vector3<f64>,
        density: f64,
        speed_of_sound: f64,
    ) -> AeroResult {
        let speed = v_air.norm();
        // α_t = atan2(√(v² + w²), u) ∈ [0, π], as edl_core::aero::aero_angles (0 at rest).
        let at = (v_air.y * v_air.y + v_air.z * v_air.z)
            .sqrt()
            .atan2(v_air.x);
        let mach = if speed_of_sound > 0.0 {
            speed / speed_of_sound
        } else {
            0.0
        };
        let half_rho = 0.5 * density;
        let hrv = half_rho * speed; // ½ ρ V
        let qbar = hrv * speed;
        let (v, w) = (v_air.y, v_air.z);
        let (p, q, r) = (w_air.x, w_air.y, w_air.z);
        let zero = Vector3::zeros();
        let (force, moment, r_ref) = match self {
            Aero::None => (zero, zero, zero),
            Aero::Drag { area, cd } => {
                let f = -(hrv * area * cd.eval(mach, at)) * v_air;
                (f, zero, zero)
            }
            Aero::Axisymmetric {
                area,
                diameter,
                r_ref,
                cx,
                cz_alpha,
                cyp_alpha,
                cl,
                clp,
                cm_alpha,
                cmq,
            } => {
                let d = *diameter;
                let c_x = cx.eval(mach, at);
                let c_za = cz_alpha.eval(mach, at);
                let c_ma = cm_alpha.eval(mach, at);
                let mut fy = -c_za * hrv * v;
                let mut fz = -c_za * hrv * w;
                if !cyp_alpha.is_zero() {
                    let c = cyp_alpha.eval(mach, at);
                    // q̄ (p d / 2V)(w/V) = ½ ρ p d w / 2
                    fy += c * half_rho * p * d * w * 0.5;
                    fz -= c * half_rho * p * d * v * 0.5;
                }
                let f = Vector3::new(-qbar * c_x, fy, fz) * *area;
                let damp = hrv * d * 0.5; // q̄ d/(2V)
                let l = qbar * cl.eval(mach, at) + clp.eval(mach, at) * damp * p;
                let cmq_v = cmq.eval(mach, at);
                let m = c_ma * hrv * w + cmq_v * damp * q;
                let n = -c_ma * hrv * v + cmq_v * damp * r;
                (f, Vector3::new(l, m, n) * (*area * d), *r_ref)
            }
            Aero::BodyAxis {
                area,
                span,
                chord,
                r_ref,
                c,
            } => {
                let (b, cb) = (*span, *chord);
                let e = |k: usize| c[k].eval(mach, at);
                let f = Vector3::new(e(0), e(1), e(2)) * (qbar * area);
                let db = hrv * b * 0.5; // q̄ b/(2V)
                let dc = hrv * cb * 0.5;
                let l = (qbar * e(3) + db * (e(6) * p + e(7) * r)) * area * b;
                let m = (qbar * e(4) + dc * e(8) * q) * area * cb;
                let n = (qbar * e(5) + db * (e(9) * p + e(10) * r)) * area * b;
                (f, Vector3::new(l, m, n), *r_ref)
            }
        };
        let moment = moment + r_ref.cross(&force);
        AeroResult {
            force,
            moment,
            alpha_total: at,
            mach,
            dynamic_pressure: qbar,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::{AeroModel, BodyPoint, Coefficient};

    fn c(v: f64) -> Coefficient {
        Coefficient::Constant(v)
    }

    fn axisymmetric(r_ref: BodyPoint) -> Aero {
        let m = AeroModel::Axisymmetric {
            reference_area_m2: 0.5,
            reference_diameter_m: 0.8,
            moment_reference_from_cg_m: r_ref,
            cx: c(0.3),
            cz_alpha: c(2.0),
            cyp_alpha: c(0.4),
            cl: c(0.01),
            clp: c(-0.1),
            cm_alpha: c(-1.5),
            cmq: c(-6.0),
        };
        Aero::build(&m).unwrap_or_else(|e| panic!("{e}"))
    }

    /// A body-axis model with only the direct damping terms C_lp = C_mq = C_nr = `damping`.
    fn body_axis(area: f64, span: f64, chord: f64, damping: f64) -> AeroModel {
        AeroModel::BodyAxis {
            reference_area_m2: area,
            span_m: span,
            chord_m: chord,
            moment_reference_from_cg_m: BodyPoint::default(),
            cx: c(0.0),
            cy: c(0.0),
            cz: c(0.0),
            cl: c(0.0),
            cm: c(0.0),
            cn: c(0.0),
            clp: c(damping),
            clr: c(0.0),
            cmq: c(damping),
            cnp: c(0.0),
            cnr: c(damping),
        }
    }

    #[test]
    fn axisymmetric_matches_the_papers_equations() {
        let a = axisymmetric(BodyPoint::default());
        let (rho, sound) = (0.8, 320.0);
        let v = Vector3::new(250.0, -30.0, 45.0);
        let w = Vector3::new(0.7, -0.2, 0.3);
        let r = a.evaluate(&v, &w, rho, sound);
        let vv = v.norm();
        let q = 0.5 * rho * vv * vv;
        let (area, d) = (0.5, 0.8);
        let x = -q * area * 0.3;
        let y = q * area * (-2.0 * v.y / vv + 0.4 * w.x * d / (2.0 * vv) * v.z / vv);
        let z = q * area * (-2.0 * v.z / vv - 0.4 * w.x * d / (2.0 * vv) * v.y / vv);
        let l = q * area * d * (0.01 - 0.1 * w.x * d / (2.0 * vv));
        let m = q * area * d * (-1.5 * v.z / vv - 6.0 * w.y * d / (2.0 * vv));
        let n = q * area * d * (1.5 * v.y / vv - 6.0 * w.z * d / (2.0 * vv));
        let f_ref = Vector3::new(x, y, z);
        let m_ref = Vector3::new(l, m, n);
        assert!((r.force - f_ref).norm() < 1e-10 * f_ref.norm());
        assert!((r.moment - m_ref).norm() < 1e-10 * m_ref.norm());
        assert!((r.mach - vv / sound).abs() < 1e-15);
        assert!((r.dynamic_pressure - q).abs() < 1e-9);
        // Statically stable: positive w (positive α) gives a nose-down moment.
        assert!(
            a.evaluate(
                &Vector3::new(100.0, 0.0, 10.0),
                &Vector3::zeros(),
                1.0,
                300.0
            )
            .moment
            .y < 0.0
        );
    }

    #[test]
    fn moments_are_transferred_to_the_centre_of_gravity() {
        let offset = BodyPoint {
            x_m: 0.35,
            y_m: -0.02,
            z_m: 0.05,
        };
        let a0 = axisymmetric(BodyPoint::default());
        let a1 = axisymmetric(offset);
        let v = Vector3::new(200.0, 20.0, -60.0);
        let w = Vector3::new(0.1, 0.2, -0.3);
        let r0 = a0.evaluate(&v, &w, 1.1, 330.0);
        let r1 = a1.evaluate(&v, &w, 1.1, 330.0);
        let arm = Vector3::new(0.35, -0.02, 0.05);
        assert_eq!(r0.force, r1.force);
        let expected = r0.moment + arm.cross(&r0.force);
        assert!((r1.moment - expected).norm() < 1e-12 * expected.norm());
    }

    #[test]
    fn zero_airspeed_gives_zero_and_never_nan() {
        for a in [
            axisymmetric(BodyPoint {
                x_m: 0.2,
                y_m: 0.0,
                z_m: 0.0,
            }),
            Aero::build(&AeroModel::Drag {
                reference_area_m2: 0.1,
                cd: c(1.0),
            })
            .unwrap_or_else(|e| panic!("{e}")),
        ] {
            let r = a.evaluate(&Vector3::zeros(), &Vector3::new(1.0, 2.0, 3.0), 1.2, 340.0);
            assert_eq!(r.force, Vector3::zeros());
            assert_eq!(r.moment, Vector3::zeros());
            assert_eq!(r.alpha_total, 0.0);
            assert_eq!(r.mach, 0.0);
        }
    }

    #[test]
    fn drag_opposes_the_airflow_and_body_axis_damping() {
        let a = Aero::build(&AeroModel::Drag {
            reference_area_m2: 0.0182415,
            cd: c(0.1),
        })
        .unwrap_or_else(|e| panic!("{e}"));
        let v = Vector3::new(3.0, -4.0, 12.0);
        let r = a.evaluate(&v, &Vector3::zeros(), 1.0, 340.0);
        let expected = -0.5 * 13.0 * 13.0 * 0.0182415 * 0.1 * v / 13.0;
        assert!((r.force - expected).norm() < 1e-14);
        // NESC brick damping: L = q S b Clp p b/(2V), etc.
        let m = body_axis(0.0206449, 0.101599, 0.203201, -1.0);
        let b = Aero::build(&m).unwrap_or_else(|e| panic!("{e}"));
        let (vv, rho) = (100.0, 0.5);
        let w = Vector3::new(0.3, -0.4, 0.5);
        let r = b.evaluate(&Vector3::new(vv, 0.0, 0.0), &w, rho, 300.0);
        let q = 0.5 * rho * vv * vv;
        let s = 0.0206449;
        let (span, chord) = (0.101599, 0.203201);
        let expected = Vector3::new(
            -q * s * span * w.x * span / (2.0 * vv),
            -q * s * chord * w.y * chord / (2.0 * vv),
            -q * s * span * w.z * span / (2.0 * vv),
        );
        assert!((r.moment - expected).norm() < 1e-14);
        // All-zero body-axis coefficients are no aerodynamics at all.
        let zero = body_axis(1.0, 1.0, 1.0, 0.0);
        assert!(matches!(Aero::build(&zero), Ok(Aero::None)));
    }

    #[test]
    fn tables_interpolate_and_are_smooth_at_zero_incidence() {
        let t = Coefficient::Table {
            mach: vec![0.0, 2.0],
            alpha_total_deg: vec![0.0, 10.0, 90.0, 180.0],
            values: vec![1.0, 2.0, 3.0, 4.0, 3.0, 4.0, 5.0, 6.0],
        };
        let c = Coef::build("t", &t).unwrap_or_else(|e| panic!("{e}"));
        // Linear in Mach, linear inside an interior interval.
        assert!((c.eval(1.0, 50f64.to_radians()) - 3.5).abs() < 1e-12);
        assert!((c.eval(0.0, 10f64.to_radians()) - 2.0).abs() < 1e-12);
        // First interval: quadratic with zero slope at 0.
        assert!((c.eval(0.0, 5f64.to_radians()) - 1.25).abs() < 1e-12);
        assert!((c.eval(0.0, 0.0) - 1.0).abs() < 1e-15);
        // Last interval: quadratic with zero slope at 180.
        assert!((c.eval(0.0, 135f64.to_radians()) - 3.75).abs() < 1e-12);
        // Clamped in Mach.
        assert!((c.eval(5.0, 0.0) - 3.0).abs() < 1e-12);
        let s = Coefficient::Series {
            mach: vec![0.0, 1.0],
            c0: vec![0.3, 0.5],
            c2: vec![1.0, 1.0],
            c4: vec![],
        };
        let c = Coef::build("s", &s).unwrap_or_else(|e| panic!("{e}"));
        let e2 = 30f64.to_radians().sin().powi(2);
        assert!((c.eval(0.5, 30f64.to_radians()) - (0.4 + e2)).abs() < 1e-12);
    }
}
