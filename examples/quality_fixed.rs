//! Prints graspd's epsilon and hull volume for the fixed grasp that
//! `benches/quality_scipy.py` scores with scipy, so `benches/quality_scipy.sh` can set the two
//! side by side: three point contacts on a 5 cm sphere, mu 0.5, 8 edges, torque scale 5 cm,
//! moments about an off-centre centre of mass.
//!
//!     cargo run --release --example quality_fixed

use graspd::force::{Contact, Vec3};
use graspd::quality::{QualityParams, TANGENT_CONVENTION, evaluate};

fn main() {
    let radius = 0.05;
    let dirs = [
        Vec3::new(1.0, 0.1, 0.2),
        Vec3::new(-0.5, 0.85, -0.1),
        Vec3::new(-0.45, -0.8, 0.15),
    ];
    let contacts: Vec<Contact> = dirs
        .iter()
        .map(|d| {
            let u = d.normalize();
            Contact::point(u * radius, Some(u), 0.5)
        })
        .collect();
    let params = QualityParams {
        cone_edges: 8,
        torque_scale: radius,
        reference: Vec3::new(0.002, -0.001, 0.003),
    };
    let q = evaluate(&contacts, &params);
    println!("tangents: {TANGENT_CONVENTION}");
    println!("graspd epsilon {:.15e} volume {:.15e}", q.epsilon, q.volume);
}
