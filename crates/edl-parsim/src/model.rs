//! The equations of motion: a point mass over the case's planet, in inertial (ECI)
//! Cartesian coordinates, with wind.
//!
//! State y = (r, v): ECI position and inertial velocity (6 components). With the planet's
//! gravitation g(r) (edl-core [`edl_core::planet::Planet`]), its rotation ω about +z and the
//! wind w (north, east; relative to the ground) at the height h(r):
//!
//! - v_rel = v − ω ẑ × r (Earth-relative velocity), v_air = v_rel − w_eci(r) with
//!   w_eci = w_n n̂ + w_e ê (the local north and east unit vectors at r, inertial axes);
//! - r̈ = g(r) − (ρ(h) |v_air| C_DA(t, M) / 2m) v_air, M = |v_air| / a(h),
//!   C_DA = C_D,body(M, α)·A_ref (if the body's drag acts) + Σ_i C_D,i(M)·S_i(t) over the open
//!   or opening canopies: every drag along −v_air.
//!
//! The wind terms are skipped when the wind is calm and the rotation terms when ω = 0 (the
//! paper's planet), so that the 2-D cases cost what they cost in 2-D; the right-hand side
//! allocates nothing and reads no file.

use std::cell::Cell;

use edl_atmos::{Atmosphere, LoadedAtmosphere, LoadedWind};
use edl_core::interpolation::{Extrapolation, segment_near};
use edl_core::table::{Table1D, Table2D};
use nalgebra::{SVector, Vector3};

use crate::case::BodyDrag;
use crate::geometry::{Geometry, Place};
use crate::opening::{AreaLaw, Shock};

/// State vector: ECI position \[m\], inertial velocity \[m/s\].
pub(crate) type State = SVector<f64, 6>;

/// The position of a state.
#[inline]
pub(crate) fn position(y: &State) -> Vector3<f64> {
    Vector3::new(y[0], y[1], y[2])
}

/// The inertial velocity of a state.
#[inline]
pub(crate) fn velocity(y: &State) -> Vector3<f64> {
    Vector3::new(y[3], y[4], y[5])
}

/// The direct evaluation of the common atmospheres (see [`Air::fast`]).
#[derive(Clone, Copy, Debug)]
pub(crate) enum FastAir {
    Us76(edl_atmos::Us76),
    /// (density, speed of sound) of a uniform atmosphere.
    Uniform(f64, f64),
    General,
}

/// The atmosphere and wind of a run, loaded once (cheap to clone: files are shared).
#[derive(Clone, Debug)]
pub(crate) struct Air {
    pub atmosphere: LoadedAtmosphere,
    /// The same model when it is US76 or uniform, evaluated directly: only the density and
    /// the speed of sound are computed ([`edl_atmos::Us76::density_speed_of_sound`]; the
    /// viscosity, temperature and molar mass are not; same values).
    pub fast: FastAir,
    pub wind: LoadedWind,
    /// Ground altitude \[m\]: below it (trial stages of the step crossing it) an atmosphere
    /// failure is answered with the air at the ground.
    pub ground: f64,
}

impl Air {
    /// The air of a loaded atmosphere and wind over the ground at `ground`.
    pub(crate) fn new(atmosphere: LoadedAtmosphere, wind: LoadedWind, ground: f64) -> Self {
        Air {
            fast: match &atmosphere {
                LoadedAtmosphere::Us76(u) => FastAir::Us76(*u),
                LoadedAtmosphere::Constant(c) => {
                    FastAir::Uniform(c.density_kg_m3, c.speed_of_sound_m_s)
                }
                _ => FastAir::General,
            },
            atmosphere,
            wind,
            ground,
        }
    }

    #[inline(always)]
    fn state(&self, h: f64) -> Result<(f64, f64), edl_atmos::AtmosError> {
        match &self.fast {
            FastAir::Uniform(rho, a) if h.is_finite() => Ok((*rho, *a)),
            FastAir::Us76(u) => u.density_speed_of_sound(h),
            _ => self
                .atmosphere
                .state(h)
                .map(|s| (s.density_kg_m3, s.speed_of_sound_m_s)),
        }
    }

