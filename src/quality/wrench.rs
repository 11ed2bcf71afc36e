//! Contact wrenches: the tangent convention, the friction pyramid and the soft-finger
//! torsion wrenches (docs/quality.md, "Contact wrenches").

use super::params::QualityParams;
use crate::force::{Contact, Real, Vec3};

/// One wrench `(fx, fy, fz, tx, ty, tz)`, the torque already divided by the torque scale.
pub type Wrench = [Real; 6];

/// How the tangents `t1`, `t2` of a contact are chosen, so that another program can rebuild
/// exactly the same pyramid edges.
pub const TANGENT_CONVENTION: &str = "n is the unit inward normal (minus the outward surface \
normal); t1 is the unit component of (reference - position) orthogonal to n when that component \
is longer than 1e-6 times |reference - position|, otherwise the unit component of (1,0,0) \
orthogonal to n when longer than 1e-6, otherwise that of (0,1,0); t2 = n x t1; edge k of m \
(k = 0..m-1) is n + mu (cos(2 pi k/m) t1 + sin(2 pi k/m) t2), the force of unit normal component, \
and its wrench is (f, (position - reference) x f / torque_scale).";

/// How a soft contact's torsion enters the hull, in a sentence another program can follow.
pub const SOFT_CONVENTION: &str = "a soft contact with torsional friction length gamma > 0 adds \
the two wrenches of unit normal force and full torsion, (n, ((position - reference) x n +/- \
gamma n) / torque_scale); gamma = 0 adds nothing (a point contact); mu = 0 gives the single edge n.";

/// Relative length below which a projected direction is taken as zero (see
/// [`TANGENT_CONVENTION`]).
const TANGENT_EPS: Real = 1e-6;

/// The unit tangents `(t1, t2)` of a contact with unit inward normal `n` at `position`
/// ([`TANGENT_CONVENTION`]). Tied to the reference point so that moving the contacts and the
/// reference together moves the pyramids with them (epsilon is then invariant).
pub fn tangents(n: &Vec3, position: &Vec3, reference: &Vec3) -> (Vec3, Vec3) {
    let r = reference - position;
    let rt = r - n * n.dot(&r);
    let t1 = if rt.norm() > TANGENT_EPS * r.norm() && rt.norm() > 0.0 {
        rt.normalize()
    } else {
        let x = Vec3::x();
        let xt = x - n * n.dot(&x);
        if xt.norm() > TANGENT_EPS {
            xt.normalize()
        } else {
            let y = Vec3::y();
            (y - n * n.dot(&y)).normalize()
        }
    };
    (t1, n.cross(&t1))
}

/// The unit inward normal of a contact, or why the contact cannot be scored.
pub fn inward_normal(c: &Contact) -> Result<Vec3, &'static str> {
    let n = c.normal.ok_or("no normal")?;
    let len = n.norm();
    if !(len.is_finite() && len > 0.0) {
        return Err("a zero or non-finite normal");
    }
    Ok(-n / len)
}

/// Checks one contact and answers its unit inward normal.
pub fn check_contact(c: &Contact) -> Result<Vec3, &'static str> {
    if !c.position.iter().all(|v| v.is_finite()) {
        return Err("a non-finite contact position");
    }
    let n = inward_normal(c)?;
    if !(c.mu.is_finite() && c.mu >= 0.0) {
        return Err("a negative or non-finite friction coefficient");
    }
    let g = c.model.gamma();
    if !(g.is_finite() && g >= 0.0) {
        return Err("a negative or non-finite torsional friction length");
    }
    Ok(n)
}

/// The wrench of a force `f` at `p` about the reference, torque divided by the torque scale.
#[inline]
fn wrench(f: &Vec3, p: &Vec3, params: &QualityParams) -> Wrench {
    let t = (p - params.reference).cross(f) / params.torque_scale;
    [f.x, f.y, f.z, t.x, t.y, t.z]
}

/// Appends the wrenches of one contact to `out`: the `m` pyramid edges with unit normal force
/// (one wrench, the normal, when `mu = 0`), and for a soft contact with `gamma > 0` the two
/// torsion wrenches `(n, (r x n ± gamma n) / torque_scale)`.
pub fn push_contact_wrenches(c: &Contact, n: &Vec3, params: &QualityParams, out: &mut Vec<Wrench>) {
    let m = params.cone_edges;
    if c.mu == 0.0 {
        out.push(wrench(n, &c.position, params));
    } else {
        let (t1, t2) = tangents(n, &c.position, &params.reference);
        let step = std::f64::consts::TAU / m as Real;
        for k in 0..m {
            let (s, co) = (step * k as Real).sin_cos();
            let f = n + (t1 * co + t2 * s) * c.mu;
            out.push(wrench(&f, &c.position, params));
        }
    }
    let gamma = c.model.gamma();
    if gamma > 0.0 {
        let base = wrench(n, &c.position, params);
        let tz = n * (gamma / params.torque_scale);
        for sign in [1.0, -1.0] {
            out.push([
                base[0],
                base[1],
                base[2],
                base[3] + sign * tz.x,
                base[4] + sign * tz.y,
                base[5] + sign * tz.z,
            ]);
        }
    }
}

/// All contact wrenches of a grasp in contact order (the points whose hull the measures
/// use), or why the grasp cannot be scored.
pub fn contact_wrenches(
    contacts: &[Contact],
    params: &QualityParams,
) -> Result<Vec<Wrench>, &'static str> {
    params.validate()?;
    if contacts.is_empty() {
        return Err("no contacts");
    }
    let mut out = Vec::with_capacity(contacts.len() * (params.cone_edges + 2));
    for c in contacts {
        let n = check_contact(c)?;
        push_contact_wrenches(c, &n, params, &mut out);
    }
    Ok(out)
}
