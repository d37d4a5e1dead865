//! Value parsers for the flags, and the flags `index` and `gmi` share.

use std::str::FromStr;

use clap::Args;
use manipulab_core::interference::BodySizes;
use manipulab_core::mechanism::{Builtin, Design, Mechanism};
use manipulab_core::robots::rpc3::Actuation;
use manipulab_core::{Limit, PolytopeKind};

use super::output::{Failure, usage};

#[derive(Debug, Args)]
pub(super) struct Common {
    /// Mechanism: rpc3 (the 3-RPC of sec. 4) or pu3rpr (the cable platform of sec. 8).
    #[arg(long, default_value = "rpc3")]
    pub(super) robot: Robot,
    /// A mechanism described in a file (TOML: docs/MECHANISM-FILES.md;
    /// assets/mechanisms/ has examples), instead of --robot. Its
    /// parameters are set by --geometry and varied by the atlas's --vary.
    #[arg(long, value_name = "FILE", conflicts_with = "robot")]
    pub(super) mechanism: Option<std::path::PathBuf>,
    /// Actuated joints of the 3-RPC: prismatic, revolute or mixed (all six);
    /// the same as `--variant actuation=…`.
    #[arg(long, default_value = "mixed")]
    pub(super) actuation: Actuation,
    /// A variant of the mechanism, NAME=VALUE (repeatable): the 3-RPC's
    /// actuation=prismatic|revolute|mixed. A mechanism names its own
    /// variants; the error lists them.
    #[arg(long = "variant", value_name = "NAME=VALUE")]
    pub(super) variant: Vec<String>,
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
    /// The file of `--mechanism`, read and compiled once per invocation:
    /// a FIFO or a pipe (`/dev/stdin`, `<(…)`) can be read only once.
    #[arg(skip)]
    pub(super) loaded: std::sync::OnceLock<Result<manipulab_core::described::Described, String>>,
}

impl Common {
    /// The mechanism `--robot` names with the variant the flags choose
    /// (`--actuation`, and `index` for a part of the task space), at its
    /// default geometry.
    pub(super) fn base(&self, part: Option<&str>) -> Result<Box<dyn Mechanism>, Failure> {
        let mut file = None;
        let m: Box<dyn Mechanism> = if let Some(path) = &self.mechanism {
            let d = self
                .loaded
                .get_or_init(|| manipulab_core::described::load(path).map_err(|e| e.to_string()))
                .clone()
                .map_err(|e| usage(&format!("--mechanism: {e}")))?;
            file = Some(d.clone());
            Box::new(d)
        } else {
            Design {
                id: self.robot.0.id.to_owned(),
                value: serde_json::json!({ "actuation": self.actuation }),
            }
            .build()
            .map_err(|e| usage(&format!("--robot: {e}")))?
        };
        let m = self.with_variants(m)?;
        let Some(part) = part else {
            return Ok(m);
        };
        // A part the mechanism declares, or the whole polytope.
        let names: Vec<&str> = std::iter::once("volume")
            .chain(m.parts().iter().map(|p| p.name.as_str()))
            .collect();
        if !names.contains(&part) {
            return Err(usage(&format!(
                "--part {}: not a part of {} (its parts: {})",
                manipulab_core::error::one_line(part, 60),
                m.title(),
                names.join(", ")
            )));
        }
        if let Some(d) = file {
            // The same compiled file, measuring its part.
            return Ok(Box::new(
                d.with_part(part)
                    .map_err(|e| usage(&format!("--part: {e}")))?,
            ));
        }
        let mut design = m.design();
        design.value["part"] = serde_json::json!(part);
        design.build().map_err(|e| usage(&format!("--part: {e}")))
    }

