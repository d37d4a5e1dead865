//! What a report says of a mechanism, in words built from what the
//! mechanism declares (its title, variants, measured part, task
//! coordinates and actuators), the same way for every mechanism: the core
//! hands out data, the command line writes the English.

use manipulab_core::PolytopeKind;
use manipulab_core::mechanism::Mechanism;

/// The mechanism's choices in words: each variant's value (`mixed
/// actuation`), then the part `m` is measured over (`angular index`).
pub(crate) fn choices(m: &dyn Mechanism) -> Vec<String> {
    let design = m.design().value;
    let mut words: Vec<String> = m
        .variants()
        .iter()
        .filter_map(|v| {
            design
                .get(v.name)
                .and_then(|x| x.as_str())
                .map(|x| format!("{x} {}", v.name))
        })
        .collect();
    if let Some(p) = m.measured_part() {
        words.push(format!("{} index", p.name));
    }
    words
}

/// What a report's first words say: title, choices and polytope
/// (`3-RPC, mixed actuation, sum polytope`).
pub(crate) fn describe(m: &dyn Mechanism, polytope: PolytopeKind) -> String {
    let mut words = vec![m.title().to_owned()];
    words.extend(choices(m));
    words.push(format!("{polytope} polytope"));
    words.join(", ")
}

/// A grid's counts in words, `41×41×41`.
pub(crate) fn grid(counts: &[usize]) -> String {
    counts
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join("×")
}

/// A pose in words: `p = (0, 0, 0.5) m` where the coordinates share one
/// unit, else each named (`pose z = 0.5 m, α = 0 rad, β = 0 rad`).
pub(crate) fn pose(m: &dyn Mechanism, pose: &[f64]) -> String {
    let task = m.task();
    if task.iter().all(|t| t.unit == task[0].unit) {
        let values: Vec<String> = pose.iter().map(ToString::to_string).collect();
        return format!("p = ({}) {}", values.join(", "), task[0].unit);
    }
    let coords: Vec<String> = task
        .iter()
        .zip(pose)
        .map(|(t, v)| format!("{} = {v} {}", t.name, t.unit))
        .collect();
    format!("pose {}", coords.join(", "))
}

/// The coordinate an actuator's speed symbol is the rate of: the symbol
/// without its dot (`ḋ1` → `d1`, `θ̇2` → `θ2`).
pub(crate) fn joint_name(speed: &str) -> String {
    speed
        .chars()
        .filter(|&c| c != '\u{307}')
        .map(|c| match c {
            'ḋ' => 'd',
            'ẋ' => 'x',
            'ẏ' => 'y',
            'ż' => 'z',
            'ṙ' => 'r',
            'ṡ' => 's',
            'ṗ' => 'p',
            'ḟ' => 'f',
            'ṫ' => 't',
            'ḣ' => 'h',
            'ṁ' => 'm',
            'ṅ' => 'n',
            other => other,
        })
        .collect()
}

/// The actuator coordinates at `pose` in words, each with its unit
/// (`joints l1 = 0.5831 m, …, d = 0.5000 m`), or `None` where they have no
/// values.
pub(crate) fn joints(m: &dyn Mechanism, pose: &[f64]) -> Option<String> {
    let q = m.joints(pose);
    let actuators = m.actuators();
    if q.len() != actuators.len() || q.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let words: Vec<String> = actuators
        .iter()
        .zip(&q)
        .map(|(a, v)| {
            format!(
                "{} = {v:.4} {}",
                joint_name(&a.name),
                a.kind.coordinate_unit()
            )
        })
        .collect();
    Some(format!("joints {}", words.join(", ")))
}

/// The limits' order for a message: the mechanism, its choices and its
/// actuators (`3-RPC, mixed actuation (ḋ1, ḋ2, ḋ3, θ̇1, θ̇2, θ̇3)`).
pub(crate) fn limits_order(m: &dyn Mechanism) -> String {
    let mut words = vec![m.title().to_owned()];
    words.extend(choices(m));
    let names: Vec<String> = m.actuators().into_iter().map(|a| a.name).collect();
    format!("{} ({})", words.join(", "), names.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_names_drop_the_dot() {
        assert_eq!(joint_name("ḋ1"), "d1");
        assert_eq!(joint_name("θ̇2"), "θ2");
        assert_eq!(joint_name("l̇3"), "l3");
        assert_eq!(joint_name("ḋ"), "d");
        assert_eq!(joint_name("q"), "q");
    }

    #[test]
    fn every_builtin_is_described_from_its_spec() {
        for b in manipulab_core::robots::BUILTINS {
            let m = (b.default)();
            let d = describe(&*m, PolytopeKind::Sum);
            assert!(d.starts_with(m.title()), "{d}");
            assert!(d.ends_with("sum polytope"), "{d}");
            let j = joints(&*m, &m.home()).expect("the home pose has joints");
            assert_eq!(j.matches(" = ").count(), m.actuators().len(), "{j}");
            let o = limits_order(&*m);
            assert!(o.contains(&m.actuators()[0].name), "{o}");
        }
    }
}
