//! Rigid-body dynamics of the whole tree: inverse dynamics (recursive
//! Newton-Euler), the gravity vector and the joint-space mass matrix
//! (composite rigid bodies), with an optional payload on a tip link, and the
//! torque margins against the URDF effort limits.
//!
//! [`Dynamics`] is built once from a [`Model`] (constant joint placements,
//! spatial inertias with fixed links already lumped by the model, the
//! payload, gravity) and is immutable and `Send + Sync`; [`DynamicsData`]
//! holds one thread's buffers, so the hot paths allocate nothing.
//!
//! Conventions (Pinocchio's, and `oracle.json`'s): the world frame is the
//! root link frame; gravity is an acceleration given in that frame (default
//! `(0, 0, -9.81)` m/s²); `tau = M(q) qdd + C(q, qd) qd + g(q)`. Vectors
//! "over joints" have one entry per moving joint in `model.moving_joints`
//! order (`nv`); vectors "over coordinates" have one entry per independent
//! coordinate (`nq`): a mimic follower moves with `q_f = m q_l + o`,
//! `qd_f = m qd_l`, `qdd_f = m qdd_l`, and the generalized force of a leader
//! is `f_l + m f_f`. Kinematic-loop or motor models (armature, friction,
//! damping) play no part. Frames and spatial algebra follow Featherstone's
//! "Rigid Body Dynamics Algorithms": motion vectors `[w; v]` and force
//! vectors `[n; f]` at the body origin in body axes.
//!
//! Not here: forward dynamics, contact, floating bases.

use nalgebra::{DMatrix, Matrix3, Rotation3, Unit, Vector3};

use crate::model::{Coordinate, JointType, Model, Transform};

/// Standard gravity along -z of the root frame, m/s².
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// A point mass (with optional rotational inertia) rigidly attached to a
/// link, e.g. the load carried by a gripper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Payload {
    /// The link the payload is attached to (usually the chain's tip).
    pub link: usize,
    /// kg
    pub mass: f64,
    /// Centre of mass in the link frame, m.
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass in link axes, kg·m².
    pub inertia: Matrix3<f64>,
}

/// What the dynamics are computed with, besides the model.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicsOptions {
    /// Gravity acceleration in the root link frame, m/s².
    pub gravity: Vector3<f64>,
    /// A load attached to a link; None: no payload.
    pub payload: Option<Payload>,
}

impl Default for DynamicsOptions {
    fn default() -> Self {
        Self {
            gravity: Vector3::from(DEFAULT_GRAVITY),
            payload: None,
        }
    }
}

/// Why the dynamics cannot be set up with the given options.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// The payload's link (named) is outside the root link's tree.
    #[error("link '{0}' is not connected to the root link, so it cannot carry a payload")]
    DetachedPayloadLink(String),
    /// A payload quantity (first) is not finite; the second is what else
    /// it must be (e.g. " and not negative"), or empty.
    #[error("the payload {0} must be finite{1}")]
    BadPayload(&'static str, &'static str),
    /// The gravity vector has a non-finite component.
    #[error("gravity must be three finite numbers")]
    BadGravity,
}

/// Mass properties about a body's origin, in body axes: the compact form of
/// a spatial inertia.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Inertia {
    /// kg
    mass: f64,
    /// mass * centre of mass, kg·m
    h: Vector3<f64>,
    /// Rotational inertia about the body origin, kg·m².
    about_origin: Matrix3<f64>,
}

/// `|c|² 1 - c cᵀ`: the parallel-axis term per unit mass.
fn parallel_axis(c: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::identity() * c.norm_squared() - c * c.transpose()
}

