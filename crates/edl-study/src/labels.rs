//! Human labels with units for every trajectory column (ParSim, TumSim) and every study
//! metric (the flattened summary, [`crate::metrics`]), used by every plot and report.
//!
//! A name is read as a path of segments (`stages[drogue].deploy.altitude_m`): the stage
//! (`stages[drogue]` or `stages[name=drogue]`) becomes a `drogue: ` prefix, the last segment
//! gives the quantity and its unit (the unit from the name's suffix, the convention of
//! DESIGN.md §5: `_m_s` → m/s, `_Pa` → Pa, `_deg` → deg ...; the quantity from [`QUANTITIES`]
//! or the words of the name), and the segments between give where it was taken (`landing` →
//! "at landing", `deploy` → "at deployment", `max_mach_at` → "at max Mach"). So
//! `stages[drogue].deploy.altitude_m` reads "drogue: altitude at deployment \[m\]". A name that
//! is not in the tables still gets a readable label from its words and suffix.

/// A label: the quantity (with where and which stage) and its unit (empty: dimensionless).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Label {
    /// The quantity, e.g. "drogue: altitude at deployment".
    pub text: String,
    /// The unit, e.g. "m" (empty for a dimensionless quantity or a flag).
    pub unit: String,
}

impl Label {
    /// "text [unit]", or the text alone for a dimensionless quantity.
    pub fn with_unit(&self) -> String {
        if self.unit.is_empty() {
            self.text.clone()
        } else {
            format!("{} [{}]", self.text, self.unit)
        }
    }
}

/// Unit suffixes of names and their units, longest first.
pub const UNITS: [(&str, &str); 18] = [
    ("_W_m2", "W/m²"),
    ("_J_m2", "J/m²"),
    ("_kg_m3", "kg/m³"),
    ("_deg_s", "deg/s"),
    ("_m_s2", "m/s²"),
    ("_m_s", "m/s"),
    ("_kg_m2", "kg·m²"),
    ("_m2", "m²"),
    ("_Pa", "Pa"),
    ("_pa", "Pa"),
    ("_kg", "kg"),
    ("_deg", "deg"),
    ("_km", "km"),
    ("_N", "N"),
    ("_K", "K"),
    ("_m", "m"),
    ("_s", "s"),
    ("_g", "g"),
];

/// Quantities whose words alone would not read well (name without its unit suffix → text),
/// and dimensionless names with a unit of their own.
pub const QUANTITIES: [(&str, &str); 30] = [
    ("p", "roll rate p"),
    ("q", "pitch rate q"),
    ("r", "yaw rate r"),
    ("yaw", "yaw ψ"),
    ("pitch", "pitch θ"),
    ("roll", "roll φ"),
    ("alpha_total", "total angle of attack"),
    ("max_alpha_total", "max total angle of attack"),
    ("bay_flow_angle", "angle between bay normal and flow"),
    ("aero_roll", "aerodynamic roll angle"),
    ("mach", "Mach number"),
    ("max_mach", "max Mach number"),
    ("velocity_north", "north velocity"),
    ("velocity_east", "east velocity"),
    ("velocity_down", "down velocity"),
    ("eci_x", "ECI x"),
    ("eci_y", "ECI y"),
    ("eci_z", "ECI z"),
    ("eci_vx", "ECI velocity x"),
    ("eci_vy", "ECI velocity y"),
    ("eci_vz", "ECI velocity z"),
    ("range", "downrange distance"),
    ("drift", "distance from the launch site"),
    ("north", "north of the launch site"),
    ("east", "east of the launch site"),
    ("envelope_pass", "all envelope checks pass"),
    ("pass", "check passes"),
    ("deployed", "deployed"),
    ("force", "force"),
    ("time", "time"),
];

/// Where-segments (between the stage and the quantity) and how they read.
const PLACES: [(&str, &str); 10] = [
    ("landing", "at landing"),
    ("initial", "at release"),
    ("deploy", "at deployment"),
    ("trigger", "at trigger"),
    ("line_stretch", "at line stretch"),
    ("full_open", "at full opening"),
    ("disreef", "at disreef"),
    ("end", "at the end"),
    ("peak_force", "at peak force"),
    ("max_speed", "at max speed"),
];

