//! Settings as states and links wrote them before each mechanism had its
//! own ([`Settings::builtins`]): the robot by its type's name (`"Rpc3"`),
//! and the paper's two robots' flat fields (`actuation`, `rpc3_pose`,
//! `rpc3_prismatic`, `rpc3_revolute`, `rpc3_geometry`, `pu_pose`,
//! `pu_cables`, `pu_cylinder`, `pu_geometry`). This reader is the one place
//! that knows those names: each becomes what the user set for that
//! built-in (its variant, pose, parameters and limits by actuator name).
//! `tests/fixtures/` keeps states written by the version before.

use serde::Deserialize;

use super::{BuiltinState, MechanismFile, Settings, Shown, ViewToggles};
use crate::interference::BodySizes;
use crate::limits::Limit;
use crate::mechanism::Mechanism;
use crate::polytope::P3;

/// The settings' fields the versions before wrote, beside today's.
pub const FIELDS: [&str; 9] = [
    "actuation",
    "rpc3_pose",
    "rpc3_prismatic",
    "rpc3_revolute",
    "rpc3_geometry",
    "pu_pose",
    "pu_cables",
    "pu_cylinder",
    "pu_geometry",
];

/// The settings as read: today's fields and the flat ones of before.
#[derive(Default, Deserialize)]
#[serde(default)]
pub struct SettingsWire {
    robot: Shown,
    builtins: std::collections::BTreeMap<String, BuiltinState>,
    bodies: BodySizes,
    files: Vec<MechanismFile>,
    display: ViewToggles,
    actuation: Option<String>,
    rpc3_pose: Option<P3>,
    rpc3_prismatic: Option<Vec<Limit>>,
    rpc3_revolute: Option<Vec<Limit>>,
    rpc3_geometry: Option<serde_json::Map<String, serde_json::Value>>,
    pu_pose: Option<P3>,
    pu_cables: Option<Vec<Limit>>,
    pu_cylinder: Option<Limit>,
    pu_geometry: Option<serde_json::Map<String, serde_json::Value>>,
}

/// The parameters of an old geometry object that differ from the
/// built-in's defaults, read by the built-in itself (its design with that
/// geometry): a geometry it does not take gives none.
fn params_of(
    base: &dyn Mechanism,
    g: &serde_json::Map<String, serde_json::Value>,
) -> Vec<(String, f64)> {
    // Over the defaults, as the old reader took a partial geometry.
    let mut d = base.design();
    if let Some(own) = d.value.get_mut("geometry").and_then(|v| v.as_object_mut()) {
        for (k, v) in g {
            own.insert(k.clone(), v.clone());
        }
    }
    let Ok(m) = d.build() else {
        return Vec::new();
    };
    base.params()
        .iter()
        .filter_map(|p| {
            let v = m.param(p)?;
            (base.param(p) != Some(v)).then(|| (p.to_string(), v))
        })
        .collect()
}

impl From<SettingsWire> for Settings {
    fn from(w: SettingsWire) -> Self {
        let mut s = Settings {
            robot: w.robot,
            builtins: w.builtins,
            bodies: w.bodies,
            files: w.files,
            display: w.display,
        };
        let builtin = |id: &str| {
            crate::robots::BUILTINS
                .iter()
                .find(|b| b.id == id)
                .map(|b| (b.default)())
        };
        // The 3-RPC: its actuation, pose, geometry, and its prismatic and
        // revolute limits (the mixed variant's actuators, in order).
        let old_rpc3 = w.actuation.is_some()
            || w.rpc3_pose.is_some()
            || w.rpc3_geometry.is_some()
            || w.rpc3_prismatic.is_some()
            || w.rpc3_revolute.is_some();
        if let Some(rpc3) = builtin("rpc3").filter(|_| old_rpc3) {
            let st = s.builtin_mut("rpc3");
            if let Some(a) = w.actuation {
                st.variants
                    .insert("actuation".into(), a.to_ascii_lowercase());
            }
            if let Some(p) = w.rpc3_pose {
                st.pose = Some(crate::pose::Pose::from(p));
            }
            if let Some(g) = &w.rpc3_geometry {
                st.params.extend(params_of(&*rpc3, g));
            }
            let mut mixed = rpc3.design();
            mixed.value["actuation"] = serde_json::json!("mixed");
            let names: Vec<String> = mixed
                .build()
                .map(|m| m.actuators().into_iter().map(|a| a.name).collect())
                .unwrap_or_default();
            let (p, r) = names.split_at(names.len().min(3));
            for (names, limits) in [(p, w.rpc3_prismatic), (r, w.rpc3_revolute)] {
                for (n, l) in names.iter().zip(limits.unwrap_or_default()) {
                    st.limits.insert(n.clone(), l);
                }
            }
        }
        // The PU-3RPR: its pose, geometry, cables' and cylinder's limits.
        let old_pu = w.pu_pose.is_some()
            || w.pu_geometry.is_some()
            || w.pu_cables.is_some()
            || w.pu_cylinder.is_some();
        if let Some(pu) = builtin("pu3rpr").filter(|_| old_pu) {
            let st = s.builtin_mut("pu3rpr");
            if let Some(p) = w.pu_pose {
                st.pose = Some(crate::pose::Pose::from(p));
            }
            if let Some(g) = &w.pu_geometry {
                st.params.extend(params_of(&*pu, g));
            }
            let limits = w
                .pu_cables
                .map_or_else(|| vec![None; 3], |c| c.into_iter().map(Some).collect())
                .into_iter()
                .chain([w.pu_cylinder]);
            for (a, l) in pu.actuators().into_iter().zip(limits) {
                if let Some(l) = l {
                    st.limits.insert(a.name, l);
                }
            }
        }
        s
    }
}