    /// (density, speed of sound) at altitude `h`.
    #[inline]
    pub(crate) fn eval(&self, h: f64) -> Result<(f64, f64), edl_atmos::AtmosError> {
        match self.state(h) {
            Ok(v) => Ok(v),
            Err(e) => {
                if h < self.ground {
                    if let Ok(v) = self.state(self.ground) {
                        return Ok(v);
                    }
                }
                Err(e)
            }
        }
    }
}

/// A 1-D table prepared for repeated evaluation along a trajectory: linear interpolation,
/// clamped (as [`Table1D::eval`], but the first value for a NaN argument), with the segment
/// searched from the previous call's ([`segment_near`]) so that the usual call, near the
/// previous argument, needs no search.
#[derive(Debug)]
pub(crate) struct FastTable<'a> {
    x: &'a [f64],
    y: &'a [f64],
    hint: Cell<usize>,
}

impl<'a> FastTable<'a> {
    pub(crate) fn new(t: &'a Table1D) -> Self {
        FastTable {
            x: t.x(),
            y: t.y(),
            hint: Cell::new(0),
        }
    }

    /// The table's value at `q` (its first value for a NaN `q`).
    #[inline]
    pub(crate) fn eval(&self, q: f64) -> f64 {
        segment_near(self.x, q, Extrapolation::Clamp, &self.hint)
            .map_or(self.y[0], |s| s.value(self.y))
    }
}

/// The body's drag coefficient in the current phase.
#[derive(Debug)]
pub(crate) enum BodyCd<'a> {
    Constant(f64),
    Table(FastTable<'a>),
    Grid(&'a Table2D, f64),
}

impl<'a> BodyCd<'a> {
    /// Resolves the body's drag model at angle of attack `alpha_deg` (validated to exist).
    pub(crate) fn resolve(drag: &'a BodyDrag, alpha_deg: f64) -> Self {
        match drag {
            BodyDrag::Constant { cd } => BodyCd::Constant(*cd),
            BodyDrag::Mach { cd_over_mach } => BodyCd::Table(FastTable::new(cd_over_mach)),
            BodyDrag::PerAlpha { tables } => {
                let mut best = &tables[0];
                for t in tables {
                    if (t.alpha_deg - alpha_deg).abs() < (best.alpha_deg - alpha_deg).abs() {
                        best = t;
                    }
                }
                BodyCd::Table(FastTable::new(&best.cd_over_mach))
            }
            BodyDrag::MachAlpha { cd_mach_alpha_deg } => BodyCd::Grid(cd_mach_alpha_deg, alpha_deg),
        }
    }

    #[inline]
    pub(crate) fn eval(&self, mach: f64) -> f64 {
        match self {
            BodyCd::Constant(c) => *c,
            BodyCd::Table(t) => t.eval(mach),
            BodyCd::Grid(t, a) => t.eval(mach, *a),
        }
    }
}

/// A canopy's fixed aerodynamic data.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CanopyAero<'a> {
    /// C_D0·S0 \[m²\].
    pub cds0: f64,
    pub mach_factor: Option<&'a Table1D>,
}

impl CanopyAero<'_> {
    #[inline]
    pub(crate) fn cds(&self, mach: f64) -> f64 {
        match self.mach_factor {
            Some(t) => self.cds0 * t.eval(mach),
            None => self.cds0,
        }
    }
}

/// The configuration of one phase: what the canopies and the body do.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PhaseConfig {
    pub laws: Vec<AreaLaw>,
    pub shocks: Vec<Option<Shock>>,
    pub body_on: bool,
    pub body_alpha: f64,
    /// The stage flown on elastic lines, if any ([`crate::elastic`]): its canopy is a mass of
    /// its own and its law acts on that mass, not on the body.
    pub elastic: Option<ElasticPhase>,
}

/// The stage on elastic lines in a phase.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ElasticPhase {
    pub stage: usize,
    /// Past line stretch (the canopy's drag by its opening law, else the pack's).
    pub stretched: bool,
}

/// A trajectory sample as recorded during the run: the state; the columns are derived when
/// the trajectory is first asked for ([`crate::RunOutput`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct RawRow {
    pub t: f64,
    pub y: [f64; 6],
    pub phase: u32,
    pub config: u32,
    /// The canopy's state while the lines are elastic: its index in the recorder's
    /// `canopy_rows` ([`NO_CANOPY`] otherwise).
    pub canopy: u32,
}

