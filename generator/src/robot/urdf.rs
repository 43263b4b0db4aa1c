//! A URDF file read into a kinematic chain: the movable joints in order from the root, each
//! with its placement, its axis and the 10 standard inertial parameters of the body it moves.
//!
//! The format is the ROS one (the URDF XML specification, <https://wiki.ros.org/urdf/XML>:
//! `robot`, `link`, `joint`); `docs/urdf.md` §5 is the design note this follows, §7 why the XML
//! layer is roxmltree. Only what the dynamics needs is read: links' `<inertial>`, joints'
//! `type`, `<parent>`, `<child>`, `<origin>`, `<axis>`, `<limit>` and `<mimic>`; visuals,
//! collisions, transmissions and other elements are skipped, and so are unknown attributes
//! (the Panda's non-standard `<dynamics>` ones).
//!
//! Conventions, as URDF defines them:
//!
//! - `origin` is `xyz` (metres) and `rpy` (radians, fixed axes): R = R_z(yaw)·R_y(pitch)·R_x(roll);
//!   a missing `origin` is the identity, a missing `axis` is (1, 0, 0) (normalised here; a zero
//!   axis is an error on a movable joint, and a fixed joint's `axis` is not read, as urdfdom
//!   does not read it);
//! - a link without `<inertial>` has zero mass; `<inertial><origin>` places the centre of mass
//!   and the axes of `<inertia>` (about the centre of mass) in the link's frame;
//! - a joint's frame is its child link's frame.
//!
//! [`Chain::from_urdf`] folds every link attached by a fixed joint, or by a joint the caller
//! locks (held at 0), into the body of the movable joint it hangs from: each body's parameters
//! are [m, h_x, h_y, h_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz], h = m·c, and I the inertia about
//! the joint frame's origin, in that frame — Pinocchio's order (`Inertia::toDynamicParameters`).
//! The base (the root link and what is fixed to it) does not move, and its inertia never
//! enters. Every mistake is a [`UrdfError`] at a line and column of the text; nothing panics on
//! bad input.

use std::collections::HashMap;
use std::fmt;

use roxmltree::{Document, Node, TextPos};

/// A 3×3 matrix, rows first.
pub type Mat3 = [[f64; 3]; 3];
/// A 3-vector.
pub type Vec3 = [f64; 3];

/// A mistake in a URDF text, at a 1-based line and column (in characters).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UrdfError {
    /// The line, from 1.
    pub line: u32,
    /// The column, from 1.
    pub column: u32,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for UrdfError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.message)
    }
}

impl std::error::Error for UrdfError {}

/// A place in the text (1-based line and column).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Position {
    /// The line, from 1.
    pub line: u32,
    /// The column, from 1.
    pub column: u32,
}

impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

impl From<TextPos> for Position {
    fn from(p: TextPos) -> Self {
        Position {
            line: p.row,
            column: p.col,
        }
    }
}

fn error(at: Position, message: impl Into<String>) -> UrdfError {
    UrdfError {
        line: at.line,
        column: at.column,
        message: message.into(),
    }
}

/// A rigid transform: a frame's rotation and origin in another frame's coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// The frame's axes in the outer frame (columns).
    pub rotation: Mat3,
    /// The frame's origin in the outer frame.
    pub translation: Vec3,
}

impl Pose {
    /// No rotation, no translation.
    pub const IDENTITY: Pose = Pose {
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        translation: [0.0; 3],
    };

    /// A URDF `origin`: translation `xyz`, rotation [`rpy_matrix`]`(rpy)`.
    pub fn from_xyz_rpy(xyz: Vec3, rpy: Vec3) -> Pose {
        Pose {
            rotation: rpy_matrix(rpy),
            translation: xyz,
        }
    }

    /// `self ∘ inner`: a frame placed by `inner` in the frame that `self` places.
    pub fn then(&self, inner: &Pose) -> Pose {
        let t = mat_vec(&self.rotation, &inner.translation);
        Pose {
            rotation: mat_mul(&self.rotation, &inner.rotation),
            translation: [
                t[0] + self.translation[0],
                t[1] + self.translation[1],
                t[2] + self.translation[2],
            ],
        }
    }
}

