//! Value parsers for the flags, and the flags `index` and `gmi` share.

use std::str::FromStr;

use crate::interference::BodySizes;
use crate::robots::pu3rpr::{Pu3rpr, Pu3rprGeometry};
use crate::robots::rpc3::{Actuation, Rpc3, Rpc3Geometry};
use crate::{Limit, PolytopeKind};
use clap::Args;

use super::output::{Failure, usage};

#[derive(Debug, Args)]
pub(super) struct Common {
    /// Mechanism: rpc3 (the 3-RPC of sec. 4) or pu3rpr (the cable platform of sec. 8).
    #[arg(long, default_value = "rpc3")]
    pub(super) robot: Robot,
    /// Actuated joints of the 3-RPC: prismatic, revolute or mixed (all six).
    #[arg(long, default_value = "mixed")]
    pub(super) actuation: Actuation,
    /// Speed limits, one per actuator, prismatic first: V for ±V, or MIN:MAX
    /// (m/s for prismatic, rad/s for revolute), each within ±1e9 and, unless
    /// 0 (a locked actuator), at least 1e-12 wide. Default: 0.25 m/s, 0.5 rad/s
    /// (3-RPC); cables 0.5 m/s and cylinder 0.25 m/s (PU-3RPR, l1, l2, l3, d).
    /// pu3rpr: the geometry's cable_speed and cylinder_speed (--geometry,
    /// or the atlas's --vary) set these same limits, so neither may be
    /// given with --limits.
    #[arg(long, value_name = "V1,V2,…", allow_hyphen_values = true)]
    pub(super) limits: Option<LimitList>,
    /// Polytope: sum (the paper's Minkowski sum) or consistent (the
    /// intersection every actuator can follow; beyond the paper).
    #[arg(long, default_value = "sum")]
    pub(super) polytope: PolytopeKind,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub(super) json: bool,
    /// Geometry, NAME=VALUE pairs (m, m/s) over the defaults. rpc3: r_a,
    /// r_b, leg_min, leg_max. pu3rpr: base_radius, platform_radius,
    /// cable_min, cable_max, cylinder_min, cylinder_max, cable_speed,
    /// cylinder_speed. Lengths within (0, 1e3] m.
    #[arg(long, value_name = "NAME=V,…")]
    pub(super) geometry: Option<GeometryList>,
    /// Body sizes and the interference margin, NAME=VALUE pairs in m over
    /// the defaults: leg_radius (0.015), cable_radius (0.003),
    /// barrel_radius (0.03), barrel_length (0.2), rod_radius (0.012),
    /// base_thickness (0.01), platform_thickness (0.01), joint_length
    /// (0.05), margin (0.005). A pose
    /// whose bodies come closer than the margin interferes.
    #[arg(long, value_name = "NAME=V,…")]
    pub(super) bodies: Option<GeometryList>,
}

impl Common {
    pub(super) fn limits(&self) -> Result<Vec<Limit>, Failure> {
        if let Robot::Pu3rpr = self.robot {
            if self.limits.is_some()
                && let Some(name) = self
                    .geometry
                    .iter()
                    .flat_map(|l| &l.0)
                    .map(|(n, _)| n.as_str())
                    .find(|n| SPEEDS.contains(n))
            {
                return Err(speed_conflict("--geometry", name));
            }
            return match &self.limits {
                None => Ok(self.pu3rpr()?.default_limits()),
                Some(LimitList(l)) if l.len() == 4 => Ok(l.clone()),
                Some(LimitList(l)) => Err(usage(&format!(
                    "--limits needs 4 values for pu3rpr (l1, l2, l3, d), got {}",
                    l.len()
                ))),
            };
        }
        match &self.limits {
            None => Ok(self.actuation.default_limits()),
            Some(LimitList(l)) if l.len() == self.actuation.count() => Ok(l.clone()),
            Some(LimitList(l)) => Err(usage(&format!(
                "--limits needs {} values for {} actuation (prismatic first), got {}",
                self.actuation.count(),
                self.actuation,
                l.len()
            ))),
        }
    }

    pub(super) fn rpc3(&self, command: &str) -> Result<Rpc3, Failure> {
        match self.robot {
            Robot::Rpc3 => {
                Rpc3::new(self.rpc3_geometry()?).map_err(|e| usage(&format!("--geometry: {e}")))
            }
            Robot::Pu3rpr => Err(usage(&format!("{command} supports --robot rpc3 only"))),
        }
    }

    /// The 3-RPC's geometry: the defaults with `--geometry` over them.
    pub(super) fn rpc3_geometry(&self) -> Result<Rpc3Geometry, Failure> {
        let mut g = Rpc3Geometry::default();
        for (name, v) in self.geometry.iter().flat_map(|l| &l.0) {
            g.set(name, *v)
                .map_err(|e| usage(&format!("--geometry: {e}")))?;
        }
        Ok(g)
    }

    /// The body sizes: the defaults with `--bodies` over them.
    pub(super) fn bodies(&self) -> Result<BodySizes, Failure> {
        let own: &[&str] = match self.robot {
            Robot::Rpc3 => &BodySizes::RPC3,
            Robot::Pu3rpr => &BodySizes::PU3RPR,
        };
        bodies(self.bodies.as_ref(), own, self.robot.title())
    }

