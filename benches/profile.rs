//! What the profiler costs a frame: the spans a game frame records (eight,
//! two of them nested), with the profiler on and off.

use criterion::{Criterion, criterion_group, criterion_main};
use zoetrope::profile::Profiler;

fn frame(p: &mut Profiler) {
    p.begin_frame();
    p.begin("events");
    p.end();
    p.begin("update");
    p.end_with_count(1);
    p.begin("prepare");
    p.scope("animation", |_| {});
    p.scope("behaviour", |_| {});
    p.end();
    p.begin("render");
    p.scope("encode", |_| {});
    p.end();
    p.begin("present");
    p.end();
    p.end_frame();
}

fn overhead(c: &mut Criterion) {
    let mut on = Profiler::new(true);
    c.bench_function("profile/frame_of_8_spans_on", |b| b.iter(|| frame(&mut on)));
    let mut off = Profiler::new(false);
    c.bench_function("profile/frame_of_8_spans_off", |b| {
        b.iter(|| frame(&mut off))
    });
    let mut all = Profiler::new(true).record_all();
    c.bench_function("profile/frame_of_8_spans_recording_all", |b| {
        b.iter(|| frame(&mut all))
    });
}

criterion_group!(benches, overhead);
criterion_main!(benches);