/// URDF's roll-pitch-yaw (radians, about the fixed x, y, z axes): R_z(yaw)·R_y(pitch)·R_x(roll).
pub fn rpy_matrix([roll, pitch, yaw]: Vec3) -> Mat3 {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    out
}

fn mat_vec(a: &Mat3, v: &Vec3) -> Vec3 {
    [0, 1, 2].map(|i| (0..3).map(|k| a[i][k] * v[k]).sum())
}

fn transpose(a: &Mat3) -> Mat3 {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| a[j][i]))
}

/// The joint types read (URDF's `planar` and `floating` are not supported).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis, with position limits.
    Revolute,
    /// Rotation about the axis, without position limits.
    Continuous,
    /// Translation along the axis.
    Prismatic,
    /// No motion: the child is part of its parent's body.
    Fixed,
}

/// A joint's `<limit>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// `lower` (radians or metres; 0 when absent, as URDF says).
    pub lower: f64,
    /// `upper` (0 when absent).
    pub upper: f64,
    /// `effort`, the largest joint effort.
    pub effort: f64,
    /// `velocity`, the largest joint speed.
    pub velocity: f64,
}

/// A link's `<inertial>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    /// `<mass value>`.
    pub mass: f64,
    /// `<origin>`: the centre of mass and the inertia's axes in the link's frame.
    pub origin: Pose,
    /// `<inertia>` about the centre of mass: ixx, ixy, ixz, iyy, iyz, izz (URDF's order).
    pub inertia: [f64; 6],
}

/// A `<link>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// `name`.
    pub name: String,
    /// `<inertial>`, if any (none: zero mass).
    pub inertial: Option<Inertial>,
    /// Where the element starts.
    pub position: Position,
}

/// A `<joint>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// `name`.
    pub name: String,
    /// `type`.
    pub kind: JointKind,
    /// `<parent link>`: an index into [`Urdf::links`].
    pub parent: usize,
    /// `<child link>`: an index into [`Urdf::links`].
    pub child: usize,
    /// `<origin>`: the child link's frame in the parent link's frame at q = 0.
    pub origin: Pose,
    /// `<axis xyz>`, normalised, in the joint's (the child link's) frame.
    pub axis: Vec3,
    /// `<limit>`, if any.
    pub limits: Option<Limits>,
    /// `<mimic joint>`, if any.
    pub mimic: Option<String>,
    /// Where the element starts.
    pub position: Position,
}

/// A URDF document: its links and joints in document order, checked to form one tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Urdf {
    /// `<robot name>`.
    pub name: String,
    /// Every `<link>`.
    pub links: Vec<Link>,
    /// Every `<joint>`.
    pub joints: Vec<Joint>,
    /// The root link (the one no joint has as its child): an index into `links`.
    pub root: usize,
    /// Where `<robot>` starts.
    pub position: Position,
}

struct Reader<'a, 'input> {
    doc: &'a Document<'input>,
}

impl<'a, 'input> Reader<'a, 'input> {
    fn pos(&self, node: Node) -> Position {
        self.doc.text_pos_at(node.range().start).into()
    }

    fn value_pos(&self, node: Node, attribute: &str) -> Position {
        match node.attribute_node(attribute) {
            Some(a) => self.doc.text_pos_at(a.range_value().start).into(),
            None => self.pos(node),
        }
    }

    fn required<'n>(&self, node: Node<'n, 'input>, attribute: &str) -> Result<&'n str, UrdfError> {
        node.attribute(attribute).ok_or_else(|| {
            let tag = node.tag_name().name();
            error(
                self.pos(node),
                format!("`<{tag}>` has no `{attribute}` attribute"),
            )
        })
    }