/// [`RawRow::canopy`] of a row without a canopy mass of its own.
pub(crate) const NO_CANOPY: u32 = u32::MAX;

/// Everything derived at one (t, y), for the outputs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Diag {
    pub t: f64,
    pub altitude: f64,
    /// Unwrapped downrange angle (or the flat distance).
    pub theta: f64,
    /// Earth-relative speed.
    pub speed: f64,
    /// Horizontal Earth-relative speed (the ground speed).
    pub v_h: f64,
    /// Vertical speed, positive up.
    pub v_v: f64,
    pub fpa_deg: f64,
    pub airspeed: f64,
    /// Course over ground \[deg\], [0, 360).
    pub heading_deg: f64,
    pub wind_north: f64,
    pub wind_east: f64,
    pub place: Place,
    pub mach: f64,
    pub q: f64,
    pub rho: f64,
    pub body_drag: f64,
    pub total_force: f64,
    pub decel_g: f64,
    pub heat_flux: f64,
}

/// What [`Model::diag`] and [`Model::quantities`] share: air data, forces and heating.
struct Flow {
    rho: f64,
    mach: f64,
    q: f64,
    body_drag: f64,
    total_force: f64,
    decel_g: f64,
    heat_flux: f64,
}

/// Indices of the scalar quantities whose maxima the summary reports; stage loads follow.
pub(crate) const Q_SPEED: usize = 0;
pub(crate) const Q_MACH: usize = 1;
pub(crate) const Q_DYNP: usize = 2;
pub(crate) const Q_HEAT: usize = 3;
pub(crate) const Q_DECEL: usize = 4;
pub(crate) const Q_BODY: usize = 5;
pub(crate) const Q_TOTAL: usize = 6;
pub(crate) const Q_STAGE0: usize = 7;

/// The ODE system of one phase.
#[derive(Debug)]
pub(crate) struct Model<'a> {
    pub geo: &'a Geometry,
    pub air: &'a Air,
    /// ω of the planet (0: no rotation terms).
    omega: f64,
    /// (R, μ) of a sphere: the right-hand side's height and gravity share |r| (the same values
    /// as [`edl_core::planet::Planet::height`] and `gravity`, one square root fewer).
    sphere: Option<(f64, f64)>,
    pub mass: f64,
    /// 1 / `mass` (the right-hand side multiplies).
    inv_mass: f64,
    pub body_area: f64,
    pub body_on: bool,
    pub body_cd: BodyCd<'a>,
    pub nose_radius: f64,
    pub canopies: &'a [CanopyAero<'a>],
    pub laws: Vec<AreaLaw>,
    pub shocks: Vec<Option<Shock>>,
    /// The wind table's interval of the last lookup ([`LoadedWind::wind_ned_near`]: the same
    /// values as a binary search, without it along the trajectory).
    wind_hint: Cell<usize>,
    /// The last height's (density, speed of sound): the right-hand side's last evaluation is
    /// at the step's end, where the recorder evaluates next.
    air_memo: Cell<(u64, f64, f64)>,
    /// Off the sphere, the last position's height (its bits as the key): the right-hand
    /// side's last evaluation is at the step's end, where the events evaluate next (the
    /// ellipsoid's [`Planet::height`] is the height of its [`Planet::local`]: one value).
    ///
    /// [`Planet::height`]: edl_core::planet::Planet::height
    /// [`Planet::local`]: edl_core::planet::Planet::local
    height_memo: Cell<([u64; 3], f64)>,
    /// In wind, the last position's height and wind (inertial axes), its bits as the key: the
    /// right-hand side's last evaluation is at the step's end, where the recorder evaluates
    /// next (the local frame and the wind table are not evaluated twice there).
    wind_memo: Cell<([u64; 3], f64, Vector3<f64>)>,
    /// First atmosphere failure seen by the right-hand side (altitude, the model's error).
    pub air_error: std::cell::RefCell<Option<(f64, edl_atmos::AtmosError)>>,
}