impl Inertia {
    const ZERO: Inertia = Inertia {
        mass: 0.0,
        h: Vector3::new(0.0, 0.0, 0.0),
        about_origin: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// `mass` at `com` with `inertia_com` about the centre of mass.
    fn new(mass: f64, com: &Vector3<f64>, inertia_com: &Matrix3<f64>) -> Self {
        Self {
            mass,
            h: com * mass,
            about_origin: inertia_com + parallel_axis(com) * mass,
        }
    }

    fn add(&mut self, other: &Inertia) {
        self.mass += other.mass;
        self.h += other.h;
        self.about_origin += other.about_origin;
    }

    /// The same inertia in the parent frame, where the body frame has
    /// rotation `r` and origin `t`.
    fn in_parent(&self, r: &Matrix3<f64>, t: &Vector3<f64>) -> Inertia {
        let rh = r * self.h;
        let rotated = r * self.about_origin * r.transpose();
        // I_o' = R I_o Rᵀ - m S(Rc) + m S(Rc + t), expanded in h = m c so
        // that no division by the mass is needed (massless bodies are common).
        let cross = rh * t.transpose();
        let shift = Matrix3::identity() * (2.0 * rh.dot(t) + self.mass * t.norm_squared())
            - cross
            - cross.transpose()
            - t * t.transpose() * self.mass;
        Inertia {
            mass: self.mass,
            h: rh + t * self.mass,
            about_origin: rotated + shift,
        }
    }

    /// Force `[n; f]` = I [w; v].
    #[inline]
    fn apply(&self, w: &Vector3<f64>, v: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        (
            self.about_origin * w + self.h.cross(v),
            v * self.mass - self.h.cross(w),
        )
    }
}

/// One moving joint and the body it moves.
#[derive(Debug, Clone)]
struct Segment {
    /// Parent body (0 = the root body, which does not move).
    parent: usize,
    /// Rotation and origin of the joint frame in the parent body frame.
    parent_from_joint_rotation: Matrix3<f64>,
    parent_from_joint_translation: Vector3<f64>,
    /// Unit axis in the joint (= body) frame.
    axis: Vector3<f64>,
    /// `(k, sign)` when the axis is `sign` times coordinate axis `k`: the
    /// common case, where a rotation changes two columns only.
    aligned: Option<(usize, f64)>,
    prismatic: bool,
    coordinate: Coordinate,
    inertia: Inertia,
}

/// The model's tree prepared for dynamics; see the module docs.
#[derive(Debug, Clone)]
pub struct Dynamics {
    /// Segment `i` moves body `i + 1` through joint `model.moving_joints[i]`.
    segments: Vec<Segment>,
    /// Gravity in the root frame, m/s².
    pub gravity: Vector3<f64>,
    /// Number of moving joints.
    pub nv: usize,
    /// Number of independent coordinates.
    pub nq: usize,
}

/// One body's state in an algorithm pass, body frame.
#[derive(Debug, Clone, Copy)]
struct BodyState {
    /// Rotation of the body frame in its parent body frame.
    rotation: Matrix3<f64>,
    /// The body origin in the parent body frame.
    translation: Vector3<f64>,
    /// Spatial velocity `[w; v]` and acceleration `[dw; dv]`.
    w: Vector3<f64>,
    v: Vector3<f64>,
    dw: Vector3<f64>,
    dv: Vector3<f64>,
    /// Spatial force `[n; f]`.
    n: Vector3<f64>,
    f: Vector3<f64>,
}

impl BodyState {
    const ZERO: BodyState = BodyState {
        rotation: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        translation: Vector3::new(0.0, 0.0, 0.0),
        w: Vector3::new(0.0, 0.0, 0.0),
        v: Vector3::new(0.0, 0.0, 0.0),
        dw: Vector3::new(0.0, 0.0, 0.0),
        dv: Vector3::new(0.0, 0.0, 0.0),
        n: Vector3::new(0.0, 0.0, 0.0),
        f: Vector3::new(0.0, 0.0, 0.0),
    };
}

/// Scratch buffers for one thread's dynamics computations.
#[derive(Debug, Clone)]
pub struct DynamicsData {
    /// Per body (index 0 = root): placement, motion and force.
    bodies: Vec<BodyState>,
    composite: Vec<Inertia>,
    q_joints: Vec<f64>,
    qd_joints: Vec<f64>,
    qdd_joints: Vec<f64>,
    /// Joint torques/forces over moving joints, N·m or N.
    pub tau: Vec<f64>,
    /// Generalized forces over independent coordinates, N·m or N.
    pub tau_reduced: Vec<f64>,
    /// Mass matrix over moving joints, `nv x nv`.
    pub mass_matrix: DMatrix<f64>,
    /// Mass matrix over independent coordinates, `nq x nq`.
    pub mass_matrix_reduced: DMatrix<f64>,
}

impl DynamicsData {
    /// Buffers sized for `dynamics`.
    pub fn new(dynamics: &Dynamics) -> Self {
        let bodies = dynamics.segments.len() + 1;
        Self {
            bodies: vec![BodyState::ZERO; bodies],
            composite: vec![Inertia::ZERO; bodies],
            q_joints: vec![0.0; dynamics.nv],
            qd_joints: vec![0.0; dynamics.nv],
            qdd_joints: vec![0.0; dynamics.nv],
            tau: vec![0.0; dynamics.nv],
            tau_reduced: vec![0.0; dynamics.nq],
            mass_matrix: DMatrix::zeros(dynamics.nv, dynamics.nv),
            mass_matrix_reduced: DMatrix::zeros(dynamics.nq, dynamics.nq),
        }
    }
}

impl Dynamics {
    /// Prepares `model` for dynamics with the given gravity and payload.
    pub fn new(model: &Model, options: &DynamicsOptions) -> Result<Self, DynamicsError> {
        if !options.gravity.iter().all(|g| g.is_finite()) {
            return Err(DynamicsError::BadGravity);
        }
        let mut segments: Vec<Segment> = model
            .bodies
            .iter()
            .skip(1)
            .filter_map(|body| {
                let (parent, j) = (body.parent?, body.joint?);
                let joint = &model.joints[j];
                let body_from_parent_link =
                    model.link_in_body[joint.parent_link].map_or(Transform::identity(), |(_, t)| t);
                let placement = body_from_parent_link * joint.parent_from_joint;
                Some(Segment {
                    parent,
                    parent_from_joint_rotation: *placement.rotation.matrix(),
                    parent_from_joint_translation: placement.translation.vector,
                    axis: joint.axis,
                    aligned: (0..3).find_map(|k| {
                        let others = (0..3).filter(|&i| i != k).all(|i| joint.axis[i] == 0.0);
                        (others && joint.axis[k].abs() == 1.0).then_some((k, joint.axis[k]))
                    }),
                    prismatic: joint.joint_type == JointType::Prismatic,
                    coordinate: joint.coordinate,
                    inertia: Inertia::new(body.mass, &body.com, &body.inertia),
                })
            })
            .collect();
        if let Some(p) = &options.payload {
            let finite = |m: &[f64]| m.iter().all(|x| x.is_finite());
            if !(p.mass.is_finite() && p.mass >= 0.0) {
                return Err(DynamicsError::BadPayload("mass", " and not negative"));
            }
            if !finite(p.com.as_slice()) {
                return Err(DynamicsError::BadPayload("centre of mass", ""));
            }
            if !finite(p.inertia.as_slice()) {
                return Err(DynamicsError::BadPayload("inertia", ""));
            }
            let Some((body, body_from_link)) = model.link_in_body.get(p.link).copied().flatten()
            else {
                let name = model.links.get(p.link).map_or("?", |l| l.name.as_str());
                return Err(DynamicsError::DetachedPayloadLink(name.to_string()));
            };
            // A payload on the root body (a fixed-base robot's base) moves
            // nothing and changes no joint torque.
            if body > 0 {
                let r = body_from_link.rotation.matrix();
                let com = body_from_link * nalgebra::Point3::from(p.com);
                let inertia = r * p.inertia * r.transpose();
                segments[body - 1]
                    .inertia
                    .add(&Inertia::new(p.mass, &com.coords, &inertia));
            }
        }
        Ok(Self {
            nv: segments.len(),
            nq: model.nq(),
            segments,
            gravity: options.gravity,
        })
    }