    fn numbers<const N: usize>(&self, node: Node, attribute: &str) -> Result<[f64; N], UrdfError> {
        let text = self.required(node, attribute)?;
        let at = self.value_pos(node, attribute);
        let words: Vec<&str> = text.split_whitespace().collect();
        if words.len() != N {
            let what = if N == 1 {
                "one number".to_string()
            } else {
                format!("{N} numbers")
            };
            return Err(error(
                at,
                format!(
                    "`{attribute}` needs {what}, found {}: `{text}`",
                    words.len()
                ),
            ));
        }
        let mut out = [0.0; N];
        for (x, word) in out.iter_mut().zip(words) {
            *x = word
                .parse::<f64>()
                .map_err(|_| error(at, format!("`{word}` in `{attribute}` is not a number")))?;
            if !x.is_finite() {
                return Err(error(
                    at,
                    format!("`{word}` in `{attribute}` is not a finite number"),
                ));
            }
        }
        Ok(out)
    }

    fn number(&self, node: Node, attribute: &str) -> Result<f64, UrdfError> {
        self.numbers::<1>(node, attribute).map(|[x]| x)
    }

    fn optional_number(&self, node: Node, attribute: &str, default: f64) -> Result<f64, UrdfError> {
        if node.has_attribute(attribute) {
            self.number(node, attribute)
        } else {
            Ok(default)
        }
    }

    /// `<origin xyz rpy>` among `node`'s children (identity if absent; each attribute 0 if absent).
    fn origin(&self, node: Node) -> Result<Pose, UrdfError> {
        let Some(origin) = child(node, "origin") else {
            return Ok(Pose::IDENTITY);
        };
        let xyz = if origin.has_attribute("xyz") {
            self.numbers(origin, "xyz")?
        } else {
            [0.0; 3]
        };
        let rpy = if origin.has_attribute("rpy") {
            self.numbers(origin, "rpy")?
        } else {
            [0.0; 3]
        };
        Ok(Pose::from_xyz_rpy(xyz, rpy))
    }

    fn inertial(&self, link: Node) -> Result<Option<Inertial>, UrdfError> {
        let Some(inertial) = child(link, "inertial") else {
            return Ok(None);
        };
        let missing =
            |tag: &str| error(self.pos(inertial), format!("`<inertial>` has no `<{tag}>`"));
        let mass_node = child(inertial, "mass").ok_or_else(|| missing("mass"))?;
        let mass = self.number(mass_node, "value")?;
        let inertia_node = child(inertial, "inertia").ok_or_else(|| missing("inertia"))?;
        let mut inertia = [0.0; 6];
        for (x, name) in inertia
            .iter_mut()
            .zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"])
        {
            *x = self.number(inertia_node, name)?;
        }
        Ok(Some(Inertial {
            mass,
            origin: self.origin(inertial)?,
            inertia,
        }))
    }
}

fn child<'a, 'input>(node: Node<'a, 'input>, tag: &str) -> Option<Node<'a, 'input>> {
    node.children()
        .find(|c| c.is_element() && c.tag_name().name() == tag)
}

/// ` (did you mean `x`?)` for the closest of `candidates`, or nothing.
pub(crate) fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> String {
    match crate::diag::suggest(name, candidates) {
        Some(s) => format!(" (did you mean `{s}`?)"),
        None => String::new(),
    }
}

impl Urdf {
    /// Reads a URDF text: its links and joints, checked to form one tree (one root, each link
    /// the child of at most one joint, no loop, every named link present).
    pub fn parse(text: &str) -> Result<Urdf, UrdfError> {
        let doc = Document::parse(text).map_err(|e| {
            let at: Position = e.pos().into();
            let message = e.to_string().replacen(&format!(" at {at}"), "", 1);
            error(at, format!("not well-formed XML: {message}"))
        })?;
        let r = Reader { doc: &doc };
        let robot = doc.root_element();
        if robot.tag_name().name() != "robot" {
            return Err(error(
                r.pos(robot),
                format!(
                    "the root element is `<{}>`, not `<robot>`",
                    robot.tag_name().name()
                ),
            ));
        }
        let name = r.required(robot, "name")?.to_string();
        let (links, link_index) = r.links(robot)?;
        let (joints, parent_joint) = r.joints(robot, &links, &link_index)?;
        let root = root_link(r.pos(robot), &links, &joints, &parent_joint)?;
        check_reached(root, &links, &joints, &parent_joint)?;
        let position = r.pos(robot);
        Ok(Urdf {
            name,
            links,
            joints,
            root,
            position,
        })
    }
}

