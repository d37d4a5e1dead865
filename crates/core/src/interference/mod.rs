//! Interference: a mechanism's bodies as parry3d shapes and the smallest
//! clearance between the pairs of bodies that can touch.
//!
//! The paper's indices (eq. 3.4–4.6) take a pose as possible whenever the
//! joint limits allow it; a real mechanism also needs its links not to run
//! into each other. Each body is a parry3d [`Capsule`] (a leg, a cable, a
//! rod) or a [`Cylinder`] (a plate, a barrel) placed at the pose, with the
//! sizes the mechanism declares ([`BodySize`]) and the user sets by name
//! ([`BodySizes`]); the clearance of a pair is parry's signed distance
//! between the two shapes (GJK, EPA when they overlap: negative by the
//! depth of the overlap). A pose *interferes* when a clearance is below the
//! [`MARGIN`].
//!
//! A link is attached to a plate at each end: the part of it within a
//! joint length of that joint belongs to the joint and is left out when
//! the link is checked against that plate ([`link`]), so that a leg does
//! not "touch" the plate it is mounted on. Which pairs are checked is the
//! mechanism's ([`BodyScene::pairs`]; the built-ins list theirs in their
//! own files).

use nalgebra::{UnitQuaternion, Vector3};
use parry3d_f64::math::{Isometry, Point};
use parry3d_f64::query::Contact;
use parry3d_f64::query::details::{
    closest_points_segment_segment_with_locations_nD, contact_support_map_support_map,
    intersection_test_support_map_support_map,
};
use parry3d_f64::shape::{Capsule, Cylinder, SupportMap};

use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::name::{Name, Shared};
use crate::polytope::P3;
use crate::vec3::{add_scaled, norm, sub};

mod exact;

/// The interference margin every mechanism with bodies declares: a pose
/// interferes when two bodies come closer than this, m.
pub const MARGIN: BodySize = BodySize::new(
    "margin",
    0.005,
    "a pose interferes when two bodies come closer than this",
);

/// Most body sizes a mechanism declares.
pub const MAX_BODY_SIZES: usize = 16;

/// One body size a mechanism declares ([`crate::mechanism::Mechanism::body_sizes`]):
/// its name, its default and what it is. Every size is a length, m.
#[derive(Clone, Debug, PartialEq)]
pub struct BodySize {
    /// Its name (`--bodies NAME=…`, the app's Bodies panel, a file's body
    /// expressions).
    pub name: Name,
    /// Its value unless the user sets one, m.
    pub default: f64,
    /// What it is, for people.
    pub about: Name,
}

impl BodySize {
    /// A size with constant texts (the built-ins').
    pub const fn new(name: &'static str, default: f64, about: &'static str) -> Self {
        Self {
            name: Name::new(name),
            default,
            about: Name::new(about),
        }
    }
}

/// The body sizes the user set, by name; a size not here is at the
/// mechanism's default ([`BodySize::default`]). Persisted flat, as
/// `{"leg_radius": 0.02, "margin": 0.01}`. One map serves every
/// mechanism: each reads the names it declares
/// ([`Self::resolve`]), so a margin set once holds for all of them.
///
/// Read from a file or a link, it holds at most [`Self::MAX_SET`] sizes
/// with names of at most [`Self::MAX_NAME`] characters: beyond, it is an
/// error of the state, found while reading (a state of a million names is
/// not kept in memory to be refused later).
// A list sorted by name, not a `BTreeMap`: a few entries, and the
// browser's bundle has a size budget.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BodySizes(Vec<(Name, f64)>);

impl Serialize for BodySizes {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<'de> Deserialize<'de> for BodySizes {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = BodySizes;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(
                    f,
                    "body sizes: a map of at most {} names to lengths in m",
                    BodySizes::MAX_SET
                )
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<BodySizes, A::Error> {
                use serde::de::Error;
                let mut out = BodySizes::default();
                while let Some(name) = map.next_key::<std::borrow::Cow<'de, str>>()? {
                    if name.chars().count() > BodySizes::MAX_NAME {
                        return Err(A::Error::custom(format!(
                            "a body size's name is longer than {} characters",
                            BodySizes::MAX_NAME
                        )));
                    }
                    let value: f64 = map.next_value()?;
                    out.insert(Name::from(&*name), value);
                    if out.0.len() > BodySizes::MAX_SET {
                        return Err(A::Error::custom(format!(
                            "more than {} body sizes",
                            BodySizes::MAX_SET
                        )));
                    }
                }
                Ok(out)
            }
        }
        d.deserialize_map(Visitor)
    }
}

impl BodySizes {
    /// Most sizes a state read from a file or a link sets.
    pub const MAX_SET: usize = 256;
    /// Longest name of a size read from a file or a link, in characters.
    pub const MAX_NAME: usize = 64;

    fn find(&self, name: &str) -> Result<usize, usize> {
        self.0.binary_search_by(|(k, _)| k.as_str().cmp(name))
    }

    /// Set `name` to `value`, replacing a value set before.
    fn insert(&mut self, name: Name, value: f64) {
        match self.find(&name) {
            Ok(k) => self.0[k].1 = value,
            Err(k) => self.0.insert(k, (name, value)),
        }
    }