    /// `m` with the variants `--variant` chooses, each checked against
    /// the variants `m` declares (the message names `m` and lists them).
    fn with_variants(&self, m: Box<dyn Mechanism>) -> Result<Box<dyn Mechanism>, Failure> {
        if self.variant.is_empty() {
            return Ok(m);
        }
        let line = |s: &str| manipulab_core::error::one_line(s, 60);
        let known = m.variants();
        let mut design = m.design();
        for v in &self.variant {
            let Some((name, value)) = v.split_once('=') else {
                return Err(usage(&format!("--variant {}: give NAME=VALUE", line(v))));
            };
            let Some(spec) = known.iter().find(|k| k.name == name) else {
                let names: Vec<&str> = known.iter().map(|k| k.name).collect();
                return Err(usage(&format!(
                    "--variant {}: {} has {}",
                    line(name),
                    m.title(),
                    if names.is_empty() {
                        "no variants".to_owned()
                    } else {
                        format!("the variants {}", names.join(", "))
                    }
                )));
            };
            if !spec.values.contains(&value) {
                return Err(usage(&format!(
                    "--variant {name}={}: the {}'s {name} is one of {}",
                    line(value),
                    m.title(),
                    spec.values.join(", ")
                )));
            }
            design.value[name] = serde_json::json!(value);
        }
        design
            .build()
            .map_err(|e| usage(&format!("--variant: {e}")))
    }

    /// The geometry `--geometry` sets, over the defaults of `base`.
    pub(super) fn mechanism(&self, base: &dyn Mechanism) -> Result<Box<dyn Mechanism>, Failure> {
        base.with_params(&self.params())
            .map_err(|e| usage(&format!("--geometry: {e}")))
    }

    /// The parameters `--geometry` sets.
    pub(super) fn params(&self) -> Vec<(&str, f64)> {
        self.geometry
            .iter()
            .flat_map(|l| &l.0)
            .map(|(n, v)| (n.as_str(), *v))
            .collect()
    }

    /// The speed limits: `--limits`, one per actuator of `base`, or the
    /// defaults of the mechanism `--geometry` makes (its speeds may be
    /// parameters).
    pub(super) fn limits(&self, base: &dyn Mechanism) -> Result<Vec<Limit>, Failure> {
        let speed = |n: &&str| base.speed_param(n).is_some();
        if self.limits.is_some()
            && let Some(name) = self
                .geometry
                .iter()
                .flat_map(|l| &l.0)
                .map(|(n, _)| n.as_str())
                .find(speed)
        {
            return Err(speed_conflict("--geometry", name, base));
        }
        let n = base.actuators().len();
        match &self.limits {
            // The defaults depend on the geometry where a speed is one of
            // its parameters.
            None if base.params().iter().any(|p| base.speed_param(p).is_some()) => {
                Ok(self.mechanism(base)?.default_limits())
            }
            None => Ok(base.default_limits()),
            Some(LimitList(l)) if l.len() == n => Ok(l.clone()),
            Some(LimitList(l)) => Err(usage(&format!(
                "--limits needs {n} values for {}, got {}",
                crate::prose::limits_order(base),
                l.len()
            ))),
        }
    }

    /// The body sizes: the defaults with `--bodies` over them, each one
    /// the mechanism's bodies use.
    pub(super) fn bodies(&self, base: &dyn Mechanism) -> Result<BodySizes, Failure> {
        bodies(
            self.bodies.as_ref(),
            base.body_sizes(),
            &format!("the {}", base.title()),
        )
    }
}

/// A built-in mechanism, by its name (`rpc3`, `pu3rpr`).
#[derive(Clone, Copy)]
pub(super) struct Robot(pub(super) &'static Builtin);

impl std::fmt::Debug for Robot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.0.id)
    }
}

/// `--limits` beside a speed that `flag` sets: one line.
pub(super) fn speed_conflict(flag: &str, name: &str, m: &dyn Mechanism) -> Failure {
    usage(&format!(
        "{flag} {name} and --limits both set the {}'s speed limits: give one of them ({name} sets its actuators to ±V when --limits is not given)",
        m.title()
    ))
}

/// Body sizes: the defaults with `list` over them, each a size that `own`
/// (the mechanism's) declares, so that none is silently unused.
pub(super) fn bodies(
    list: Option<&GeometryList>,
    own: &[manipulab_core::interference::BodySize],
    robot: &str,
) -> Result<BodySizes, Failure> {
    let mut b = BodySizes::default();
    for (name, v) in list.iter().flat_map(|l| &l.0) {
        if !own.iter().any(|o| o.name == name.as_str()) {
            let names: Vec<&str> = own.iter().map(|o| o.name.as_str()).collect();
            return Err(usage(&format!(
                "--bodies: {name} is not a body of {robot} (its sizes: {})",
                names.join(", ")
            )));
        }
        b.set(name, *v)
            .map_err(|e| usage(&format!("--bodies: {e}")))?;
    }
    Ok(b)
}

