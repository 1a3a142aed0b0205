//! Grading a class: 200 answer files against one key (every kind of exercise once), in
//! memory (`grade_class` and the report files) and end to end through the binary
//! (`dynbook grade --answers DIR --out REPORT_DIR`: reading, grading, writing).

use std::collections::BTreeMap;

use criterion::{Criterion, criterion_group, criterion_main};
use dynbook::exercise::{Expected, Key, generate, grade, render};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const STUDENTS: usize = 200;

/// A student's answers: per entry the key, an equivalent rewrite, a 7-digit decimal
/// form (the numeric comparison), a sign error, or nothing.
fn answers(key: &Key, rng: &mut ChaCha8Rng) -> String {
    let mut out = BTreeMap::new();
    let pick = |t: &str, rng: &mut ChaCha8Rng| -> serde_json::Value {
        match rng.random_range(0..5) {
            0 | 1 => t.into(),
            2 => format!("({t}) + cos(q1)^2 - 1 + sin(q1)^2").into(),
            3 => format!("1.0000001*({t})").into(),
            _ => format!("-({t})").into(),
        }
    };
    for s in &key.slots {
        if rng.random_range(0..10) == 0 {
            continue;
        }
        let v: serde_json::Value = match &s.expected {
            Expected::Expr { text, .. } => pick(text, rng),
            Expected::Matrix { entries, .. } => entries
                .iter()
                .map(|r| r.iter().map(|e| pick(&e.text, rng)).collect::<Vec<_>>())
                .collect::<Vec<_>>()
                .into(),
            Expected::Number { value, .. } => (value * rng.random_range(0.998..1.002)).into(),
            Expected::Choice { value, .. } => value.clone().into(),
            Expected::Joints { text, .. } => text.clone().into(),
            Expected::Coefficients { entries, .. } => entries
                .iter()
                .map(|e| e.text.clone())
                .collect::<Vec<_>>()
                .into(),
            Expected::Regressor { entries, .. } => entries
                .iter()
                .map(|r| r.iter().map(|e| e.text.clone()).collect::<Vec<_>>())
                .collect::<Vec<_>>()
                .into(),
        };
        out.insert(s.id.clone(), v);
    }
    serde_json::to_string(&out).unwrap()
}

fn bench_grading(c: &mut Criterion) {
    let sheet = generate(7, 9, &[]).unwrap();
    let key = sheet.key();
    let mut rng = ChaCha8Rng::seed_from_u64(200);
    let files: Vec<(String, Result<String, String>)> = (0..STUDENTS)
        .map(|k| (format!("student{k:03}.json"), Ok(answers(&key, &mut rng))))
        .collect();
    let mut group = c.benchmark_group("grading");
    group.sample_size(10);
    group.bench_function("grade_class 200 answer files (in memory)", |b| {
        b.iter(|| grade::grade_class(&key, &files, vec![]).files())
    });

    let tmp = tempfile::tempdir().unwrap();
    let key_path = tmp.path().join("key.json");
    std::fs::write(&key_path, render::key_json(&sheet).unwrap()).unwrap();
    let dir = tmp.path().join("answers");
    std::fs::create_dir(&dir).unwrap();
    for (name, text) in &files {
        std::fs::write(dir.join(name), text.as_ref().unwrap()).unwrap();
    }
    let out = tmp.path().join("report");
    group.bench_function("dynbook grade --answers DIR (200 files, end to end)", |b| {
        b.iter(|| {
            let o = std::process::Command::new(env!("CARGO_BIN_EXE_dynbook"))
                .args(["grade", "--key"])
                .arg(&key_path)
                .arg("--answers")
                .arg(&dir)
                .arg("--out")
                .arg(&out)
                .output()
                .unwrap();
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        })
    });
    group.finish();
}

criterion_group!(benches, bench_grading);
criterion_main!(benches);
