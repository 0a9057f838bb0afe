//! A lattice spec the model cannot build is refused naming what is wrong (never a panic,
//! never a lattice of garbage).

use chahan::{Container, Lattice, LatticeError, LatticeSpec};

/// A square lattice's spacing must be a positive, finite length: 0, −1 cm, NaN and ±∞ are
/// each refused as `BadSpacing` carrying the value given; a positive spacing too fine for
/// the pan is refused for its point count instead, and 1 cm builds.
#[test]
fn a_square_lattice_with_a_spacing_that_is_not_a_positive_length_is_refused_as_bad_spacing() {
    let pan = Container::round_pan();
    for s in [0.0, -0.01, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        match Lattice::new(&pan, LatticeSpec::Square { spacing_m: s }) {
            Err(LatticeError::BadSpacing(got)) => {
                assert!(got.to_bits() == s.to_bits(), "{s}: reported {got}")
            }
            other => panic!("spacing {s}: {:?}", other.map(|l| l.len())),
        }
    }
    assert!(matches!(
        Lattice::new(&pan, LatticeSpec::Square { spacing_m: 1e-6 }),
        Err(LatticeError::TooManyPoints(_))
    ));
    assert!(Lattice::new(&pan, LatticeSpec::Square { spacing_m: 0.01 }).is_ok());
}
