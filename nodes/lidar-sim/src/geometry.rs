//! Analytic shapes and their ray intersections. Rays start outside every shape (the
//! sensor is never inside an object), so each test returns the entry distance along a
//! unit direction and the outward surface normal there.

use nalgebra::{Rotation3, Vector3};

pub type Vec3 = Vector3<f32>;

/// Hits closer than this are the ray's own origin (or a grazing numerical artefact).
const T_MIN: f32 = 1e-4;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub t: f32,
    pub normal: Vec3,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// Ellipsoid with semi-axes `radii` (local x, y, z), turned by `yaw` about z.
    Ellipsoid { centre: Vec3, radii: Vec3, yaw: f32 },
    /// Segment a–b swept by a sphere of radius `r` (limbs, rails).
    Capsule { a: Vec3, b: Vec3, r: f32 },
    /// Box with half sizes `half` (local x, y, z), turned by `yaw` about z.
    Box { centre: Vec3, half: Vec3, yaw: f32 },
    /// Upright cylinder over the circle (x, y, r) from z0 to z1.
    Cylinder {
        x: f32,
        y: f32,
        r: f32,
        z0: f32,
        z1: f32,
    },
    /// Cylinder with flat caps from a to b, any axis (wheels, crossbars).
    Rod { a: Vec3, b: Vec3, r: f32 },
}

/// Axis-aligned bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub min: Vec3,
    pub max: Vec3,
}

impl Aabb {
    pub fn empty() -> Aabb {
        Aabb {
            min: Vec3::repeat(f32::INFINITY),
            max: Vec3::repeat(f32::NEG_INFINITY),
        }
    }
    pub fn union(&self, other: &Aabb) -> Aabb {
        Aabb {
            min: self.min.inf(&other.min),
            max: self.max.sup(&other.max),
        }
    }
    pub fn centre(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }
    pub fn size(&self) -> Vec3 {
        self.max - self.min
    }
    pub fn contains(&self, p: &Vec3, margin: f32) -> bool {
        (0..3).all(|i| p[i] >= self.min[i] - margin && p[i] <= self.max[i] + margin)
    }
}

fn yaw_rotation(yaw: f32) -> Rotation3<f32> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), yaw)
}

/// Nearest entry of a ray into the sphere (centre c, radius r).
fn sphere(o: &Vec3, d: &Vec3, c: &Vec3, r: f32) -> Option<Hit> {
    let oc = o - c;
    let b = oc.dot(d);
    let h = b * b - (oc.norm_squared() - r * r);
    if h < 0.0 {
        return None;
    }
    let t = -b - h.sqrt();
    (t > T_MIN).then(|| Hit {
        t,
        normal: (o + d * t - c).normalize(),
    })
}

fn nearer(a: Option<Hit>, b: Option<Hit>) -> Option<Hit> {
    match (a, b) {
        (Some(x), Some(y)) => Some(if x.t <= y.t { x } else { y }),
        (x, None) => x,
        (None, y) => y,
    }
}

impl Shape {
    pub fn intersect(&self, o: &Vec3, d: &Vec3) -> Option<Hit> {
        match *self {
            Shape::Ellipsoid { centre, radii, yaw } => {
                // Into the unit sphere's frame; t is unchanged by the (non-normalising) scaling.
                let rot = yaw_rotation(yaw);
                let lo = (rot.inverse() * (o - centre)).component_div(&radii);
                let ld = (rot.inverse() * d).component_div(&radii);
                let a = ld.norm_squared();
                let b = lo.dot(&ld);
                let h = b * b - a * (lo.norm_squared() - 1.0);
                if h < 0.0 {
                    return None;
                }
                let t = (-b - h.sqrt()) / a;
                let local = lo + ld * t;
                let normal = rot * local.component_div(&radii).normalize();
                (t > T_MIN).then_some(Hit { t, normal })
            }
            Shape::Capsule { a, b, r } => {
                // The union of the side of the infinite cylinder (within the segment) and the
                // two end spheres: the nearest entry into any part is the entry into the union.
                let side = cylinder_side(o, d, a, b, r);
                nearer(side, nearer(sphere(o, d, &a, r), sphere(o, d, &b, r)))
            }
            Shape::Box { centre, half, yaw } => {
                let rot = yaw_rotation(yaw);
                let lo = rot.inverse() * (o - centre);
                let ld = rot.inverse() * d;
                let (mut t_near, mut t_far, mut axis) = (f32::NEG_INFINITY, f32::INFINITY, 0);
                for i in 0..3 {
                    if ld[i].abs() < 1e-12 {
                        if lo[i].abs() > half[i] {
                            return None;
                        }
                        continue;
                    }
                    let (t0, t1) = ((-half[i] - lo[i]) / ld[i], (half[i] - lo[i]) / ld[i]);
                    let (t0, t1) = if t0 < t1 { (t0, t1) } else { (t1, t0) };
                    if t0 > t_near {
                        t_near = t0;
                        axis = i;
                    }
                    t_far = t_far.min(t1);
                }
                if t_near > t_far || t_near <= T_MIN {
                    return None;
                }
                let mut local_normal = Vec3::zeros();
                local_normal[axis] = -ld[axis].signum();
                Some(Hit {
                    t: t_near,
                    normal: rot * local_normal,
                })
            }
            Shape::Cylinder { x, y, r, z0, z1 } => {
                let (ox, oy) = (o.x - x, o.y - y);
                let a = d.x * d.x + d.y * d.y;
                let side = if a > 1e-12 {
                    let b = ox * d.x + oy * d.y;
                    let h = b * b - a * (ox * ox + oy * oy - r * r);
                    let t = if h >= 0.0 { (-b - h.sqrt()) / a } else { -1.0 };
                    let z = o.z + t * d.z;
                    (t > T_MIN && z >= z0 && z <= z1).then(|| Hit {
                        t,
                        normal: Vec3::new(ox + t * d.x, oy + t * d.y, 0.0).normalize(),
                    })
                } else {
                    None
                };
                let cap = |zc: f32, up: f32| {
                    if d.z * up >= 0.0 {
                        return None; // the ray leaves through this cap, never enters it
                    }
                    let t = (zc - o.z) / d.z;
                    let (px, py) = (ox + t * d.x, oy + t * d.y);
                    (t > T_MIN && px * px + py * py <= r * r).then(|| Hit {
                        t,
                        normal: Vec3::new(0.0, 0.0, up),
                    })
                };
                nearer(side, nearer(cap(z1, 1.0), cap(z0, -1.0)))
            }
            Shape::Rod { a, b, r } => {
                let side = cylinder_side(o, d, a, b, r);
                let ba = b - a;
                let u = ba / ba.norm();
                // A flat cap: entered only when the ray runs against its outward normal.
                let cap = |c: Vec3, n: Vec3| {
                    let dn = n.dot(d);
                    if dn >= -1e-9 {
                        return None;
                    }
                    let t = (c - o).dot(&n) / dn;
                    let q = o + d * t - c;
                    (t > T_MIN && q.norm_squared() <= r * r).then_some(Hit { t, normal: n })
                };
                nearer(side, nearer(cap(a, -u), cap(b, u)))
            }
        }
    }