    /// Expands coordinates (length `nq`) to joints (length `nv`): positions
    /// with the mimic offset, velocities and accelerations without.
    fn expand(&self, coordinates: &[f64], joints: &mut [f64], with_offset: bool) {
        for (s, out) in self.segments.iter().zip(joints.iter_mut()) {
            *out = match s.coordinate {
                Coordinate::Independent(k) => coordinates[k],
                Coordinate::Mimic {
                    leader,
                    multiplier,
                    offset,
                } => multiplier * coordinates[leader] + if with_offset { offset } else { 0.0 },
                Coordinate::None => 0.0,
            };
        }
    }

    /// Folds forces over joints into generalized forces over coordinates.
    fn reduce(&self, joints: &[f64], coordinates: &mut [f64]) {
        coordinates.fill(0.0);
        for (s, &f) in self.segments.iter().zip(joints) {
            match s.coordinate {
                Coordinate::Independent(k) => coordinates[k] += f,
                Coordinate::Mimic {
                    leader, multiplier, ..
                } => coordinates[leader] += multiplier * f,
                Coordinate::None => {}
            }
        }
    }

    /// The generalized-velocity selection: `dq_joint / dq_coordinate` of
    /// segment `i` as (coordinate, factor).
    fn selection(&self, i: usize) -> Option<(usize, f64)> {
        match self.segments[i].coordinate {
            Coordinate::Independent(k) => Some((k, 1.0)),
            Coordinate::Mimic {
                leader, multiplier, ..
            } => Some((leader, multiplier)),
            Coordinate::None => None,
        }
    }