    /// The value set for `name`, if any.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.find(name).ok().map(|k| self.0[k].1)
    }

    /// The value of `size`: the one set, else its default.
    pub fn value(&self, size: &BodySize) -> f64 {
        self.get(&size.name).unwrap_or(size.default)
    }

    /// The margin: the one set, else [`MARGIN`]'s default.
    pub fn margin(&self) -> f64 {
        self.value(&MARGIN)
    }

    /// Set size `name` to `value`, checked as a length.
    ///
    /// # Errors
    /// A value that is not a length in `[0, 1e3]` m (nothing is set).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), InputError> {
        check_size(name, value)?;
        // `+ 0.0`: a negative zero is zero.
        self.insert(Name::from(name), value + 0.0);
        Ok(())
    }

    /// `self` with size `name` set to `value`, unchecked ([`Self::validate`]
    /// checks it).
    #[must_use]
    pub fn with(mut self, name: &str, value: f64) -> Self {
        self.insert(Name::from(name), value);
        self
    }

    /// Size `name` back at its mechanism's default.
    pub fn remove(&mut self, name: &str) {
        if let Ok(k) = self.find(name) {
            self.0.remove(k);
        }
    }

    /// Every size set, by name.
    pub fn iter(&self) -> impl Iterator<Item = (&Name, f64)> {
        self.0.iter().map(|(k, v)| (k, *v))
    }

    /// Check every size set: finite and within `[0, 1e3]` m.
    ///
    /// # Errors
    /// The first size out of range.
    pub fn validate(&self) -> Result<(), InputError> {
        self.0.iter().try_for_each(|(k, v)| check_size(k, *v))
    }

    /// Check the sizes `spec` declares (a mechanism's), where set: finite
    /// and within `[0, 1e3]` m. A size it does not declare is not its
    /// concern (the map serves every mechanism).
    ///
    /// # Errors
    /// The first of its sizes out of range.
    pub fn validate_for(&self, spec: &[BodySize]) -> Result<(), InputError> {
        spec.iter()
            .chain(std::iter::once(&MARGIN))
            .filter_map(|s| self.get(&s.name).map(|v| (&s.name, v)))
            .try_for_each(|(k, v)| check_size(k, v))
    }

    /// The values of the sizes `spec` declares, in its order (the margin
    /// kept apart): what a mechanism's bodies read at every pose, resolved
    /// once per evaluation rather than looked up by name per pose.
    pub fn resolve(&self, spec: &[BodySize]) -> Sizes {
        let mut values = [0.0; MAX_BODY_SIZES];
        for (v, s) in values.iter_mut().zip(spec) {
            *v = self.value(s);
        }
        Sizes {
            values,
            len: spec.len().min(MAX_BODY_SIZES) as u8,
            margin: self.margin(),
        }
    }

    /// The sizes `spec` declares with their values, in its order (the
    /// `bodies` of the JSON reports).
    pub fn of(&self, spec: &[BodySize]) -> serde_json::Map<String, serde_json::Value> {
        spec.iter()
            .map(|s| (s.name.to_string(), serde_json::json!(self.value(s))))
            .collect()
    }
}

fn check_size(name: &str, value: f64) -> Result<(), InputError> {
    if value.is_finite() && (0.0..=crate::error::MAX_POSE).contains(&value) {
        Ok(())
    } else {
        Err(InputError::Size {
            name: name.chars().take(40).collect::<String>().into(),
            value,
        })
    }
}

/// A mechanism's body sizes resolved for one evaluation
/// ([`BodySizes::resolve`]): indexed in the order the mechanism declares
/// them, and the margin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sizes {
    values: [f64; MAX_BODY_SIZES],
    len: u8,
    /// A pose interferes when a clearance is below this, m.
    pub margin: f64,
}

impl Sizes {
    /// The values, in the order of the mechanism's
    /// [`body_sizes`](crate::mechanism::Mechanism::body_sizes).
    pub fn values(&self) -> &[f64] {
        &self.values[..usize::from(self.len)]
    }
}

impl std::ops::Index<usize> for Sizes {
    type Output = f64;
    fn index(&self, k: usize) -> &f64 {
        &self.values()[k]
    }
}

/// The shape of a body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BodyShape {
    /// A segment swept by a ball: a leg, a cable, the rod (world points).
    Capsule {
        /// One end of the axis, m.
        a: P3,
        /// The other end, m.
        b: P3,
        /// Radius, m.
        radius: f64,
    },
    /// A flat cylinder: a plate or the barrel.
    Disc {
        /// Centre, m.
        center: P3,
        /// Unit axis.
        axis: P3,
        /// Radius, m.
        radius: f64,
        /// Half of the height along the axis, m.
        half_height: f64,
    },
}

/// One body at a pose.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Its name, e.g. `leg 2` or `platform`.
    pub name: Name,
    /// Its shape, in world coordinates.
    pub shape: BodyShape,
}

/// The clearance of one pair of bodies.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Clearance {
    /// Signed distance between the two shapes, m: negative by the depth of
    /// an overlap.
    pub distance: f64,
    /// The bodies' names.
    pub pair: [Name; 2],
    /// The closest points (on an overlap: the deepest points), m.
    pub points: [P3; 2],
}

/// The bodies of a mechanism at one pose, and the pairs that can touch.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyScene {
    /// Every body; a leg or cable appears once whole and once without each
    /// of its joint ends.
    pub bodies: Vec<Body>,
    /// Indices into `bodies` of the pairs checked.
    pub pairs: Shared<[(u8, u8)]>,
    /// The number of distinct bodies to draw (the first entries).
    pub drawn: usize,
}

/// A link from `a` (base joint) to `b` (platform joint): whole, without
/// its platform end, without its base end.
#[inline]
pub(crate) fn link(name: &Name, a: P3, b: P3, radius: f64, joint: f64) -> [Body; 3] {
    let len = norm(sub(b, a));
    let (dir, cut) = if len > 0.0 {
        (
            [
                (b[0] - a[0]) / len,
                (b[1] - a[1]) / len,
                (b[2] - a[2]) / len,
            ],
            joint.min(0.5 * len),
        )
    } else {
        ([0.0, 0.0, 1.0], 0.0)
    };
    let capsule = |a, b| Body {
        name: name.clone(),
        shape: BodyShape::Capsule { a, b, radius },
    };
    [
        capsule(a, b),
        capsule(a, add_scaled(b, dir, -cut)),
        capsule(add_scaled(a, dir, cut), b),
    ]
}

/// Three links' bodies ([`link`]) in a scene's order: the three whole,
/// then the three without their platform end, then without their base end.
#[inline]
pub(crate) fn by_end(links: [[Body; 3]; 3]) -> [Body; 9] {
    let [[a0, a1, a2], [b0, b1, b2], [c0, c1, c2]] = links;
    [a0, b0, c0, a1, b1, c1, a2, b2, c2]
}