/// The element children of `node` with tag `tag`, in document order.
fn elements<'a, 'input: 'a>(
    node: Node<'a, 'input>,
    tag: &'static str,
) -> impl Iterator<Item = Node<'a, 'input>> {
    node.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == tag)
}

impl<'a, 'input> Reader<'a, 'input> {
    /// Every `<link>` of `<robot>`, with its index by name (a second link of a name is an
    /// error at it).
    fn links(&self, robot: Node) -> Result<(Vec<Link>, HashMap<String, usize>), UrdfError> {
        let mut links = Vec::new();
        let mut link_index: HashMap<String, usize> = HashMap::new();
        for node in elements(robot, "link") {
            let name = self.required(node, "name")?.to_string();
            if let Some(&first) = link_index.get(&name) {
                let first: &Link = &links[first];
                return Err(error(
                    self.pos(node),
                    format!(
                        "a second link named `{name}` (the first is at {})",
                        first.position
                    ),
                ));
            }
            link_index.insert(name.clone(), links.len());
            links.push(Link {
                name,
                inertial: self.inertial(node)?,
                position: self.pos(node),
            });
        }
        Ok((links, link_index))
    }

    /// Every `<joint>` of `<robot>`, and for each link the joint whose child it is (a second
    /// joint of a name, or a second parent of a link, is an error at the joint).
    fn joints(
        &self,
        robot: Node,
        links: &[Link],
        link_index: &HashMap<String, usize>,
    ) -> Result<(Vec<Joint>, Vec<Option<usize>>), UrdfError> {
        let mut joints: Vec<Joint> = Vec::new();
        let mut joint_index: HashMap<String, usize> = HashMap::new();
        let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
        for node in elements(robot, "joint") {
            let name = self.required(node, "name")?.to_string();
            if let Some(&first) = joint_index.get(&name) {
                return Err(error(
                    self.pos(node),
                    format!(
                        "a second joint named `{name}` (the first is at {})",
                        joints[first].position
                    ),
                ));
            }
            let kind = self.joint_kind(node, &name)?;
            let parent = self.joint_end(node, &name, "parent", links, link_index)?;
            let child_link = self.joint_end(node, &name, "child", links, link_index)?;
            let axis = self.axis(node, &name, kind)?;
            let limits = self.limits(node, &name, kind)?;
            let mimic = match child(node, "mimic") {
                Some(m) => Some(self.required(m, "joint")?.to_string()),
                None => None,
            };
            let index = joints.len();
            if let Some(other) = parent_joint[child_link] {
                let other = &joints[other];
                return Err(error(
                    self.pos(node),
                    format!(
                        "link `{}` has two parents: joint `{}` (at {}) and joint `{name}`",
                        links[child_link].name, other.name, other.position
                    ),
                ));
            }
            parent_joint[child_link] = Some(index);
            joint_index.insert(name.clone(), index);
            joints.push(Joint {
                name,
                kind,
                parent,
                child: child_link,
                origin: self.origin(node)?,
                axis,
                limits,
                mimic,
                position: self.pos(node),
            });
        }
        Ok((joints, parent_joint))
    }

    /// A joint's `type` (revolute, continuous, prismatic or fixed).
    fn joint_kind(&self, node: Node, name: &str) -> Result<JointKind, UrdfError> {
        match self.required(node, "type")? {
            "revolute" => Ok(JointKind::Revolute),
            "continuous" => Ok(JointKind::Continuous),
            "prismatic" => Ok(JointKind::Prismatic),
            "fixed" => Ok(JointKind::Fixed),
            other => Err(error(
                self.value_pos(node, "type"),
                format!(
                    "joint `{name}`: type `{other}` is not supported \
                     (revolute, continuous, prismatic and fixed are)"
                ),
            )),
        }
    }