/// The canopy laws acting on the body: all but the one of a stage on elastic lines.
fn body_laws(cfg: &PhaseConfig) -> Vec<AreaLaw> {
    let mut laws = cfg.laws.clone();
    if let Some(law) = cfg.elastic.and_then(|e| laws.get_mut(e.stage)) {
        *law = AreaLaw::Off;
    }
    laws
}

/// Gravitation −μ·r/|r|³ of a sphere at r, with r2 = |r|² and rn = |r| (0 at the centre).
#[inline]
fn sphere_gravity(r: &Vector3<f64>, r2: f64, rn: f64, mu: f64) -> Vector3<f64> {
    if r2 == 0.0 {
        Vector3::zeros()
    } else {
        r * (-mu / (r2 * rn))
    }
}

/// Course \[deg\] in [0, 360) of a horizontal (north, east) vector (0 for a zero vector).
fn course_deg(north: f64, east: f64) -> f64 {
    let d = east.atan2(north).to_degrees();
    let d = if d < 0.0 { d + 360.0 } else { d };
    if d >= 360.0 { 0.0 } else { d }
}

impl<'a> Model<'a> {
    /// The model of one phase.
    pub(crate) fn new(
        body: &'a crate::case::Body,
        geo: &'a Geometry,
        air: &'a Air,
        canopies: &'a [CanopyAero<'a>],
        mass: f64,
        cfg: &PhaseConfig,
    ) -> Self {
        Model {
            geo,
            air,
            omega: geo.planet.omega_rad_s(),
            sphere: match geo.planet {
                edl_core::planet::Planet::Sphere {
                    radius_m, mu_m3_s2, ..
                } => Some((radius_m, mu_m3_s2)),
                _ => None,
            },
            mass,
            inv_mass: 1.0 / mass,
            body_area: body.area_m2(),
            body_on: cfg.body_on,
            body_cd: BodyCd::resolve(&body.drag, cfg.body_alpha),
            nose_radius: body.nose_radius_m,
            canopies,
            laws: body_laws(cfg),
            shocks: cfg.shocks.clone(),
            wind_hint: Cell::new(0),
            air_memo: Cell::new((u64::MAX, f64::NAN, f64::NAN)),
            height_memo: Cell::new(([u64::MAX; 3], f64::NAN)),
            wind_memo: Cell::new(([u64::MAX; 3], f64::NAN, Vector3::zeros())),
            air_error: Default::default(),
        }
    }

    #[inline]
    pub(crate) fn air_at(&self, h: f64) -> (f64, f64) {
        let (bits, rho, a) = self.air_memo.get();
        if bits == h.to_bits() {
            return (rho, a);
        }
        match self.air.eval(h) {
            Ok(v) => {
                self.air_memo.set((h.to_bits(), v.0, v.1));
                v
            }
            Err(e) => {
                let mut first = self.air_error.borrow_mut();
                if first.is_none() {
                    *first = Some((h, e));
                }
                (0.0, 340.0)
            }
        }
    }

    /// Drag area of the body and canopies at (t, M) \[m²\].
    #[inline]
    fn drag_area(&self, t: f64, mach: f64) -> f64 {
        let mut cda = if self.body_on {
            self.body_cd.eval(mach) * self.body_area
        } else {
            0.0
        };
        for (c, law) in self.canopies.iter().zip(&self.laws) {
            if !matches!(law, AreaLaw::Off) {
                cda += c.cds(mach) * law.factor(t);
            }
        }
        cda
    }

    /// The height of a position (inlined on the sphere).
    #[inline]
    fn height(&self, r: &Vector3<f64>) -> f64 {
        match self.sphere {
            Some((radius, _)) => r.norm() - radius,
            None => {
                let key = [r.x.to_bits(), r.y.to_bits(), r.z.to_bits()];
                let (k, h) = self.height_memo.get();
                if k == key {
                    return h;
                }
                let h = self.geo.planet.height(r);
                self.height_memo.set((key, h));
                h
            }
        }
    }

    /// The gravitation at position `r` \[m/s²\].
    #[inline]
    pub(crate) fn gravity(&self, r: &Vector3<f64>) -> Vector3<f64> {
        match self.sphere {
            Some((_, mu)) => {
                let r2 = r.norm_squared();
                sphere_gravity(r, r2, r2.sqrt(), mu)
            }
            None => self.geo.planet.gravity(r),
        }
    }

    /// The altitude at a state.
    #[inline]
    pub(crate) fn altitude(&self, y: &State) -> f64 {
        self.height(&position(y))
    }

    /// Earth-relative velocity (inertial axes).
    #[inline]
    fn v_rel(&self, r: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        if self.omega == 0.0 {
            *v
        } else {
            self.geo.planet.earth_relative_velocity(r, v)
        }
    }

    /// (altitude, Earth-relative velocity, air-relative velocity) at a state: the wind's
    /// local frame only when there is wind.
    #[inline]
    pub(crate) fn velocities(&self, y: &State) -> (f64, Vector3<f64>, Vector3<f64>) {
        let r = position(y);
        let h = if self.air.wind.is_calm() {
            self.height(&r)
        } else {
            0.0
        };
        self.velocities_at(y, h)
    }

    /// [`Model::velocities`] with the height `h` already known when the wind is calm.
    #[inline]
    fn velocities_at(&self, y: &State, h: f64) -> (f64, Vector3<f64>, Vector3<f64>) {
        let r = position(y);
        let v_rel = self.v_rel(&r, &velocity(y));
        if self.air.wind.is_calm() {
            (h, v_rel, v_rel)
        } else {
            let key = [r.x.to_bits(), r.y.to_bits(), r.z.to_bits()];
            let (k, h, w_eci) = self.wind_memo.get();
            if k == key {
                return (h, v_rel, v_rel - w_eci);
            }
            let l = self.geo.planet.local(&r);
            if self.sphere.is_none() {
                self.height_memo.set((key, l.height_m));
            }
            let w = self.air.wind.wind_ned_near(l.height_m, &self.wind_hint);
            let w_eci = l.horizontal(w.x, w.y);
            self.wind_memo.set((key, l.height_m, w_eci));
            (l.height_m, v_rel, v_rel - w_eci)
        }
    }

    /// (Mach, dynamic pressure) at a state, from the airspeed.
    #[inline]
    pub(crate) fn mach_q(&self, y: &State) -> (f64, f64) {
        let (h, _, va) = self.velocities(y);
        let (rho, a) = self.air_at(h);
        let v2 = va.norm_squared();
        (v2.sqrt() / a, 0.5 * rho * v2)
    }

    /// All outputs at (t, y); the canopies' reported loads go to `loads`.
    pub(crate) fn diag(&self, t: f64, y: &State, theta_ref: f64, loads: &mut [f64]) -> Diag {
        let r = position(y);
        let l = self.geo.planet.local(&r);
        let v_rel = self.v_rel(&r, &velocity(y));
        let w = if self.air.wind.is_calm() {
            Vector3::zeros()
        } else {
            self.air.wind.wind_ned_near(l.height_m, &self.wind_hint)
        };
        let v_air = v_rel - l.horizontal(w.x, w.y);
        let speed = v_rel.norm();
        let airspeed = v_air.norm();
        let (vn, ve) = l.north_east(&v_rel);
        let v_h = vn.hypot(ve);
        let v_v = v_rel.dot(&l.up);
        let f = self.flow(t, l.height_m, airspeed, loads);
        Diag {
            t,
            altitude: l.height_m,
            theta: self.geo.downrange_angle(t, &r, theta_ref),
            speed,
            v_h,
            v_v,
            fpa_deg: if speed > 0.0 {
                v_v.atan2(v_h).to_degrees()
            } else {
                0.0
            },
            airspeed,
            heading_deg: course_deg(vn, ve),
            wind_north: w.x,
            wind_east: w.y,
            place: self.geo.place(t, &r),
            mach: f.mach,
            q: f.q,
            rho: f.rho,
            body_drag: f.body_drag,
            total_force: f.total_force,
            decel_g: f.decel_g,
            heat_flux: f.heat_flux,
        }
    }

    /// The summary quantities only (no angles, no place) at (t, y), into `out`; returns the
    /// altitude. The hot path of the maxima search.
    #[inline]
    pub(crate) fn quantities(&self, t: f64, y: &State, loads: &mut [f64], out: &mut [f64]) -> f64 {
        let (altitude, v_rel, v_air) = self.velocities(y);
        let f = self.flow(t, altitude, v_air.norm(), loads);
        out[Q_SPEED] = v_rel.norm();
        out[Q_MACH] = f.mach;
        out[Q_DYNP] = f.q;
        out[Q_HEAT] = f.heat_flux;
        out[Q_DECEL] = f.decel_g;
        out[Q_BODY] = f.body_drag;
        out[Q_TOTAL] = f.total_force;
        out[Q_STAGE0..].copy_from_slice(loads);
        altitude
    }
    /// Air data, forces and heating at `altitude` and airspeed `speed` (time `t` for the canopies); the
    /// canopies' reported loads go to `loads`.
    #[inline]
    fn flow(&self, t: f64, altitude: f64, speed: f64, loads: &mut [f64]) -> Flow {
        let (rho, a) = self.air_at(altitude);
        let mach = if a > 0.0 { speed / a } else { 0.0 };
        let q = 0.5 * rho * speed * speed;
        let body_drag = if self.body_on {
            q * self.body_cd.eval(mach) * self.body_area
        } else {
            0.0
        };
        let total_force = body_drag + self.loads(t, q, mach, loads);
        Flow {
            rho,
            mach,
            q,
            body_drag,
            total_force,
            decel_g: total_force / (self.mass * edl_core::constants::G0),
            heat_flux: if rho > 0.0 {
                edl_core::heating::sutton_graves_heat_flux(rho, speed, self.nose_radius)
            } else {
                0.0
            },
        }
    }

    /// The canopies' reported loads into `loads`; returns their sum.
    #[inline]
    fn loads(&self, t: f64, q: f64, mach: f64, loads: &mut [f64]) -> f64 {
        let mut total = 0.0;
        for (k, ((c, law), shock)) in self
            .canopies
            .iter()
            .zip(&self.laws)
            .zip(&self.shocks)
            .enumerate()
        {
            let f = if matches!(law, AreaLaw::Off) {
                0.0
            } else {
                let mut f = q * c.cds(mach) * law.factor(t);
                if let Some(s) = shock {
                    f *= s.multiplier(t);
                }
                f
            };
            loads[k] = f;
            total += f;
        }
        total
    }
}