#[inline]
pub(crate) fn disc(name: Name, center: P3, axis: P3, radius: f64, half_height: f64) -> Body {
    Body {
        name,
        shape: BodyShape::Disc {
            center,
            axis,
            radius,
            half_height,
        },
    }
}

/// Axis-aligned box of a body: `(min, max)`.
fn aabb(b: &Body) -> (P3, P3) {
    match b.shape {
        BodyShape::Capsule { a, b, radius } => (
            std::array::from_fn(|k| a[k].min(b[k]) - radius),
            std::array::from_fn(|k| a[k].max(b[k]) + radius),
        ),
        BodyShape::Disc {
            center,
            axis,
            radius,
            half_height,
        } => {
            let e: P3 = std::array::from_fn(|k| {
                radius * (1.0 - axis[k] * axis[k]).max(0.0).sqrt() + half_height * axis[k].abs()
            });
            (
                std::array::from_fn(|k| center[k] - e[k]),
                std::array::from_fn(|k| center[k] + e[k]),
            )
        }
    }
}

/// Distance between two boxes: a lower bound of the shapes' distance.
fn box_distance(a: &(P3, P3), b: &(P3, P3)) -> f64 {
    let mut s = 0.0;
    for k in 0..3 {
        let gap = (a.0[k] - b.1[k]).max(b.0[k] - a.1[k]).max(0.0);
        s += gap * gap;
    }
    s.sqrt()
}

/// A body as a parry shape in its local frame, with its placement.
enum Parry {
    Capsule(Capsule),
    Cylinder(Cylinder, Isometry<f64>),
}

fn parry(b: &Body) -> Parry {
    match b.shape {
        BodyShape::Capsule { a, b, radius } => {
            Parry::Capsule(Capsule::new(Point::from(a), Point::from(b), radius))
        }
        BodyShape::Disc {
            center,
            axis,
            radius,
            half_height,
        } => {
            // parry's cylinder stands on its local y axis.
            let rot = UnitQuaternion::rotation_between(&Vector3::y(), &Vector3::from(axis))
                .unwrap_or_else(|| {
                    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
                });
            // `max(0.0) + 0.0`: a negative zero (`--bodies
            // base_thickness=-0`) is zero; parry's constructor asserts a
            // positive sign.
            Parry::Cylinder(
                Cylinder::new(half_height.max(0.0) + 0.0, radius.max(0.0) + 0.0),
                Isometry::from_parts(Vector3::from(center).into(), rot),
            )
        }
    }
}

/// Signed distance of two support-map shapes placed at `p1`, `p2`, with
/// the world points; `None` when they are farther apart than `prediction`.
fn contact_of<A: SupportMap, B: SupportMap>(
    p1: &Isometry<f64>,
    a: &A,
    p2: &Isometry<f64>,
    b: &B,
    prediction: f64,
) -> Option<(f64, P3, P3)> {
    let pos12 = p1.inv_mul(p2);
    let world = |c: &Contact| {
        let w1 = p1 * c.point1;
        let w2 = p2 * c.point2;
        (c.dist, [w1.x, w1.y, w1.z], [w2.x, w2.y, w2.z])
    };
    match contact_support_map_support_map(&pos12, a, b, prediction) {
        Some(c) => Some(world(&c)),
        // GJK and EPA both failed on overlapping shapes (degenerate ones):
        // they touch, with the depth unknown.
        None if intersection_test_support_map_support_map(&pos12, a, b) => {
            let c = p1.translation.vector;
            Some((0.0, [c.x, c.y, c.z], [c.x, c.y, c.z]))
        }
        None => None,
    }
}

/// Signed distance between two bodies, if below `prediction`: exact for
/// capsule pairs, for a capsule whose axis stays outside a disc, and for
/// discs with parallel axes; discs at an angle that are apart are GJK's
/// points refined by alternating projections (within 1e-8 m, tested); the
/// rest (an axis through a disc, tilted discs that overlap) is EPA's depth
/// (module `exact`).
fn pair_contact(a: &Body, b: &Body, prediction: f64) -> Option<(f64, P3, P3)> {
    use exact::{Cyl, Found};
    let below = |c: (f64, P3, P3)| (c.0 <= prediction).then_some(c);
    match (a.shape, b.shape) {
        (BodyShape::Disc { .. }, BodyShape::Capsule { .. }) => {
            pair_contact(b, a, prediction).map(|(d, p, q)| (d, q, p))
        }
        (
            BodyShape::Capsule {
                a: a0,
                b: a1,
                radius,
            },
            BodyShape::Disc {
                center,
                axis,
                radius: r,
                half_height,
            },
        ) => {
            let cyl = Cyl::new(center, axis, r, half_height);
            match exact::capsule_cylinder(a0, a1, radius, &cyl, prediction) {
                Found::At(d, p, q) => Some((d, p.into(), q.into())),
                Found::Beyond => None,
                // The axis enters the disc: EPA's depth.
                Found::Enters => parry_contact(a, b, prediction),
            }
        }
        (
            BodyShape::Disc {
                center: c1,
                axis: x1,
                radius: r1,
                half_height: h1,
            },
            BodyShape::Disc {
                center: c2,
                axis: x2,
                radius: r2,
                half_height: h2,
            },
        ) => {
            let (x, y) = (Cyl::new(c1, x1, r1, h1), Cyl::new(c2, x2, r2, h2));
            if let Some(c) = exact::parallel_cylinders(&x, &y) {
                return below(c);
            }
            let c = parry_contact(a, b, prediction)?;
            if c.0 > 0.0 {
                below(exact::refine_apart(&x, &y, c.1, c.2))
            } else {
                Some(c)
            }
        }
        _ => parry_contact(a, b, prediction),
    }
}

/// [`pair_contact`] by parry alone.
fn parry_contact(a: &Body, b: &Body, prediction: f64) -> Option<(f64, P3, P3)> {
    let id = Isometry::identity();
    let prediction = prediction.max(0.0);
    match (parry(a), parry(b)) {
        (Parry::Capsule(x), Parry::Capsule(y)) => capsule_capsule(&x, &y, prediction),
        (Parry::Capsule(x), Parry::Cylinder(y, py)) => contact_of(&id, &x, &py, &y, prediction),
        (Parry::Cylinder(x, px), Parry::Capsule(y)) => contact_of(&px, &x, &id, &y, prediction),
        (Parry::Cylinder(x, px), Parry::Cylinder(y, py)) => {
            contact_of(&px, &x, &py, &y, prediction)
        }
    }
}

