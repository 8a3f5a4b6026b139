//! External benchmarks of the potential-flow models (issue 4): Lee, Price & Wong (1999),
//! Hodges & Pierce (2011), Theodorsen's function, Wagner's indicial lift.

use stallflutter::{Case, Model};

fn case(name: &str) -> Case {
    let path = format!("{}/../../cases/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    Case::from_toml_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Lee, Price & Wong (1999): linear flutter U* = 6.2851 with Wagner (Jones) aerodynamics.
#[test]
fn lee_price_wong_linear_flutter_speed() {
    let model = Model::new(&case("lee-price-wong-1999")).unwrap();
    let r = model.flutter(0.0).unwrap();
    let v = r.reduced_velocity().expect("flutters");
    eprintln!("LPW U* = {v:.6}");
    assert!(rel(v, 6.2851) < 5e-4, "U* = {v}, expected 6.2851 +- 0.05 %");
}

/// The `wagner` model's circulatory lift after a unit step in angle of attack (held, `q = 0`)
/// is `2 pi phi(s)` with Jones's `phi(s) = 1 - 0.165 e^{-0.0455 s} - 0.335 e^{-0.3 s}`.
#[test]
fn wagner_indicial_lift_is_jones_function() {
    use stallflutter::aero::potential::{wagner_jones, Wagner};
    use stallflutter::aero::{AeroInput, AeroModel, Branch};
    let (u, chord) = (12.0, 0.4);
    let b = 0.5 * chord;
    let m = Wagner::new(u, chord, 0.3, b);
    let alpha = 1.0;
    let inp = AeroInput {
        alpha,
        q: 0.0,
        alpha_dot: 0.0,
    };
    // RK4 on the two states from rest (flow settled at alpha = 0) up to s = 60 semichords.
    let mut x = [0.0f64; 2];
    let dt = 1e-3;
    let f = |x: &[f64; 2]| {
        let mut d = [0.0; 2];
        m.derivatives(x, &inp, &(), Branch::AsWritten, &mut d);
        d
    };
    let mut worst = 0.0f64;
    for n in 0..=((60.0 * b / u) / dt) as usize {
        let t = n as f64 * dt;
        let s = u * t / b;
        let cl = m.loads(&x, alpha, 0.0, &(), Branch::AsWritten).cl;
        worst = worst.max((cl / (2.0 * std::f64::consts::PI) - wagner_jones(s)).abs());
        let k1 = f(&x);
        let k2 = f(&[x[0] + 0.5 * dt * k1[0], x[1] + 0.5 * dt * k1[1]]);
        let k3 = f(&[x[0] + 0.5 * dt * k2[0], x[1] + 0.5 * dt * k2[1]]);
        let k4 = f(&[x[0] + dt * k3[0], x[1] + dt * k3[1]]);
        for i in 0..2 {
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    // RK4 with dt = 1e-3 s (0.06 semichords) is accurate to ~1e-10 here.
    assert!(worst < 1e-9, "max |Cl/2pi - phi(s)| = {worst:e}");
}
