//! Building the whole workbook (directive expansion, derivations with their checks,
//! MathML conversion and the mdBook HTML renderer), and rendering one homework item.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use dynbook::homework::Catalog;
use dynbook::render::Format;

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            if entry.file_name() != "build" {
                copy_dir(&entry.path(), &target);
            }
        } else {
            std::fs::copy(entry.path(), &target).unwrap();
        }
    }
}

fn bench_book(c: &mut Criterion) {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("book");
    let tmp = tempfile::tempdir().unwrap();
    let book = tmp.path().join("book");
    copy_dir(&src, &book);
    // Chapters derive the models of the robot files beside the book.
    copy_dir(&src.join("../robots"), &tmp.path().join("robots"));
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
