//! Cost of the survey computation on the simulated hallway: forward chain vs SDP
//! relaxation, and one Umeyama fit.

use criterion::{criterion_group, criterion_main, Criterion};
use footmark_core::geometry::Umeyama;
use footmark_survey::chain::MarkerFitter;
use footmark_survey::instrument::InstrumentSpec;
use footmark_survey::layout::Layout;
use footmark_survey::pipeline::Surveyor;
use footmark_survey::sim::simulate_hallway_survey;
use footmark_survey::Role;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let sim = simulate_hallway_survey(1, &InstrumentSpec::ms50());
    let mut g = c.benchmark_group("hallway_survey");
    for relax in [false, true] {
        let mut s = Surveyor::new(MarkerFitter::new(Layout::default()));
        s.relax = relax;
        let name = if relax {
            "relaxed_sdp"
        } else {
            "forward_chain"
        };
        g.bench_function(name, |b| {
            b.iter(|| s.run(black_box(&sim.forward), Some(black_box(&sim.backward))))
        });
    }
    g.finish();
    let layout = Layout::default();
    let st = &sim.forward.stations[0];
    let pts = st.points_of(1);
    let src: Vec<_> = Role::ALL
        .iter()
        .filter_map(|r| layout.nominal(1, *r))
        .collect();
    let dst: Vec<_> = pts.iter().map(|p| p.p_station).collect();
    c.bench_function("umeyama_5_points", |b| {
        b.iter(|| Umeyama::default().align(black_box(&src), black_box(&dst)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