    /// The same shape moved up by `dz` (things standing on a raised sidewalk).
    pub fn lifted(&self, dz: f32) -> Shape {
        let up = Vec3::new(0.0, 0.0, dz);
        match *self {
            Shape::Ellipsoid { centre, radii, yaw } => Shape::Ellipsoid {
                centre: centre + up,
                radii,
                yaw,
            },
            Shape::Capsule { a, b, r } => Shape::Capsule {
                a: a + up,
                b: b + up,
                r,
            },
            Shape::Box { centre, half, yaw } => Shape::Box {
                centre: centre + up,
                half,
                yaw,
            },
            Shape::Cylinder { x, y, r, z0, z1 } => Shape::Cylinder {
                x,
                y,
                r,
                z0: z0 + dz,
                z1: z1 + dz,
            },
            Shape::Rod { a, b, r } => Shape::Rod {
                a: a + up,
                b: b + up,
                r,
            },
        }
    }

    pub fn aabb(&self) -> Aabb {
        match *self {
            Shape::Ellipsoid { centre, radii, yaw } => {
                let (s, c) = yaw.sin_cos();
                let hx = ((radii.x * c).powi(2) + (radii.y * s).powi(2)).sqrt();
                let hy = ((radii.x * s).powi(2) + (radii.y * c).powi(2)).sqrt();
                let half = Vec3::new(hx, hy, radii.z);
                Aabb {
                    min: centre - half,
                    max: centre + half,
                }
            }
            Shape::Capsule { a, b, r } => {
                let rr = Vec3::repeat(r);
                Aabb {
                    min: a.inf(&b) - rr,
                    max: a.sup(&b) + rr,
                }
            }
            Shape::Box { centre, half, yaw } => {
                let (s, c) = yaw.sin_cos();
                let hx = half.x * c.abs() + half.y * s.abs();
                let hy = half.x * s.abs() + half.y * c.abs();
                let h = Vec3::new(hx, hy, half.z);
                Aabb {
                    min: centre - h,
                    max: centre + h,
                }
            }
            Shape::Cylinder { x, y, r, z0, z1 } => Aabb {
                min: Vec3::new(x - r, y - r, z0),
                max: Vec3::new(x + r, y + r, z1),
            },
            Shape::Rod { a, b, r } => {
                // A disc of radius r perpendicular to u reaches r·sqrt(1 − u_i²) along axis i.
                let u = (b - a).normalize();
                let e = Vec3::new(
                    r * (1.0 - u.x * u.x).max(0.0).sqrt(),
                    r * (1.0 - u.y * u.y).max(0.0).sqrt(),
                    r * (1.0 - u.z * u.z).max(0.0).sqrt(),
                );
                Aabb {
                    min: a.inf(&b) - e,
                    max: a.sup(&b) + e,
                }
            }
        }
    }
}

/// The ray's entry into the side of the cylinder of radius `r` around segment `a`–`b`
/// (within the segment, ends excluded: the caller's spheres or caps own them).
fn cylinder_side(o: &Vec3, d: &Vec3, a: Vec3, b: Vec3, r: f32) -> Option<Hit> {
    let ba = b - a;
    let oa = o - a;
    let baba = ba.norm_squared();
    let bard = ba.dot(d);
    let baoa = ba.dot(&oa);
    let qa = baba - bard * bard;
    if qa <= 1e-9 * baba {
        return None; // parallel to the axis: only the ends can be hit
    }
    let qb = baba * oa.dot(d) - baoa * bard;
    let qc = baba * oa.norm_squared() - baoa * baoa - r * r * baba;
    let h = qb * qb - qa * qc;
    let t = if h >= 0.0 {
        (-qb - h.sqrt()) / qa
    } else {
        -1.0
    };
    let y = baoa + t * bard;
    (t > T_MIN && y > 0.0 && y < baba).then(|| {
        let p = o + d * t;
        let axis = a + ba * (y / baba);
        Hit {
            t,
            normal: (p - axis).normalize(),
        }
    })
}
