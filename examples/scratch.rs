use dynbook::derive::{DeriveOptions, derive_robot};
use dynbook::robot::Model;
fn main() {
    for f in std::env::args().skip(1) {
        let model = Model::load(&f).unwrap();
        let t0 = std::time::Instant::now();
        let r = derive_robot(&model, DeriveOptions::default());
        let dt = t0.elapsed();
        match r {
            Ok(d) => {
                let terms: usize = d.model.m.iter().map(|e| e.n_terms()).sum();
                println!("{f}: {:?}, M terms {terms}, max err {:.2e}", dt, d.verification.max_rel_error);
                if d.model.n <= 3 {
                    for k in 0..d.model.n { for j in k..d.model.n { println!("  m{}{} = {}", k+1, j+1, d.model.m[(k,j)].to_latex()); } }
                    for k in 0..d.model.n { println!("  c{} = {}", k+1, d.model.c[k].to_latex()); println!("  g{} = {}", k+1, d.model.g[k].to_latex()); }
                }
            }
            Err(e) => println!("{f}: ERROR {e}"),
        }
    }
}