    /// Body placements for joint positions `q` (length `nv`).
    fn placements(&self, data: &mut DynamicsData, q: &[f64]) {
        for (i, s) in self.segments.iter().enumerate() {
            let (r, t) = if s.prismatic {
                (
                    s.parent_from_joint_rotation,
                    s.parent_from_joint_translation
                        + s.parent_from_joint_rotation * (s.axis * q[i]),
                )
            } else if let Some((k, sign)) = s.aligned {
                // R Rk(θ): columns a = k+1 and b = k+2 turn by θ, k stays.
                let (sn, c) = libm::sincos(sign * q[i]);
                let (a, b) = ((k + 1) % 3, (k + 2) % 3);
                let mut r = s.parent_from_joint_rotation;
                let ca = r.column(a).into_owned();
                let cb = r.column(b).into_owned();
                r.set_column(a, &(ca * c + cb * sn));
                r.set_column(b, &(cb * c - ca * sn));
                (r, s.parent_from_joint_translation)
            } else {
                let motion = Rotation3::from_axis_angle(&Unit::new_unchecked(s.axis), q[i]);
                (
                    s.parent_from_joint_rotation * motion.matrix(),
                    s.parent_from_joint_translation,
                )
            };
            let body = &mut data.bodies[i + 1];
            body.rotation = r;
            body.translation = t;
        }
    }