/// Two capsules by parry's closed-form segment–segment closest points
/// (exact, where GJK stops at a relative tolerance near 1e-7).
fn capsule_capsule(x: &Capsule, y: &Capsule, prediction: f64) -> Option<(f64, P3, P3)> {
    let (l1, l2) = closest_points_segment_segment_with_locations_nD(
        (&x.segment.a, &x.segment.b),
        (&y.segment.a, &y.segment.b),
    );
    let (c1, c2) = (x.segment.point_at(&l1), y.segment.point_at(&l2));
    let gap = c2 - c1;
    let axis = gap.norm();
    let dist = axis - x.radius - y.radius;
    if dist > prediction {
        return None;
    }
    // Points on the surfaces. Axes that meet have no direction between
    // them: the deepest points then lie across both axes.
    let n = if axis > 0.0 {
        gap / axis
    } else {
        let d1 = x.segment.b - x.segment.a;
        let d2 = y.segment.b - y.segment.a;
        [
            d1.cross(&d2),
            d1.cross(&Vector3::x()),
            d1.cross(&Vector3::y()),
        ]
        .into_iter()
        .find_map(|v| v.try_normalize(0.0))
        .unwrap_or_else(Vector3::z)
    };
    let (p1, p2) = (c1 + n * x.radius, c2 - n * y.radius);
    Some((dist, [p1.x, p1.y, p1.z], [p2.x, p2.y, p2.z]))
}

/// Most bodies a scene has (the PU-3RPR's 13).
const MAX_BODIES: usize = 13;

/// Largest distance looked for, m: beyond any body of a model within 1e3 m.
const FAR: f64 = 1e4;

/// [`BodyScene::interference`] of bodies and pairs held anywhere (a
/// mechanism's per-pose check builds its bodies on the stack: no
/// allocation per pose).
pub fn interference_of(bodies: &[Body], pairs: &[(u8, u8)], margin: f64) -> Option<Clearance> {
    let mut boxes = [([0.0; 3], [0.0; 3]); MAX_BODIES];
    for (b, body) in boxes.iter_mut().zip(bodies) {
        *b = aabb(body);
    }
    for &(i, j) in pairs {
        let (i, j) = (i as usize, j as usize);
        let (Some(a), Some(b)) = (bodies.get(i), bodies.get(j)) else {
            continue;
        };
        let near =
            i >= MAX_BODIES || j >= MAX_BODIES || box_distance(&boxes[i], &boxes[j]) <= margin;
        if near
            && let Some((d, pa, pb)) = pair_contact(a, b, margin)
            && d < margin
        {
            return Some(Clearance {
                distance: d,
                pair: [a.name.clone(), b.name.clone()],
                points: [pa, pb],
            });
        }
    }
    None
}

impl BodyScene {
    /// The smallest clearance over the checked pairs, exactly: the pairs
    /// are visited by the distance of their bounding boxes (a lower bound),
    /// and parry is asked only for the pairs that could beat the best so
    /// far.
    pub fn min_clearance(&self) -> Option<Clearance> {
        self.search(FAR)
    }

    /// The first pair found closer than `margin`, or `None` when the pose is
    /// free. Pairs whose bounding boxes are `margin` apart are not asked
    /// (the per-pose path of `gmi` and the atlas: no sort, no allocation).
    pub fn interference(&self, margin: f64) -> Option<Clearance> {
        interference_of(&self.bodies, &self.pairs, margin)
    }

    /// The clearance of every checked pair, in the order of the pairs.
    pub fn clearances(&self) -> Vec<Clearance> {
        self.pairs
            .iter()
            .filter_map(|&(i, j)| {
                let (a, b) = (self.bodies.get(i as usize)?, self.bodies.get(j as usize)?);
                pair_contact(a, b, FAR).map(|(d, pa, pb)| Clearance {
                    distance: d,
                    pair: [a.name.clone(), b.name.clone()],
                    points: [pa, pb],
                })
            })
            .collect()
    }

