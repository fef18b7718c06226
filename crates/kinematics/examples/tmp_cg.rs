#[path = "../benches/support/instances.rs"]
mod instances;
use stewart_kinematics::assembly::{solve_all, AllOptions};
fn main() {
    let set = instances::instances(16);
    let o = AllOptions {
        parallel: false,
        ..AllOptions::default()
    };
    let _ = solve_all(&set[0].0, &set[0].1, &set[0].2, &o);
    for (b, p, l) in &set {
        std::hint::black_box(solve_all(b, p, l, &o).unwrap());
    }
}
