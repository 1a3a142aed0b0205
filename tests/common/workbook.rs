//! A private copy of the workbook (book/ and the robot files its chapters derive) in a
//! temporary folder, for tests and benches that build it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// Copies `from` into `to` recursively, leaving out build output.
pub fn copy_dir(from: &Path, to: &Path) {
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

/// Copies the workbook into `tmp` and returns the path of the copied book folder.
pub fn copy_workbook(tmp: &Path) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let book = tmp.join("book");
    copy_dir(&root.join("book"), &book);
    // Chapters derive the models of the robot files beside the book.
    copy_dir(&root.join("robots"), &tmp.join("robots"));
    book
}
