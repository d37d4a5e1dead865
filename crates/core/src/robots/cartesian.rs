//! A third built-in, for the tests only: the Cartesian 3-P robot (three
//! orthogonal prismatic actuators, `J = I`), whose every index is known in
//! closed form. It shows what a new mechanism touches: this file and one
//! line of the registry ([`super::BUILTINS`]); `index`, `gmi` and the atlas
//! then take it through the one evaluation path.

use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::indices::{ActuatorGroup, ActuatorKind, TaskRow, VelocityModel};
use crate::interference::{BodyScene, BodySize, MARGIN, Sizes};
use crate::limits::Limit;
use crate::mechanism::{
    Actuator, Builtin, CoordKind, Design, Drawing, Kinematics, KinematicsError, Measure, Mechanism,
    Role, TaskCoord, Workspace, design_field,
};
use crate::name::Name;
use crate::polytope::Zonotope;

/// Its geometry: each axis travels over `[0, stroke]` m at up to `speed`
/// m/s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Geometry {
    /// Travel of each axis, m.
    pub stroke: f64,
    /// Speed limit of each axis (symmetric), m/s.
    pub speed: f64,
}

impl Default for Geometry {
    fn default() -> Self {
        Self {
            stroke: 1.0,
            speed: 0.5,
        }
    }
}

/// The Cartesian robot.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Cartesian {
    geometry: Geometry,
}

impl Cartesian {
    /// Checked: a stroke in `(0, 1e3]` m.
    ///
    /// # Errors
    /// A stroke out of range.
    pub fn new(geometry: Geometry) -> Result<Self, InputError> {
        crate::error::check_length("stroke", geometry.stroke, false)?;
        crate::error::check_length("speed", geometry.speed, false)?;
        Ok(Self { geometry })
    }
}

/// The registry's entry.
pub const BUILTIN: Builtin = Builtin {
    id: "cartesian",
    default: || Box::new(Cartesian::default()),
    from_design: |v| Ok(Box::new(Cartesian::new(design_field(v, "geometry")?)?)),
};

static TASK: [TaskCoord; 3] = [
    TaskCoord {
        name: Name::new("x"),
        unit: Name::new("m"),
        kind: CoordKind::Axial,
        range: (0.0, 1.0),
    },
    TaskCoord {
        name: Name::new("y"),
        unit: Name::new("m"),
        kind: CoordKind::Axial,
        range: (0.0, 1.0),
    },
    TaskCoord {
        name: Name::new("z"),
        unit: Name::new("m"),
        kind: CoordKind::Axial,
        range: (0.0, 1.0),
    },
];

impl Kinematics for Cartesian {
    type Solved = ();
    type Data = ();
    fn solve(&self, _: &mut (), pose: &[f64]) -> Result<(), KinematicsError> {
        crate::error::check_pose(pose, 3)?;
        let pose = crate::pose::three(pose);
        let max = self.geometry.stroke;
        for (k, &q) in pose.iter().enumerate() {
            if !(0.0..=max).contains(&q) {
                return Err(KinematicsError::OutOfReach {
                    joint: format!("axis {}", k + 1),
                    length: q,
                    min: 0.0,
                    max,
                });
            }
        }
        Ok(())
    }
    fn check_bodies(
        &self,
        _: &mut (),
        _: &(),
        _: &[f64],
        _: &Sizes,
    ) -> Result<(), KinematicsError> {
        Ok(())
    }
    fn scene(
        &self,
        _: &mut (),
        _: &(),
        p: &[f64],
        sizes: &Sizes,
    ) -> Result<BodyScene, KinematicsError> {
        Ok(self.bodies(p, sizes))
    }
    fn mixed(
        &self,
        _: &mut (),
        _: &(),
        pose: &[f64],
        limits: &[Limit],
    ) -> Result<Zonotope, KinematicsError> {
        let pose = crate::pose::three(pose);
        Ok(self.velocity_model(&pose, limits)?.mixed_polytope()?)
    }
    fn model(
        &self,
        _: &mut (),
        _: &(),
        pose: &[f64],
        limits: &[Limit],
    ) -> Result<VelocityModel, KinematicsError> {
        let pose = crate::pose::three(pose);
        self.velocity_model(&pose, limits)
    }
}

