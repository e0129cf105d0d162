//! The fuzz targets (`fuzz/src/lib.rs`) on stable Rust: every committed corpus input, then
//! two seconds per target of inputs mutated from it (byte flips, insertions, deletions,
//! splices; seeded, so a failure repeats). The coverage-guided runs are `cargo fuzz run`.

#[path = "../fuzz/src/lib.rs"]
mod targets;

use std::path::PathBuf;
use std::time::{Duration, Instant};

type Target = fn(&[u8]);

const TARGETS: [(&str, Target); 4] = [
    ("scenario", targets::scenario),
    ("movingai", targets::movingai),
    ("nav2", targets::nav2),
    ("plan", targets::plan),
];

fn corpus(name: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/corpus")
        .join(name);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap();
            (p, bytes)
        })
        .collect()
}

#[test]
fn every_corpus_input_runs_clean() {
    for (name, target) in TARGETS {
        let inputs = corpus(name);
        assert!(!inputs.is_empty(), "no corpus for {name}");
        for (path, bytes) in inputs {
            let t = Instant::now();
            eprintln!("{name}: {}", path.display());
            target(&bytes);
            assert!(
                t.elapsed() < Duration::from_secs(20),
                "{}: {:?}",
                path.display(),
                t.elapsed()
            );
        }
    }
}

/// A small deterministic generator.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 33
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

fn mutate(rng: &mut Lcg, input: &[u8], other: &[u8]) -> Vec<u8> {
    let mut v = input.to_vec();
    for _ in 0..=rng.below(4) {
        let at = rng.below(v.len() + 1);
        match rng.below(5) {
            0 if !v.is_empty() => {
                let i = at.min(v.len() - 1);
                v[i] ^= 1 << rng.below(8);
            }
            1 => v.insert(at, rng.next() as u8),
            2 if at < v.len() => {
                let n = rng.below(16).min(v.len() - at);
                v.drain(at..at + n);
            }
            3 => {
                // Digits and the characters the formats are made of.
                let alphabet = b"0123456789-.eE,[]{}\":# @\n";
                let b = alphabet[rng.below(alphabet.len())];
                v.insert(at, b);
            }
            _ => {
                let from = rng.below(other.len() + 1);
                let n = rng.below(64).min(other.len() - from);
                v.splice(at..at, other[from..from + n].iter().copied());
            }
        }
    }
    v
}

#[test]
fn mutated_corpus_inputs_run_clean() {
    let seconds: u64 = std::env::var("MRRT_FUZZ_SECONDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2);
    for (k, (name, target)) in TARGETS.into_iter().enumerate() {
        let inputs = corpus(name);
        let mut rng = Lcg(0x5eed + k as u64);
        let end = Instant::now() + Duration::from_secs(seconds);
        let mut runs = 0u64;
        while Instant::now() < end {
            let a = &inputs[rng.below(inputs.len())].1;
            let b = &inputs[rng.below(inputs.len())].1;
            let input = mutate(&mut rng, a, b);
            let caught = std::panic::catch_unwind(|| target(&input));
            if caught.is_err() {
                let keep = std::env::temp_dir().join(format!("mrrt-fuzz-{name}-{runs}"));
                std::fs::write(&keep, &input).unwrap();
                panic!("{name}: input {} failed", keep.display());
            }
            runs += 1;
        }
        eprintln!("{name}: {runs} mutated inputs");
    }
}