impl FromStr for Robot {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        manipulab_core::robots::builtin(s).map(Self).map_err(|_| {
            let ids: Vec<&str> = manipulab_core::robots::BUILTINS
                .iter()
                .map(|b| b.id)
                .collect();
            let (last, rest) = ids.split_last().unwrap_or((&"", &[]));
            format!(
                "unknown robot '{s}' (expected {} or {last})",
                rest.join(", ")
            )
        })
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

/// 1 to 6 positive integers: one grid count per task coordinate (how
/// many the mechanism needs is checked against it: [`Counts::for_mechanism`]).
#[derive(Clone, Debug)]
pub(super) struct Counts(pub(super) Vec<usize>, String);

impl FromStr for Counts {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let parts: Vec<&str> = s.split(',').collect();
        if parts.len() > manipulab_core::pose::MAX_TASK {
            return Err(format!(
                "needs one comma-separated count per task coordinate (at most {}), got {}",
                manipulab_core::pose::MAX_TASK,
                parts.len()
            ));
        }
        let mut out = Vec::with_capacity(parts.len());
        for p in parts {
            let n: usize = p
                .trim()
                .parse()
                .map_err(|_| format!("'{p}' is not a whole number"))?;
            if n == 0 {
                return Err("grid counts must be at least 1, got 0".to_owned());
            }
            out.push(n);
        }
        Ok(Self(out, s.to_owned()))
    }
}

impl Counts {
    /// The counts of `given`, one per task coordinate of `m`, or the
    /// default: 41 along each (11 for a mechanism of more than 3
    /// coordinates, whose grid grows as 11ⁿ).
    pub(super) fn for_mechanism(
        given: Option<&Self>,
        m: &dyn Mechanism,
        flag: &str,
        default: usize,
    ) -> Result<Vec<usize>, Failure> {
        let n = m.task().len();
        match given {
            None => Ok(vec![if n > 3 { 11 } else { default }; n]),
            Some(c) if c.0.len() == n => Ok(c.0.clone()),
            Some(c) => Err(usage(&format!(
                "{flag} {}: needs {n} counts for {} (one per task coordinate: {}), got {}",
                c.1,
                m.title(),
                coordinate_names(m),
                c.0.len()
            ))),
        }
    }
}

/// The task coordinates' names, `x, y, z`.
pub(super) fn coordinate_names(m: &dyn Mechanism) -> String {
    m.task()
        .iter()
        .map(|t| t.name.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

/// 1 to 12 comma-separated finite numbers: a pose (one per task
/// coordinate) or a workspace box (a pair per coordinate); how many the
/// mechanism needs is checked against it.
#[derive(Clone, Debug)]
pub(super) struct List(pub(super) Vec<f64>, pub(super) String);

impl FromStr for List {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let parts: Vec<&str> = s.split(',').collect();
        let most = 2 * manipulab_core::pose::MAX_TASK;
        if parts.len() > most {
            return Err(format!(
                "needs at most {most} comma-separated numbers, got {}",
                parts.len()
            ));
        }
        let values = parts.into_iter().map(number).collect::<Result<_, _>>()?;
        Ok(Self(values, s.to_owned()))
    }
}

impl List {
    /// The pose of `m` this gives: one value per task coordinate.
    pub(super) fn pose(&self, m: &dyn Mechanism) -> Result<manipulab_core::Pose, Failure> {
        let n = m.task().len();
        if self.0.len() != n {
            return Err(usage(&format!(
                "--pose {}: needs {n} values for {} (one per task coordinate: {}), got {}",
                self.1,
                m.title(),
                coordinate_names(m),
                self.0.len()
            )));
        }
        manipulab_core::Pose::new(&self.0).map_err(|e| usage(&e))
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
