//! Detection on the three real photographs against the AprilTag project's reference corners.

mod common;

use footmark_tags::{DetectorConfig, GrayImage, TagDetector};
use nalgebra::Point2;

struct Reference {
    id: u32,
    corners: [Point2<f64>; 4],
}

/// Parse `id, (x y), (x y), (x y), (x y)` lines.
fn read_reference(text: &str) -> Vec<Reference> {
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let cleaned: String = l
                .chars()
                .map(|c| {
                    if c == '(' || c == ')' || c == ',' {
                        ' '
                    } else {
                        c
                    }
                })
                .collect();
            let v: Vec<f64> = cleaned
                .split_whitespace()
                .map(|s| s.parse::<f64>().unwrap())
                .collect();
            assert_eq!(v.len(), 9, "line {l}");
            Reference {
                id: v[0] as u32,
                corners: [
                    Point2::new(v[1], v[2]),
                    Point2::new(v[3], v[4]),
                    Point2::new(v[5], v[6]),
                    Point2::new(v[7], v[8]),
                ],
            }
        })
        .collect()
}

#[test]
fn real_photos_match_reference_corners() {
    let dir = common::shared_dir().join("data/apriltag-photos");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "jpg"))
        .collect();
    names.sort();
    assert_eq!(names.len(), 3);
    let mut det = TagDetector::new(DetectorConfig {
        decimation: 1.0,
        refine_edges: false,
        ..DetectorConfig::default()
    })
    .unwrap();
    for jpg in names {
        let refs = read_reference(&std::fs::read_to_string(jpg.with_extension("txt")).unwrap());
        assert!(refs.len() >= 10);
        let img = GrayImage::read(&jpg).unwrap();
        let found = det.detect(&img).unwrap();
        let mut missed = 0;
        let mut worst: f64 = 0.0;
        for r in &refs {
            let m = found.iter().find(|d| {
                d.id == r.id
                    && d.corners
                        .iter()
                        .zip(&r.corners)
                        .all(|(a, b)| (a - b).norm() < 1.0)
            });
            match m {
                Some(d) => {
                    for (a, b) in d.corners.iter().zip(&r.corners) {
                        worst = worst.max((a - b).norm());
                    }
                }
                None => missed += 1,
            }
        }
        eprintln!(
            "{}: {} reference tags, {} found, {} missed, worst corner {:.4} px",
            jpg.display(),
            refs.len(),
            found.len(),
            missed,
            worst
        );
        assert!(
            missed <= 1,
            "{}: {missed} reference tags missed",
            jpg.display()
        );
    }
}