    /// Inverse dynamics over joints (`q`, `qd`, `qdd`: length `nv`, rad or
    /// m and their rates): the torques/forces `tau` (length `nv`, N·m or N)
    /// that produce `qdd`, gravity included. Result in `data.tau`.
    pub fn rnea_joints<'d>(
        &self,
        data: &'d mut DynamicsData,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> &'d [f64] {
        self.placements(data, q);
        // The root "accelerates upwards" at -g: gravity for every body at once.
        let root = &mut data.bodies[0];
        root.w = Vector3::zeros();
        root.v = Vector3::zeros();
        root.dw = Vector3::zeros();
        root.dv = -self.gravity;
        for (i, s) in self.segments.iter().enumerate() {
            let (wp, vp, dwp, dvp) = {
                let p = &data.bodies[s.parent];
                (p.w, p.v, p.dw, p.dv)
            };
            let body = &mut data.bodies[i + 1];
            let r = &body.rotation;
            let t = body.translation;
            let mut w = r.tr_mul(&wp);
            let mut v = r.tr_mul(&(vp + wp.cross(&t)));
            let mut dw = r.tr_mul(&dwp);
            let mut dv = r.tr_mul(&(dvp + dwp.cross(&t)));
            if s.prismatic {
                let sv = s.axis * qd[i];
                // a += v x (S qd) with S qd = [0; sv].
                dv += w.cross(&sv) + s.axis * qdd[i];
                v += sv;
            } else {
                let sw = s.axis * qd[i];
                // a += v x (S qd) with S qd = [sw; 0].
                dw += w.cross(&sw) + s.axis * qdd[i];
                dv += v.cross(&sw);
                w += sw;
            }
            let (n_a, f_a) = s.inertia.apply(&dw, &dv);
            let (n_v, f_v) = s.inertia.apply(&w, &v);
            // f = I a + v x* (I v)
            body.n = n_a + w.cross(&n_v) + v.cross(&f_v);
            body.f = f_a + w.cross(&f_v);
            body.w = w;
            body.v = v;
            body.dw = dw;
            body.dv = dv;
        }
        self.backward(data);
        &data.tau
    }

    /// The backward pass of RNEA: each body's force (set by the forward
    /// pass) projected on its joint axis into `data.tau`, and added to its
    /// parent's.
    fn backward(&self, data: &mut DynamicsData) {
        for (i, s) in self.segments.iter().enumerate().rev() {
            let body = &data.bodies[i + 1];
            data.tau[i] = if s.prismatic {
                s.axis.dot(&body.f)
            } else {
                s.axis.dot(&body.n)
            };
            let fp = body.rotation * body.f;
            let np = body.rotation * body.n + body.translation.cross(&fp);
            let parent = &mut data.bodies[s.parent];
            parent.n += np;
            parent.f += fp;
        }
    }

    /// Inverse dynamics over independent coordinates (`q`, `qd`, `qdd`:
    /// length `nq`): generalized forces (length `nq`, N·m or N), mimic
    /// followers folded into their leaders. Also fills `data.tau`.
    pub fn rnea<'d>(
        &self,
        data: &'d mut DynamicsData,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> &'d [f64] {
        let mut qj = std::mem::take(&mut data.q_joints);
        let mut qdj = std::mem::take(&mut data.qd_joints);
        let mut qddj = std::mem::take(&mut data.qdd_joints);
        self.expand(q, &mut qj, true);
        self.expand(qd, &mut qdj, false);
        self.expand(qdd, &mut qddj, false);
        self.rnea_joints(data, &qj, &qdj, &qddj);
        data.q_joints = qj;
        data.qd_joints = qdj;
        data.qdd_joints = qddj;
        self.reduce(&data.tau, &mut data.tau_reduced);
        &data.tau_reduced
    }