/// The quantity and unit of one name segment.
fn quantity(segment: &str) -> (String, String) {
    let (stem, unit) = UNITS
        .iter()
        .find_map(|(suffix, unit)| {
            segment
                .strip_suffix(suffix)
                .filter(|s| !s.is_empty())
                .map(|s| (s, *unit))
        })
        .unwrap_or((segment, ""));
    let stem = stem.trim_end_matches("_at");
    let text = QUANTITIES
        .iter()
        .find(|(k, _)| *k == stem)
        .map_or_else(|| stem.replace('_', " "), |(_, t)| (*t).to_string());
    (text, unit.to_string())
}

/// How a where-segment reads ("at landing", "at max Mach number"; a reefed stage's
/// `peaks[disreef_1]` "at the disreef 1 peak").
fn place(segment: &str) -> String {
    if let Some((_, t)) = PLACES.iter().find(|(k, _)| *k == segment) {
        return (*t).to_string();
    }
    if let Some(which) = segment
        .strip_prefix("peaks[")
        .and_then(|s| s.strip_suffix(']'))
    {
        return format!("at the {} peak", which.replace('_', " "));
    }
    format!("at {}", quantity(segment).0)
}

/// The label of a trajectory column or a metric (module docs).
pub fn label(name: &str) -> Label {
    let mut segments: Vec<&str> = name.split('.').collect();
    let mut prefix = String::new();
    if let Some(first) = segments.first() {
        if let Some(stage) = first
            .strip_prefix("stages[")
            .and_then(|s| s.strip_suffix(']'))
        {
            prefix = format!("{}: ", stage.trim_start_matches("name="));
            segments.remove(0);
        }
    }
    let Some((last, middle)) = segments.split_last() else {
        return Label {
            text: name.to_string(),
            unit: String::new(),
        };
    };
    // `envelope.mach.margin` → "Mach number envelope margin"; `force_drogue_N` → "drogue force".
    let (mut text, unit, wheres) = match middle {
        [wheres @ .., "envelope", what] => (
            format!("{} envelope {last}", quantity(what).0),
            String::new(),
            wheres,
        ),
        _ => match last
            .strip_prefix("force_")
            .and_then(|s| s.strip_suffix("_N"))
        {
            Some(stage) if middle.is_empty() => (format!("{stage} force"), "N".to_string(), middle),
            _ => {
                let (t, u) = quantity(last);
                (t, u, middle)
            }
        },
    };
    let places: Vec<String> = wheres.iter().map(|s| place(s)).collect();
    if !places.is_empty() {
        text = format!("{text} {}", places.join(" "));
    }
    Label {
        text: format!("{prefix}{text}"),
        unit,
    }
}

/// "text [unit]" of a name ([`label`], [`Label::with_unit`]).
pub fn with_unit(name: &str) -> String {
    label(name).with_unit()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_and_metrics_read_as_words_with_units() {
        let cases = [
            ("altitude_m", "altitude [m]"),
            ("speed_m_s", "speed [m/s]"),
            ("dynamic_pressure_Pa", "dynamic pressure [Pa]"),
            ("heat_flux_W_m2", "heat flux [W/m²]"),
            ("p_deg_s", "roll rate p [deg/s]"),
            ("alpha_total_deg", "total angle of attack [deg]"),
            ("force_drogue_N", "drogue force [N]"),
            ("mach", "Mach number"),
            ("landing.speed_m_s", "speed at landing [m/s]"),
            (
                "stages[drogue].deploy.altitude_m",
                "drogue: altitude at deployment [m]",
            ),
            ("stages[name=main].area_m2", "main: area [m²]"),
            (
                "stages[drogue].peak_force.force_N",
                "drogue: force at peak force [N]",
            ),
            (
                "stages[main].peaks[disreef_1].force_N",
                "main: force at the disreef 1 peak [N]",
            ),
            (
                "stages[main].peaks[opening].time_s",
                "main: time at the opening peak [s]",
            ),
            ("max_mach_at.altitude_m", "altitude at max Mach number [m]"),
            (
                "stages[drogue].envelope.mach.margin",
                "drogue: Mach number envelope margin",
            ),
            ("max_dynamic_pressure_Pa", "max dynamic pressure [Pa]"),
            ("unknown_thing", "unknown thing"),
        ];
        for (name, want) in cases {
            assert_eq!(with_unit(name), want, "{name}");
        }
    }
}
