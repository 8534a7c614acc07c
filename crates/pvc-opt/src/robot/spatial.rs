//! The little spatial algebra RNEA and the kinematics need (Featherstone, *Rigid Body Dynamics
//! Algorithms*, ch. 2), over nalgebra's fixed-size types: no allocation anywhere.
//!
//! A [`Placement`] maps child coordinates to parent coordinates, `x_parent = R x_child + p`
//! (Pinocchio's `liMi`). [`Motion`] is a twist or spatial acceleration `(ω, v)` and [`Force`] a
//! wrench `(n, f)`, both at the origin of the frame they are expressed in.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

/// A rigid transform: rotation `r` and translation `p` (m), child to parent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// Rotation, child to parent.
    pub r: Matrix3<f64>,
    /// Child origin in parent coordinates (m).
    pub p: Vector3<f64>,
}

impl Placement {
    /// The identity.
    pub fn identity() -> Self {
        Self { r: Matrix3::identity(), p: Vector3::zeros() }
    }

    /// URDF's `<origin xyz rpy>`: `R = Rz(yaw) Ry(pitch) Rx(roll)`.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        let r = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).into_inner();
        Self { r, p: Vector3::from(xyz) }
    }

    /// Rotation by `angle` (rad) about the unit `axis`.
    pub fn rotation(axis: &Unit<Vector3<f64>>, angle: f64) -> Self {
        Self { r: Rotation3::from_axis_angle(axis, angle).into_inner(), p: Vector3::zeros() }
    }

    /// Translation by `p` (m).
    pub fn translation(p: Vector3<f64>) -> Self {
        Self { r: Matrix3::identity(), p }
    }

    /// `self · other` (apply `other` first).
    pub fn compose(&self, other: &Placement) -> Placement {
        Placement { r: self.r * other.r, p: self.r * other.p + self.p }
    }

    /// A point given in the child frame, in parent coordinates.
    pub fn apply(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.r * x + self.p
    }

    /// A motion expressed in the parent frame, re-expressed in the child frame (`X⁻¹ v`).
    pub fn motion_to_child(&self, m: &Motion) -> Motion {
        Motion { w: self.r.tr_mul(&m.w), v: self.r.tr_mul(&(m.v + m.w.cross(&self.p))) }
    }

    /// A force expressed in the child frame, re-expressed in the parent frame (`Xᵀ f`).
    pub fn force_to_parent(&self, f: &Force) -> Force {
        let lin = self.r * f.f;
        Force { n: self.r * f.n + self.p.cross(&lin), f: lin }
    }
}

/// A twist or spatial acceleration: angular part `w` (rad/s), linear part `v` (m/s) of the
/// point at the frame origin.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Angular part.
    pub w: Vector3<f64>,
    /// Linear part.
    pub v: Vector3<f64>,
}

impl Motion {
    /// `k·self`.
    pub fn scaled(&self, k: f64) -> Motion {
        Motion { w: self.w * k, v: self.v * k }
    }

    /// `self + k·other`.
    pub fn add_scaled(&self, other: &Motion, k: f64) -> Motion {
        Motion { w: self.w + other.w * k, v: self.v + other.v * k }
    }

    /// The motion cross product `self × m`.
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion { w: self.w.cross(&m.w), v: self.w.cross(&m.v) + self.v.cross(&m.w) }
    }

    /// The force cross product `self ×* f`.
    pub fn cross_force(&self, f: &Force) -> Force {
        Force { n: self.w.cross(&f.n) + self.v.cross(&f.f), f: self.w.cross(&f.f) }
    }

    /// `self · f` (power).
    pub fn dot(&self, f: &Force) -> f64 {
        self.w.dot(&f.n) + self.v.dot(&f.f)
    }
}

/// A wrench: moment `n` (N·m) about the frame origin and force `f` (N).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    /// Moment about the origin.
    pub n: Vector3<f64>,
    /// Force.
    pub f: Vector3<f64>,
}

impl Force {
    /// `self + other`.
    pub fn add(&self, other: &Force) -> Force {
        Force { n: self.n + other.n, f: self.f + other.f }
    }
}

/// The inertia of a rigid body in a frame: mass (kg), centre of mass `com` (m) and rotational
/// inertia `i_com` about the centre of mass (kg·m²), in that frame's axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// Mass in kg.
    pub mass: f64,
    /// Centre of mass (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass (kg·m²).
    pub i_com: Matrix3<f64>,
}

impl Inertia {
    /// No mass.
    pub fn zero() -> Self {
        Self { mass: 0.0, com: Vector3::zeros(), i_com: Matrix3::zeros() }
    }

    /// This inertia, given in a child frame, expressed in the parent frame of `x`.
    pub fn transformed(&self, x: &Placement) -> Inertia {
        Inertia { mass: self.mass, com: x.apply(&self.com), i_com: x.r * self.i_com * x.r.transpose() }
    }

    /// The inertia of two bodies welded together (both in the same frame): parallel axes.
    pub fn merged(&self, other: &Inertia) -> Inertia {
        let mass = self.mass + other.mass;
        if mass <= 0.0 {
            return Inertia { mass: 0.0, com: Vector3::zeros(), i_com: self.i_com + other.i_com };
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let shift = |m: f64, c: &Vector3<f64>| {
            let d = c - com;
            (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * m
        };
        let i_com = self.i_com + shift(self.mass, &self.com) + other.i_com + shift(other.mass, &other.com);
        Inertia { mass, com, i_com }
    }

    /// The momentum `I·v` of the body moving with the twist `v` (at the frame origin).
    pub fn times(&self, v: &Motion) -> Force {
        let f = (v.v - self.com.cross(&v.w)) * self.mass;
        Force { n: self.i_com * v.w + self.com.cross(&f), f }
    }
}