    /// The gravity vector g(q) over independent coordinates (length `nq`,
    /// N·m or N): the forces that hold the robot still at `q`.
    ///
    /// RNEA at rest: with no joint velocity or acceleration, a body's
    /// spatial acceleration is the root's `[0; -g]` carried into its frame
    /// (`dv = Rᵀ dv_parent`), and its force is its inertia times that, with
    /// no velocity-product terms (`n = h x dv`, `f = m dv`). The same
    /// numbers as [`Self::rnea`] with zero rates, in about half the time.
    pub fn gravity<'d>(&self, data: &'d mut DynamicsData, q: &[f64]) -> &'d [f64] {
        let mut qj = std::mem::take(&mut data.q_joints);
        self.expand(q, &mut qj, true);
        self.placements(data, &qj);
        data.q_joints = qj;
        data.bodies[0].dv = -self.gravity;
        for (i, s) in self.segments.iter().enumerate() {
            let dvp = data.bodies[s.parent].dv;
            let body = &mut data.bodies[i + 1];
            let dv = body.rotation.tr_mul(&dvp);
            body.n = s.inertia.h.cross(&dv);
            body.f = dv * s.inertia.mass;
            body.dv = dv;
        }
        self.backward(data);
        self.reduce(&data.tau, &mut data.tau_reduced);
        &data.tau_reduced
    }

    /// The joint-space mass matrix over joints (`q`: length `nv`), by the
    /// composite-rigid-body algorithm: `nv x nv`, symmetric, kg·m² / kg.
    pub fn mass_matrix_joints<'d>(
        &self,
        data: &'d mut DynamicsData,
        q: &[f64],
    ) -> &'d DMatrix<f64> {
        self.placements(data, q);
        for (i, s) in self.segments.iter().enumerate() {
            data.composite[i + 1] = s.inertia;
        }
        for (i, s) in self.segments.iter().enumerate().rev() {
            let b = i + 1;
            let in_parent =
                data.composite[b].in_parent(&data.bodies[b].rotation, &data.bodies[b].translation);
            data.composite[s.parent].add(&in_parent);
        }
        data.mass_matrix.fill(0.0);
        for (i, s) in self.segments.iter().enumerate() {
            let b = i + 1;
            let c = &data.composite[b];
            // F = I^c S
            let (mut n, mut f) = if s.prismatic {
                (c.h.cross(&s.axis), s.axis * c.mass)
            } else {
                (c.about_origin * s.axis, s.axis.cross(&c.h))
            };
            let mut j = i;
            loop {
                let sj = &self.segments[j];
                let m = if sj.prismatic {
                    sj.axis.dot(&f)
                } else {
                    sj.axis.dot(&n)
                };
                data.mass_matrix[(i, j)] = m;
                data.mass_matrix[(j, i)] = m;
                let bj = j + 1;
                if sj.parent == 0 {
                    break;
                }
                let placement = &data.bodies[bj];
                f = placement.rotation * f;
                n = placement.rotation * n + placement.translation.cross(&f);
                j = sj.parent - 1;
            }
        }
        &data.mass_matrix
    }

    /// The mass matrix over independent coordinates (`q`: length `nq`):
    /// `Sᵀ M S` with `S` the joint-from-coordinate velocity map (mimic
    /// multipliers), `nq x nq`. Also fills `data.mass_matrix`.
    pub fn mass_matrix<'d>(&self, data: &'d mut DynamicsData, q: &[f64]) -> &'d DMatrix<f64> {
        let mut qj = std::mem::take(&mut data.q_joints);
        self.expand(q, &mut qj, true);
        self.mass_matrix_joints(data, &qj);
        data.q_joints = qj;
        data.mass_matrix_reduced.fill(0.0);
        for a in 0..self.nv {
            let Some((ka, sa)) = self.selection(a) else {
                continue;
            };
            for b in 0..self.nv {
                if let Some((kb, sb)) = self.selection(b) {
                    data.mass_matrix_reduced[(ka, kb)] += sa * sb * data.mass_matrix[(a, b)];
                }
            }
        }
        &data.mass_matrix_reduced
    }
}

/// The torque margin of one configuration: `|tau| / effort` per independent
/// coordinate (None where the joint has no positive effort limit), and the
/// coordinate with the largest margin.
#[derive(Debug, Clone, PartialEq)]
pub struct Margins {
    /// `|tau| / effort` per independent coordinate (dimensionless); None
    /// where the joint has no positive effort limit.
    pub margin: Vec<Option<f64>>,
    /// (coordinate index, margin) of the binding joint, if any has a limit.
    pub binding: Option<(usize, f64)>,
}

/// Margins of generalized forces `tau` (length `nq`) against the effort
/// limits of the coordinates' joints.
pub fn margins(model: &Model, tau: &[f64]) -> Margins {
    let margin: Vec<Option<f64>> = model
        .coordinates
        .iter()
        .zip(tau)
        .map(|(&j, t)| model.joints[j].usable_effort().map(|e| t.abs() / e))
        .collect();
    let binding = margin
        .iter()
        .enumerate()
        .filter_map(|(k, m)| m.map(|m| (k, m)))
        .max_by(|a, b| a.1.total_cmp(&b.1));
    Margins { margin, binding }
}