    /// The link a joint's `<parent>` or `<child>` (`tag`) names: an index into `links`.
    fn joint_end(
        &self,
        node: Node,
        name: &str,
        tag: &str,
        links: &[Link],
        link_index: &HashMap<String, usize>,
    ) -> Result<usize, UrdfError> {
        let Some(e) = child(node, tag) else {
            return Err(error(
                self.pos(node),
                format!("joint `{name}` has no `<{tag}>`"),
            ));
        };
        let link = self.required(e, "link")?;
        link_index.get(link).copied().ok_or_else(|| {
            error(
                self.value_pos(e, "link"),
                format!(
                    "joint `{name}`: no link named `{link}`{}",
                    did_you_mean(link, links.iter().map(|l| l.name.as_str()))
                ),
            )
        })
    }

    /// A joint's `<axis xyz>`, normalised ((1, 0, 0) if absent; a zero axis is an error).
    fn axis(&self, node: Node, name: &str, kind: JointKind) -> Result<Vec3, UrdfError> {
        // A fixed joint has no axis: urdfdom does not read it, so neither does this (the
        // Kinova and TIAGo URDFs carry `<axis xyz="0 0 0"/>` on fixed joints).
        match child(node, "axis").filter(|_| kind != JointKind::Fixed) {
            None => Ok([1.0, 0.0, 0.0]),
            Some(a) => {
                let v: Vec3 = self.numbers(a, "xyz")?;
                let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                if norm == 0.0 {
                    return Err(error(
                        self.value_pos(a, "xyz"),
                        format!("joint `{name}`: the axis is zero"),
                    ));
                }
                Ok(v.map(|x| x / norm))
            }
        }
    }

    /// A joint's `<limit>`: required of a revolute or prismatic joint.
    fn limits(&self, node: Node, name: &str, kind: JointKind) -> Result<Option<Limits>, UrdfError> {
        match child(node, "limit") {
            Some(l) => Ok(Some(Limits {
                lower: self.optional_number(l, "lower", 0.0)?,
                upper: self.optional_number(l, "upper", 0.0)?,
                effort: self.number(l, "effort")?,
                velocity: self.number(l, "velocity")?,
            })),
            None if matches!(kind, JointKind::Revolute | JointKind::Prismatic) => Err(error(
                self.pos(node),
                format!(
                    "joint `{name}` has no `<limit>` (a revolute or prismatic joint needs one)"
                ),
            )),
            None => Ok(None),
        }
    }
}