impl Mechanism for Cartesian {
    fn id(&self) -> &str {
        "cartesian"
    }
    fn title(&self) -> &str {
        "Cartesian 3-P"
    }
    fn task(&self) -> &[TaskCoord] {
        &TASK
    }
    fn volume_unit(&self) -> &str {
        "(m/s)^3"
    }
    fn workspace(&self) -> Workspace {
        let s = self.geometry.stroke;
        Workspace {
            min: crate::pose::Pose::of([0.0; 3]),
            max: crate::pose::Pose::of([s; 3]),
        }
    }
    fn params(&self) -> &[Name] {
        static PARAMS: [Name; 2] = [Name::new("stroke"), Name::new("speed")];
        &PARAMS
    }
    fn param_spec(&self, name: &str) -> Option<crate::mechanism::ParamSpec> {
        use crate::mechanism::ParamKind::{Length, Speed};
        let (label, unit, kind) = match name {
            "speed" => ("speed", "m/s", Speed),
            "stroke" => ("stroke", "m", Length),
            _ => return None,
        };
        Some(crate::mechanism::ParamSpec::new(label, unit, kind))
    }
    fn param(&self, name: &str) -> Option<f64> {
        match name {
            "stroke" => Some(self.geometry.stroke),
            "speed" => Some(self.geometry.speed),
            _ => None,
        }
    }
    fn speed_param(&self, name: &str) -> Option<std::ops::Range<usize>> {
        (name == "speed").then_some(0..3)
    }
    fn design_with(&self, values: &[(&str, f64)]) -> Result<Design, InputError> {
        let mut g = self.geometry.clone();
        for &(name, v) in values {
            match name {
                "stroke" => g.stroke = v,
                "speed" => g.speed = v,
                _ => {
                    return Err(InputError::UnknownParameter {
                        name: name.chars().take(40).collect(),
                        known: Name::new("stroke, speed"),
                    });
                }
            }
        }
        Ok(Design {
            id: "cartesian".into(),
            value: serde_json::json!({ "geometry": g }),
        })
    }
    fn with_params(&self, values: &[(&str, f64)]) -> Result<Box<dyn Mechanism>, InputError> {
        self.design_with(values)?.build()
    }
    fn design(&self) -> Design {
        Design {
            id: "cartesian".into(),
            value: serde_json::json!({ "geometry": self.geometry }),
        }
    }
    fn actuators(&self) -> Vec<Actuator> {
        ["ḋx", "ḋy", "ḋz"]
            .into_iter()
            .map(|name| Actuator {
                name: name.into(),
                group: Name::new("prismatic"),
                kind: ActuatorKind::Prismatic,
                limit: Limit {
                    min: -self.geometry.speed,
                    max: self.geometry.speed,
                },
            })
            .collect()
    }
    fn body_sizes(&self) -> &[BodySize] {
        static SIZES: [BodySize; 1] = [MARGIN];
        &SIZES
    }
    fn joints(&self, pose: &[f64]) -> Vec<f64> {
        let pose = crate::pose::three(pose);
        pose.to_vec()
    }
    fn velocity_model(
        &self,
        pose: &[f64],
        limits: &[Limit],
    ) -> Result<VelocityModel, KinematicsError> {
        let pose = crate::pose::three(pose);
        self.solve(&mut (), &pose)?;
        let i = nalgebra::DMatrix::identity(3, 3);
        let rows = ["ẋ", "ẏ", "ż"].map(|n| TaskRow::new(n, "m/s")).to_vec();
        let group = ActuatorGroup {
            name: "prismatic".into(),
            kind: ActuatorKind::Prismatic,
            jacobian: i.clone(),
            inverse: Some(i),
            limits: limits.to_vec(),
        };
        Ok(VelocityModel::new(rows, vec![group])?)
    }
    fn bodies(&self, _: &[f64], _: &Sizes) -> BodyScene {
        BodyScene {
            bodies: Vec::new(),
            pairs: crate::name::Shared::new(&[]),
            drawn: 0,
        }
    }
    fn drawing(&self, p: &[f64], _: &Sizes) -> Drawing {
        let p = crate::pose::three(p);
        let mut d = Drawing::default();
        for k in 0..3 {
            let mut end = [0.0; 3];
            end[k] = p[k];
            d.cylinder([0.0; 3], end, 0.01, Role::Group(0));
            d.faults.push(!(0.0..=self.geometry.stroke).contains(&p[k]));
        }
        d
    }
    fn evaluate(
        &self,
        _: &mut crate::mechanism::Data,
        pose: &[f64],
        m: &Measure<'_>,
        want: crate::mechanism::Want<'_>,
    ) -> Result<crate::mechanism::Evaluated, KinematicsError> {
        // A closed form: its workspace is `()`, nothing to look up.
        crate::mechanism::evaluate(self, &mut (), pose, m, want)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atlas::{AtlasJob, Vary};
    use crate::indices::PolytopeKind;
    use approx::assert_relative_eq;

    /// Through the registry and the one evaluation path: the box `J · [−v,
    /// v]³` has volume 8 v³ and μmin = v at every reachable pose, so the GMI
    /// is 8 v³; a stroke `s` reaches the samples of the box `[0, 2]³` (10
    /// cells an axis) whose midpoints are at most `s`; a varied speed is the
    /// actuators' limit.
    #[test]
    fn a_third_built_in_goes_through_index_gmi_and_the_atlas() {
        let robot = (super::super::builtin("cartesian").unwrap().default)();
        let limits = robot.default_limits();
        let measure = Measure::new(&*robot, &limits, PolytopeKind::Sum, None).unwrap();
        let s = robot
            .summary(
                &mut crate::mechanism::Data::new(),
                &[0.5, 0.5, 0.5],
                &measure,
            )
            .unwrap();
        assert_relative_eq!(s.volume, 1.0, epsilon = 1e-12);
        assert_relative_eq!(s.mu_min, 0.5, epsilon = 1e-12);
        let twice = Workspace::new(&[0.0; 3], &[2.0; 3]).unwrap();
        let g = crate::analysis::gmi(&*robot, &measure, twice, &[10, 10, 10], &|_, _| {}).unwrap();
        assert_relative_eq!(g.gmi, 1.0, epsilon = 1e-12);
        assert_eq!((g.samples, g.excluded), (125, 875));
        let job = AtlasJob {
            design: robot.design(),
            vary: [
                Vary::parse("stroke=0.5:2:4").unwrap(),
                Vary::parse("speed=0.25:0.5:2").unwrap(),
            ],
            limits,
            polytope: PolytopeKind::Sum,
            workspace: twice,
            grid: vec![10, 10, 10],
            bodies: crate::interference::BodySizes::default(),
        };
        let atlas = job
            .run(&std::sync::atomic::AtomicBool::new(false), &|_, _| {})
            .unwrap()
            .unwrap();
        for (cell, per_axis) in atlas.cells.iter().zip([3.0, 5.0, 8.0, 10.0].repeat(2)) {
            let [_, v] = cell.values;
            assert_relative_eq!(cell.gmi.unwrap(), 8.0 * v * v * v, max_relative = 1e-12);
            assert_relative_eq!(
                cell.reachable,
                f64::powi(per_axis / 10.0, 3),
                epsilon = 1e-12
            );
        }
        // m does not depend on the stroke: the best is the first design
        // at the higher speed.
        assert_eq!(atlas.best, Some(4));
    }
}