    /// The PU-3RPR: the default geometry with `--geometry` over it.
    pub(super) fn pu3rpr(&self) -> Result<Pu3rpr, Failure> {
        let mut g = Pu3rprGeometry::default();
        for (name, v) in self.geometry.iter().flat_map(|l| &l.0) {
            g.set(name, *v)
                .map_err(|e| usage(&format!("--geometry: {e}")))?;
        }
        Pu3rpr::new(g).map_err(|e| usage(&format!("--geometry: {e}")))
    }
}

#[derive(Clone, Copy, Debug)]
pub(super) enum Robot {
    Rpc3,
    Pu3rpr,
}

impl Robot {
    /// The robot's name in messages.
    pub(super) fn title(self) -> &'static str {
        match self {
            Self::Rpc3 => "the 3-RPC",
            Self::Pu3rpr => "the PU-3RPR",
        }
    }
}

/// The PU-3RPR's geometry parameters that are speed limits.
pub(super) const SPEEDS: [&str; 2] = ["cable_speed", "cylinder_speed"];

/// `--limits` beside a speed that `flag` sets: one line.
pub(super) fn speed_conflict(flag: &str, name: &str) -> Failure {
    usage(&format!(
        "{flag} {name} and --limits both set the PU-3RPR's speed limits: give one of them ({name} sets its actuators to ±V when --limits is not given)"
    ))
}

/// Body sizes: the defaults with `list` over them, each a size that `own`
/// (the robot's) names, so that none is silently unused.
pub(super) fn bodies(
    list: Option<&GeometryList>,
    own: &[&str],
    robot: &str,
) -> Result<BodySizes, Failure> {
    let mut b = BodySizes::default();
    for (name, v) in list.iter().flat_map(|l| &l.0) {
        b.set(name, *v)
            .map_err(|e| usage(&format!("--bodies: {e}")))?;
        if !own.contains(&name.as_str()) {
            return Err(usage(&format!(
                "--bodies: {name} is not a body of {robot} (its sizes: {})",
                own.join(", ")
            )));
        }
    }
    Ok(b)
}

impl FromStr for Robot {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "rpc3" => Ok(Self::Rpc3),
            "pu3rpr" => Ok(Self::Pu3rpr),
            _ => Err(format!("unknown robot '{s}' (expected rpc3 or pu3rpr)")),
        }
    }
}

pub(super) fn number(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("'{s}' is not a number"))?;
    if v.is_finite() {
        // `+ 0.0`: a negative zero is zero (it would print as -0 and
        // fail sign checks downstream).
        Ok(v + 0.0)
    } else {
        Err(format!("'{s}' is not a finite number"))
    }
}

/// Exactly `N` comma-separated finite numbers.
#[derive(Clone, Copy, Debug)]
pub(super) struct Numbers<const N: usize>(pub(super) [f64; N]);

impl<const N: usize> FromStr for Numbers<N> {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let parts: Vec<&str> = s.split(',').collect();
        if parts.len() != N {
            return Err(format!(
                "needs {N} comma-separated numbers, got {}",
                parts.len()
            ));
        }
        let mut out = [0.0; N];
        for (o, p) in out.iter_mut().zip(parts) {
            *o = number(p)?;
        }
        Ok(Self(out))
    }
}

/// Three positive integers.
#[derive(Clone, Copy, Debug)]
pub(super) struct Counts(pub(super) [usize; 3]);

impl FromStr for Counts {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let parts: Vec<&str> = s.split(',').collect();
        if parts.len() != 3 {
            return Err(format!(
                "needs 3 comma-separated counts, got {}",
                parts.len()
            ));
        }
        let mut out = [0; 3];
        for (o, p) in out.iter_mut().zip(parts) {
            *o = p
                .trim()
                .parse()
                .map_err(|_| format!("'{p}' is not a whole number"))?;
            if *o == 0 {
                return Err("grid counts must be at least 1, got 0".to_owned());
            }
        }
        Ok(Self(out))
    }
}

/// Geometry overrides: `NAME=VALUE`, comma-separated (the names are
/// checked against the robot's when it is built).
#[derive(Clone, Debug)]
pub(super) struct GeometryList(pub(super) Vec<(String, f64)>);

impl FromStr for GeometryList {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        s.split(',')
            .map(|item| {
                let (name, v) = item
                    .split_once('=')
                    .ok_or_else(|| format!("'{item}' is not NAME=VALUE"))?;
                Ok((name.trim().to_owned(), number(v)?))
            })
            .collect::<Result<Vec<_>, String>>()
            .map(Self)
    }
}

/// Limits: `V` (symmetric ±V) or `MIN:MAX`, comma-separated.
#[derive(Clone, Debug)]
pub(super) struct LimitList(pub(super) Vec<Limit>);

impl FromStr for LimitList {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        s.split(',')
            .map(|item| {
                let lim = match item.split_once(':') {
                    Some((lo, hi)) => Limit::new(number(lo)?, number(hi)?),
                    None => {
                        let v = number(item)?;
                        if v < 0.0 {
                            return Err(format!(
                                "limit '{item}' is negative (give V for ±V, or MIN:MAX)"
                            ));
                        }
                        Limit::symmetric(v)
                    }
                };
                lim.map_err(|e| format!("limit '{item}': {e}"))
            })
            .collect::<Result<Vec<_>, _>>()
            .map(Self)
    }
}