    fn search(&self, limit: f64) -> Option<Clearance> {
        let boxes: Vec<(P3, P3)> = self.bodies.iter().map(aabb).collect();
        let mut order: Vec<(f64, usize)> = self
            .pairs
            .iter()
            .enumerate()
            .filter(|(_, (i, j))| usize::from(*i.max(j)) < boxes.len())
            .map(|(k, &(i, j))| (box_distance(&boxes[i as usize], &boxes[j as usize]), k))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut best: Option<Clearance> = None;
        for (bound, k) in order {
            let cap = best.as_ref().map_or(limit, |b| b.distance.min(limit));
            // A box distance is a lower bound of a clearance that is not
            // negative; boxes that touch (bound 0) may hold an overlap of
            // any depth, so they are all asked, even when the best so far
            // is an overlap.
            if bound > 0.0 && bound > cap {
                break;
            }
            let (i, j) = self.pairs[k];
            let (a, b) = (&self.bodies[i as usize], &self.bodies[j as usize]);
            if let Some((d, pa, pb)) = pair_contact(a, b, cap.max(0.0))
                && d.is_finite()
                && best.as_ref().is_none_or(|c| d < c.distance)
            {
                best = Some(Clearance {
                    distance: d,
                    pair: [a.name.clone(), b.name.clone()],
                    points: [pa, pb],
                });
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanism::KinematicsError;
    use crate::mechanism::{Mechanism, check_scene};
    use crate::robots::pu3rpr::Pu3rprMechanism as Pu3rpr;
    use crate::robots::rpc3::{PAIRS as RPC3_PAIRS, Rpc3Mechanism as Rpc3, WORKSPACE};

    /// A mechanism's bodies at a pose (drawn as they stand).
    fn rpc3_scene(m: &dyn Mechanism, pose: P3, sizes: &BodySizes) -> BodyScene {
        m.bodies(&pose, &sizes.resolve(m.body_sizes()))
    }
    use rpc3_scene as pu3rpr_scene;

    /// Whether the bodies at a pose keep the margin.
    fn check_rpc3(m: &dyn Mechanism, pose: P3, sizes: &BodySizes) -> Result<(), KinematicsError> {
        check_scene(&rpc3_scene(m, pose, sizes), sizes.margin())
    }
    use check_rpc3 as check_pu3rpr;

    /// Segment–segment distance, closed form (Ericson, Real-Time Collision
    /// Detection, sec. 5.1.9), independent of parry.
    fn segment_distance(p1: P3, q1: P3, p2: P3, q2: P3) -> f64 {
        let dot = |a: P3, b: P3| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let d1 = sub(q1, p1);
        let d2 = sub(q2, p2);
        let r = sub(p1, p2);
        let (a, e, f) = (dot(d1, d1), dot(d2, d2), dot(d2, r));
        let (c, b) = (dot(d1, r), dot(d1, d2));
        let denom = a * e - b * b;
        let mut s = if denom > 1e-14 * a * e {
            ((b * f - c * e) / denom).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let mut t = (b * s + f) / e;
        if t < 0.0 {
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else if t > 1.0 {
            t = 1.0;
            s = ((b - c) / a).clamp(0.0, 1.0);
        }
        norm(sub(add_scaled(p1, d1, s), add_scaled(p2, d2, t)))
    }

    fn capsules(a: (P3, P3), b: (P3, P3), r: f64) -> BodyScene {
        let cap = |name, (a, b): (P3, P3)| Body {
            name,
            shape: BodyShape::Capsule { a, b, radius: r },
        };
        BodyScene {
            bodies: vec![cap(Name::new("a"), a), cap(Name::new("b"), b)],
            pairs: Shared::new(&[(0, 1)]),
            drawn: 2,
        }
    }

    #[test]
    fn capsule_clearance_is_the_segment_distance_less_the_radii() {
        let r = 0.01;
        type Case = (&'static str, (P3, P3), (P3, P3), f64);
        let cases: [Case; 5] = [
            // Parallel, 0.1 apart.
            (
                "parallel",
                ([0.0; 3], [1.0, 0.0, 0.0]),
                ([0.2, 0.1, 0.0], [0.7, 0.1, 0.0]),
                0.1,
            ),
            // Crossing at right angles, 0.05 apart in z.
            (
                "crossing",
                ([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
                ([0.0, -1.0, 0.05], [0.0, 1.0, 0.05]),
                0.05,
            ),
            // Touching: the axes exactly two radii apart.
            (
                "touching",
                ([0.0; 3], [1.0, 0.0, 0.0]),
                ([0.5, 0.02, -1.0], [0.5, 0.02, 1.0]),
                0.02,
            ),
            // End to end on one line, a gap of 0.3.
            (
                "end-to-end",
                ([0.0; 3], [1.0, 1.0, 1.0]),
                ([1.1, 1.1, 1.1], [2.0, 2.0, 2.0]),
                0.1 * 3f64.sqrt(),
            ),
            // Crossing through each other: overlap by two radii.
            (
                "through",
                ([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
                ([0.0, -1.0, 0.0], [0.0, 1.0, 0.0]),
                0.0,
            ),
        ];
        for (what, a, b, axis_distance) in cases {
            let analytic = segment_distance(a.0, a.1, b.0, b.1);
            assert!(
                (analytic - axis_distance).abs() < 1e-12,
                "{what}: {analytic}"
            );
            let c = capsules(a, b, r).min_clearance().unwrap();
            assert!(
                (c.distance - (analytic - 2.0 * r)).abs() < 1e-9,
                "{what}: parry {} vs {}",
                c.distance,
                analytic - 2.0 * r
            );
            let gap = norm(sub(c.points[1], c.points[0]));
            assert!(
                (gap - c.distance.abs()).abs() < 1e-9,
                "{what}: points {gap}"
            );
        }
        // Random segments against the closed form.
        let mut u = uniform(7);
        let mut next = || 2.0 * u() - 1.0;
        for _ in 0..500 {
            let mut p = || [next(), next(), next()];
            let (a, b) = ((p(), p()), (p(), p()));
            let analytic = segment_distance(a.0, a.1, b.0, b.1);
            if analytic < 3.0 * r {
                continue; // overlapping: EPA's depth is checked above
            }
            let c = capsules(a, b, r).min_clearance().unwrap();
            assert!((c.distance - (analytic - 2.0 * r)).abs() < 1e-9);
        }
    }

    type V = Vector3<f64>;

    /// A seeded uniform stream on [0, 1) (a 64-bit LCG): repeatable random
    /// cases.
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// The support function of a body, `max u·x` over it: the only
    /// property of the shapes the independent checks below use.
    fn support(body: &Body, u: &V) -> f64 {
        match body.shape {
            BodyShape::Capsule { a, b, radius } => {
                u.dot(&V::from(a)).max(u.dot(&V::from(b))) + radius * u.norm()
            }
            BodyShape::Disc {
                center,
                axis,
                radius,
                half_height,
            } => {
                let ax = V::from(axis).normalize();
                let along = u.dot(&ax);
                u.dot(&V::from(center))
                    + radius * (u - ax * along).norm()
                    + half_height * along.abs()
            }
        }
    }

    /// `h(u) = h_A(u) + h_B(−u)`, the support function of `A − B`.
    fn h(a: &Body, b: &Body, u: &V) -> f64 {
        support(a, u) + support(b, &-u)
    }

    /// The signed distance of two convex bodies from their support
    /// functions alone: `−min over unit u of h_A(u) + h_B(−u)` (the
    /// distance from the origin to the boundary of `A − B`, negative
    /// inside), by 40 000 directions on a Fibonacci sphere and a pattern
    /// search in the tangent plane from the best 12.
    fn sd_by_support(a: &Body, b: &Body) -> f64 {
        let n = 40_000;
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        let mut starts: Vec<(f64, V)> = (0..n)
            .map(|k| {
                let z = 1.0 - (2.0 * k as f64 + 1.0) / n as f64;
                let r = (1.0 - z * z).sqrt();
                let t = golden * k as f64;
                let u = V::new(r * t.cos(), r * t.sin(), z);
                (h(a, b, &u), u)
            })
            .collect();
        starts.sort_by(|x, y| x.0.total_cmp(&y.0));
        let least = starts
            .iter()
            .take(12)
            .map(|&(mut best, mut u)| {
                let mut step = 0.05;
                while step > 1e-13 {
                    let helper = if u.x.abs() < 0.9 { V::x() } else { V::y() };
                    let e1 = u.cross(&helper).normalize();
                    let e2 = u.cross(&e1);
                    let mut moved = false;
                    for k in 0..16 {
                        let t = std::f64::consts::TAU * k as f64 / 16.0;
                        let w = (u + (e1 * t.cos() + e2 * t.sin()) * step).normalize();
                        let v = h(a, b, &w);
                        if v < best {
                            (best, u, moved) = (v, w, true);
                            break;
                        }
                    }
                    if !moved {
                        step *= 0.5;
                    }
                }
                best
            })
            .fold(f64::INFINITY, f64::min);
        -least
    }

    /// Whether `p` lies on or in `body`, to `tol`.
    fn holds(body: &Body, p: P3, tol: f64) -> bool {
        let p = V::from(p);
        match body.shape {
            BodyShape::Capsule { a, b, radius } => {
                let (a, b) = (V::from(a), V::from(b));
                let d = b - a;
                let t = if d.norm_squared() > 0.0 {
                    ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                (p - (a + d * t)).norm() <= radius + tol
            }
            BodyShape::Disc {
                center,
                axis,
                radius,
                half_height,
            } => {
                let ax = V::from(axis).normalize();
                let v = p - V::from(center);
                let along = v.dot(&ax);
                along.abs() <= half_height + tol && (v - ax * along).norm() <= radius + tol
            }
        }
    }

    /// A clearance of bodies that are apart, certified: its points lie on
    /// the bodies (so it is not below the distance) and the support
    /// functions along the line between them separate the bodies by as
    /// much (so it is not above it), to `tol`.
    fn certify_apart(a: &Body, b: &Body, c: &Clearance, tol: f64) {
        assert!(holds(a, c.points[0], 1e-12), "{c:?}");
        assert!(holds(b, c.points[1], 1e-12), "{c:?}");
        let gap = V::from(c.points[1]) - V::from(c.points[0]);
        assert!((gap.norm() - c.distance).abs() <= tol, "{c:?}");
        let u = gap / gap.norm();
        let separation = -h(a, b, &u);
        assert!(
            c.distance - separation <= tol,
            "{}: {} but the bodies are only {separation} apart along the line",
            c.pair.join("–"),
            c.distance
        );
    }

    /// The bound a clearance of bodies that are apart is certified to:
    /// 1e-9 m, and 1e-8 m for two discs at an angle (GJK's points refined
    /// by alternating projections, which converge slowly where a tilted
    /// face meets a rim).
    fn tolerance(a: &Body, b: &Body) -> f64 {
        match (a.shape, b.shape) {
            (BodyShape::Disc { axis: x, .. }, BodyShape::Disc { axis: y, .. })
                if V::from(x).cross(&V::from(y)).norm() > 1e-15 =>
            {
                1e-8
            }
            _ => 1e-9,
        }
    }

    /// Issue #22, item 2: the cable–platform clearance docs/MODEL.md (*Interference*) promised
    /// to 1e-8 m was 4.6e-6 m too large (GJK on the disc); now exact.
    #[test]
    fn a_cable_against_the_platform_is_exact() {
        let pu = Pu3rpr::default();
        let x = [0.7175008532424585, -0.13120111124341882, 0.6052180888241643];
        let scene = pu3rpr_scene(&pu, x, &BodySizes::default());
        let all = scene.clearances();
        let c = all
            .iter()
            .min_by(|a, b| a.distance.total_cmp(&b.distance))
            .unwrap();
        assert!(
            (c.distance - 0.036_247_651_4).abs() < 1e-9,
            "{c:?} (the distance is 0.0362476514 m)"
        );
        // Every pair apart at random poses is exact to 1e-9 m.
        let mut next = uniform(11);
        let (mut disc_pairs, mut tilted) = (0, 0);
        for _ in 0..300 {
            let x = [0.3 + 0.5 * next(), 1.2 * next() - 0.6, 1.2 * next() - 0.6];
            let scene = pu3rpr_scene(&pu, x, &BodySizes::default());
            for (c, &(i, j)) in scene.clearances().iter().zip(scene.pairs.iter()) {
                let (a, b) = (&scene.bodies[i as usize], &scene.bodies[j as usize]);
                if c.distance > 0.0 {
                    certify_apart(a, b, c, tolerance(a, b));
                    disc_pairs += usize::from(matches!(b.shape, BodyShape::Disc { .. }));
                    tilted += usize::from(matches!(a.shape, BodyShape::Disc { .. }));
                }
            }
        }
        assert!(disc_pairs > 1000 && tilted > 200, "{disc_pairs} {tilted}");
    }

    /// Issue #22, item 1: with two or more pairs overlapping, the smallest
    /// clearance is the smallest, pair and all. Before, the search stopped
    /// at the first overlap (a box distance of 0 is no lower bound of a
    /// negative clearance).
    #[test]
    fn the_deepest_overlap_is_the_minimum() {
        // The issue's two cases, with the pair the independent check names.
        let thin = Rpc3::new(
            crate::robots::rpc3::Rpc3Geometry {
                r_b: 0.0,
                ..Default::default()
            },
            crate::robots::rpc3::Actuation::Mixed,
        )
        .unwrap();
        let legs = rpc3_scene(&thin, [0.03, -0.02, 0.45], &BodySizes::default());
        let c = legs.min_clearance().unwrap();
        assert_eq!(c.pair, ["leg 2", "leg 3"], "{c:?}");
        assert!((c.distance - sd_by_support(&legs.bodies[1], &legs.bodies[2])).abs() < 1e-9);
        assert!(c.distance < -0.015, "{c:?}");
        let thick = BodySizes::default()
            .with("base_thickness", 1e3)
            .with("platform_thickness", 1e3);
        let plates = rpc3_scene(&Rpc3::default(), [0.0, 0.0, 0.5], &thick);
        let c = plates.min_clearance().unwrap();
        assert_eq!(c.pair, ["platform", "base"], "{c:?}");
        assert!((c.distance + 0.7).abs() < 1e-12, "{c:?}");
        // A margin of 0 still sees an overlap (boxes that touch are asked).
        assert!(plates.interference(0.0).is_some());
        // Random poses of both robots with bodies thick enough to overlap:
        // the minimum against the independent one, pair by pair.
        let mut next = uniform(5);
        let fat = BodySizes::default()
            .with("leg_radius", 0.06)
            .with("cable_radius", 0.05)
            .with("barrel_radius", 0.08)
            .with("rod_radius", 0.04)
            .with("base_thickness", 0.2)
            .with("platform_thickness", 0.1);
        let (pu, rpc) = (Pu3rpr::default(), Rpc3::default());
        let mut overlapping = 0;
        for k in 0..40 {
            let scene = if k % 2 == 0 {
                let p = [0.4 * next() - 0.2, 0.4 * next() - 0.2, 0.1 + 0.5 * next()];
                rpc3_scene(&rpc, p, &fat)
            } else {
                let x = [0.15 + 0.5 * next(), 1.6 * next() - 0.8, 1.6 * next() - 0.8];
                pu3rpr_scene(&pu, x, &fat)
            };
            let all = scene.clearances();
            let overlaps = all.iter().filter(|c| c.distance < 0.0).count();
            if overlaps < 2 {
                continue;
            }
            overlapping += 1;
            // The search finds the smallest of all pairs, pair and all.
            let smallest = all
                .iter()
                .min_by(|a, b| a.distance.total_cmp(&b.distance))
                .unwrap();
            let c = scene.min_clearance().unwrap();
            assert_eq!(
                (c.distance, c.pair),
                (smallest.distance, smallest.pair.clone()),
                "case {k}"
            );
            // Each pair against the independent computation: apart,
            // certified to 1e-9 m; overlapping, to 5e-5 m (the support
            // search's own precision, and EPA's where it is used).
            for (c, &(i, j)) in all.iter().zip(scene.pairs.iter()) {
                let (a, b) = (&scene.bodies[i as usize], &scene.bodies[j as usize]);
                if c.distance > 0.0 {
                    certify_apart(a, b, c, tolerance(a, b));
                } else {
                    let d = sd_by_support(a, b);
                    assert!((c.distance - d).abs() < 5e-5, "case {k}: {c:?} against {d}");
                }
            }
        }
        assert!(overlapping >= 10, "{overlapping} cases with two overlaps");
    }

    #[test]
    fn legs_made_to_cross_are_flagged() {
        // Each leg lies in its limb's vertical plane through the z axis, so
        // two legs meet only on the axis; with u_1·p = u_2·p = −0.4 both
        // cross it at the same height.
        let robot = Rpc3::default();
        let py = (-0.4 - 0.2) / (3f64.sqrt() / 2.0);
        let p = [-0.4, py, 0.5];
        let sizes = BodySizes::default();
        let scene = rpc3_scene(&robot, p, &sizes);
        let legs = scene
            .clearances()
            .into_iter()
            .find(|c| c.pair == ["leg 1", "leg 2"])
            .unwrap();
        assert!(
            (legs.distance + 2.0 * crate::robots::rpc3::BODY_SIZES[0].default).abs() < 1e-6,
            "{legs:?}"
        );
        let min = scene.min_clearance().unwrap();
        assert!(min.distance <= legs.distance);
        assert!(scene.interference(sizes.margin()).is_some());
        assert!(matches!(
            check_rpc3(&robot, p, &sizes),
            Err(KinematicsError::Interference { .. })
        ));
        // Away from the crossing the same legs are free.
        assert!(check_rpc3(&robot, [0.0, 0.0, 0.5], &sizes).is_ok());
    }

    #[test]
    fn the_minimum_is_the_smallest_pair_and_the_search_agrees() {
        let robot = Rpc3::default();
        let sizes = BodySizes::default();
        for p in [
            [0.0, 0.0, 0.5],
            [0.1, -0.05, 0.42],
            [-0.3, 0.2, 0.3],
            [0.0, 0.0, 0.05],
        ] {
            let scene = rpc3_scene(&robot, p, &sizes);
            let all = scene.clearances();
            assert_eq!(all.len(), RPC3_PAIRS.len());
            let smallest = all.iter().map(|c| c.distance).fold(f64::INFINITY, f64::min);
            let min = scene.min_clearance().unwrap();
            assert!((min.distance - smallest).abs() < 1e-12, "{p:?}");
            assert_eq!(
                scene.interference(sizes.margin()).is_some(),
                smallest < sizes.margin(),
                "{p:?}"
            );
        }
        // A platform sunk to the base plate interferes with it.
        let low = rpc3_scene(&robot, [0.0, 0.0, 0.005], &sizes);
        assert!(low.interference(sizes.margin()).is_some());
    }

    #[test]
    fn the_paper_workspaces_are_free_with_the_default_bodies() {
        let sizes = BodySizes::default();
        let robot = Rpc3::default();
        let ws = WORKSPACE;
        let n = 9;
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    let f = |a: usize, t: usize| {
                        ws.min[a] + (ws.max[a] - ws.min[a]) * t as f64 / (n - 1) as f64
                    };
                    let p = [f(0, i), f(1, j), f(2, k)];
                    assert!(check_rpc3(&robot, p, &sizes).is_ok(), "{p:?}");
                }
            }
        }
        // The PU-3RPR along sec. 8.3's path and the app's pose ranges.
        let pu = Pu3rpr::default();
        for z in [0.4, 0.5, 0.6, 0.7] {
            for a in [-0.3, 0.0, 0.3] {
                for b in [-0.3, 0.0, 0.3] {
                    assert!(check_pu3rpr(&pu, [z, a, b], &sizes).is_ok(), "{z} {a} {b}");
                }
            }
        }
    }

    #[test]
    fn a_steep_tilt_brings_the_platform_onto_the_barrel() {
        let pu = Pu3rpr::default();
        let sizes = BodySizes::default();
        // The barrel's top is 0.2 m up; at z = 0.3 a tilt of 1.2 rad drops
        // the plate's edge below it.
        let err = check_pu3rpr(&pu, [0.3, 0.0, 1.2], &sizes).unwrap_err();
        assert!(err.to_string().starts_with("interference: "), "{err}");
        let scene = pu3rpr_scene(&pu, [0.3, 0.0, 1.2], &sizes);
        let c = scene.min_clearance().unwrap();
        assert!(c.distance < sizes.margin());
        assert_eq!(scene.bodies.len(), 13);
    }

    /// The per-pose check builds a built-in's bodies on the stack
    /// (`Kinematics::check_bodies`); it classifies every reached pose as
    /// the scene the app and `index` see does, naming the same pair at
    /// the same clearance, with bodies thick enough to overlap often.
    #[test]
    fn the_stack_check_is_the_scenes() {
        use crate::mechanism::{Data, Measure};
        let fat = BodySizes::default()
            .with("leg_radius", 0.03)
            .with("cable_radius", 0.02)
            .with("barrel_radius", 0.06);
        let (pu, rpc) = (Pu3rpr::default(), Rpc3::default());
        let mut next = uniform(17);
        let (mut hits, mut free) = (0, 0);
        for k in 0..600 {
            let (m, p): (&dyn Mechanism, P3) = if k % 2 == 0 {
                (
                    &rpc,
                    [0.3 * next() - 0.15, 0.3 * next() - 0.15, 0.2 + 0.6 * next()],
                )
            } else {
                (
                    &pu,
                    [0.2 + 0.6 * next(), 1.4 * next() - 0.7, 1.4 * next() - 0.7],
                )
            };
            let limits = m.default_limits();
            let measure = Measure::new(m, &limits, crate::PolytopeKind::Sum, Some(&fat)).unwrap();
            let scene = check_scene(&rpc3_scene(m, p, &fat), fat.margin());
            match m.volume(&mut Data::new(), &p, &measure) {
                Err(e @ KinematicsError::Interference { .. }) => {
                    assert_eq!(Err(e), scene, "{} at {p:?}", m.id());
                    hits += 1;
                }
                Err(KinematicsError::OutOfReach { .. }) => {}
                _ => {
                    assert_eq!(scene, Ok(()), "{} at {p:?}", m.id());
                    free += 1;
                }
            }
        }
        assert!(hits > 50 && free > 50, "{hits} interfering, {free} free");
    }

    #[test]
    fn sizes_are_checked_by_name() {
        let mut s = BodySizes::default();
        s.set("margin", 0.01).unwrap();
        assert_eq!(s.margin(), 0.01);
        let e = s.set("margin", -1.0).unwrap_err().to_string();
        assert!(e.contains("margin -1 is outside"), "{e}");
        let e = s.set("margin", f64::NAN).unwrap_err().to_string();
        assert_eq!(e, "margin must be finite, got NaN");
        assert_eq!(s.margin(), 0.01, "a refused value sets nothing");
        assert!(s.with("margin", 1e308).validate().is_err());
    }

    /// A mechanism reads the sizes it declares, in its order, at their
    /// defaults unless set; a name it does not declare is not its.
    #[test]
    fn sizes_resolve_in_the_mechanisms_order() {
        let spec = [
            BodySize::new("b", 0.2, ""),
            BodySize::new("a", 0.1, ""),
            MARGIN,
        ];
        let set = BodySizes::default().with("a", 0.5).with("other", 9.0);
        // A bad size of another mechanism's is not this one's concern.
        let other = set.clone().with("elsewhere", -1.0);
        assert!(other.validate().is_err());
        assert_eq!(other.validate_for(&spec), Ok(()));
        let e = other
            .with("b", f64::INFINITY)
            .validate_for(&spec)
            .unwrap_err();
        assert_eq!(e.to_string(), "b must be finite, got inf");
        let r = set.resolve(&spec);
        assert_eq!(r.values(), [0.2, 0.5, MARGIN.default]);
        assert_eq!((r[1], r.margin), (0.5, MARGIN.default));
        assert_eq!(
            serde_json::Value::Object(set.of(&spec)).to_string(),
            r#"{"b":0.2,"a":0.5,"margin":0.005}"#
        );
    }

    /// The flat form written before sizes were per mechanism (every size
    /// of both robots) reads unchanged, and writes back flat.
    #[test]
    fn the_flat_form_of_before_reads_unchanged() {
        let old = r#"{"leg_radius":0.015,"cable_radius":0.003,"barrel_radius":0.03,"barrel_length":0.2,"rod_radius":0.012,"base_thickness":0.01,"platform_thickness":0.02,"joint_length":0.05,"margin":0.005}"#;
        let s: BodySizes = serde_json::from_str(old).unwrap();
        assert_eq!(s.get("platform_thickness"), Some(0.02));
        assert_eq!(s.iter().count(), 9);
        let back: BodySizes = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
        assert_eq!(back, s);
        let rpc = crate::robots::rpc3::BODY_SIZES.clone();
        assert_eq!(s.resolve(&rpc).values(), [0.015, 0.01, 0.02, 0.05, 0.005]);
        // Bounded while read: too many names, or too long a name.
        let many: String = (0..=BodySizes::MAX_SET)
            .map(|k| format!("\"s{k}\":0.1"))
            .collect::<Vec<_>>()
            .join(",");
        let e = serde_json::from_str::<BodySizes>(&format!("{{{many}}}")).unwrap_err();
        assert!(e.to_string().starts_with("more than 256 body sizes"), "{e}");
        let long = format!("{{\"{}\":0.1}}", "x".repeat(65));
        let e = serde_json::from_str::<BodySizes>(&long).unwrap_err();
        assert!(e.to_string().contains("longer than 64"), "{e}");
        assert!(serde_json::from_str::<BodySizes>("[1]").is_err());
    }
}