impl edl_ode::OdeSystem<6> for Model<'_> {
    #[inline]
    fn rhs(&self, t: f64, y: &State) -> State {
        let r = position(y);
        let (h_sphere, g) = match self.sphere {
            Some((radius, mu)) => {
                let r2 = r.norm_squared();
                let rn = r2.sqrt();
                (rn - radius, sphere_gravity(&r, r2, rn, mu))
            }
            // with wind, `velocities_at` finds the height with the local frame
            None => (
                if self.air.wind.is_calm() {
                    self.height(&r)
                } else {
                    0.0
                },
                self.geo.planet.gravity(&r),
            ),
        };
        let (h, _, va) = self.velocities_at(y, h_sphere);
        let (rho, a) = self.air_at(h);
        let speed = va.norm();
        let mach = if a > 0.0 { speed / a } else { 0.0 };
        let k = 0.5 * rho * speed * self.drag_area(t, mach) * self.inv_mass;
        State::new(
            y[3],
            y[4],
            y[5],
            g.x - k * va.x,
            g.y - k * va.y,
            g.z - k * va.z,
        )
    }
}

impl crate::phase_system::PhaseSystem<6> for Model<'_> {
    fn geo(&self) -> &Geometry {
        self.geo
    }
    #[inline]
    fn body_state(&self, y: &State) -> State {
        *y
    }
    #[inline]
    fn canopy_state(&self, _y: &State) -> Option<State> {
        None
    }
    #[inline]
    fn quantities(&self, t: f64, y: &State, loads: &mut [f64], out: &mut [f64]) -> f64 {
        Model::quantities(self, t, y, loads, out)
    }
    #[inline]
    fn altitude(&self, y: &State) -> f64 {
        Model::altitude(self, y)
    }
    #[inline]
    fn mach_q(&self, y: &State) -> (f64, f64) {
        Model::mach_q(self, y)
    }
    fn take_air_error(&self) -> Option<(f64, edl_atmos::AtmosError)> {
        self.air_error.take()
    }
}
