//! Shared helpers of the flight tests: the examples and the drag-only twin of a ParSim case.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use edl_flight::{DeploymentCheck, FlightCase, FreeFall};
use edl_parsim::{BodyDrag, ParSimCase};
use edl_tumsim::case::{AeroModel, Body, Coefficient, Inertia, Initial, Integrator};

/// The repository's examples folder.
pub fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// A ParSim example.
pub fn parsim_example(name: &str) -> ParSimCase {
    ParSimCase::from_path(&examples().join(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// A flight example.
pub fn flight_example(name: &str) -> FlightCase {
    FlightCase::from_path(&examples().join(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// The flight whose 6DOF phase is the ParSim body of `p` as a drag-only TumSim body (C_D over
/// Mach of `body.drag`, the same at every angle of attack; the reference area π d²/4), with
/// the release, planet, atmosphere, wind, stages and integration of `p`, and `free_fall`
/// integrated by DOP853 at `rtol` = `atol` = `tol`.
pub fn drag_only_twin(p: &ParSimCase, tol: f64) -> FlightCase {
    let (mach, cd) = match &p.body.drag {
        BodyDrag::PerAlpha { tables } => {
            let t = &tables[0].cd_over_mach;
            (t.x().to_vec(), t.y().to_vec())
        }
        BodyDrag::Mach { cd_over_mach } => (cd_over_mach.x().to_vec(), cd_over_mach.y().to_vec()),
        BodyDrag::Constant { cd } => (vec![0.0], vec![*cd]),
        other => panic!("no drag-only twin for {other:?}"),
    };
    let values: Vec<f64> = cd.iter().flat_map(|c| [*c, *c]).collect();
    let i = &p.initial;
    let (sin_h, cos_h) = i.heading_deg.to_radians().sin_cos();
    let (sin_g, cos_g) = i.flight_path_angle_deg.to_radians().sin_cos();
    let d = p.body.diameter_m;
    FlightCase {
        name: format!("{} (drag-only twin)", p.name),
        description: String::new(),
        earth: p.earth.clone(),
        atmosphere: p.atmosphere.clone(),
        wind: p.wind.clone(),
        wind_perturbation: p.wind_perturbation,
        launch_site: p.launch_site.clone(),
        ground_altitude_m: p.ground_altitude_m,
        free_fall: FreeFall {
            body: Body {
                mass_kg: p.body.mass_kg,
                inertia_kg_m2: Inertia {
                    ixx: 0.1,
                    iyy: 1.5,
                    izz: 1.5,
                    ixy: 0.0,
                    ixz: 0.0,
                    iyz: 0.0,
                },
            },
            aero: AeroModel::Drag {
                reference_area_m2: p
                    .body
                    .reference_area_m2
                    .unwrap_or(std::f64::consts::PI * d * d / 4.0),
                cd: Coefficient::Table {
                    mach,
                    alpha_total_deg: vec![0.0, 180.0],
                    values,
                },
            },
            initial: Initial {
                latitude_deg: i.latitude_deg,
                longitude_deg: i.longitude_deg,
                altitude_m: i.altitude_m,
                velocity_north_m_s: i.speed_m_s * cos_g * cos_h,
                velocity_east_m_s: i.speed_m_s * cos_g * sin_h,
                velocity_down_m_s: -i.speed_m_s * sin_g,
                yaw_deg: i.heading_deg,
                pitch_deg: 0.0,
                roll_deg: 0.0,
                p_deg_s: 0.0,
                q_deg_s: 0.0,
                r_deg_s: 0.0,
            },
            integrator: Integrator::Dop853 {
                rtol: tol,
                atol: tol,
                max_step_s: None,
            },
            output_step_s: 0.1,
            bay_normal_body: [-1.0, 0.0, 0.0],
            attitude_handoff: None,
        },
        descent_body: p.body.clone(),
        stages: p.stages.clone(),
        deployment_check: DeploymentCheck::default(),
        integration: p.integration.clone(),
        budget: p.budget,
    }
}