/// The one link no joint has as its child (none, or two, is an error; `robot` is where
/// `<robot>` starts).
fn root_link(
    robot: Position,
    links: &[Link],
    joints: &[Joint],
    parent_joint: &[Option<usize>],
) -> Result<usize, UrdfError> {
    let roots: Vec<usize> = (0..links.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    match roots.as_slice() {
        [root] => Ok(*root),
        [] if links.is_empty() => Err(error(robot, "the robot has no links")),
        [a, b, ..] => Err(error(
            links[*b].position,
            format!(
                "two root links, `{}` and `{}`: no joint has either as its child \
                 (a URDF is one tree)",
                links[*a].name, links[*b].name
            ),
        )),
        // No root: every link has a parent, so following parents from link 0 loops.
        [] => Err(loop_error(links, joints, parent_joint, 0)),
    }
}

/// Every link is reached from `root`. Each link has at most one parent: a link the root does
/// not reach lies on, or under, a loop of joints (the error).
fn check_reached(
    root: usize,
    links: &[Link],
    joints: &[Joint],
    parent_joint: &[Option<usize>],
) -> Result<(), UrdfError> {
    let mut reached = vec![false; links.len()];
    let mut stack = vec![root];
    while let Some(l) = stack.pop() {
        reached[l] = true;
        stack.extend(
            joints
                .iter()
                .filter(|j| j.parent == l && !reached[j.child])
                .map(|j| j.child),
        );
    }
    match reached.iter().position(|&r| !r) {
        Some(l) => Err(loop_error(links, joints, parent_joint, l)),
        None => Ok(()),
    }
}

/// The loop above link `start` (whose parent chain never reaches a root), reported at the
/// loop's joint that comes first in the document.
fn loop_error(
    links: &[Link],
    joints: &[Joint],
    parent_joint: &[Option<usize>],
    start: usize,
) -> UrdfError {
    let mut seen = vec![false; links.len()];
    let mut l = start;
    while !seen[l] {
        seen[l] = true;
        match parent_joint[l] {
            Some(j) => l = joints[j].parent,
            None => break, // not reached: `start` has no root above it
        }
    }
    // `l` is on the loop: collect its joints, parents first.
    let mut cycle = Vec::new();
    let mut m = l;
    while let Some(j) = parent_joint[m] {
        cycle.push(j);
        m = joints[j].parent;
        if m == l {
            break;
        }
    }
    cycle.reverse();
    let first = cycle.iter().copied().min().unwrap_or(0);
    let names: Vec<&str> = cycle.iter().map(|&j| joints[j].name.as_str()).collect();
    let at = joints
        .get(first)
        .map_or(Position { line: 1, column: 1 }, |j| j.position);
    error(
        at,
        format!(
            "the joints {} form a loop (a URDF is a tree)",
            names.join(" → ")
        ),
    )
}

/// A movable joint of a [`Chain`] and the body it moves.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainJoint {
    /// The joint's name.
    pub name: String,
    /// Revolute, continuous or prismatic.
    pub kind: JointKind,
    /// The joint whose body this one hangs from (an index into [`Chain::joints`], earlier than
    /// this one), or `None` for the base.
    pub parent: Option<usize>,
    /// The joint's frame at q = 0 in its parent joint's frame (or the root link's): rotation.
    pub rotation: Mat3,
    /// … and translation.
    pub translation: Vec3,
    /// The axis (unit) in the joint's frame.
    pub axis: Vec3,
    /// `<limit>`, if any.
    pub limits: Option<Limits>,
    /// The body's 10 standard parameters about the joint frame's origin, in that frame:
    /// [m, h_x, h_y, h_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz].
    pub parameters: [f64; 10],
    /// The links of the body: the joint's child link first, then those folded into it, each
    /// with its frame in the joint's frame.
    pub links: Vec<(String, Pose)>,
    /// The `<inertial>` of each of those links that has one, as the URDF writes it, with the
    /// link's name and where its element starts (for the physical-consistency claims).
    pub inertials: Vec<(String, Position, Inertial)>,
}

/// The movable joints of a URDF in order, parents first, with fixed and locked joints folded.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// The root link's name.
    pub root: String,
    /// The joints, q's order.
    pub joints: Vec<ChainJoint>,
}

/// Which body a link belongs to during the walk.
#[derive(Clone, Copy)]
enum Owner {
    Base,
    Body(usize),
    /// Moved by a movable joint that is neither chosen nor locked (an index into the URDF's
    /// joints): only allowed where it hangs from the base.
    Ignored(usize),
}

impl Chain {
    /// The chain of a URDF text.
    ///
    /// `joints`: the chain's joints in q's order (parents before children); `None` takes every
    /// movable joint not in `locked`, depth first from the root in document order. `locked`:
    /// joints held at 0 and folded like fixed ones. A movable joint that is neither chosen nor
    /// locked is an error when it moves a part of the chain, and is ignored when it hangs from
    /// the base. A name the URDF lacks is reported at `<robot>` (the caller knows where it wrote
    /// the name).
    pub fn from_urdf(
        text: &str,
        joints: Option<&[&str]>,
        locked: &[&str],
    ) -> Result<Chain, UrdfError> {
        Urdf::parse(text)?.chain(joints, locked)
    }
}

