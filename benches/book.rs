//! Building the whole workbook (directive expansion, derivations with their checks,
//! MathML conversion and the mdBook HTML renderer), and rendering one homework item.

use criterion::{Criterion, criterion_group, criterion_main};
use dynbook::homework::Catalog;
use dynbook::page::Format;

#[path = "../tests/common/workbook.rs"]
mod workbook;

use workbook::copy_workbook;

fn bench_book(c: &mut Criterion) {
    let tmp = tempfile::tempdir().unwrap();
    let book = copy_workbook(tmp.path());
    let mut group = c.benchmark_group("book");
    group.sample_size(10);
    group.bench_function("build whole workbook", |b| {
        b.iter(|| dynbook::book::build(&book, Catalog::embedded().unwrap()).unwrap())
    });
    group.finish();

    let catalog = Catalog::embedded().unwrap();
    c.bench_function("homework steiner to markdown", |b| {
        b.iter(|| catalog.render("steiner", Format::Md, true).unwrap())
    });
}

criterion_group!(benches, bench_book);
criterion_main!(benches);
