//! Classifier model reader: no panic; an accepted model has a valid kernel and classes.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = std::path::Path::new("fuzz.json");
    if let Ok(m) = footmark_classify::Model::from_json(text, path) {
        assert!(m.svm.gamma > 0.0);
        assert!(m.normaliser.scale.iter().all(|s| *s > 0.0));
        assert!(m.svm.sv_class.iter().all(|&c| c < m.classes.len()));
    }
});