impl Urdf {
    fn joint_named(&self, name: &str) -> Result<usize, UrdfError> {
        self.joints
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| {
                error(
                    self.position,
                    format!(
                        "no joint named `{name}`{}",
                        did_you_mean(name, self.joints.iter().map(|j| j.name.as_str()))
                    ),
                )
            })
    }

    /// [`Chain::from_urdf`] on a parsed document.
    pub fn chain(&self, chosen: Option<&[&str]>, locked: &[&str]) -> Result<Chain, UrdfError> {
        let mut is_locked = vec![false; self.joints.len()];
        for name in locked {
            is_locked[self.joint_named(name)?] = true;
        }
        let slot = self.slots(chosen, &is_locked)?;
        let n = slot.iter().flatten().count();
        let mut bodies: Vec<Option<ChainJoint>> = vec![None; n];

        // Walk the tree from the root, carrying each link's owner and its frame in the owner's.
        let mut stack = vec![(self.root, Owner::Base, Pose::IDENTITY)];
        while let Some((l, owner, pose)) = stack.pop() {
            if let Owner::Body(b) = owner
                && let Some(body) = bodies[b].as_mut()
            {
                self.fold_link(body, l, pose);
            }
            // In document order (so the first mistake in the text is the one reported), then
            // pushed reversed so the stack pops them in document order.
            let at = stack.len();
            for j in (0..self.joints.len()).filter(|&j| self.joints[j].parent == l) {
                let (owner, pose) = self.step(j, &slot, &is_locked, owner, pose, &mut bodies)?;
                stack.push((self.joints[j].child, owner, pose));
            }
            stack[at..].reverse();
        }
        let joints: Vec<ChainJoint> = bodies.into_iter().flatten().collect();
        if joints.len() != n {
            // A chosen joint the walk never reached cannot happen in a tree; be safe anyway.
            return Err(error(
                self.position,
                "a chosen joint is not reachable from the root",
            ));
        }
        Ok(Chain {
            root: self.links[self.root].name.clone(),
            joints,
        })
    }

    /// Joint `j` moves: it is neither fixed nor locked.
    fn movable(&self, j: usize, is_locked: &[bool]) -> bool {
        self.joints[j].kind != JointKind::Fixed && !is_locked[j]
    }

    /// The position of each chosen joint in q's order (`None`: not in the chain). Without a
    /// choice, every movable joint, depth first from the root.
    fn slots(
        &self,
        chosen: Option<&[&str]>,
        is_locked: &[bool],
    ) -> Result<Vec<Option<usize>>, UrdfError> {
        let mut slot: Vec<Option<usize>> = vec![None; self.joints.len()];
        match chosen {
            Some(names) => {
                for (k, name) in names.iter().enumerate() {
                    let j = self.joint_named(name)?;
                    let joint = &self.joints[j];
                    let why = if slot[j].is_some() {
                        Some("is named twice")
                    } else if is_locked[j] {
                        Some("is also locked")
                    } else if joint.kind == JointKind::Fixed {
                        Some("is fixed")
                    } else {
                        None
                    };
                    if let Some(why) = why {
                        return Err(error(self.position, format!("joint `{name}` {why}")));
                    }
                    slot[j] = Some(k);
                }
            }
            None => {
                let mut order = Vec::new();
                self.depth_first(self.root, &mut order);
                for (k, j) in order
                    .into_iter()
                    .filter(|&j| self.movable(j, is_locked))
                    .enumerate()
                {
                    slot[j] = Some(k);
                }
            }
        }
        Ok(slot)
    }

    /// Link `l`, placed by `pose` in a body's joint frame, added to that body: its name and
    /// frame, its `<inertial>`, and its 10 parameters summed into the body's.
    fn fold_link(&self, body: &mut ChainJoint, l: usize, pose: Pose) {
        let link = &self.links[l];
        body.links.push((link.name.clone(), pose));
        if let Some(inertial) = &link.inertial {
            body.inertials
                .push((link.name.clone(), link.position, *inertial));
            let p = folded(inertial, &pose);
            for (x, y) in body.parameters.iter_mut().zip(p) {
                *x += y;
            }
        }
    }

    /// One step of the walk, across joint `j` from a link owned by `owner` at `pose`: the
    /// owner of the joint's child link and its frame in the owner's. A chosen joint starts its
    /// body in `bodies`; a fixed or locked one folds the child into the owner; a movable joint
    /// outside the chain is ignored below the base and an error inside a body.
    fn step(
        &self,
        j: usize,
        slot: &[Option<usize>],
        is_locked: &[bool],
        owner: Owner,
        pose: Pose,
        bodies: &mut [Option<ChainJoint>],
    ) -> Result<(Owner, Pose), UrdfError> {
        let joint = &self.joints[j];
        let body_name = |b: usize| bodies[b].as_ref().map_or("", |b| b.name.as_str());
        match (slot[j], owner) {
            (Some(_), Owner::Ignored(i)) => Err(error(
                joint.position,
                format!(
                    "joint `{}` hangs from joint `{}`, which is neither in the chain nor locked",
                    joint.name, self.joints[i].name
                ),
            )),
            (Some(k), _) => {
                let parent = match owner {
                    Owner::Body(b) => Some(b),
                    _ => None,
                };
                if let Some(p) = parent.filter(|&p| p > k) {
                    return Err(error(
                        joint.position,
                        format!(
                            "joint `{}` comes before its parent joint `{}` in the chain's order",
                            joint.name,
                            body_name(p)
                        ),
                    ));
                }
                bodies[k] = Some(new_body(joint, parent, pose.then(&joint.origin)));
                Ok((Owner::Body(k), Pose::IDENTITY))
            }
            // Fixed, or locked (held at 0, where its transform is its origin; a locked
            // mimic joint too).
            (None, _) if !self.movable(j, is_locked) => Ok((owner, pose.then(&joint.origin))),
            (None, Owner::Body(b)) => {
                let hint = match &joint.mimic {
                    Some(m) => format!(" (it mimics `{m}`: lock it)"),
                    None => " (name it among the chain's joints, or lock it)".to_string(),
                };
                Err(error(
                    joint.position,
                    format!(
                        "joint `{}` moves a part of joint `{}`'s body but is neither in the chain nor locked{hint}",
                        joint.name,
                        body_name(b)
                    ),
                ))
            }
            (None, _) => Ok((Owner::Ignored(j), Pose::IDENTITY)),
        }
    }

    /// The joints in depth-first pre-order from `link`, children in document order.
    fn depth_first(&self, link: usize, out: &mut Vec<usize>) {
        let children =
            |l: usize| (0..self.joints.len()).filter(move |&j| self.joints[j].parent == l);
        let mut stack: Vec<usize> = children(link).collect();
        stack.reverse();
        while let Some(j) = stack.pop() {
            out.push(j);
            let at = stack.len();
            stack.extend(children(self.joints[j].child));
            stack[at..].reverse();
        }
    }
}

