//! `pislerp import ulog` on the 4 MB PX4 fixture (`fixtures/ulog/sample.ulg`: 68.9 s, 17,070 IMU
//! samples at 250 Hz, the magnetometer inside `sensor_combined`, EKF2's attitude): parsing with
//! `px4-ulog`, placing the sensors on the IMU rows, and writing the stream CSV into memory (the
//! command's whole job but the final file write).
//!
//! `cargo bench -p pislerp-benches --bench import`.

use std::path::Path;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use pislerp_harness::import::sensor_log::Window;
use pislerp_harness::import::ulog::read_ulog;
use pislerp_harness::io::stream::write_stream;

fn bench_import(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures/ulog/sample.ulg");
    let rows = read_ulog(&path).unwrap().log.rows(Window::default(), "sample.ulg").unwrap();
    let mut group = c.benchmark_group("import");
    group.throughput(Throughput::Elements(rows.len() as u64));
    group.bench_function("ulog-sample-4MB", |b| {
        b.iter(|| {
            let imported = read_ulog(&path).unwrap();
            let rows = imported.log.rows(Window::default(), "sample.ulg").unwrap();
            let mut out = Vec::with_capacity(8 << 20);
            write_stream(&rows, &mut out).unwrap();
            out.len()
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench_import
}
criterion_main!(benches);
