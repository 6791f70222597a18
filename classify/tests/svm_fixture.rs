//! The trained SVM stays bit-identical: models trained on fixed seeded data are compared,
//! as JSON (shortest round-trip floats, so equal text is equal bits), with the models the
//! solver produced when the fixtures were written (tests/data/svm_*.json, written by the
//! SMO of main before the solver was split into steps, issue #15).
//!
//! `FOOTMARK_BLESS=1 cargo test -p footmark-classify --test svm_fixture` rewrites the
//! fixtures (only when the solver is meant to change).

use footmark_classify::{FeatureMatrix, Svm, SvmParams};
use rand::{Rng, SeedableRng};
use std::path::PathBuf;

/// `per_class` rows of `dim` values for each of three overlapping classes (class
/// centres 0.8 apart along the first axes, unit spread), in class order.
fn data(seed: u64, dim: usize, per_class: usize) -> (FeatureMatrix, Vec<usize>) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut x = FeatureMatrix::new(dim);
    let mut y = Vec::new();
    for class in 0..3 {
        for _ in 0..per_class {
            let row: Vec<f64> = (0..dim)
                .map(|d| {
                    let centre = if d % 3 == class { 0.8 } else { 0.0 };
                    centre + rng.gen_range(-1.0..1.0) + rng.gen_range(-1.0..1.0)
                })
                .collect();
            assert!(x.push(&row));
            y.push(class);
        }
    }
    (x, y)
}

fn check(name: &str, x: &FeatureMatrix, y: &[usize], p: &SvmParams) {
    let svm = Svm::train(x, y, 3, p).unwrap();
    let json = serde_json::to_string_pretty(&svm).unwrap() + "\n";
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("tests/data/{name}.json"));
    if std::env::var_os("FOOTMARK_BLESS").is_some() {
        std::fs::write(&path, &json).unwrap();
    }
    let want = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (FOOTMARK_BLESS=1 writes it)", path.display()));
    assert!(
        json == want,
        "{name}: the trained model differs from {}",
        path.display()
    );
    // the fixture has bounded and free support vectors in every machine, so the test
    // reaches both clipping branches and rho from free vectors
    assert!(svm
        .pairs
        .iter()
        .all(|m| m.iterations > 10 && m.coef.len() > 5));
}

/// Short feature vectors: kernel columns computed on demand, with the least recently
/// used evicted (1 MiB holds 436 columns of the 600 + 600 rows of a pair).
#[test]
fn column_cache_solver_is_unchanged() {
    let (x, y) = data(11, 6, 600);
    let p = SvmParams {
        gamma: 0.3,
        c: 2.0,
        cache_mib: 1,
        ..SvmParams::default()
    };
    check("svm_columns", &x, &y, &p);
}

/// Long feature vectors: the whole kernel matrix at once (one matrix product).
#[test]
fn full_kernel_solver_is_unchanged() {
    let (x, y) = data(12, 130, 40);
    let p = SvmParams {
        gamma: 1.0 / 130.0,
        ..SvmParams::default()
    };
    check("svm_full_kernel", &x, &y, &p);
}