/// A chosen joint's body, empty, its frame at q = 0 placed by `placement` in its parent's
/// (`parent`: the parent joint's body, `None` for the base).
fn new_body(joint: &Joint, parent: Option<usize>, placement: Pose) -> ChainJoint {
    ChainJoint {
        name: joint.name.clone(),
        kind: joint.kind,
        parent,
        rotation: placement.rotation,
        translation: placement.translation,
        axis: joint.axis,
        limits: joint.limits,
        parameters: [0.0; 10],
        links: Vec::new(),
        inertials: Vec::new(),
    }
}

/// A link's `<inertial>` as 10 standard parameters about the origin of a frame in which the link's
/// frame is placed by `pose`.
fn folded(inertial: &Inertial, pose: &Pose) -> [f64; 10] {
    let frame = pose.then(&inertial.origin);
    let m = inertial.mass;
    let c = frame.translation;
    let [ixx, ixy, ixz, iyy, iyz, izz] = inertial.inertia;
    let i_urdf = [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]];
    let r = frame.rotation;
    let i_c = mat_mul(&mat_mul(&r, &i_urdf), &transpose(&r));
    // I = I_C + m·S(c)ᵀS(c) = I_C + m·(|c|²·1 − c cᵀ).
    let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    let i = |a: usize, b: usize| {
        let delta = if a == b { cc } else { 0.0 };
        i_c[a][b] + m * (delta - c[a] * c[b])
    };
    [
        m,
        m * c[0],
        m * c[1],
        m * c[2],
        i(0, 0),
        i(0, 1),
        i(1, 1),
        i(0, 2),
        i(1, 2),
        i(2, 2),
    ]
}
